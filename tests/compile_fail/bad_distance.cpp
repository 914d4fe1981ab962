// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#include "common.hpp"
struct Dist {
  using value_type = float;
  float row(const float*, const float*, int) const { return 0.f; }
};
reid::SpsPipeline<Source, FloatDesc, Dist> p;
