// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// The binary-descriptor rows of the benchmark matrix (matrix.hpp): BRIEF-256, ORB, FREAK, Hamming.
#include "bench/matrix.hpp"
#include "reid/descriptors/brief.hpp"
#include "reid/descriptors/freak.hpp"
#include "reid/descriptors/orb.hpp"

void bench_configs::register_binary(const Options& o) {
  register_descriptor<reid::Brief<256>>("brief", o);
  register_descriptor<reid::Orb>("orb", o);
  register_descriptor<reid::Freak>("freak", o);
}
