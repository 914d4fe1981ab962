// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// Fixture of the layer check (tests/CMakeLists.txt, layers.*): VIOLATION: the core includes a higher layer
#pragma once
#include "reid/matching/match.hpp"
