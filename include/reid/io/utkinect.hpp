// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Thread safety: the functions here keep no shared state; calls on different objects or files may
// run on several threads at once.

// UTKinect-Action3D readers (L. Xia, C.-C. Chen, J. K. Aggarwal, CVPR-W 2012): the joint files
// joints_sXX_eYY.txt and the action labels actionLabel.txt / actionLabel_modified.txt.

#include <filesystem>
#include <istream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "reid/core/joint_set.hpp"
#include "reid/core/skeleton.hpp"
#include "reid/io/text.hpp"

namespace reid::io {

/// One row of a UTKinect joint file.
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
struct UtkFrame {
  int frame = 0;                ///< RGB/depth frame id of column 1 (not contiguous; may repeat)
  Skeleton<KinectV1> skeleton;  ///< 20 joints, metres, reid camera frame (see read_utkinect_joints)
};

/// Subject and session of a joint file name.
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
struct UtkSequence {
  int subject = 0;  ///< sXX
  int session = 0;  ///< eYY (the dataset's two recordings per subject)
  friend bool operator==(const UtkSequence& a, const UtkSequence& b) {
    return a.subject == b.subject && a.session == b.session;
  }
};

/// One labelled action of a sequence. start/end are frame ids as in column 1 of the joint file,
/// empty where the label file says NaN (one such entry exists: s10_e02 carry).
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
struct UtkAction {
  std::string name;  ///< walk, sitDown, standUp, pickUp, carry, throw, push, pull, waveHands, clapHands
  std::optional<int> start;
  std::optional<int> end;
};

/// The labels of one "sXX_eYY" block of actionLabel.txt, in file order.
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
struct UtkLabels {
  UtkSequence sequence;
  std::vector<UtkAction> actions;
};

/// "sXX_eYY" (two digits at least, as in the dataset).
[[nodiscard]] inline std::string to_string(const UtkSequence& s) {
  const auto two = [](int v) { return (v < 10 ? "0" : "") + std::to_string(v); };
  return "s" + two(s.subject) + "_e" + two(s.session);
}

namespace detail {
/// "sXX_eYY" (one or more digits each) -> subject, session.
[[nodiscard]] inline std::optional<UtkSequence> utk_sequence(std::string_view s) noexcept {
  if (s.size() < 5 || s[0] != 's') return std::nullopt;
  const std::size_t u = s.find('_');
  if (u == std::string_view::npos || u + 2 > s.size() || s[u + 1] != 'e') return std::nullopt;
  const std::string_view a = s.substr(1, u - 1), b = s.substr(u + 2);
  if (!all_digits(a) || !all_digits(b) || a.size() > 6 || b.size() > 6) return std::nullopt;
  return UtkSequence{digits_value(a), digits_value(b)};
}
}  // namespace detail

/// Parses a joint file name "joints_sXX_eYY.txt" (a directory part is ignored); empty otherwise.
[[nodiscard]] inline std::optional<UtkSequence> parse_utkinect_joints_name(std::string_view name) noexcept {
  name = detail::file_name_of(name);
  constexpr std::string_view kPrefix = "joints_", kSuffix = ".txt";
  if (name.size() <= kPrefix.size() + kSuffix.size() || name.substr(0, kPrefix.size()) != kPrefix ||
      name.substr(name.size() - kSuffix.size()) != kSuffix)
    return std::nullopt;
  return detail::utk_sequence(name.substr(kPrefix.size(), name.size() - kPrefix.size() - kSuffix.size()));
}

/// Reads a UTKinect joint file: one row per skeleton, whitespace separated, 61 columns: the frame
/// id, then 20 joints x (x, y, z) in metres in the Microsoft Kinect SDK v1 order (= reid::KinectV1).
///
/// Conversions, because the files carry neither a tracking state nor reid's axes:
/// - every joint gets JointState::kTracked (the files keep only skeletons the SDK tracked and
///   have no per-joint state; inferred joints are therefore indistinguishable);
/// - the SDK's skeleton space has y up; reid's camera frame has y down (x right, z forward), so
///   y is negated and x, z are kept. That is the SDK's own skeleton-to-depth-image mapping
///   (NuiTransformSkeletonToDepthImage: u = w/2 + k x / z, v = h/2 - k y / z), so
///   PinholeCamera::project lands where the SDK puts the joint in its (mirrored) images. Against
///   the physical scene it is a reflection, not a rotation: a person facing the sensor has the
///   left shoulder at the smaller x, as in a mirror. Lengths, heights and angles are unchanged.
/// Rows are returned in file order; frame ids are non-contiguous and some appear twice (two
/// skeleton rows for one frame id in every file); both rows are kept.
/// Throws reid::Error(source, line, what) for an empty file, a wrong column count, a truncated
/// last line, a non-numeric or non-finite coordinate, a negative or non-integer frame id, or a
/// line longer than TextLimits::max_line_bytes, and for more than `limits` allow (rows, lines,
/// bytes). Blank lines are skipped.
[[nodiscard]] inline std::vector<UtkFrame> read_utkinect_joints(std::istream& in,
                                                                std::string source = std::string(kMemorySource),
                                                                const TextLimits& limits = {}) {
  constexpr std::size_t kCols = 1 + 3 * static_cast<std::size_t>(KinectV1::kCount);
  LineReader r(in, std::move(source), limits);
  std::vector<UtkFrame> frames;
  bool any_line = false;
  while (r.next()) {
    any_line = true;
    if (detail::trim(r.line()).empty()) continue;
    const auto t = r.columns(kCols, 0, "frame id, then 20 joints x (x, y, z)");
    r.count_row("skeleton rows");
    UtkFrame f;
    f.frame = static_cast<int>(r.integer(t[0], 1, 0, std::numeric_limits<int>::max()));
    for (int j = 0; j < KinectV1::kCount; ++j) {
      const std::size_t c = 1 + 3 * static_cast<std::size_t>(j);
      auto& p = f.skeleton.position[static_cast<std::size_t>(j)];
      p.x() = r.finite_float(t[c], c + 1);
      p.y() = -r.finite_float(t[c + 1], c + 2);  // SDK y up -> reid y down
      p.z() = r.finite_float(t[c + 2], c + 3);
      f.skeleton.state[static_cast<std::size_t>(j)] = JointState::kTracked;
    }
    frames.push_back(std::move(f));
  }
  if (!any_line) r.fail("empty file");
  if (frames.empty()) r.fail("no skeleton rows (only blank lines)");
  return frames;
}

/// read_utkinect_joints over a file. Throws reid::Error(path, 0, "cannot open ...") when it cannot.
[[nodiscard]] inline std::vector<UtkFrame> read_utkinect_joints(const std::filesystem::path& path,
                                                                const TextLimits& limits = {}) {
  auto in = open_input(path);
  return read_utkinect_joints(in, path.string(), limits);
}

/// read_utkinect_joints over bytes in memory (for tests and fuzzing).
[[nodiscard]] inline std::vector<UtkFrame> parse_utkinect_joints(std::string_view text,
                                                                 std::string source = std::string(kMemorySource),
                                                                 const TextLimits& limits = {}) {
  std::istringstream in{std::string(text)};
  return read_utkinect_joints(in, std::move(source), limits);
}

/// Reads actionLabel.txt (or actionLabel_modified.txt): blocks of a line "sXX_eYY" followed by
/// lines "action: start end" (frame ids; "NaN" for an unknown one -> empty optional).
/// Throws reid::Error(source, line, what) for an empty file, an action line before any block, a
/// malformed block name or action line, a duplicated block, a start after its end, or a block
/// without actions, and for more than `limits` allow (blocks and actions count as rows).
/// Blank lines and trailing blanks are accepted.
[[nodiscard]] inline std::vector<UtkLabels> read_utkinect_labels(std::istream& in,
                                                                 std::string source = std::string(kMemorySource),
                                                                 const TextLimits& limits = {}) {
  LineReader r(in, std::move(source), limits);
  std::vector<UtkLabels> out;
  bool any_line = false;
  std::size_t block_line = 0;
  const auto frame_or_nan = [&](std::string_view tok, std::size_t col) -> std::optional<int> {
    if (detail::iequals(tok, "nan")) return std::nullopt;
    return static_cast<int>(r.integer(tok, col, 0, std::numeric_limits<int>::max()));
  };
  const auto check_block_has_actions = [&]() {
    if (!out.empty() && out.back().actions.empty())
      throw Error(r.source(), block_line, "block " + to_string(out.back().sequence) + " has no action lines");
  };
  while (r.next()) {
    any_line = true;
    const std::string_view line = detail::trim(r.line());
    if (line.empty()) continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) {
      const auto seq = detail::utk_sequence(line);
      if (!seq)
        r.fail("expected a block name sXX_eYY or an action line 'name: start end', found " + detail::quote(line));
      check_block_has_actions();
      r.count_row("label blocks and actions");
      for (const auto& b : out)
        if (b.sequence == *seq) r.fail("duplicated block " + detail::quote(line));
      out.push_back(UtkLabels{*seq, {}});
      block_line = r.number();
      continue;
    }
    if (out.empty()) r.fail("action line before the first sXX_eYY block");
    r.count_row("label blocks and actions");
    const std::string_view name = detail::trim(line.substr(0, colon));
    if (name.empty()) r.fail("action line without an action name");
    for (char c : name)
      if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'))
        r.fail("action name " + detail::quote(name) + " has characters other than letters, digits and '_'");
    const auto t = detail::split_ws(line.substr(colon + 1), 2);
    if (t.size() != 2)
      r.fail("action line needs 2 frame ids after ':' (start end, or NaN), found " + std::to_string(t.size()) +
             (t.size() > 2 ? " or more" : ""));
    UtkAction a{std::string(name), frame_or_nan(t[0], 2), frame_or_nan(t[1], 3)};
    if (a.start && a.end && *a.start > *a.end)
      r.fail("start frame " + std::to_string(*a.start) + " after end frame " + std::to_string(*a.end));
    out.back().actions.push_back(std::move(a));
  }
  if (!any_line) r.fail("empty file");
  if (out.empty()) r.fail("no sXX_eYY block");
  check_block_has_actions();
  return out;
}

/// read_utkinect_labels over a file. Throws reid::Error(path, 0, "cannot open ...") when it cannot.
[[nodiscard]] inline std::vector<UtkLabels> read_utkinect_labels(const std::filesystem::path& path,
                                                                 const TextLimits& limits = {}) {
  auto in = open_input(path);
  return read_utkinect_labels(in, path.string(), limits);
}

/// read_utkinect_labels over bytes in memory (for tests and fuzzing).
[[nodiscard]] inline std::vector<UtkLabels> parse_utkinect_labels(std::string_view text,
                                                                  std::string source = std::string(kMemorySource),
                                                                  const TextLimits& limits = {}) {
  std::istringstream in{std::string(text)};
  return read_utkinect_labels(in, std::move(source), limits);
}

}  // namespace reid::io
