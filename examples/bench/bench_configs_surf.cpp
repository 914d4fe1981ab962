// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// The SURF rows of the benchmark matrix (matrix.hpp), in their own translation unit.
#include "bench/matrix.hpp"
#include "reid/descriptors/surf.hpp"

void bench_configs::register_surf(const Options& o) {
  register_descriptor<reid::Surf>("surf", o);
  register_crop_descriptor<reid::Surf>("surf", o);
}
