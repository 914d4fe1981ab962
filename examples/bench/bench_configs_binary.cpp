// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// The BRIEF-256 and ORB rows of the benchmark matrix (matrix.hpp), Hamming; FREAK has its own unit
// (the three together took 65 s of CPU to compile, over the 60 s a unit may take here).
#include "bench/matrix.hpp"
#include "reid/descriptors/brief.hpp"
#include "reid/descriptors/orb.hpp"

void bench_configs::register_binary(const Options& o) {
  register_descriptor<reid::Brief<256>>("brief", o);
  register_descriptor<reid::Orb>("orb", o);
  register_crop_descriptor<reid::Brief<256>>("brief", o);
  register_crop_descriptor<reid::Orb>("orb", o);
}
