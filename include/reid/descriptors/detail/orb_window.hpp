// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The OpenCV pyramid-window machinery of reid::Orb (see reid/descriptors/orb.hpp for the rule
// each step reproduces): the 7x7 float Gaussian of a level window, the turned and rounded
// pattern, the intensity centroid, the sampling, and the per-thread buffers.
// Thread safety: free functions over caller-owned buffers; scratch() is per thread.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "reid/descriptors/detail/dispatch.hpp"
#include "reid/descriptors/detail/linear_exact_resize.hpp"
#include "reid/descriptors/detail/orb_pattern.hpp"

namespace reid::detail {

namespace orb {

/// Reach of the turned pattern in level pixels (OpenCV's descPatchSize for patchSize 31).
inline constexpr int kReach = 22;
/// Half-width of the 7x7 smoothing kernel.
inline constexpr int kBlurMargin = 3;
/// Half-width of the raw level window a keypoint needs.
inline constexpr int kHalf = kReach + kBlurMargin;
/// Side of the smoothed window the samples are read from.
inline constexpr int kSmoothSide = 2 * kReach + 1;
/// Radius of the intensity-centroid patch (OpenCV: patchSize / 2).
inline constexpr int kCentroidRadius = 15;
/// Largest full-resolution crop side a keypoint may need (larger: not described).
inline constexpr int kMaxCropSide = 8192;

/// The float taps of cv::getGaussianKernel(7, 2, CV_32F), centre last: g_{+-3}, g_{+-2}, g_{+-1}, g_0
/// (exp(-k^2 / 8) normalised; tests/test_freak_orb.cpp checks them against OpenCV bit for bit).
inline constexpr float kBlurTaps[4] = {0x1.1f5f62p-4f, 0x1.0c70fcp-3f, 0x1.869472p-3f, 0x1.ba95cp-3f};

/// fma(a, b, c) in float for the operands of the blur (see the file comment): the double
/// product-sum, rounded once.
[[nodiscard]] inline float fused(float a, float b, float c) noexcept {
  return static_cast<float>(static_cast<double>(a) * static_cast<double>(b) + static_cast<double>(c));
}

/// Round to nearest, ties to even, for |v| < 2^22: adding and removing 1.5 * 2^23 leaves the
/// rounded value (IEEE default rounding), without a call into libm as lrintf can be.
[[nodiscard]] inline int round_even(float v) noexcept {
  constexpr float kMagic = 12582912.f;
  return static_cast<int>((v + kMagic) - kMagic);
}

/// A smoothed value rounded to nearest-even and saturated to 0..255 (OpenCV's cvRound + pack).
[[nodiscard]] inline std::uint8_t round_blur(float s) noexcept {
  return static_cast<std::uint8_t>(std::clamp(round_even(std::min(s, 1e6f)), 0, 255));
}

/// Largest |offset| of a turned, rounded pattern point: sqrt(13^2 + 13^2) rounded.
inline constexpr int kMaxOffset = 18;

/// Half-widths of the rows of OpenCV's circular centroid patch (radius 15): umax[v] for v = 0..15,
/// made symmetric in u and v as OpenCV does.
struct CentroidRows {
  int umax[kCentroidRadius + 2] = {};
  CentroidRows() noexcept {
    const int h = kCentroidRadius;
    const int vmax = static_cast<int>(std::floor(h * std::sqrt(2.f) / 2 + 1));
    const int vmin = static_cast<int>(std::ceil(h * std::sqrt(2.f) / 2));
    for (int v = 0; v <= vmax; ++v)
      umax[v] = static_cast<int>(std::lrint(std::sqrt(static_cast<double>(h * h - v * v))));
    for (int v = h, v0 = 0; v >= vmin; --v) {
      while (umax[v0] == umax[v0 + 1]) ++v0;
      umax[v] = v0;
      ++v0;
    }
  }
};

/// Intensity-centroid angle (OpenCV's convention: degrees in [0, 360), clockwise in the image) of
/// the patch around `centre`, a pointer into an 8-bit image with row step `step`; the patch of
/// radius 15 must be readable.
[[nodiscard]] inline float centroid_angle(const std::uint8_t* centre, std::ptrdiff_t step) noexcept {
  static const CentroidRows rows;
  int m01 = 0, m10 = 0;
  for (int u = -kCentroidRadius; u <= kCentroidRadius; ++u) m10 += u * centre[u];
  for (int v = 1; v <= kCentroidRadius; ++v) {
    int v_sum = 0;
    const int d = rows.umax[v];
    for (int u = -d; u <= d; ++u) {
      const int plus = centre[u + v * step], minus = centre[u - v * step];
      v_sum += plus - minus;
      m10 += u * (plus + minus);
    }
    m01 += v * v_sum;
  }
  if (m01 == 0 && m10 == 0) return 0.f;
  double deg = std::atan2(static_cast<double>(m01), static_cast<double>(m10)) * (180.0 / 3.14159265358979323846);
  if (deg < 0.0) deg += 360.0;
  const auto a = static_cast<float>(deg);
  return a >= 360.f ? 0.f : a;
}

/// The 512 pattern points turned by `angle_deg` (degrees, OpenCV's convention) and rounded as
/// OpenCV does, as offsets into a window of row stride kSmoothSide; returns their largest
/// |coordinate| (<= kMaxOffset), the reach the smoothed window must cover.
inline int pattern_offsets(float angle_deg, std::int16_t* offsets) noexcept {
  const float rad = angle_deg * static_cast<float>(3.14159265358979323846 / 180.f);
  const auto a = static_cast<float>(std::cos(static_cast<double>(rad)));
  const auto b = static_cast<float>(std::sin(static_cast<double>(rad)));
  // Each product is the exact double product rounded once to float, i.e. IEEE float
  // multiplication, and cannot be fused with the subtraction (OpenCV's build does not fuse them).
  auto mul = [](int p, float c) { return static_cast<float>(static_cast<double>(p) * static_cast<double>(c)); };
  int reach = 0;
  for (int i = 0; i < kPairs; ++i)
    for (int e = 0; e < 2; ++e) {
      // the table holds signed offsets (-15..15), read as numbers
      const int c = 2 * e;
      const int px = kPattern[i][c], py = kPattern[i][c + 1];  // NOLINT(bugprone-signed-char-misuse)
      const int ix = round_even(mul(px, a) - mul(py, b)), iy = round_even(mul(px, b) + mul(py, a));
      reach = std::max(reach, std::max(std::abs(ix), std::abs(iy)));
      offsets[static_cast<std::ptrdiff_t>(2) * i + e] = static_cast<std::int16_t>(iy * kSmoothSide + ix);
    }
  return reach;
}

/// The 256 bits of one row from the smoothed window `sm` (kSmoothSide square, centre at
/// (kReach, kReach)) at the offsets of pattern_offsets: bit j of byte i is
/// I(p_{16i+2j}) < I(p_{16i+2j+1}).
inline void sample_row(const std::uint8_t* sm, const std::int16_t* offsets, std::uint8_t* row) noexcept {
  const std::uint8_t* c = sm + static_cast<std::ptrdiff_t>(kReach) * kSmoothSide + kReach;
  for (int i = 0; i < kPairs / 8; ++i) {
    int val = 0;
    for (int j = 0; j < 8; ++j) {
      const std::int16_t* o = offsets + static_cast<std::ptrdiff_t>(2) * (8 * i + j);
      val |= (c[o[0]] < c[o[1]] ? 1 : 0) << j;
    }
    row[i] = static_cast<std::uint8_t>(val);
  }
}

/// The body of smooth_window with fma(a, b, c) either the hardware's (kHardwareFma, in a
/// function compiled for FMA) or `fused` (the same value, see the file comment of orb.hpp).
template <bool kHardwareFma>
REID_DISPATCH_INLINE void smooth_body(const LevelWindow& top, int cx, int cy, int reach, float* tmp,
                                      std::uint8_t* out) noexcept {
  const auto fma = [](float a, float b, float c) {
#if REID_DISPATCH
    if constexpr (kHardwareFma) return __builtin_fmaf(a, b, c);
#endif
    return fused(a, b, c);
  };
  const auto stride = static_cast<std::ptrdiff_t>(top.w);
  const float g[7] = {kBlurTaps[0], kBlurTaps[1], kBlurTaps[2], kBlurTaps[3], kBlurTaps[2], kBlurTaps[1], kBlurTaps[0]};
  const int side = 2 * reach + 1;
  // row pass: rows cy-reach-3..cy+reach+3, columns cx-reach..cx+reach, taps left to right
  for (int y = 0; y < side + 2 * kBlurMargin; ++y) {
    const std::uint8_t* src = top.px.data() +
                              static_cast<std::ptrdiff_t>(cy - reach - kBlurMargin + y - top.y0) * stride +
                              (cx - reach - kBlurMargin - top.x0);
    float* t = tmp + static_cast<std::ptrdiff_t>(y) * kSmoothSide;
    float f[kSmoothSide + 2 * kBlurMargin];  // the row as floats once, not once per tap
    for (int x = 0; x < side + 2 * kBlurMargin; ++x) f[x] = static_cast<float>(src[x]);
    for (int x = 0; x < side; ++x) t[x] = fma(f[x], g[0], 0.f);
    for (int k = 1; k < 7; ++k)
      for (int x = 0; x < side; ++x) t[x] = fma(f[x + k], g[k], t[x]);
  }
  // column pass: centre first, then the symmetric pairs outwards
  float s[kSmoothSide];
  for (int y = 0; y < side; ++y) {
    const float* t = tmp + static_cast<std::ptrdiff_t>(y + kBlurMargin) * kSmoothSide;
    for (int x = 0; x < side; ++x) s[x] = fma(t[x], g[3], 0.f);
    for (int k = 1; k <= 3; ++k) {
      const float* up = t - static_cast<std::ptrdiff_t>(k) * kSmoothSide;
      const float* dn = t + static_cast<std::ptrdiff_t>(k) * kSmoothSide;
      for (int x = 0; x < side; ++x) s[x] = fma(dn[x] + up[x], g[3 + k], s[x]);
    }
    std::uint8_t* o = out + static_cast<std::ptrdiff_t>(kReach - reach + y) * kSmoothSide + (kReach - reach);
    for (int x = 0; x < side; ++x) o[x] = round_blur(s[x]);
  }
}

/// smooth_window without hardware FMA (any CPU).
inline void smooth_window_portable(const LevelWindow& top, int cx, int cy, int reach, float* tmp,
                                   std::uint8_t* out) noexcept {
  smooth_body<false>(top, cx, cy, reach, tmp, out);
}

#if REID_DISPATCH
/// smooth_window compiled for AVX2 + FMA: the same values (a fused multiply-add is one
/// rounding of the exact result either way), eight pixels per instruction.
__attribute__((target("avx2,fma"))) inline void smooth_window_fma(const LevelWindow& top, int cx, int cy, int reach,
                                                                  float* tmp, std::uint8_t* out) noexcept {
  smooth_body<true>(top, cx, cy, reach, tmp, out);
}
#endif

/// Smooths the part within `reach` (<= kReach) of (cx, cy) of `top` (a level window covering it
/// by reach + kBlurMargin) into `out` (kSmoothSide square, centre at (kReach, kReach)), as
/// OpenCV's float 7x7 Gaussian does (see the file comment of orb.hpp). The loops run over x
/// innermost, so that they vectorise; each pixel's operations keep OpenCV's order. On x86-64
/// with GCC or Clang a copy compiled for FMA runs when the CPU has it (same values).
inline void smooth_window(const LevelWindow& top, int cx, int cy, int reach, float* tmp, std::uint8_t* out) noexcept {
#if REID_DISPATCH
  if (detail::cpu_has_fma()) return smooth_window_fma(top, cx, cy, reach, tmp, out);
#endif
  smooth_window_portable(top, cx, cy, reach, tmp, out);
}

/// One keypoint to describe: its index, level, level-L centre and the padding of the virtual
/// image it is described in (0: the image itself; > 0: the image extended by the border model).
struct Job {
  std::size_t kp = 0;
  int level = 0, cx = 0, cy = 0, pad = 0;
  int reach = kMaxOffset;  ///< reach of the turned pattern (level pixels)
};

/// A group's level-L box, inclusive.
struct Box {
  int level = 0, x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  [[nodiscard]] long long area() const noexcept {
    return static_cast<long long>(x1 - x0 + 1) * static_cast<long long>(y1 - y0 + 1);
  }
};

/// Per-thread buffers of reid::Orb: grown to the largest batch and window seen, never shrunk.
struct Scratch {
  std::vector<Job> jobs;
  std::vector<Box> box;
  std::vector<int> group;
  std::vector<int> lo_x, hi_x, lo_y, hi_y, size_w, size_h;
  LevelWindow win[2];
  std::vector<float> tmp;
  std::vector<std::int16_t> offsets;  ///< kPairs * 2 per job
  std::vector<std::uint8_t> smooth;
};
inline Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace orb

}  // namespace reid::detail
