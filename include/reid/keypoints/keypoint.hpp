// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Keypoints are core vocabulary: they live in reid/core/keypoint.hpp. This path is kept for
// code written against it.
#include "reid/core/keypoint.hpp"
