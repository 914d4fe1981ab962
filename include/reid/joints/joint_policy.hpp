// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <cstddef>
#include <string_view>

#include "reid/core/joint_mask.hpp"
#include "reid/core/joint_plan.hpp"
#include "reid/core/joint_set.hpp"
#include "reid/core/keypoint.hpp"

namespace reid {

// Joint policies are stateless value types: plan() is const and safe to call concurrently.

/// TJ (SPS Sec. II-C1, Eq. 3): a row for every joint that is tracked in this frame and has a
/// usable keypoint. Two TJ signatures are compared on the joints present in both.
/// Thread safety: stateless; every member is const and safe to call from several threads at once.
struct TrackedJoints {
  static constexpr std::string_view kName = "tj";
  template <class JS>
  [[nodiscard]] JointPlan plan(const Keypoints& kps) const {
    JointPlan p;
    for (int j = 0; j < JS::kCount; ++j) {
      const Keypoint& k = kps.points[static_cast<std::size_t>(j)];
      if (k.usable() && k.tracked) p.assign(j, j);
    }
    return p;
  }
};

/// AJ (SPS Sec. II-C2, Eq. 4): a row for every joint with a usable keypoint, tracked or not;
/// the row of a joint that is not tracked is the descriptor at its symmetric joint when that
/// one is tracked (symmetric-joint substitution).
/// Thread safety: stateless; every member is const and safe to call from several threads at once.
struct AllJoints {
  static constexpr std::string_view kName = "aj";
  template <class JS>
  [[nodiscard]] JointPlan plan(const Keypoints& kps) const {
    JointPlan p;
    for (int j = 0; j < JS::kCount; ++j) {
      const Keypoint& k = kps.points[static_cast<std::size_t>(j)];
      const int m = JS::kSymmetric[static_cast<std::size_t>(j)];
      const Keypoint& km = kps.points[static_cast<std::size_t>(m)];
      const bool own_tracked = k.usable() && k.tracked;
      const bool mirror_tracked = m != j && km.usable() && km.tracked;
      if (!own_tracked && mirror_tracked) {
        p.assign(j, m);  // symmetric-joint substitution
      } else if (k.usable()) {
        p.assign(j, j);
      }
    }
    return p;
  }
};

/// NHF (SPS Sec. III-A): the base policy without the hands-and-feet joints (wrists, hands,
/// ankles and feet), which trackers misplace most. Composes with TJ or AJ.
/// Thread safety: stateless; every member is const and safe to call from several threads at once.
template <class Base = TrackedJoints>
struct NoHandsFeet {
  static constexpr std::string_view kName = "nhf";
  Base base;
  template <class JS>
  [[nodiscard]] JointPlan plan(const Keypoints& kps) const {
    const JointPlan b = base.template plan<JS>(kps);
    JointMask drop;
    for (int j : JS::kHandsFeet) drop.set(j);
    JointPlan p;
    for (int j = 0; j < JS::kCount; ++j) {
      const int from = b.source[static_cast<std::size_t>(j)];
      if (from >= 0 && !drop.test(j) && !drop.test(from)) p.assign(j, from);
    }
    return p;
  }
};

/// One row for the whole person, for global descriptors (a colour histogram of every point of the
/// person, SPS Sec. III-A's baseline) that describe the same thing at whichever keypoint they get:
/// row 0 of the signature, described at the first usable keypoint (in joint order, tracked joints
/// first). Two such signatures always share their row.
/// Thread safety: stateless; every member is const and safe to call from several threads at once.
struct WholePerson {
  static constexpr std::string_view kName = "whole";
  template <class JS>
  [[nodiscard]] JointPlan plan(const Keypoints& kps) const {
    JointPlan p;
    for (const bool tracked_only : {true, false})
      for (int j = 0; j < JS::kCount; ++j) {
        const Keypoint& k = kps.points[static_cast<std::size_t>(j)];
        if (k.usable() && (k.tracked || !tracked_only)) {
          p.assign(0, j);
          return p;
        }
      }
    return p;
  }
};

}  // namespace reid
