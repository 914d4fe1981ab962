// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// No value_type and the distance left to its default: the reid: message, not "no type named value_type".
#include "common.hpp"
struct D {
  static constexpr int dims = 4;
  bool operator()(const reid::ImageView&, const reid::Keypoint&, float*) const { return true; }
};
reid::SpsPipeline<Source, D> p;
