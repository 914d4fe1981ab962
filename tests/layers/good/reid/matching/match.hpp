// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// Fixture of the layer check (tests/CMakeLists.txt, layers.*): allowed: same layer and lower
#pragma once
#include "reid/distances/dist.hpp"
#include "reid/matching/detail/helper.hpp"
