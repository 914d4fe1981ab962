// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#include "common.hpp"
struct D {
  using value_type = double;
  static constexpr int dims = 4;
};
using X = reid::default_distance_t<D>;
X x;
