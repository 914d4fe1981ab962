// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Thread safety: the functions here keep no shared state; calls on different objects or files may
// run on several threads at once.

// UCalgary "Normal & Abnormal Gait" readers (P. Kozlow, N. Abid, S. Yanushkevich, IEEE SSCI 2017):
// the Kinect v2 GeometricPositions CSV files and their names.

#include <array>
#include <filesystem>
#include <istream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/core/joint_set.hpp"
#include "reid/core/skeleton.hpp"
#include "reid/io/text.hpp"

namespace reid::io {

/// Number and names of the derived distances the authors append after the 18 joints.
inline constexpr int kUCalgaryExtras = 8;
inline constexpr std::array<std::string_view, kUCalgaryExtras> kUCalgaryExtraNames = {
    "SholdD", "LSHD", "RSHD", "HIPD", "LWristSpineD", "RWristSpineD", "ShoulDX", "HipDX"};

/// One row (frame) of a GeometricPositions file.
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
struct UCalgaryFrame {
  Skeleton<UCalgary18> skeleton;                ///< 18 joints, metres, reid camera frame (y down)
  std::array<float, kUCalgaryExtras> extras{};  ///< the derived distances, in kUCalgaryExtraNames order
};

/// Gait condition of a run, the last part of the file name.
enum class UCalgaryCondition {
  kNormal,         ///< _N: runs 1-2
  kAbnormalRight,  ///< _AR: simulated right-leg abnormality, runs 3-4
  kAbnormalLeft,   ///< _AL: simulated left-leg abnormality, runs 5-6
  kExperimental,   ///< _OA: run 7 of subjects 1-5, which the authors say to ignore
};

enum class Gender { kMale, kFemale };

/// What a file name "subjectN_Seq_K_Gen_<M|F>_GeometricPositions_<N|AR|AL|OA>.csv" says.
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
struct UCalgaryRun {
  int subject = 0;  ///< N (1..28 in the dataset)
  int run = 0;      ///< K, the sequence / run number (1..7)
  Gender gender = Gender::kMale;
  UCalgaryCondition condition = UCalgaryCondition::kNormal;
};

/// Parses a GeometricPositions file name (a directory part is ignored); empty when it is not one.
[[nodiscard]] inline std::optional<UCalgaryRun> try_parse_ucalgary_name(std::string_view name) noexcept {
  name = detail::file_name_of(name);
  const auto eat = [&name](std::string_view lit) {
    if (name.substr(0, lit.size()) != lit) return false;
    name.remove_prefix(lit.size());
    return true;
  };
  const auto number = [&name](int& v) {
    std::size_t n = 0;
    while (n < name.size() && name[n] >= '0' && name[n] <= '9') ++n;
    if (n == 0 || n > 6) return false;
    v = detail::digits_value(name.substr(0, n));
    name.remove_prefix(n);
    return true;
  };
  UCalgaryRun r;
  if (!eat("subject") || !number(r.subject) || !eat("_Seq_") || !number(r.run) || !eat("_Gen_")) return std::nullopt;
  if (eat("M"))
    r.gender = Gender::kMale;
  else if (eat("F"))
    r.gender = Gender::kFemale;
  else
    return std::nullopt;
  if (!eat("_GeometricPositions_")) return std::nullopt;
  if (eat("N.csv"))
    r.condition = UCalgaryCondition::kNormal;
  else if (eat("AR.csv"))
    r.condition = UCalgaryCondition::kAbnormalRight;
  else if (eat("AL.csv"))
    r.condition = UCalgaryCondition::kAbnormalLeft;
  else if (eat("OA.csv"))
    r.condition = UCalgaryCondition::kExperimental;
  else
    return std::nullopt;
  if (!name.empty()) return std::nullopt;
  return r;
}

/// try_parse_ucalgary_name, throwing reid::Error(name, 0, what) when the name does not fit.
[[nodiscard]] inline UCalgaryRun parse_ucalgary_name(std::string_view name) {
  if (auto r = try_parse_ucalgary_name(name)) return *r;
  throw Error(std::string(name), 0,
              "not a UCalgary GeometricPositions file name "
              "(expected subjectN_Seq_K_Gen_<M|F>_GeometricPositions_<N|AR|AL|OA>.csv)");
}

/// Reads a GeometricPositions CSV: one header line, then one comma-separated row of 62 columns
/// per frame: 18 joints x (X, Y, Z) in metres in reid::UCalgary18 order, then the 8 distances of
/// kUCalgaryExtraNames. Kinect v2 camera space has Y up; reid's camera frame has y down, so Y is
/// negated (X, Z kept; the same mapping as read_utkinect_joints, see there). Every joint gets
/// JointState::kTracked (the files carry no state).
/// Throws reid::Error(source, line, what) for an empty file (the known case is
/// sub21/Run4/subject21_Seq_4_Gen_M_GeometricPositions_AR.csv), a header without 62 columns or
/// that is numeric (a missing header), no frame rows, a wrong column count, a truncated last
/// line, an empty, non-numeric or non-finite field, an overlong line, or more than `limits`
/// allow (frame rows, lines, bytes). Blank lines are skipped.
[[nodiscard]] inline std::vector<UCalgaryFrame> read_ucalgary_positions(std::istream& in,
                                                                        std::string source = std::string(kMemorySource),
                                                                        const TextLimits& limits = {}) {
  constexpr std::size_t kJointCols = 3 * static_cast<std::size_t>(UCalgary18::kCount);
  constexpr std::size_t kCols = kJointCols + kUCalgaryExtras;
  LineReader r(in, std::move(source), limits);
  if (!r.next()) r.fail("empty file (expected a header line and 120 frame rows)");
  {
    const auto h = r.columns(kCols, ',', "header: 18 joints x (X, Y, Z), then 8 distances");
    if (detail::to_double(h[0])) r.fail("the header line is missing: line 1 is numeric");
  }
  std::vector<UCalgaryFrame> frames;
  while (r.next()) {
    if (detail::trim(r.line()).empty()) continue;
    const auto t = r.columns(kCols, ',', "18 joints x (X, Y, Z), then 8 distances");
    r.count_row("frame rows");
    UCalgaryFrame f;
    for (std::size_t c = 0; c < kCols; ++c)
      if (t[c].empty()) r.fail("column " + std::to_string(c + 1) + ": empty field");
    for (int j = 0; j < UCalgary18::kCount; ++j) {
      const std::size_t c = 3 * static_cast<std::size_t>(j);
      auto& p = f.skeleton.position[static_cast<std::size_t>(j)];
      p.x() = r.finite_float(t[c], c + 1);
      p.y() = -r.finite_float(t[c + 1], c + 2);  // Kinect v2 Y up -> reid y down
      p.z() = r.finite_float(t[c + 2], c + 3);
      f.skeleton.state[static_cast<std::size_t>(j)] = JointState::kTracked;
    }
    for (std::size_t e = 0; e < static_cast<std::size_t>(kUCalgaryExtras); ++e)
      f.extras[e] = r.finite_float(t[kJointCols + e], kJointCols + e + 1);
    frames.push_back(std::move(f));
  }
  if (frames.empty()) r.fail("no frame rows after the header");
  return frames;
}

/// read_ucalgary_positions over a file. Throws reid::Error(path, 0, "cannot open ...") when it cannot.
[[nodiscard]] inline std::vector<UCalgaryFrame> read_ucalgary_positions(const std::filesystem::path& path,
                                                                        const TextLimits& limits = {}) {
  auto in = open_input(path);
  return read_ucalgary_positions(in, path.string(), limits);
}

/// read_ucalgary_positions over bytes in memory (for tests and fuzzing).
[[nodiscard]] inline std::vector<UCalgaryFrame> parse_ucalgary_positions(
    std::string_view text, std::string source = std::string(kMemorySource), const TextLimits& limits = {}) {
  std::istringstream in{std::string(text)};
  return read_ucalgary_positions(in, std::move(source), limits);
}

}  // namespace reid::io
