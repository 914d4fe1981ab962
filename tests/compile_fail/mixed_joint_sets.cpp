// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#include "common.hpp"
float f(const reid::Signature<float, reid::KinectV1>& a, const reid::Signature<float, reid::Nite>& b) {
  return reid::signature_distance(reid::Euclidean{}, a, b);
}
