// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Portable randomness for the synthetic generator: every number is a pure function of integer
// keys (seed, identity, sequence, frame, pixel), so a frame is the same whatever else was
// rendered before it. No std::*_distribution (their output is implementation-defined).

#include <cmath>
#include <cstdint>

namespace reid::synth::detail {

/// The splitmix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
[[nodiscard]] constexpr std::uint64_t mix64(std::uint64_t x) noexcept {
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBull;
  x ^= x >> 31;
  return x;
}

/// Hash of a key sequence; the order of the keys matters.
[[nodiscard]] constexpr std::uint64_t hash_keys(std::uint64_t h) noexcept { return mix64(h); }
template <class... Rest>
[[nodiscard]] constexpr std::uint64_t hash_keys(std::uint64_t h, std::uint64_t k, Rest... rest) noexcept {
  return hash_keys(mix64(h ^ mix64(k + 0x9E3779B97F4A7C15ull)), static_cast<std::uint64_t>(rest)...);
}

/// A splitmix64 stream: small, fast, and the same numbers on every platform.
class Rng {
 public:
  explicit constexpr Rng(std::uint64_t seed) noexcept : state_(seed) {}

  constexpr std::uint64_t next() noexcept {
    state_ += 0x9E3779B97F4A7C15ull;
    return mix64(state_);
  }
  /// Uniform in [0, 1), 24 bits.
  float uniform() noexcept { return static_cast<float>(next() >> 40) * 0x1.0p-24f; }
  /// Uniform in [lo, hi).
  float uniform(float lo, float hi) noexcept { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n), n > 0.
  int below(int n) noexcept { return static_cast<int>((next() >> 33) % static_cast<std::uint64_t>(n)); }
  /// True with probability p.
  bool chance(float p) noexcept { return uniform() < p; }
  /// -1 or +1.
  float sign() noexcept { return (next() >> 63) ? 1.f : -1.f; }
  /// Approximately standard normal (Irwin-Hall sum of four uniforms, bounded by +-3.46).
  float normal() noexcept { return (uniform() + uniform() + uniform() + uniform() - 2.f) * 1.7320508f; }

 private:
  std::uint64_t state_;
};

/// 32-bit integer hash ("lowbias32", C. Wellons), used on lattice points and pixels.
[[nodiscard]] constexpr std::uint32_t hash32(std::uint32_t x) noexcept {
  x ^= x >> 16;
  x *= 0x7FEB352Du;
  x ^= x >> 15;
  x *= 0x846CA68Bu;
  x ^= x >> 16;
  return x;
}

/// Hash of a 3D lattice point, uniform in [0, 1).
[[nodiscard]] inline float lattice01(int x, int y, int z, std::uint32_t seed) noexcept {
  const std::uint32_t h =
      hash32(static_cast<std::uint32_t>(x) * 0x8DA6B343u ^ static_cast<std::uint32_t>(y) * 0xD8163841u ^
             static_cast<std::uint32_t>(z) * 0xCB1AB31Fu ^ seed);
  return static_cast<float>(h >> 8) * 0x1.0p-24f;
}

/// Hash of a 2D lattice point, uniform in [0, 1).
[[nodiscard]] inline float lattice01(int x, int y, std::uint32_t seed) noexcept {
  return lattice01(x, y, 0x51ED, seed);
}

[[nodiscard]] inline int floor_int(float x) noexcept { return static_cast<int>(std::floor(x)); }
[[nodiscard]] inline float fract(float x) noexcept { return x - std::floor(x); }
[[nodiscard]] inline float smooth01(float t) noexcept { return t * t * (3.f - 2.f * t); }
[[nodiscard]] inline float lerp(float a, float b, float t) noexcept { return a + (b - a) * t; }
[[nodiscard]] inline float clamp01(float x) noexcept { return x < 0.f ? 0.f : (x > 1.f ? 1.f : x); }
[[nodiscard]] inline float smoothstep(float e0, float e1, float x) noexcept {
  return smooth01(clamp01((x - e0) / (e1 - e0)));
}

/// Trilinear value noise in [0, 1) with smoothstep fade; the lattice has unit spacing.
[[nodiscard]] inline float value_noise(float x, float y, float z, std::uint32_t seed) noexcept {
  const int ix = floor_int(x), iy = floor_int(y), iz = floor_int(z);
  const float fx = smooth01(x - static_cast<float>(ix)), fy = smooth01(y - static_cast<float>(iy)),
              fz = smooth01(z - static_cast<float>(iz));
  const float c000 = lattice01(ix, iy, iz, seed), c100 = lattice01(ix + 1, iy, iz, seed);
  const float c010 = lattice01(ix, iy + 1, iz, seed), c110 = lattice01(ix + 1, iy + 1, iz, seed);
  const float c001 = lattice01(ix, iy, iz + 1, seed), c101 = lattice01(ix + 1, iy, iz + 1, seed);
  const float c011 = lattice01(ix, iy + 1, iz + 1, seed), c111 = lattice01(ix + 1, iy + 1, iz + 1, seed);
  const float x00 = lerp(c000, c100, fx), x10 = lerp(c010, c110, fx), x01 = lerp(c001, c101, fx),
              x11 = lerp(c011, c111, fx);
  return lerp(lerp(x00, x10, fy), lerp(x01, x11, fy), fz);
}

/// Bilinear value noise in [0, 1).
[[nodiscard]] inline float value_noise(float x, float y, std::uint32_t seed) noexcept {
  const int ix = floor_int(x), iy = floor_int(y);
  const float fx = smooth01(x - static_cast<float>(ix)), fy = smooth01(y - static_cast<float>(iy));
  return lerp(lerp(lattice01(ix, iy, seed), lattice01(ix + 1, iy, seed), fx),
              lerp(lattice01(ix, iy + 1, seed), lattice01(ix + 1, iy + 1, seed), fx), fy);
}

/// Two octaves of 2D value noise, in [0, 1).
[[nodiscard]] inline float fbm2(float x, float y, std::uint32_t seed) noexcept {
  return (2.f * value_noise(x, y, seed) + value_noise(2.03f * x, 2.03f * y, seed ^ 0x9E37u)) * (1.f / 3.f);
}

/// atan2 with about 1e-4 rad error, branch-light and the same on every platform.
[[nodiscard]] inline float fast_atan2(float y, float x) noexcept {
  constexpr float kPi = 3.14159265f;
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
  if (mx == 0.f) return 0.f;
  const float a = mn / mx, s = a * a;
  float r = ((-0.0464964749f * s + 0.15931422f) * s - 0.327622764f) * s * a + a;
  if (ay > ax) r = 0.5f * kPi - r;
  if (x < 0.f) r = kPi - r;
  return y < 0.f ? -r : r;
}

}  // namespace reid::synth::detail
