// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// The SIFT rows of the benchmark matrix (matrix.hpp), in their own translation unit.
#include "bench/matrix.hpp"
#include "reid/descriptors/sift.hpp"

void bench_configs::register_sift(const Options& o) {
  register_descriptor<reid::Sift>("sift", o);
  register_crop_descriptor<reid::Sift>("sift", o);
}
