// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The Microsoft Kinect SDK v1 skeleton (NUI_SKELETON_POSITION_INDEX order).

#include <array>
#include <string_view>

#include "reid/core/joint_sets/base.hpp"

namespace reid {

/// Microsoft Kinect SDK v1 (KST), 20 joints, the order used by BIWI RGBD-ID and UTKinect.
struct KinectV1 {
  static constexpr std::string_view kName = "kinect_v1";
  static constexpr int kCount = 20;
  enum Joint : int {
    kHipCenter,
    kSpine,
    kShoulderCenter,
    kHead,
    kShoulderLeft,
    kElbowLeft,
    kWristLeft,
    kHandLeft,
    kShoulderRight,
    kElbowRight,
    kWristRight,
    kHandRight,
    kHipLeft,
    kKneeLeft,
    kAnkleLeft,
    kFootLeft,
    kHipRight,
    kKneeRight,
    kAnkleRight,
    kFootRight
  };
  static constexpr std::array<std::string_view, kCount> kNames = {
      "HipCenter", "Spine",         "ShoulderCenter", "Head",       "ShoulderLeft", "ElbowLeft", "WristLeft",
      "HandLeft",  "ShoulderRight", "ElbowRight",     "WristRight", "HandRight",    "HipLeft",   "KneeLeft",
      "AnkleLeft", "FootLeft",      "HipRight",       "KneeRight",  "AnkleRight",   "FootRight"};
  static constexpr std::array<JointLink, 19> kLinks = {{{0, 1},
                                                        {1, 2},
                                                        {2, 3},
                                                        {2, 4},
                                                        {4, 5},
                                                        {5, 6},
                                                        {6, 7},
                                                        {2, 8},
                                                        {8, 9},
                                                        {9, 10},
                                                        {10, 11},
                                                        {0, 12},
                                                        {12, 13},
                                                        {13, 14},
                                                        {14, 15},
                                                        {0, 16},
                                                        {16, 17},
                                                        {17, 18},
                                                        {18, 19}}};
  static constexpr std::array<int, kCount> kSymmetric = {0, 1, 2,  3,  8,  9,  10, 11, 4,  5,
                                                         6, 7, 16, 17, 18, 19, 12, 13, 14, 15};
  static constexpr std::array<int, 8> kHandsFeet = {kWristLeft, kHandLeft, kWristRight, kHandRight,
                                                    kAnkleLeft, kFootLeft, kAnkleRight, kFootRight};
  static constexpr std::array<int, kCount> kToCommon = {0,  1,  20, 3,  4,  5,  6,  7,  8,  9,
                                                        10, 11, 12, 13, 14, 15, 16, 17, 18, 19};
};

}  // namespace reid
