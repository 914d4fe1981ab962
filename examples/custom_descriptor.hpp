// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Writing your own descriptor policy: a plain struct, no base class, no registration.
// This one describes each joint by a coarse colour histogram of its Eq. 1 neighbourhood. Used by
// examples/custom_descriptor.cpp (plugged into the SPS pipeline) and examples/bench_configs.cpp (the
// benchmark matrix, where it joins by being added to a type list).

#include <algorithm>
#include <cstdint>

#include "reid/core/image_view.hpp"
#include "reid/core/keypoint.hpp"

/// 4x4x4 RGB histogram of the disc of radius r around the joint, L1-normalised.
/// Thread safety: stateless; the call operator is const and safe to call concurrently.
struct ColourHistogram {
  using value_type = float;        // real rows -> Euclidean distance by default
  static constexpr int dims = 64;  // elements per row
  struct Setting {
    int bins = 4;
  };  // (fixed at 4 here; a Setting is where knobs go)
  Setting setting;

  bool operator()(const reid::ImageView& img, const reid::Keypoint& kp, float* row) const {
    if (img.channels() < 3) return false;  // needs colour
    const int r = std::max(2, static_cast<int>(kp.radius)), cx = static_cast<int>(kp.x), cy = static_cast<int>(kp.y);
    std::fill(row, row + dims, 0.f);
    float n = 0.f;
    for (int y = std::max(0, cy - r); y <= std::min(img.height - 1, cy + r); ++y)
      for (int x = std::max(0, cx - r); x <= std::min(img.width - 1, cx + r); ++x) {
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > r * r) continue;
        const std::uint8_t* p = img.pixel(x, y);
        row[(p[0] >> 6) * 16 + (p[1] >> 6) * 4 + (p[2] >> 6)] += 1.f;
        n += 1.f;
      }
    if (n == 0.f) return false;
    for (int i = 0; i < dims; ++i) row[i] /= n;
    return true;
  }
};
