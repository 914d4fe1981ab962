// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The configuration of a streaming re-identifier, read from a parameter file in the YAML subset a
// ROS node's parameter file uses: one `key: value` per line, `#` comments (whole line or after the
// value), blank lines, values optionally in single or double quotes. Nothing else of YAML
// (no nesting, lists, anchors or multi-line values). Example:
//
//   # reid_stream parameters
//   pipeline: sps-sift          # one of reid::runtime::kPipelineNames
//   max_distance: 0.45          # open-set: largest accepted nearest distance (.inf: none)
//   min_margin: 0.05            # open-set: smallest relative margin to the second best
//   history_frames: 30          # frames a track keeps and votes over
//   history_seconds: 3.0        # ... and their largest age
//   track_timeout: 2.0          # seconds unseen before a track is forgotten
//   min_votes: 3                # votes before a track names anyone
//   min_share: 0.5              # leader's smallest share of the votes
//   gallery: /var/lib/reid/gallery.bin
//
// Every problem is a reid::Error naming the file and the line: an unknown key (the message lists
// the keys), a repeated key, a line that is not `key: value`, a value of the wrong type or out of
// range, an unknown pipeline name (the message lists the names).

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <istream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include "reid/core/error.hpp"
#include "reid/io/text.hpp"
#include "reid/runtime/pipelines.hpp"
#include "reid/stream/reidentifier.hpp"

namespace reid::io {

/// A streaming re-identifier's configuration (defaults as stream::Setting's).
/// A plain value type: safe to share between threads.
struct StreamConfig {
  std::string pipeline = "sps-sift";                                 ///< one of runtime::kPipelineNames
  float max_distance = std::numeric_limits<float>::infinity();       ///< OpenSetRule::max_distance
  float min_margin = 0.f;                                            ///< OpenSetRule::min_margin
  int history_frames = 30;                                           ///< stream::Setting::history_frames
  double history_seconds = std::numeric_limits<double>::infinity();  ///< stream::Setting::history_seconds
  double track_timeout = 2.0;                                        ///< stream::Setting::track_timeout_s
  int min_votes = 3;                                                 ///< stream::Setting::min_votes
  float min_share = 0.5f;                                            ///< stream::Setting::min_share
  std::string gallery;                                               ///< gallery file path; empty: none given

  /// The stream::Setting these values give.
  [[nodiscard]] stream::Setting stream_setting() const noexcept {
    stream::Setting s;
    s.frame_rule.max_distance = max_distance;
    s.frame_rule.min_margin = min_margin;
    s.history_frames = history_frames;
    s.history_seconds = history_seconds;
    s.track_timeout_s = track_timeout;
    s.min_votes = min_votes;
    s.min_share = min_share;
    return s;
  }
};

/// The keys read_stream_config knows, in the order the messages list them.
inline constexpr std::string_view kStreamConfigKeys[] = {"pipeline",       "max_distance",    "min_margin",
                                                         "history_frames", "history_seconds", "track_timeout",
                                                         "min_votes",      "min_share",       "gallery"};

namespace detail {

/// A YAML-ish number: decimal, or .inf / inf (+/-), or .nan refused by the caller.
[[nodiscard]] inline std::optional<double> config_number(std::string_view v) noexcept {
  if (v == ".inf" || v == ".Inf" || v == ".INF" || v == "+.inf") return std::numeric_limits<double>::infinity();
  if (v == "-.inf" || v == "-.Inf" || v == "-.INF") return -std::numeric_limits<double>::infinity();
  return to_double(v);
}

/// The value part of a line: the comment cut (a `#` outside quotes that starts the value or
/// follows a blank), trimmed, the quotes removed. Empty optional for an unterminated quote.
[[nodiscard]] inline std::optional<std::string_view> config_value(std::string_view v) {
  v = trim(v);
  if (!v.empty() && (v.front() == '"' || v.front() == '\'')) {
    const char q = v.front();
    const std::size_t end = v.find(q, 1);
    if (end == std::string_view::npos) return std::nullopt;
    const std::string_view rest = trim(v.substr(end + 1));
    if (!rest.empty() && rest.front() != '#') return std::nullopt;
    return v.substr(1, end - 1);
  }
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i] == '#' && (i == 0 || is_space(v[i - 1]))) return trim(v.substr(0, i));
  return v;
}

}  // namespace detail

/// Reads a StreamConfig from `in` (`source` names it in errors). Keys not given keep their
/// defaults. Throws reid::Error(source, line, what) for any problem (see the header comment), and
/// the LineReader's errors (too long a line, too much input).
[[nodiscard]] inline StreamConfig read_stream_config(std::istream& in, const std::string& source,
                                                     const TextLimits& limits = {}) {
  StreamConfig c;
  LineReader r(in, source, limits);
  std::uint32_t seen = 0;
  while (r.next()) {
    std::string_view line = detail::trim(r.line());
    if (line.empty() || line.front() == '#') continue;
    if (line == "---") continue;  // a YAML document start, as rosparam dump writes
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) r.fail("expected 'key: value', got " + detail::quote(line));
    const std::string_view key = detail::trim(line.substr(0, colon));
    const auto value = detail::config_value(line.substr(colon + 1));
    if (!value) r.fail("unterminated quote or text after the quoted value of '" + std::string(key) + "'");
    std::size_t k = 0;
    while (k < std::size(kStreamConfigKeys) && kStreamConfigKeys[k] != key) ++k;
    if (k == std::size(kStreamConfigKeys)) {
      std::string keys;
      for (const std::string_view n : kStreamConfigKeys) keys += (keys.empty() ? "" : ", ") + std::string(n);
      r.fail("unknown key " + detail::quote(key) + "; keys: " + keys);
    }
    if (seen & (1u << k)) r.fail("key '" + std::string(key) + "' given twice");
    seen |= 1u << k;
    const std::string_view v = *value;
    if (v.empty()) r.fail("key '" + std::string(key) + "' has no value");
    const auto number = [&](double lo, double hi, const char* what) {
      const auto d = detail::config_number(v);
      if (!d || std::isnan(*d) || *d < lo || *d > hi)
        r.fail(std::string(key) + ": expected " + what + ", got " + detail::quote(v));
      return *d;
    };
    const auto whole = [&](std::int64_t lo, std::int64_t hi) {
      const auto i = detail::to_int(v, lo, hi);
      if (!i)
        r.fail(std::string(key) + ": expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
               "], got " + detail::quote(v));
      return static_cast<int>(*i);
    };
    constexpr double kInf = std::numeric_limits<double>::infinity();
    constexpr double kFloatMax = static_cast<double>(std::numeric_limits<float>::max());
    switch (k) {
      case 0:
        if (!runtime::is_pipeline(v))
          r.fail("unknown pipeline " + detail::quote(v) + "; pipelines: " + runtime::pipeline_list());
        c.pipeline = std::string(v);
        break;
      case 1: {
        const double d = number(0.0, kInf, "a non-negative number or .inf");
        c.max_distance = d > kFloatMax ? std::numeric_limits<float>::infinity() : static_cast<float>(d);
        break;
      }
      case 2:
        c.min_margin = static_cast<float>(number(0.0, 1.0, "a number in [0, 1]"));
        break;
      case 3:
        c.history_frames = whole(1, 100000);
        break;
      case 4:
        c.history_seconds = number(0.0, kInf, "a non-negative number of seconds or .inf");
        break;
      case 5:
        c.track_timeout = number(0.0, kInf, "a non-negative number of seconds or .inf");
        break;
      case 6:
        c.min_votes = whole(0, 100000);
        break;
      case 7:
        c.min_share = static_cast<float>(number(0.0, 1.0, "a number in [0, 1]"));
        break;
      default:
        c.gallery = std::string(v);
        break;
    }
  }
  return c;
}

/// read_stream_config over a file. Throws reid::Error(path, 0, "cannot open ...") when it cannot.
[[nodiscard]] inline StreamConfig read_stream_config(const std::filesystem::path& path, const TextLimits& limits = {}) {
  std::ifstream in = open_input(path);
  return read_stream_config(in, path.string(), limits);
}

/// read_stream_config over text in memory (for tests); `source` names it in errors.
[[nodiscard]] inline StreamConfig parse_stream_config(std::string_view text,
                                                      const std::string& source = std::string(kMemorySource)) {
  std::istringstream in{std::string(text)};
  return read_stream_config(in, source);
}

}  // namespace reid::io
