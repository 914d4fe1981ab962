// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Is this skeleton in metres and in reid's axes? A check for the two silent failures of a
// tracker's skeleton taken as it comes: millimetres (every person "too far") and y up (signatures
// of garbage that still say "ok"). Works on any joint set and on partial skeletons.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "reid/core/error.hpp"
#include "reid/core/joint_set.hpp"
#include "reid/core/skeleton.hpp"

namespace reid {

/// What check_skeleton_scale() found wrong.
enum class ScaleProblem {
  kNone = 0,       ///< plausible (or too little to judge)
  kTooFar,         ///< the joints are farther than max_range_m: not metres (millimetres?)
  kBehindCamera,   ///< the joints lie behind the camera (z <= 0): z axis reversed
  kLinksTooShort,  ///< the links are shorter than any person's (scaled twice? normalised?)
  kLinksTooLong,   ///< the links are longer than any person's (centimetres? feet?)
  kUpsideDown,     ///< the feet are clearly above the head: y up instead of y down
};

/// The limits of check_skeleton_scale(). Defaults hold every real recording we have (see the
/// tests) with wide margins; they are about units and axes, not about the person.
/// A plain value type: safe to share between threads.
struct ScaleLimits {
  /// Median joint distance from the camera above which positions are not metres. Depth sensors
  /// see people up to about 8 m (Kinect v2, 4.5 m for v1 and PrimeSense); millimetres put a
  /// person 0.5 m away at 500.
  float max_range_m = 20.f;
  /// Median link length bounds. An adult's links (kLinks of any joint set) have a median of about
  /// 0.2-0.3 m, a toddler's about half; the bounds are an order of magnitude outside.
  float min_link_m = 0.02f, max_link_m = 0.75f;
  /// The top-to-bottom vector (see check_skeleton_scale) must be at least this long to judge the
  /// vertical direction.
  float min_height_m = 0.2f;
  /// Upside down when the bottom joints are above the top joints by more than this fraction of
  /// their distance: sin(30 deg), so lying, bending and tilted cameras pass.
  float inverted_fraction = 0.5f;
};

/// What check_skeleton_scale() measured, for messages and logs. A plain value type.
struct ScaleReport {
  static constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  ScaleProblem problem = ScaleProblem::kNone;
  int joints = 0;             ///< joints with a finite position
  int links = 0;              ///< links with both ends present
  float median_range = kNaN;  ///< median distance of the joints from the camera (units of the input)
  float median_z = kNaN;      ///< median z
  float median_link = kNaN;   ///< median link length
  float uprightness = kNaN;   ///< d.y / |d| of the top-to-bottom vector d: +1 upright, 0 lying, -1 upside down

  /// Status::kImplausibleScale for any problem, kOk otherwise.
  [[nodiscard]] Status status() const noexcept {
    return problem == ScaleProblem::kNone ? Status::kOk : Status::kImplausibleScale;
  }
};

namespace detail {
/// True when joint j of s has a finite position other than exactly (0, 0, 0), which trackers
/// (Kinect SDK, OpenNI/NiTE) report for joints they lost: no joint is ever inside the sensor.
template <class JS>
[[nodiscard]] bool present(const Skeleton<JS>& s, int j) noexcept {
  return s.has_position(j) && !s.position[static_cast<std::size_t>(j)].isZero(0.f);
}

/// Median of the first n values of a (reordered); NaN for n = 0.
template <std::size_t N>
[[nodiscard]] float median_of(std::array<float, N>& a, std::size_t n) noexcept {
  if (n == 0) return std::numeric_limits<float>::quiet_NaN();
  const auto mid = a.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(a.begin(), mid, a.begin() + static_cast<std::ptrdiff_t>(n));
  if (n % 2 == 1) return *mid;
  const float hi = *mid;
  const float lo = *std::max_element(a.begin(), mid);
  return 0.5f * (lo + hi);
}

/// Mean position of the joints of s, among the common indices `common`, that have a position;
/// false when none has.
template <class JS, std::size_t N>
[[nodiscard]] bool mean_of_common(const Skeleton<JS>& s, const std::array<int, N>& common,
                                  Eigen::Vector3f& mean) noexcept {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  int n = 0;
  for (int c : common) {
    const int j = joint_from_common<JS>(c);
    if (j < 0 || !present(s, j)) continue;
    sum += s.position[static_cast<std::size_t>(j)];
    ++n;
  }
  if (n == 0) return false;
  mean = sum / static_cast<float>(n);
  return true;
}
}  // namespace detail

/// Measures skeleton s and says whether its positions look like metres in reid's camera frame
/// (x right, y down, z forward). Only joints with a finite position other than exactly (0, 0, 0)
/// count, whatever their state ((0, 0, 0) is what trackers report for a lost joint); a skeleton
/// with too little to judge passes. An x flip cannot be seen: a mirrored person is a person. The rules, in this order:
/// 1. kTooFar: the median joint distance from the camera exceeds max_range_m (millimetres).
/// 2. kBehindCamera: the median z is not positive.
/// 3. kLinksTooShort / kLinksTooLong: with 3 links or more present (a link is present when
///    both of its joints are), their median length is outside [min_link_m, max_link_m].
/// 4. kUpsideDown: "top" is the mean of the head, neck, spine-shoulder and shoulders that are
///    present, "bottom" the mean of the feet, ankles and knees (the hips when no leg joint is
///    present), all found through the common order, so any joint set works. With d = bottom - top
///    and |d| >= min_height_m, the skeleton is upside down when d.y < -inverted_fraction |d|:
///    the legs point more than 30 degrees above the horizontal. A person standing, walking,
///    sitting, bending or lying down (d roughly horizontal) passes, also under a camera tilted
///    by up to 60 degrees; a person standing with y up fails. A handstand fails too: one frame
///    cannot tell it from y up.
/// Children pass (the rules are about units and axes, and an infant's links are still ten times
/// min_link_m). Never allocates.
template <class JS>
[[nodiscard]] ScaleReport diagnose_skeleton_scale(const Skeleton<JS>& s, const ScaleLimits& lim = {}) noexcept {
  ScaleReport r;
  std::array<float, JS::kCount> range{}, z{};
  std::size_t n = 0;
  for (int j = 0; j < JS::kCount; ++j) {
    if (!detail::present(s, j)) continue;
    const Eigen::Vector3f& p = s.position[static_cast<std::size_t>(j)];
    range[n] = p.norm();
    z[n] = p.z();
    ++n;
  }
  r.joints = static_cast<int>(n);
  if (n == 0) return r;
  r.median_range = detail::median_of(range, n);
  r.median_z = detail::median_of(z, n);

  std::array<float, JS::kLinks.size()> link{};
  std::size_t m = 0;
  for (const auto& [a, b] : JS::kLinks) {
    if (!detail::present(s, a) || !detail::present(s, b)) continue;
    link[m++] = (s.position[static_cast<std::size_t>(a)] - s.position[static_cast<std::size_t>(b)]).norm();
  }
  r.links = static_cast<int>(m);
  r.median_link = detail::median_of(link, m);

  // Common (Kinect v2) indices of the top and bottom joints.
  constexpr std::array<int, 5> kTop = {KinectV2::kHead, KinectV2::kNeck, KinectV2::kSpineShoulder,
                                       KinectV2::kShoulderLeft, KinectV2::kShoulderRight};
  constexpr std::array<int, 6> kLegs = {KinectV2::kFootLeft,   KinectV2::kFootRight, KinectV2::kAnkleLeft,
                                        KinectV2::kAnkleRight, KinectV2::kKneeLeft,  KinectV2::kKneeRight};
  constexpr std::array<int, 3> kHips = {KinectV2::kSpineBase, KinectV2::kHipLeft, KinectV2::kHipRight};
  Eigen::Vector3f top, bottom;
  if (detail::mean_of_common(s, kTop, top) &&
      (detail::mean_of_common(s, kLegs, bottom) || detail::mean_of_common(s, kHips, bottom))) {
    const Eigen::Vector3f d = bottom - top;
    const float len = d.norm();
    if (len >= lim.min_height_m) r.uprightness = d.y() / len;
  }

  if (!(r.median_range <= lim.max_range_m)) {
    r.problem = ScaleProblem::kTooFar;
  } else if (!(r.median_z > 0.f)) {
    r.problem = ScaleProblem::kBehindCamera;
  } else if (m >= 3 && r.median_link < lim.min_link_m) {
    r.problem = ScaleProblem::kLinksTooShort;
  } else if (m >= 3 && r.median_link > lim.max_link_m) {
    r.problem = ScaleProblem::kLinksTooLong;
  } else if (r.uprightness < -lim.inverted_fraction) {
    r.problem = ScaleProblem::kUpsideDown;
  }
  return r;
}

/// Status::kImplausibleScale when skeleton s does not look like metres in reid's camera frame
/// (millimetres, z or y reversed, links no person has: see diagnose_skeleton_scale for the
/// rules), Status::kOk otherwise, also when s has too few joints to judge.
template <class JS>
[[nodiscard]] Status check_skeleton_scale(const Skeleton<JS>& s, const ScaleLimits& lim = {}) noexcept {
  return diagnose_skeleton_scale(s, lim).status();
}

/// A short English description of a scale problem, for messages.
[[nodiscard]] inline const char* to_string(ScaleProblem p) noexcept {
  switch (p) {
    case ScaleProblem::kNone:
      return "plausible";
    case ScaleProblem::kTooFar:
      return "joints too far from the camera: millimetres instead of metres?";
    case ScaleProblem::kBehindCamera:
      return "joints behind the camera: z axis reversed?";
    case ScaleProblem::kLinksTooShort:
      return "links shorter than any person's: wrong unit?";
    case ScaleProblem::kLinksTooLong:
      return "links longer than any person's: centimetres or feet?";
    case ScaleProblem::kUpsideDown:
      return "feet above the head: y up instead of y down?";
  }
  return "unknown scale problem";
}

}  // namespace reid
