// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// The 3D-descriptor rows of the benchmark matrix (matrix.hpp): FPFH and SHOT at the joints' 3D points,
// on the person's cloud at every second depth pixel in x and y (as reid_eval's cloud methods).
#include "bench/matrix.hpp"
#include "reid/descriptors3d/fpfh.hpp"
#include "reid/descriptors3d/shot.hpp"

namespace {
struct CloudStride {
  template <class B>
  void operator()(B& b) const {
    b.configure_extraction = [](auto& ex) { ex.cloud.setting.cloud.stride = 2; };
  }
};
}  // namespace

void bench_configs::register_3d(const Options& o) {
  register_descriptor<reid::Fpfh>("fpfh", o, CloudStride{});
  register_descriptor<reid::Shot>("shot", o, CloudStride{});
}
