// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#include "common.hpp"
struct JP {
  int plan() const { return 0; }
};
reid::SpsPipeline<Source, FloatDesc, reid::Euclidean, JP> p;
