// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// reid_eval's command line: options, their parsing (--flag VALUE and --flag=VALUE), and the
// checks made before a run starts (output files writable, option combinations meaningful).

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace reid_eval {

struct Options {
  bool demo = false;
  std::vector<std::string> datasets;  // KIND:PATH
  std::vector<std::string> methods;
  int shots = 0;   // 0 = the protocol's
  int trials = 0;  // 0 = the protocol's
  std::uint64_t seed = 42;
  int identities = 10;
  int frames = 20;
  int width = 640, height = 480;
  float radius_m = 0.f;   // R of SPS Eq. 1; 0 = the keypoint source's default
  bool flann = false;     // match through a FLANN index instead of brute force
  bool open_set = false;  // hold identities out of each trial's gallery; report DIR at FAR (open_set_eval.hpp)
  int held_out = 0;       // identities held out per trial; 0 = kDefaultHeldOutShare of them
  std::string json, csv, plot;
};

/// A method name with its one-line description and what it needs of the data.
struct MethodInfo {
  std::string name, what;
  bool needs_colour = false, needs_skeleton = false, needs_depth = false;  ///< depth: depth images and person masks
};

/// A dataset kind with its one-line description.
struct KindInfo {
  std::string kind, what;
};

[[noreturn]] inline void bad_args(const std::string& msg) {
  std::cerr << "reid_eval: " << msg << "\n(see reid_eval --help)\n";
  std::exit(2);
}

/// "reid: file: what" -> "file: what": reid::Error's prefix would double reid_eval's own.
[[nodiscard]] inline std::string without_prefix(std::string_view what) {
  if (what.substr(0, 6) == "reid: ") what.remove_prefix(6);
  return std::string(what);
}

inline long parse_int(const std::string& flag, const std::string& v, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0 || x < lo || x > hi)
    bad_args(flag + " needs a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got '" + v +
             "'");
  return x;
}

/// Checks that `path` can be written (its folder exists and is writable, the file is writable when
/// it exists) without changing it: a file that did not exist is created and removed again.
/// Returns an empty string when it can, else the reason with errno's text.
[[nodiscard]] inline std::string check_writable(const std::string& path) {
  const bool existed = ::access(path.c_str(), F_OK) == 0;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return std::string("cannot open for writing: ") + std::strerror(errno);
  ::close(fd);
  if (!existed) ::unlink(path.c_str());
  return {};
}

template <class Usage, class Methods, class Kinds>
Options parse(int argc, char** argv, Usage usage, const Methods& methods, const Kinds& kinds) {
  Options o;
  bool shots_given = false, trials_given = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    std::string inline_value;
    bool has_inline = false;
    if (a.rfind("--", 0) == 0) {
      const auto eq = a.find('=');
      if (eq != std::string::npos) {
        inline_value = a.substr(eq + 1);
        a = a.substr(0, eq);
        has_inline = true;
      }
    }
    auto value = [&]() -> std::string {
      if (has_inline) return inline_value;
      if (i + 1 >= argc) bad_args(a + " needs a value");
      return argv[++i];
    };
    auto no_value = [&] {
      if (has_inline) bad_args(a + " takes no value, got '" + a + "=" + inline_value + "'");
    };
    if (a == "--help" || a == "-h") {
      no_value();
      usage(std::cout);
      std::exit(0);
    } else if (a == "--demo") {
      no_value();
      o.demo = true;
    } else if (a == "--dataset") {
      o.datasets.push_back(value());
    } else if (a == "--method") {
      o.methods.push_back(value());
    } else if (a == "--shots") {
      o.shots = static_cast<int>(parse_int(a, value(), 1, 100000));
      shots_given = true;
    } else if (a == "--trials") {
      o.trials = static_cast<int>(parse_int(a, value(), 1, 1000));
      trials_given = true;
    } else if (a == "--seed") {
      o.seed = static_cast<std::uint64_t>(parse_int(a, value(), 0, 2147483647L));
    } else if (a == "--identities") {
      o.identities = static_cast<int>(parse_int(a, value(), 2, 1000));
    } else if (a == "--frames") {
      o.frames = static_cast<int>(parse_int(a, value(), 1, 10000));
    } else if (a == "--size") {
      const std::string v = value();
      const auto x = v.find('x');
      if (x == std::string::npos) bad_args("--size needs WxH, e.g. 1280x960, got '" + v + "'");
      o.width = static_cast<int>(parse_int("--size width", v.substr(0, x), 64, 8192));
      o.height = static_cast<int>(parse_int("--size height", v.substr(x + 1), 64, 8192));
    } else if (a == "--radius") {
      const std::string v = value();
      char* end = nullptr;
      o.radius_m = std::strtof(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(o.radius_m > 0.f && o.radius_m < 2.f))
        bad_args("--radius needs a metric radius R of Eq. 1 in metres, 0 < R < 2, got '" + v + "'");
    } else if (a == "--matcher") {
      const std::string v = value();
      if (v != "bruteforce" && v != "flann") bad_args("--matcher is bruteforce or flann, got '" + v + "'");
      o.flann = v == "flann";
    } else if (a == "--open-set") {
      no_value();
      o.open_set = true;
    } else if (a == "--held-out") {
      o.held_out = static_cast<int>(parse_int(a, value(), 1, 100000));
    } else if (a == "--json") {
      o.json = value();
    } else if (a == "--csv") {
      o.csv = value();
    } else if (a == "--plot") {
      o.plot = value();
    } else if (a.rfind("-", 0) != 0 && a.find(':') == std::string::npos) {
      bad_args("unexpected argument '" + a + "': a dataset is given as --dataset KIND:PATH");
    } else {
      bad_args("unknown argument '" + a + "'");
    }
  }
  (void)shots_given;
  (void)trials_given;
  if (o.held_out > 0 && !o.open_set)
    bad_args("--held-out K holds identities out of the gallery for the open-set evaluation: give --open-set too");
  if (o.demo == !o.datasets.empty()) bad_args("give exactly one of --demo or --dataset KIND:PATH");
  if (o.demo) o.datasets = {"synth:easy", "synth:hard"};
  std::string kind_list;
  for (const auto& k : kinds) kind_list += (kind_list.empty() ? "" : ", ") + k.kind;
  for (const auto& spec : o.datasets) {
    const auto colon = spec.find(':');
    if (colon == std::string::npos)
      bad_args("expected KIND:PATH for --dataset, got '" + spec + "'; kinds: " + kind_list);
    const std::string kind = spec.substr(0, colon);
    const bool known = std::any_of(kinds.begin(), kinds.end(), [&](const KindInfo& k) { return k.kind == kind; });
    if (!known) bad_args("unknown dataset kind '" + kind + "' in '" + spec + "'; kinds: " + kind_list);
    if (colon + 1 == spec.size()) bad_args("no PATH after '" + kind + ":' in '" + spec + "'");
  }
  for (const auto& m : o.methods) {
    const bool known = std::any_of(methods.begin(), methods.end(), [&](const MethodInfo& e) { return e.name == m; });
    if (!known) bad_args("unknown method '" + m + "'");
  }
  // Outputs are checked now, not after a run of minutes.
  for (const auto& [flag, path] :
       {std::pair<std::string, std::string>{"--json", o.json}, {"--csv", o.csv}, {"--plot", o.plot}}) {
    if (path.empty()) continue;
    const std::string why = check_writable(path);
    if (!why.empty()) bad_args(flag + " " + path + ": " + why);
  }
  return o;
}

}  // namespace reid_eval
