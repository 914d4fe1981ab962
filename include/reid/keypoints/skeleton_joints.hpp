// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string_view>

#include "reid/core/camera.hpp"
#include "reid/core/keypoint.hpp"
#include "reid/core/skeleton.hpp"

namespace reid {

/// Keypoint source of SPS: the skeleton joints, projected into the colour image, each with
/// the radius of SPS Eq. 1, r = f R / z. Joints whose 3D position is missing fall back to a
/// 2D annotation (Skeleton::pixel) with `fallback_radius_px`.
/// Frames where a joint leaves the image to the left or right, or where the person is farther than
/// `max_distance_m`, are flagged (SPS Sec. II-A and footnote 7: the tracker's skeleton is
/// poor there); whether a flagged frame is used is the pipeline's choice.
/// Stateless apart from its Setting: operator() is const, allocation-free and thread-safe.
template <class JS>
struct SkeletonJoints {
  using joint_set = JS;
  static constexpr std::string_view kName = "skeleton";

  struct Setting {
    float radius_m = 0.10f;          ///< R of Eq. 1: metric radius of the described neighbourhood
    float max_distance_m = 3.5f;     ///< beyond this the frame is flagged too_far (paper: 3.5 m)
    float border_px = 0.f;           ///< a keypoint closer than this to the border is outside
    float fallback_radius_px = 0.f;  ///< radius for joints with only a 2D position; 0 = unusable
    float min_radius_px = 1.f;       ///< smaller radii (very far joints) are unusable
    /// Flag the frame partly_outside also when a joint leaves through the top or bottom. The
    /// paper discards frames where the person is out of the image "to the right or left" (KST
    /// fails there); a close person's head or feet leaving vertically only loses those joints.
    bool flag_vertical_exits = false;
  };
  Setting setting;

  /// Keypoints of skeleton `s` in the image of camera `cam`: one per joint, in joint order.
  [[nodiscard]] Keypoints operator()(const Skeleton<JS>& s, const PinholeCamera& cam) const {
    Keypoints out;
    out.points.resize(JS::kCount);
    std::array<float, kMaxJoints> depths{};
    std::size_t n_depths = 0;
    for (int j = 0; j < JS::kCount; ++j) {
      Keypoint& k = out.points[static_cast<std::size_t>(j)];
      k.joint = j;
      k.issue = KeypointIssue::kNone;
      k.tracked = s.state[static_cast<std::size_t>(j)] == JointState::kTracked;
      if (s.has_position(j)) {
        const Eigen::Vector3f& p = s.position[static_cast<std::size_t>(j)];
        const float z = cam.depth_in_rgb(p);
        const auto uv = cam.project(p);
        if (!uv) {
          k.issue = KeypointIssue::kBehindCamera;
          continue;
        }
        depths[n_depths++] = z;
        k.point = p;
        k.x = uv->x();
        k.y = uv->y();
        const auto r = image_radius(cam.focal(), setting.radius_m, z);
        if (!r || !(*r >= setting.min_radius_px) || !std::isfinite(*r)) {
          k.issue = KeypointIssue::kBadRadius;
        } else {
          k.radius = *r;
        }
      } else if (s.has_pixel(j)) {
        k.x = s.pixel[static_cast<std::size_t>(j)].x();
        k.y = s.pixel[static_cast<std::size_t>(j)].y();
        k.radius = setting.fallback_radius_px;
        if (!(k.radius >= setting.min_radius_px)) k.issue = KeypointIssue::kBadRadius;
      } else {
        k.issue = KeypointIssue::kMissing;
        continue;
      }
      if (!cam.inside({k.x, k.y}, setting.border_px)) {
        k.issue = KeypointIssue::kOutsideImage;
        const float w = static_cast<float>(cam.width) - 1.f - setting.border_px;
        const bool sideways = k.x < setting.border_px || k.x > w;
        if (sideways || setting.flag_vertical_exits) out.flags.partly_outside = true;
      }
    }
    if (n_depths > 0) {
      const auto end = depths.begin() + static_cast<std::ptrdiff_t>(n_depths);
      auto mid = depths.begin() + static_cast<std::ptrdiff_t>(n_depths / 2);
      std::nth_element(depths.begin(), mid, end);
      out.flags.distance = *mid;
      out.flags.too_far = *mid > setting.max_distance_m;
    }
    return out;
  }
};

}  // namespace reid
