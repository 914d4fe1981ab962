// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#include "common.hpp"
struct D {
  using value_type = float;
  static constexpr int dims = 4;
};
reid::SpsPipeline<Source, D, reid::Euclidean> p;
