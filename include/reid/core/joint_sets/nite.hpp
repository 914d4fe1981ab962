// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The OpenNI 1 / NITE 1 skeleton in the IAS-Lab RGBD-ID order (not NiTE2's order: see nite2.hpp).

#include <array>
#include <string_view>

#include "reid/core/joint_sets/base.hpp"

namespace reid {

/// OpenNI / NITE (NST), 15 joints, the order used by IAS-Lab RGBD-ID: the arms and legs one
/// after the other (Head, Neck, Torso, then the left arm, ...). NiTE2's nite::JointType lists the
/// joints in another order (Head, Neck, LeftShoulder, RightShoulder, ...): a NiTE2 array copied
/// into this set compiles and gives wrong joints; use reid::Nite2 for NiTE2 trackers.
struct Nite {
  static constexpr std::string_view kName = "nite";
  static constexpr int kCount = 15;
  enum Joint : int {
    kHead,
    kNeck,
    kTorso,
    kLeftShoulder,
    kLeftElbow,
    kLeftHand,
    kRightShoulder,
    kRightElbow,
    kRightHand,
    kLeftHip,
    kLeftKnee,
    kLeftFoot,
    kRightHip,
    kRightKnee,
    kRightFoot
  };
  static constexpr std::array<std::string_view, kCount> kNames = {
      "Head",      "Neck",    "Torso",    "LeftShoulder", "LeftElbow", "LeftHand",  "RightShoulder", "RightElbow",
      "RightHand", "LeftHip", "LeftKnee", "LeftFoot",     "RightHip",  "RightKnee", "RightFoot"};
  static constexpr std::array<JointLink, 14> kLinks = {{{0, 1},
                                                        {1, 2},
                                                        {1, 3},
                                                        {3, 4},
                                                        {4, 5},
                                                        {1, 6},
                                                        {6, 7},
                                                        {7, 8},
                                                        {2, 9},
                                                        {9, 10},
                                                        {10, 11},
                                                        {2, 12},
                                                        {12, 13},
                                                        {13, 14}}};
  static constexpr std::array<int, kCount> kSymmetric = {0, 1, 2, 6, 7, 8, 3, 4, 5, 12, 13, 14, 9, 10, 11};
  static constexpr std::array<int, 4> kHandsFeet = {kLeftHand, kRightHand, kLeftFoot, kRightFoot};
  static constexpr std::array<int, kCount> kToCommon = {3, 20, 1, 4, 5, 7, 8, 9, 11, 12, 13, 15, 16, 17, 19};
};

}  // namespace reid
