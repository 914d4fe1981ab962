// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// A user's own descriptor in the benchmark matrix: the ColourHistogram of examples/custom_descriptor.hpp
// joins by one call (its 12 configurations, as every shipped descriptor).
#include "bench/matrix.hpp"
#include "custom_descriptor.hpp"

void bench_configs::register_custom(const Options& o) { register_descriptor<ColourHistogram>("custom", o); }
