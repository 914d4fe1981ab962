// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The colour-histogram baselines of the SPS paper (Sec. III-A, Table I: "Global RGB Histogram" and
// "Local RGB Histogram"), as 3D descriptor policies on the person's cloud (FrameCloud), matched with
// reid::Bhattacharyya:
//   - GlobalRgbHistogram<B>: one RGB histogram of every point of the person, B bins per channel
//     (B^3 bins), L1-normalised. The same row at every keypoint it is asked for: use it with the
//     reid::WholePerson joint policy (one row per frame);
//   - PartRgbHistograms<B>: one histogram per body part, a part being the points nearest to one
//     joint (each point of the cloud goes to the nearest keypoint with a 3D point among those of the
//     frame, within Setting::max_distance): with AllJoints or TrackedJoints, the signature is the
//     concatenation of the parts' histograms the paper compares.
// Colours are binned uniformly (channel * B / 256). A part with fewer than Setting::min_points
// points is not described (its joint gives no row). A cloud without colours describes nothing.
//
// Thread safety: the policies are stateless after construction; compute() is const and safe to call
// concurrently with distinct FrameClouds.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "reid/core/keypoint.hpp"
#include "reid/descriptors3d/frame_cloud.hpp"

namespace reid {

namespace detail {
template <int B>
[[nodiscard]] inline int rgb_bin(const PointColour& c) noexcept {
  const auto q = [](std::uint8_t v) { return (static_cast<int>(v) * B) >> 8; };
  return (q(c.x()) * B + q(c.y())) * B + q(c.z());
}
inline void normalise_l1(float* row, int n, float total) noexcept {
  const float inv = total > 0.f ? 1.f / total : 0.f;
  for (int i = 0; i < n; ++i) row[i] *= inv;
}
}  // namespace detail

/// A global RGB histogram of the person's points (see the top of this header).
template <int B = 8>
struct GlobalRgbHistogram {
  static_assert(B >= 1 && B <= 16, "reid: GlobalRgbHistogram needs 1 to 16 bins per channel");
  using value_type = float;
  static constexpr int dims = B * B * B;
  static constexpr std::size_t kD = static_cast<std::size_t>(dims);
  struct Setting {
    std::size_t min_points = 20;  ///< fewer coloured points: no row
  };
  Setting setting;

  void compute(FrameCloud& frame, const std::vector<Keypoint>& kps, float* rows, std::uint8_t* described) const {
    for (std::size_t i = 0; i < kps.size(); ++i) described[i] = 0;
    const Cloud& c = frame.cloud();
    if (kps.empty() || !c.has_colours() || c.size() < setting.min_points) return;
    float* first = rows;
    for (int b = 0; b < dims; ++b) first[b] = 0.f;
    for (const auto& col : c.colours) first[detail::rgb_bin<B>(col)] += 1.f;
    detail::normalise_l1(first, dims, static_cast<float>(c.colours.size()));
    described[0] = 1;
    for (std::size_t i = 1; i < kps.size(); ++i) {
      for (int b = 0; b < dims; ++b) rows[i * kD + static_cast<std::size_t>(b)] = first[b];
      described[i] = 1;
    }
  }
};

/// RGB histograms of the body parts: the points nearest to each joint (see the top of this header).
template <int B = 4>
struct PartRgbHistograms {
  static_assert(B >= 1 && B <= 16, "reid: PartRgbHistograms needs 1 to 16 bins per channel");
  using value_type = float;
  static constexpr int dims = B * B * B;
  static constexpr std::size_t kD = static_cast<std::size_t>(dims);
  struct Setting {
    std::size_t min_points = 20;  ///< a part with fewer points: its joint is not described
    float max_distance = 0.5f;    ///< metres: points farther from every joint belong to no part
  };
  Setting setting;

  void compute(FrameCloud& frame, const std::vector<Keypoint>& kps, float* rows, std::uint8_t* described) const {
    const std::size_t n = std::min(kps.size(), static_cast<std::size_t>(kMaxJoints));  // one per joint at most
    std::array<float, kMaxJoints> count{};
    for (std::size_t i = 0; i < kps.size(); ++i) {
      described[i] = 0;
      for (int b = 0; b < dims; ++b) rows[i * kD + static_cast<std::size_t>(b)] = 0.f;
    }
    const Cloud& c = frame.cloud();
    if (n == 0 || !c.has_colours()) return;
    const float max2 = setting.max_distance * setting.max_distance;
    for (std::size_t p = 0; p < c.size(); ++p) {
      std::size_t best = n;
      float best2 = max2;
      for (std::size_t i = 0; i < n; ++i) {
        if (!kps[i].point.allFinite()) continue;
        const float d2 = (c.points[p] - kps[i].point).squaredNorm();
        if (d2 < best2) {
          best2 = d2;
          best = i;
        }
      }
      if (best == n) continue;
      rows[best * kD + static_cast<std::size_t>(detail::rgb_bin<B>(c.colours[p]))] += 1.f;
      count[best] += 1.f;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (count[i] < static_cast<float>(setting.min_points)) continue;
      detail::normalise_l1(rows + i * kD, dims, count[i]);
      described[i] = 1;
    }
  }
};

}  // namespace reid
