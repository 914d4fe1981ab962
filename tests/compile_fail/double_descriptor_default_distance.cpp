// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// A double descriptor with the distance left to its default: one message (no default distance),
// not a second, wrong one about Hamming.
#include "common.hpp"
struct D {
  using value_type = double;
  static constexpr int dims = 4;
  bool operator()(const reid::ImageView&, const reid::Keypoint&, double*) const { return true; }
};
reid::SpsPipeline<Source, D> p;
