// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Thread safety: joint sets are compile-time constant tables, safe everywhere.

// The vocabulary every joint set shares: joint states and links. The joint-set contract is
// documented in reid/core/joint_set.hpp, which includes every joint set.

#include <cstdint>
#include <utility>

namespace reid {

/// Tracking state of one joint as skeletal trackers report it (KST and NST both provide it).
enum class JointState : std::uint8_t {
  kNotTracked = 0,  ///< position unknown or meaningless
  kInferred = 1,    ///< position estimated by the tracker but not observed (SPS: "not tracked")
  kTracked = 2,     ///< position observed; I(J_i, T_k) = 1 in SPS Eq. 2
};

/// A joint link (bone): parent and child joint index.
using JointLink = std::pair<int, int>;

}  // namespace reid
