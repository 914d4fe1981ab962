// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The Kinect for Windows SDK 2.0 skeleton (JointType order), which is also the common order.

#include <array>
#include <string_view>

#include "reid/core/joint_sets/base.hpp"

namespace reid {

/// Microsoft Kinect v2, 25 joints. This is also the common order that kToCommon maps into.
struct KinectV2 {
  static constexpr std::string_view kName = "kinect_v2";
  static constexpr int kCount = 25;
  enum Joint : int {
    kSpineBase,
    kSpineMid,
    kNeck,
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
    kFootRight,
    kSpineShoulder,
    kHandTipLeft,
    kThumbLeft,
    kHandTipRight,
    kThumbRight
  };
  static constexpr std::array<std::string_view, kCount> kNames = {
      "SpineBase",   "SpineMid",      "Neck",         "Head",       "ShoulderLeft", "ElbowLeft", "WristLeft",
      "HandLeft",    "ShoulderRight", "ElbowRight",   "WristRight", "HandRight",    "HipLeft",   "KneeLeft",
      "AnkleLeft",   "FootLeft",      "HipRight",     "KneeRight",  "AnkleRight",   "FootRight", "SpineShoulder",
      "HandTipLeft", "ThumbLeft",     "HandTipRight", "ThumbRight"};
  static constexpr std::array<JointLink, 24> kLinks = {{{0, 1},   {1, 20},  {20, 2},  {2, 3},   {20, 4},  {4, 5},
                                                        {5, 6},   {6, 7},   {7, 21},  {6, 22},  {20, 8},  {8, 9},
                                                        {9, 10},  {10, 11}, {11, 23}, {10, 24}, {0, 12},  {12, 13},
                                                        {13, 14}, {14, 15}, {0, 16},  {16, 17}, {17, 18}, {18, 19}}};
  static constexpr std::array<int, kCount> kSymmetric = {0,  1,  2,  3,  8,  9,  10, 11, 4,  5,  6,  7, 16,
                                                         17, 18, 19, 12, 13, 14, 15, 20, 23, 24, 21, 22};
  static constexpr std::array<int, 12> kHandsFeet = {kWristLeft,   kHandLeft,  kWristRight,   kHandRight,
                                                     kAnkleLeft,   kFootLeft,  kAnkleRight,   kFootRight,
                                                     kHandTipLeft, kThumbLeft, kHandTipRight, kThumbRight};
  static constexpr std::array<int, kCount> kToCommon = {0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12,
                                                        13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24};
};

}  // namespace reid
