// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Thread safety: the functions here keep no shared state; calls on different objects or files may
// run on several threads at once.

// OpenCV adapter of reid::Sift: the cv::KeyPoint that corresponds to what the policy
// computes. OpenCV's own SIFT as a reference policy (tests, benchmarks) is in
// reid/opencv/reference/sift.hpp, which this header still includes for existing code.

#include <cmath>
#include <opencv2/core.hpp>
#include <optional>

#include "reid/descriptors/sift.hpp"
#include "reid/keypoints/keypoint.hpp"
#include "reid/opencv/convert.hpp"

namespace reid::opencv {

/// The cv::KeyPoint that cv::SIFT::compute describes exactly as `sift` describes `kp`:
/// pt = (x, y), size from the radius (Sift::level), angle in OpenCV's clockwise convention,
/// octave packed as OpenCV's detector does (octave | layer << 8), class_id = joint.
/// Empty when `kp` cannot be described in any image: not usable, position or angle not
/// finite, or a radius that gives no level (the same convention as the ORB overload in
/// reid/opencv/orb.hpp).
[[nodiscard]] inline std::optional<cv::KeyPoint> to_cv_keypoint(const Keypoint& kp, const Sift& sift) {
  if (!kp.usable() || !std::isfinite(kp.x) || !std::isfinite(kp.y) || !std::isfinite(kp.angle)) return std::nullopt;
  const auto lv = sift.level(kp.radius);
  if (!lv) return std::nullopt;
  cv::KeyPoint k(cv::Point2f(kp.x, kp.y), lv->size, Sift::cv_angle(kp.angle), 0.f, 0, kp.joint);
  k.octave = (lv->octave & 255) | ((lv->layer & 255) << 8);
  return k;
}

}  // namespace reid::opencv

// The reference oracle used to live here; existing code includes this header for it.
#include "reid/opencv/reference/sift.hpp"
