// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// A window of OpenCV's cv::resize with INTER_LINEAR_EXACT (8-bit, one channel), computed from
// the source pixels it needs only: the rule OpenCV's bit-exactness test states (fixed-point
// taps from the whole-image sizes), so every window pixel equals the whole-image resize's.
// Used by reid::Orb and the adapter reid::opencv::Orb to rebuild ORB's pyramid locally (core
// only: std, no OpenCV); tests/test_orb.cpp checks it against cv::resize bit for bit.
// Thread safety: free functions; resize_window's scratch is per thread.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace reid::detail {

/// One output pixel's two taps and their 8-bit fixed-point weights (c0 + c1 == 256), for
/// a 1-D INTER_LINEAR_EXACT resize from `src_size` to `dst_size` pixels.
struct LinearTap {
  int i0 = 0, i1 = 0;
  int c0 = 256, c1 = 0;
};

/// The INTER_LINEAR_EXACT rule for output pixel x: f = (src/dst) * (x + 0.5) - 0.5 in double,
/// tap floor(f) and the next one, weight round-half-even((f - floor f) * 256), and taps clamped
/// to the source. The product goes through a volatile so that no FMA contraction changes its
/// rounding.
[[nodiscard]] inline LinearTap linear_tap(double scale, int x, int src_size) noexcept {
  volatile double prod = scale * (static_cast<double>(x) + 0.5);
  const double f = prod - 0.5;
  const double fl = std::floor(f);
  const int i = static_cast<int>(fl);
  LinearTap t;
  if (i < 0 || src_size < 2) return t;  // i0 = i1 = 0, weight 256 on one tap
  if (i >= src_size - 1) {
    t.i0 = t.i1 = src_size - 1;
    return t;
  }
  t.i0 = i;
  t.i1 = i + 1;
  t.c1 = static_cast<int>(std::nearbyint((f - fl) * 256.0));
  t.c0 = 256 - t.c1;
  return t;
}

/// A rectangle of one pyramid level (x0, y0: position of pixel 0 in whole-level coordinates).
/// `px` is grown, never shrunk, by resize_window: a window reused per thread stops allocating.
struct LevelWindow {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  std::vector<std::uint8_t> px;  ///< w * h, row-major
};

/// The source interval [lo, hi] that output interval [a, b] reads along one axis.
inline void source_span(int a, int b, int src_size, int dst_size, int& lo, int& hi) noexcept {
  const double scale = 1.0 / (static_cast<double>(dst_size) / static_cast<double>(src_size));
  const LinearTap ta = linear_tap(scale, a, src_size);
  const LinearTap tb = linear_tap(scale, b, src_size);
  lo = std::min(ta.i0, ta.i1);
  hi = std::max(tb.i0, tb.i1);
}

/// The taps of every output pixel of one axis, for a source of `src` and an output of `dst`
/// pixels. A per-thread cache keyed by (src, dst) holds them (a level's sizes repeat frame after
/// frame), so a steady-state resize computes no tap. The reference is valid until the next call
/// on the same thread.
struct AxisTaps {
  int src = -1, dst = -1;
  std::vector<LinearTap> taps;
};
[[nodiscard]] inline const std::vector<LinearTap>& axis_taps(int src_size, int dst_size) {
  constexpr std::size_t kEntries = 64;  // a few image sizes x 2 axes x the levels
  thread_local std::vector<AxisTaps> cache;
  thread_local std::size_t next = 0;
  for (const AxisTaps& a : cache)
    if (a.src == src_size && a.dst == dst_size) return a.taps;
  if (cache.capacity() < kEntries) cache.reserve(kEntries);  // never reallocated afterwards
  if (cache.size() < kEntries) {
    cache.emplace_back();
    next = cache.size() - 1;
  }
  AxisTaps& a = cache[next];  // when full: round robin (the reference stays valid until the next call)
  next = (next + 1) % kEntries;
  a.src = src_size;
  a.dst = dst_size;
  const double scale = 1.0 / (static_cast<double>(dst_size) / static_cast<double>(src_size));
  a.taps.resize(static_cast<std::size_t>(std::max(dst_size, 0)));
  for (int x = 0; x < dst_size; ++x) a.taps[static_cast<std::size_t>(x)] = linear_tap(scale, x, src_size);
  return a.taps;
}

/// Per-thread buffers of resize_window (grown, never shrunk).
struct ResizeScratch {
  std::vector<std::int32_t> left;    ///< per output column: first of its two adjacent source columns
  std::vector<std::int16_t> coeffs;  ///< per output column: its two weights, interleaved
  std::vector<float> rows;           ///< horizontal pass of every source row read
};

/// Output window [dx0, dx0 + dw) x [dy0, dy0 + dh) of the resize from a level of size
/// (sw, sh) to a level of size (dw_full, dh_full), read from `src`. `src` must cover the
/// source span of the output window. The rule is INTER_LINEAR_EXACT, 8-bit:
///   dst = (p00 c0 d0 + p01 c1 d0 + p10 c0 d1 + p11 c1 d1 + 2^15) >> 16,
/// which is exact integer arithmetic, so the pass order is free. Horizontal pass first, over
/// the source rows the window reads: every output column reads two adjacent source columns (a
/// clamped tap, weight 256 on one pixel, is given a neighbour of weight 0), so with SSE2 eight
/// of them are one 16-bit load each and two multiply-adds of 16-bit pairs (h = p0 c0 + p1 c1 <=
/// 65280). Vertical pass: h0 d0 + h1 d1 + 2^15 in float, exact (integers below 2^24), then the
/// shift as an exact multiplication by 2^-16 and truncation; it vectorises. Scratch is per thread.
inline void resize_window(const LevelWindow& src, int sw, int sh, int dw_full, int dh_full, int dx0, int dy0, int dw,
                          int dh, LevelWindow& dst) {
  thread_local ResizeScratch s;
  dst.x0 = dx0;
  dst.y0 = dy0;
  dst.w = std::max(dw, 0);
  dst.h = std::max(dh, 0);
  // precondition (callers' windows lie in the output level); anything else gives an empty window
  if (dw <= 0 || dh <= 0 || dx0 < 0 || dy0 < 0 || dx0 + dw > dw_full || dy0 + dh > dh_full) {
    dst.w = dst.h = 0;
    return;
  }
  const auto udw = static_cast<std::size_t>(dw);
  if (dst.px.size() < udw * static_cast<std::size_t>(dh)) dst.px.resize(udw * static_cast<std::size_t>(dh));
  // Columns: adjacent pairs relative to the window (a one-column window keeps its single tap).
  if (s.left.size() < udw + 8) s.left.resize(udw + 8);
  if (s.coeffs.size() < 2 * (udw + 8)) s.coeffs.resize(2 * (udw + 8));
  bool pairs = src.w >= 2;
  const std::vector<LinearTap>& tx = axis_taps(sw, dw_full);
  for (std::size_t x = 0; x < udw; ++x) {
    const LinearTap& t = tx[static_cast<std::size_t>(dx0) + x];
    int i0 = t.i0 - src.x0, c0 = t.c0, c1 = t.c1;
    if (t.i1 == t.i0) {  // one pixel of weight 256: pair it with a neighbour of weight 0
      if (i0 + 1 >= src.w) {
        --i0;
        c1 = 256;
        c0 = 0;
      } else {
        c0 = 256;
        c1 = 0;
      }
    }
    if (i0 < 0) pairs = false;
    s.left[x] = i0;
    s.coeffs[2 * x] = static_cast<std::int16_t>(c0);
    s.coeffs[2 * x + 1] = static_cast<std::int16_t>(c1);
  }
  const std::vector<LinearTap>& ty = axis_taps(sh, dh_full);  // (tx is not used after this call)
  const int r_lo = ty[static_cast<std::size_t>(dy0)].i0, r_hi = ty[static_cast<std::size_t>(dy0 + dh - 1)].i1;
  const int nrows = r_hi - r_lo + 1;
  const std::size_t hstride = (udw + 7) & ~std::size_t{7};
  if (s.rows.size() < hstride * static_cast<std::size_t>(nrows))
    s.rows.resize(hstride * static_cast<std::size_t>(nrows));
  const auto uw = static_cast<std::size_t>(src.w);
  for (int r = 0; r < nrows; ++r) {
    const std::uint8_t* p = src.px.data() + static_cast<std::size_t>(r_lo + r - src.y0) * uw;
    float* h = s.rows.data() + static_cast<std::size_t>(r) * hstride;
    std::size_t x = 0;
    if (pairs) {
#if defined(__SSE2__)
      const __m128i zero = _mm_setzero_si128();
      for (; x + 8 <= udw; x += 8) {
        const std::int32_t* l = s.left.data() + x;
        const auto pair = [&](int k) {
          std::int16_t q;
          std::memcpy(&q, p + l[k], 2);
          return q;
        };
        const __m128i v = _mm_set_epi16(pair(7), pair(6), pair(5), pair(4), pair(3), pair(2), pair(1), pair(0));
        const __m128i c_lo = _mm_loadu_si128(reinterpret_cast<const __m128i*>(s.coeffs.data() + 2 * x));
        const __m128i c_hi = _mm_loadu_si128(reinterpret_cast<const __m128i*>(s.coeffs.data() + 2 * x + 8));
        const __m128i lo = _mm_madd_epi16(_mm_unpacklo_epi8(v, zero), c_lo);
        const __m128i hi = _mm_madd_epi16(_mm_unpackhi_epi8(v, zero), c_hi);
        _mm_storeu_ps(h + x, _mm_cvtepi32_ps(lo));
        _mm_storeu_ps(h + x + 4, _mm_cvtepi32_ps(hi));
      }
#endif
      for (; x < udw; ++x) {
        const std::uint8_t* a = p + s.left[x];
        h[x] = static_cast<float>(a[0] * s.coeffs[2 * x] + a[1] * s.coeffs[2 * x + 1]);
      }
    } else {  // a one-column source window: every tap reads it
      for (; x < udw; ++x) h[x] = static_cast<float>(p[0] * (s.coeffs[2 * x] + s.coeffs[2 * x + 1]));
    }
  }
  for (int y = 0; y < dh; ++y) {
    const LinearTap& t = ty[static_cast<std::size_t>(dy0) + static_cast<std::size_t>(y)];
    const float* a = s.rows.data() + static_cast<std::size_t>(t.i0 - r_lo) * hstride;
    const float* b = s.rows.data() + static_cast<std::size_t>(t.i1 - r_lo) * hstride;
    const auto d0 = static_cast<float>(t.c0), d1 = static_cast<float>(t.c1);
    std::uint8_t* o = dst.px.data() + static_cast<std::size_t>(y) * udw;
    for (std::size_t x = 0; x < udw; ++x) {
      const float v = a[x] * d0 + b[x] * d1 + 32768.f;  // exact: integers below 2^24
      o[x] = static_cast<std::uint8_t>(std::min(static_cast<int>(v * (1.f / 65536.f)), 255));
    }
  }
}

}  // namespace reid::detail
