// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#include "common.hpp"
struct S {
  using joint_set = reid::KinectV1;
  int operator()(int) const { return 0; }
};
reid::SpsPipeline<S, FloatDesc> p;
