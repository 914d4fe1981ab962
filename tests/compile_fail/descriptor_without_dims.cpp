// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#include "common.hpp"
struct D {
  using value_type = float;
  bool operator()(const reid::ImageView&, const reid::Keypoint&, float*) const { return true; }
};
reid::SpsPipeline<Source, D, reid::Euclidean> p;
