// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#include "common.hpp"
struct A {
  void start() const {}
};
reid::SpsPipeline<Source, FloatDesc, reid::Euclidean, reid::TrackedJoints, A> p;
