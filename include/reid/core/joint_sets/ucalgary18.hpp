// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The 18 Kinect v2 joints of the UCalgary gait recordings.

#include <array>
#include <string_view>

#include "reid/core/joint_sets/base.hpp"

namespace reid {

/// The 18 Kinect v2 joints of the UCalgary gait recordings, in the files' column order.
struct UCalgary18 {
  static constexpr std::string_view kName = "ucalgary18";
  static constexpr int kCount = 18;
  enum Joint : int {
    kFootLeft,
    kAnkleLeft,
    kKneeLeft,
    kHipLeft,
    kFootRight,
    kAnkleRight,
    kKneeRight,
    kHipRight,
    kSpineBase,
    kSpineMid,
    kNeck,
    kHead,
    kShoulderLeft,
    kShoulderRight,
    kWristLeft,
    kWristRight,
    kElbowLeft,
    kElbowRight
  };
  static constexpr std::array<std::string_view, kCount> kNames = {
      "FootLeft",     "AnkleLeft",     "KneeLeft",  "HipLeft",    "FootRight", "AnkleRight",
      "KneeRight",    "HipRight",      "SpineBase", "SpineMid",   "Neck",      "Head",
      "ShoulderLeft", "ShoulderRight", "WristLeft", "WristRight", "ElbowLeft", "ElbowRight"};
  static constexpr std::array<JointLink, 17> kLinks = {{{8, 9},
                                                        {9, 10},
                                                        {10, 11},
                                                        {10, 12},
                                                        {12, 16},
                                                        {16, 14},
                                                        {10, 13},
                                                        {13, 17},
                                                        {17, 15},
                                                        {8, 3},
                                                        {3, 2},
                                                        {2, 1},
                                                        {1, 0},
                                                        {8, 7},
                                                        {7, 6},
                                                        {6, 5},
                                                        {5, 4}}};
  static constexpr std::array<int, kCount> kSymmetric = {4, 5, 6, 7, 0, 1, 2, 3, 8, 9, 10, 11, 13, 12, 15, 14, 17, 16};
  static constexpr std::array<int, 6> kHandsFeet = {kFootLeft,   kAnkleLeft, kFootRight,
                                                    kAnkleRight, kWristLeft, kWristRight};
  static constexpr std::array<int, kCount> kToCommon = {15, 14, 13, 12, 19, 18, 17, 16, 0, 1, 2, 3, 4, 8, 6, 10, 5, 9};
};

}  // namespace reid
