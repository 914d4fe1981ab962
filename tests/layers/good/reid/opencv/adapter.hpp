// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// Fixture of the layer check (tests/CMakeLists.txt, layers.*): allowed: an adapter includes its library and lower
// layers
#pragma once
#include <opencv2/core.hpp>

#include "reid/matching/match.hpp"
