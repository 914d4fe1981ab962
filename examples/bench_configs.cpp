// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
//
// The benchmark matrix of the configurations reid ships: every 2D descriptor (SIFT, SURF, BRIEF, ORB,
// FREAK), the 3D ones (FPFH, SHOT) and the custom descriptor of examples/custom_descriptor.hpp, each x
// TJ/AJ/NHF x brute-force/FLANN gallery x single-frame/vote, and each 2D descriptor on joints placed
// from person crops (<d>-crop-aj / -crop-aj-nhf, for crop data sets without skeletons), registered through
// reid/bench/pipeline_bench.hpp from the type lists of bench/matrix.hpp (one translation unit per
// descriptor family). Speed and accuracy come out of one run; pick a subset with --benchmark_filter:
//
//   bench_configs --benchmark_filter='extract/(sift|orb)-tj-bf-vote' --benchmark_out=m.json
//   bench_configs --data=synth:hard --gallery_sizes=50,0 --benchmark_filter=-nhf-
//   benchmarks/ratios.py --configs m.json --sort rank1 --pareto pareto.png
//
// Own options (before Google Benchmark's): --data=synth:easy|synth:hard|KIND:PATH (any dataset kind
// reid_eval reads with Kinect v1 joints: skeleton configurations need skeletons, crop ones any images), --identities=N
// and --frames=N (the demo's people and frames a sequence; --frames also caps the frames a dataset sequence gives),
// --gallery_sizes=N,N,... (signatures; 0 = the whole gallery of the data). allocs_* counters come from
// the replaced operator new of tests/support/allocation_counter.hpp, installed below.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "bench/matrix.hpp"
#include "eval/datasets.hpp"
#include "support/allocation_counter.hpp"

namespace {

struct Args {
  std::string data = "synth:easy";
  int identities = 10, frames = 10;
  std::vector<std::size_t> sizes{0};
};

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "bench_configs: " << why
            << "\n  own options: --data=synth:easy|synth:hard|KIND:PATH --identities=N --frames=N "
               "--gallery_sizes=N,N (0 = all)\n  then Google Benchmark's (--benchmark_filter=REGEX, "
               "--benchmark_out=FILE, ...)\n";
  std::exit(2);
}

int positive(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || x < 0 || x > 100000) usage(flag + " needs a whole number, got '" + v + "'");
  return static_cast<int>(x);
}

/// Takes our options out of argv (Google Benchmark rejects flags it does not know).
Args parse(int& argc, char** argv) {
  Args a;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const auto value = [&](const std::string& flag) -> std::string {
      return s.rfind(flag + "=", 0) == 0 ? s.substr(flag.size() + 1) : std::string();
    };
    if (s.rfind("--data=", 0) == 0) {
      a.data = value("--data");
    } else if (s.rfind("--identities=", 0) == 0) {
      a.identities = positive("--identities", value("--identities"));
      if (a.identities < 2) usage("--identities needs at least 2");
    } else if (s.rfind("--frames=", 0) == 0) {
      a.frames = positive("--frames", value("--frames"));
      if (a.frames < 1) usage("--frames needs at least 1");
    } else if (s.rfind("--gallery_sizes=", 0) == 0) {
      a.sizes.clear();
      std::stringstream ss(value("--gallery_sizes"));
      for (std::string item; std::getline(ss, item, ',');)
        a.sizes.push_back(static_cast<std::size_t>(positive("--gallery_sizes", item)));
      if (a.sizes.empty()) usage("--gallery_sizes needs at least one size");
    } else {
      argv[out++] = argv[i];
    }
  }
  argc = out;
  argv[argc] = nullptr;
  // Check --data now (it is read lazily, on the first benchmark that runs).
  const auto colon = a.data.find(':');
  const std::string kind = a.data.substr(0, colon);
  bool known = colon != std::string::npos && colon + 1 < a.data.size();
  if (known && kind == "synth")
    known = a.data == "synth:easy" || a.data == "synth:hard";
  else if (known)
    known = std::any_of(reid_eval::kind_list().begin(), reid_eval::kind_list().end(),
                        [&](const auto& k) { return k.kind == kind; });
  if (!known)
    usage("unknown data '" + a.data + "' (synth:easy, synth:hard or KIND:PATH with a kind of reid_eval --help)");
  return a;
}

/// The data of --data, read once on the first benchmark that runs.
std::shared_ptr<const reid::bench::Data<reid::KinectV1>> load(const Args& a) {
  const auto colon = a.data.find(':');
  const std::string kind = a.data.substr(0, colon), path = colon == std::string::npos ? "" : a.data.substr(colon + 1);
  if (kind == "synth") {
    if (path != "easy" && path != "hard") usage("synth data is synth:easy or synth:hard, got '" + a.data + "'");
    reid::bench::DemoSetting s;
    s.hard = path == "hard";
    s.identities = a.identities;
    s.frames = a.frames;
    return std::make_shared<const reid::bench::Data<reid::KinectV1>>(reid::bench::demo_data(s));
  }
  bool known = false;
  for (const auto& k : reid_eval::kind_list()) known = known || k.kind == kind;
  if (!known || path.empty()) usage("unknown data '" + a.data + "' (KIND:PATH with a kind of reid_eval --help)");
  try {
    reid_eval::Options o;
    const reid_eval::AnyDataset ds = reid_eval::open_dataset(a.data, o);
    return std::visit(
        [&](const auto& d) -> std::shared_ptr<const reid::bench::Data<reid::KinectV1>> {
          using D = std::decay_t<decltype(d)>;
          if constexpr (std::is_same_v<typename D::joint_set, reid::KinectV1>) {
            return std::make_shared<const reid::bench::Data<reid::KinectV1>>(
                reid::bench::dataset_data(d, static_cast<std::size_t>(a.frames)));
          } else {
            usage("'" + a.data + "' has " + std::string(D::joint_set::kName) +
                  " joints; the matrix pipelines use Kinect v1 (20-joint) skeletons");
          }
        },
        ds);
  } catch (const std::exception& e) {
    usage(e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  reid::bench::allocation_hook().start = [] {
    reid::test::AllocationCounter::count() = 0;
    reid::test::AllocationCounter::counting() = true;
  };
  reid::bench::allocation_hook().stop = [] {
    reid::test::AllocationCounter::counting() = false;
    return reid::test::AllocationCounter::count();
  };
  bench_configs::Options o;
  o.gallery_sizes = args.sizes;
  o.data = [args] {
    static const auto d = load(args);
    return d;
  };
  bench_configs::register_sift(o);
  bench_configs::register_surf(o);
  bench_configs::register_binary(o);
  bench_configs::register_freak(o);
  bench_configs::register_custom(o);
  bench_configs::register_3d(o);
  benchmark::AddCustomContext("reid_data", args.data);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
