// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// Fixture of the layer check (tests/CMakeLists.txt, layers.*): VIOLATION: OpenCV below its adapter
#pragma once
#include <opencv2/core.hpp>
