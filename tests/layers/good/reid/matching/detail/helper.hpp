// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// Fixture of the layer check (tests/CMakeLists.txt, layers.*): allowed: detail/ of matching includes the core
#pragma once
#include "reid/core/base.hpp"
