// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "reid/core/joint_mask.hpp"
#include "reid/core/joint_set.hpp"
#include "reid/core/joint_set_check.hpp"

namespace reid {

/// One skeleton of joint set JS: per joint a 3D position in the depth camera frame (metres,
/// x right, y down, z forward), an optional 2D pixel position in the colour image (for data
/// annotated in 2D only) and the tracker's state. Missing values are NaN.
/// A plain value type (fixed-size arrays, no allocation): copy it freely between threads.
template <class JS>
struct Skeleton {
  // One reid: message, naming the missing member, when JS is not a joint set (the check
  // static_asserts itself; `|| true` keeps this assert from adding a second message).
  static_assert(check_joint_set<JS>() || true);
  using joint_set = JS;
  static constexpr int kJoints = detail::joint_count_or_one<JS>();

  std::array<Eigen::Vector3f, kJoints> position;
  std::array<Eigen::Vector2f, kJoints> pixel;
  std::array<JointState, kJoints> state;

  Skeleton() {
    position.fill(Eigen::Vector3f::Constant(std::nanf("")));
    pixel.fill(Eigen::Vector2f::Constant(std::nanf("")));
    state.fill(JointState::kNotTracked);
  }

  /// True when joint j has a finite 3D position.
  [[nodiscard]] bool has_position(int j) const noexcept { return position[static_cast<std::size_t>(j)].allFinite(); }
  /// True when joint j has a finite 2D annotation.
  [[nodiscard]] bool has_pixel(int j) const noexcept { return pixel[static_cast<std::size_t>(j)].allFinite(); }
  /// True when joint j is tracked and its position (3D or 2D) is finite.
  [[nodiscard]] bool tracked(int j) const noexcept {
    return state[static_cast<std::size_t>(j)] == JointState::kTracked && (has_position(j) || has_pixel(j));
  }
  /// The tracked joints, I(J_i, T_k) = 1 of SPS Eq. 2.
  [[nodiscard]] JointMask tracked_mask() const noexcept {
    JointMask m;
    for (int j = 0; j < kJoints; ++j) m.set(j, tracked(j));
    return m;
  }
};

}  // namespace reid
