// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// A custom joint set without kSymmetric: the message names the missing member.
#include <array>
#include <string_view>

#include "common.hpp"
struct Two {
  static constexpr int kCount = 2;
  static constexpr std::array<std::string_view, 2> kNames = {"A", "B"};
  static constexpr std::array<reid::JointLink, 1> kLinks = {{{0, 1}}};
  static constexpr std::array<int, 0> kHandsFeet = {};
  static constexpr std::array<int, 2> kToCommon = {0, 1};
};
reid::Skeleton<Two> s;
