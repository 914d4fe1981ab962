// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <array>
#include <cstddef>

#include "reid/core/assert.hpp"
#include "reid/core/joint_mask.hpp"
#include "reid/core/keypoint.hpp"

namespace reid {

/// What a joint policy decides for one frame: for every joint j of the signature, the joint
/// whose descriptor fills row j (`source[j]`, -1 = no row). `describe` is the set of joints
/// at which a descriptor must be computed. A plain value type (no allocation).
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
struct JointPlan {
  std::array<int, kMaxJoints> source{};
  JointMask rows;      ///< joints that get a row in the signature
  JointMask describe;  ///< joints at which to compute a descriptor

  JointPlan() noexcept { source.fill(-1); }
  /// Row `row` is filled by the descriptor at joint `from` (both below kMaxJoints, checked).
  void assign(int row, int from) {
    REID_CHECK(row >= 0 && row < kMaxJoints && from >= 0 && from < kMaxJoints, "joint index out of range");
    source[static_cast<std::size_t>(row)] = from;
    rows.set(row);
    describe.set(from);
  }
};

}  // namespace reid
