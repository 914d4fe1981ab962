// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The FLANN adapter of reid (link reid::flann): a FLANN-indexed gallery. Only the adapter and what
// it needs (signatures, distances, the gallery interface): include reid/reid.hpp as well for the rest
// of reid, or better the narrow headers you use (each include of reid/reid.hpp costs seconds of
// compile time; see benchmarks/README.md, "Compile time").

#include "reid/flann/flann_gallery.hpp"
#include "reid/flann/stats.hpp"
