// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <optional>

namespace reid {

/// A pinhole colour camera with the rigid transform from the depth camera frame into it.
/// Distortion is assumed corrected upstream (Kinect drivers deliver registered images).
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
struct PinholeCamera {
  float fx = 525.f, fy = 525.f;                                   ///< focal lengths, pixels
  float cx = 319.5f, cy = 239.5f;                                 ///< principal point, pixels
  int width = 640, height = 480;                                  ///< image size, pixels
  Eigen::Isometry3f T_rgb_depth = Eigen::Isometry3f::Identity();  ///< depth frame -> colour frame

  /// Mean focal length f of SPS Eq. 1.
  [[nodiscard]] float focal() const noexcept { return 0.5f * (fx + fy); }

  /// Projects a point of the depth frame into the colour image. Empty when the point is not
  /// finite or not in front of the camera (z <= 0); the pixel may still lie outside the image.
  [[nodiscard]] std::optional<Eigen::Vector2f> project(const Eigen::Vector3f& p_depth) const noexcept {
    if (!p_depth.allFinite()) return std::nullopt;
    const Eigen::Vector3f p = T_rgb_depth * p_depth;
    if (!(p.z() > 0.f)) return std::nullopt;
    return Eigen::Vector2f(fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy);
  }

  /// Depth of a depth-frame point in the colour frame (z of SPS Eq. 1).
  [[nodiscard]] float depth_in_rgb(const Eigen::Vector3f& p_depth) const noexcept {
    return (T_rgb_depth * p_depth).z();
  }

  /// Back-projects pixel (u, v) at depth z (metres) into the colour frame.
  [[nodiscard]] Eigen::Vector3f back_project(float u, float v, float z) const noexcept {
    return {(u - cx) * z / fx, (v - cy) * z / fy, z};
  }

  /// True when (u, v) lies inside the image with at least `margin` pixels to every border.
  [[nodiscard]] bool inside(const Eigen::Vector2f& uv, float margin = 0.f) const noexcept {
    return uv.x() >= margin && uv.y() >= margin && uv.x() <= static_cast<float>(width) - 1.f - margin &&
           uv.y() <= static_cast<float>(height) - 1.f - margin;
  }

  /// The same camera for an image scaled by s (e.g. 2 for 640x480 -> 1280x960).
  [[nodiscard]] PinholeCamera scaled(float s) const noexcept {
    PinholeCamera c = *this;
    c.fx *= s;
    c.fy *= s;
    c.cx = (cx + 0.5f) * s - 0.5f;
    c.cy = (cy + 0.5f) * s - 0.5f;
    c.width = static_cast<int>(std::lround(static_cast<float>(width) * s));
    c.height = static_cast<int>(std::lround(static_cast<float>(height) * s));
    return c;
  }
};

/// SPS Eq. 1: the image radius r (pixels) of a sphere of metric radius R (metres) at distance z
/// (metres) from the sensor plane, seen with focal length f (pixels): r = f * R / z.
/// Empty when z is not a finite positive number.
[[nodiscard]] inline std::optional<float> image_radius(float f, float R, float z) noexcept {
  if (!std::isfinite(z) || !(z > 0.f) || !std::isfinite(f) || !std::isfinite(R)) return std::nullopt;
  return f * R / z;
}

}  // namespace reid
