// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// The FREAK rows of the benchmark matrix (matrix.hpp), Hamming, in their own translation unit.
#include "bench/matrix.hpp"
#include "reid/descriptors/freak.hpp"

void bench_configs::register_freak(const Options& o) {
  register_descriptor<reid::Freak>("freak", o);
  register_crop_descriptor<reid::Freak>("freak", o);
}
