// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#include "common.hpp"
struct NotAJointSet {};
reid::Skeleton<NotAJointSet> s;
