// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// Fixture of the layer check (tests/CMakeLists.txt, layers.*): VIOLATION: a detail/ header of eval includes io
#pragma once
#include "reid/io/reader.hpp"
