// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The NiTE2 skeleton (PrimeSense NiTE 2, on OpenNI 2) in nite::JointType / NiteJointType order.

#include <array>
#include <string_view>

#include "reid/core/joint_sets/base.hpp"

namespace reid {

/// NiTE2 (nite::JointType, NiteJointType of NiteCTypes.h), 15 joints: Head, Neck, then the
/// left/right pairs interleaved from the shoulders down, with Torso between the arms and the
/// legs. The joints are those of reid::Nite (same names, same common-order mapping) in another
/// order, so a NiTE2 joint array indexed by nite::JointType fills a Skeleton<Nite2> directly.
struct Nite2 {
  static constexpr std::string_view kName = "nite2";
  static constexpr int kCount = 15;
  enum Joint : int {
    kHead,
    kNeck,
    kLeftShoulder,
    kRightShoulder,
    kLeftElbow,
    kRightElbow,
    kLeftHand,
    kRightHand,
    kTorso,
    kLeftHip,
    kRightHip,
    kLeftKnee,
    kRightKnee,
    kLeftFoot,
    kRightFoot
  };
  static constexpr std::array<std::string_view, kCount> kNames = {
      "Head",  "Neck",    "LeftShoulder", "RightShoulder", "LeftElbow", "RightElbow", "LeftHand", "RightHand",
      "Torso", "LeftHip", "RightHip",     "LeftKnee",      "RightKnee", "LeftFoot",   "RightFoot"};
  static constexpr std::array<JointLink, 14> kLinks = {{{kHead, kNeck},
                                                        {kNeck, kTorso},
                                                        {kNeck, kLeftShoulder},
                                                        {kLeftShoulder, kLeftElbow},
                                                        {kLeftElbow, kLeftHand},
                                                        {kNeck, kRightShoulder},
                                                        {kRightShoulder, kRightElbow},
                                                        {kRightElbow, kRightHand},
                                                        {kTorso, kLeftHip},
                                                        {kLeftHip, kLeftKnee},
                                                        {kLeftKnee, kLeftFoot},
                                                        {kTorso, kRightHip},
                                                        {kRightHip, kRightKnee},
                                                        {kRightKnee, kRightFoot}}};
  static constexpr std::array<int, kCount> kSymmetric = {
      kHead,  kNeck,     kRightShoulder, kLeftShoulder, kRightElbow, kLeftElbow, kRightHand, kLeftHand,
      kTorso, kRightHip, kLeftHip,       kRightKnee,    kLeftKnee,   kRightFoot, kLeftFoot};
  static constexpr std::array<int, 4> kHandsFeet = {kLeftHand, kRightHand, kLeftFoot, kRightFoot};
  /// Kinect v2 indices: Head 3, Neck -> SpineShoulder 20 (NiTE's neck is the point between the
  /// shoulders), shoulders 4/8, elbows 5/9, hands 7/11, Torso -> SpineMid 1, hips 12/16,
  /// knees 13/17, feet 15/19 (as reid::Nite).
  static constexpr std::array<int, kCount> kToCommon = {3, 20, 4, 8, 5, 9, 7, 11, 1, 12, 16, 13, 17, 15, 19};
};

}  // namespace reid
