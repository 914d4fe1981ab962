// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// Fixture of the layer check (tests/CMakeLists.txt, layers.*): VIOLATION: FLANN adapter needs OpenCV
#pragma once
#include "reid/opencv/adapter.hpp"
