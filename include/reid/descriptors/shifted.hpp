// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Joint positions that are estimated, not measured, as a descriptor policy: Shifted<D> describes
// each joint with D at its position and at four positions around it (offset * r along the
// keypoint's own axes: right, left, down, up), and puts the five rows side by side. Paired with the
// distance ShiftTolerant<Dist> (distances/shift_tolerant.hpp), which compares a joint of one
// signature at its centre with the other's five positions (and the other way round) and keeps the
// closest, two people match where their joints are placed up to that offset apart. This is what
// joints placed from the image of a person crop need (keypoints/crop_joints.hpp): on CAVIAR4REID
// their positions move by a good part of r from shot to shot.
//
// Measured (CAVIAR4REID M = 5, 10 trials, RootSIFT at CropJoints, mean over the probe shots of
// the nearest gallery shot): offset 0 (plain SIFT) rank-1 20.6 %, nAUC 80.6; offset 0.15 r:
// 21.6 / 81.5; offset 0.3 r (the default): 23.6 / 83.2. The default was not tuned further: it is
// a third of the joint radius, inside the disc the row describes.
//
// A joint is described (ok) when D describes its centre; an offset position that D cannot describe
// (past the border under kRefuse, featureless) repeats the centre's row, so the distance still sees
// five blocks. Rows are 5 D::dims long: five times the memory and, for SIFT, about three times the
// extraction time (offset windows overlap and share pyramid patches).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

#include "reid/core/assert.hpp"
#include "reid/core/concepts.hpp"
#include "reid/core/image_view.hpp"
#include "reid/keypoints/keypoint.hpp"

namespace reid {

/// Positions per joint of Shifted<D>: the centre and four around it.
inline constexpr int kShiftPositions = 5;

namespace detail::shifted {

/// Per-thread scratch: the 5 n keypoints and their inner rows.
template <class T>
struct Scratch {
  std::vector<Keypoint> kps;
  std::vector<T> rows;
  std::vector<std::uint8_t> ok;
};
template <class T>
inline Scratch<T>& scratch() {
  thread_local Scratch<T> s;
  return s;
}

}  // namespace detail::shifted

/// Descriptor policy: D at each keypoint and at kShiftPositions - 1 positions offset by
/// `setting.offset * radius` along the keypoint's axes (its angle, counter-clockwise degrees),
/// rows side by side (centre first, then right, left, down, up in the keypoint's frame). D must have
/// a fixed length (dims > 0). Match its signatures with ShiftTolerant<Dist>.
/// Thread safety: const member functions are safe to call concurrently (scratch buffers are per
/// thread) when D's are; changing `setting` or `inner` needs exclusive access.
template <class D>
struct Shifted {
  static_assert(D::dims > 0, "reid: Shifted<D> needs a descriptor with a fixed length (dims > 0)");
  using value_type = typename D::value_type;
  static constexpr int block = D::dims;
  static constexpr int dims = D::dims * kShiftPositions;
  static constexpr std::string_view kName = "shifted";

  struct Setting {
    /// Offset of the four outer positions, in units of the keypoint radius r. 0 makes five
    /// copies of the centre row (the distance then equals D's own).
    float offset = 0.3f;
  };
  Setting setting;
  D inner;  ///< the descriptor evaluated at each position (its own settings apply)

  /// The five keypoints of kp (centre first).
  [[nodiscard]] std::array<Keypoint, kShiftPositions> positions(const Keypoint& kp) const noexcept {
    std::array<Keypoint, kShiftPositions> out;
    out.fill(kp);
    const float a = kp.angle * static_cast<float>(3.14159265358979323846 / 180.0);
    const float d = setting.offset * kp.radius;
    // the keypoint's x axis in the image (y down): counter-clockwise angle turns it upwards
    const float ux = std::cos(a) * d, uy = -std::sin(a) * d;
    const float vx = -uy, vy = ux;  // its y axis (down in the image for angle 0)
    const float dx[kShiftPositions] = {0.f, ux, -ux, vx, -vx};
    const float dy[kShiftPositions] = {0.f, uy, -uy, vy, -vy};
    for (int o = 1; o < kShiftPositions; ++o) {
      out[static_cast<std::size_t>(o)].x += dx[o];
      out[static_cast<std::size_t>(o)].y += dy[o];
    }
    return out;
  }

  /// Rows of every keypoint (row i at rows + dims i; ok[i] = 1 when its centre was described,
  /// else the row is zero). Uses D's batch form when it has one.
  void compute(const ImageView& image, const std::vector<Keypoint>& kps, value_type* rows, std::uint8_t* ok) const {
    compute(image, kps.data(), kps.size(), rows, ok);
  }

  /// Pointer form of compute (count keypoints at kps), which operator() uses: no container.
  void compute(const ImageView& image, const Keypoint* kps, std::size_t count, value_type* rows,
               std::uint8_t* ok) const {
    if (count == 0) return;
    REID_CHECK(kps != nullptr && rows != nullptr && ok != nullptr, "kps, rows and ok must hold one entry per keypoint");
    auto& s = detail::shifted::scratch<value_type>();
    const std::size_t n = count, k = kShiftPositions, b = static_cast<std::size_t>(block);
    s.kps.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const auto ps = positions(kps[i]);
      s.kps.insert(s.kps.end(), ps.begin(), ps.end());
    }
    s.rows.assign(n * k * b, value_type{});
    s.ok.assign(n * k, 0);
    if constexpr (detail::has_batch_compute<D>::value) {
      inner.compute(image, s.kps, s.rows.data(), s.ok.data());
    } else {
      for (std::size_t i = 0; i < s.kps.size(); ++i) s.ok[i] = inner(image, s.kps[i], s.rows.data() + i * b) ? 1 : 0;
    }
    for (std::size_t i = 0; i < n; ++i) {
      value_type* out = rows + i * k * b;
      const value_type* centre = s.rows.data() + i * k * b;
      ok[i] = s.ok[i * k];
      if (!ok[i]) {
        std::fill(out, out + k * b, value_type{});
        continue;
      }
      for (std::size_t o = 0; o < k; ++o) {
        const value_type* src = s.ok[i * k + o] ? centre + o * b : centre;
        std::copy(src, src + b, out + o * b);
      }
    }
  }

  /// Row of one keypoint; false (row zeroed) when its centre cannot be described.
  bool operator()(const ImageView& image, const Keypoint& kp, value_type* row) const {
    REID_CHECK(row != nullptr, "row must hold dims values");
    std::uint8_t ok = 0;
    compute(image, &kp, 1, row, &ok);
    return ok != 0;
  }
};

}  // namespace reid
