// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Sensor noise of the synthetic frames: colour noise in grey levels and depth noise growing as
// z^2 with 1 mm quantisation, read from two precomputed tables at a per-frame offset so that
// frames differ, each frame is reproducible, and adding it costs one pass of vector adds.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "reid/synth/detail/random.hpp"

namespace reid::synth::detail {

/// Tables of triangular noise (sum of two uniforms: range [-1, 1], standard deviation
/// 1/sqrt(6)), scaled to the requested standard deviations.
/// Const member functions are safe to call concurrently; the tables are immutable after construction.
class SensorNoise {
 public:
  static constexpr std::size_t kTable = std::size_t{1} << 20;  ///< entries per table (a power of two)
  static constexpr std::size_t kBlock = 64;                    ///< noise is added in blocks of this length

  SensorNoise() = default;
  /// Draws the tables from `rng`: colour noise of standard deviation `rgb_sigma` grey levels,
  /// depth noise of sigma = depth_k z^2 metres.
  SensorNoise(Rng& rng, float rgb_sigma, float depth_k) {
    colour_.resize(kTable);
    depth_.resize(kTable);
    for (std::size_t i = 0; i < kTable; ++i) {
      const std::uint64_t h = rng.next();
      auto u16 = [h](unsigned k) { return static_cast<float>((h >> (16u * k)) & 0xFFFFu) * (1.f / 65536.f); };
      const float a = u16(0) + u16(1) - 1.f, b = u16(2) + u16(3) - 1.f;
      colour_[i] = static_cast<std::int16_t>(std::lround(a * rgb_sigma * 2.4494897f));
      depth_[i] = b * depth_k * 2.4494897f;
    }
  }

  /// A table offset drawn from `rng` (one draw).
  [[nodiscard]] static std::size_t offset(Rng& rng) noexcept {
    return static_cast<std::size_t>(rng.next() & (kTable - 1));
  }

  /// Adds the colour table, read cyclically from `offset`, to every byte (saturating).
  void add_colour(std::vector<std::uint8_t>& px, std::size_t offset) const noexcept {
    std::uint8_t* p = px.data();
    const std::int16_t* t = colour_.data();
    auto add = [](int a, int b) { return static_cast<std::uint8_t>(std::clamp(a + b, 0, 255)); };
    for_blocks(px.size(), offset, [p, t, add](std::size_t i, std::size_t o, std::size_t len) {
      if (len != kBlock) {
        for (std::size_t k = 0; k < len; ++k) p[i + k] = add(p[i + k], t[o + k]);
        return;
      }
      // A full block through local arrays: fixed length and no aliasing, so the compiler
      // vectorises it even at -O2.
      std::uint8_t a[kBlock];
      std::int16_t b[kBlock];
      std::memcpy(a, p + i, sizeof a);
      std::memcpy(b, t + o, sizeof b);
      for (std::size_t k = 0; k < kBlock; ++k) a[k] = add(a[k], b[k]);
      std::memcpy(p + i, a, sizeof a);
    });
  }

  /// Adds depth noise of sigma = depth_k z^2 to every measured pixel and quantises to 1 mm
  /// (0, no measurement, stays 0).
  void add_depth(std::vector<float>& depth, std::size_t offset) const noexcept {
    float* d = depth.data();
    const float* t = depth_.data();
    // Depths are positive metres or 0, so truncating z * 1000 + 0.5 rounds to the millimetre and keeps 0.
    auto add = [](float z, float n) {
      return static_cast<float>(static_cast<int>((z + n * z * z) * 1000.f + 0.5f)) * 0.001f;
    };
    for_blocks(depth.size(), offset, [d, t, add](std::size_t i, std::size_t o, std::size_t len) {
      if (len != kBlock) {
        for (std::size_t k = 0; k < len; ++k) d[i + k] = add(d[i + k], t[o + k]);
        return;
      }
      float a[kBlock], b[kBlock];
      std::memcpy(a, d + i, sizeof a);
      std::memcpy(b, t + o, sizeof b);
      for (std::size_t k = 0; k < kBlock; ++k) a[k] = add(a[k], b[k]);
      std::memcpy(d + i, a, sizeof a);
    });
  }

 private:
  /// Calls op(i, o, len) over [0, n) in blocks of at most kBlock elements, with o the matching
  /// position in a table read cyclically from `offset` (a block never wraps).
  template <class Op>
  static void for_blocks(std::size_t n, std::size_t offset, Op op) noexcept {
    for (std::size_t i = 0; i < n;) {
      const std::size_t len = std::min({kBlock, n - i, kTable - offset});
      op(i, offset, len);
      i += len;
      offset = (offset + len) & (kTable - 1);
    }
  }

  std::vector<std::int16_t> colour_;  ///< kTable colour offsets (grey levels)
  std::vector<float> depth_;          ///< kTable depth noise factors (sigma / z^2 units)
};

}  // namespace reid::synth::detail
