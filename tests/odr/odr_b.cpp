// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#include "reid/reid.hpp"
#include "reid/reid_flann.hpp"
#include "reid/reid_opencv.hpp"
#include "reid/synth/people.hpp"  // not part of reid/reid.hpp

int odr_b_joint_count() { return reid::KinectV1::kCount; }

float odr_b_distance() {
  reid::Signature<float, reid::KinectV1> a(1), b(1);
  const float x = 1.f, y = 4.f;
  a.push_row(0, &x);
  b.push_row(0, &y);
  return reid::signature_distance(reid::Euclidean{}, a, b);
}
