// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// Fixture of the layer check (tests/CMakeLists.txt, layers.*): allowed: the umbrella includes everything
#pragma once
#include "reid/io/reader.hpp"
#include "reid/matching/match.hpp"
