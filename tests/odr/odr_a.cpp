// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// Two translation units that include every header link together: no non-inline definition
// leaks out of a header (an ODR violation would be a duplicate symbol at link time).
#include <cstdio>

#include "reid/reid.hpp"
#include "reid/reid_flann.hpp"
#include "reid/reid_opencv.hpp"
#include "reid/synth/people.hpp"  // not part of reid/reid.hpp

int odr_b_joint_count();
float odr_b_distance();

int main() {
  reid::Signature<float, reid::KinectV1> a(1), b(1);
  const float x = 1.f, y = 4.f;
  a.push_row(0, &x);
  b.push_row(0, &y);
  const bool ok = odr_b_joint_count() == reid::KinectV1::kCount &&
                  odr_b_distance() == reid::signature_distance(reid::Euclidean{}, a, b);
  std::printf("odr: %s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
