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

#include "reid/descriptors/detail/dispatch.hpp"
#if REID_DISPATCH
#include <immintrin.h>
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
  std::vector<std::uint8_t> masks;   ///< AVX2 pass: per group of 8 output columns, its 32-byte shuffle
  std::vector<std::int32_t> base;    ///< AVX2 pass: per group, its first source column (-1: scalar)
};

/// What the two passes of resize_window need (see there).
struct ResizePlan {
  const LevelWindow* src = nullptr;
  LevelWindow* dst = nullptr;
  const LinearTap* ty = nullptr;  ///< taps of the output rows, from output row dy0
  ResizeScratch* s = nullptr;
  std::size_t udw = 0, hstride = 0;
  int r_lo = 0, nrows = 0, dh = 0;
  bool pairs = true;
};

/// The vertical pass of resize_window (the body of each copy).
/// `padded`: each row is computed to hstride (a multiple of 8) columns; the columns past udw spill
/// into the next row, which overwrites them, and past the last row into the 16 bytes of slack
/// resize_window keeps (so the vector loop has no scalar tail).
REID_DISPATCH_INLINE void resize_vertical(const ResizePlan& q, bool padded = false) noexcept {
  // locals, so that the byte stores cannot alias the bounds and the loop vectorises
  const std::size_t udw = q.udw, hstride = q.hstride, cols = padded ? hstride : udw;
  const float* rows = q.s->rows.data();
  std::uint8_t* out = q.dst->px.data();
  for (int y = 0; y < q.dh; ++y) {
    const LinearTap t = q.ty[y];
    const float* __restrict a = rows + static_cast<std::size_t>(t.i0 - q.r_lo) * hstride;
    const float* __restrict b = rows + static_cast<std::size_t>(t.i1 - q.r_lo) * hstride;
    const auto d0 = static_cast<float>(t.c0), d1 = static_cast<float>(t.c1);
    std::uint8_t* __restrict o = out + static_cast<std::size_t>(y) * udw;
    for (std::size_t x = 0; x < cols; ++x) {
      const float v = a[x] * d0 + b[x] * d1 + 32768.f;  // exact: integers below 2^24
      o[x] = static_cast<std::uint8_t>(std::min(static_cast<int>(v * (1.f / 65536.f)), 255));
    }
  }
}

/// The horizontal pass of one source row, one output column at a time (any target).
REID_DISPATCH_INLINE void resize_row_scalar(const ResizePlan& q, const std::uint8_t* p, float* h, std::size_t x,
                                            std::size_t end) noexcept {
  const ResizeScratch& s = *q.s;
  if (q.pairs) {
    for (; x < end; ++x) {
      const std::uint8_t* a = p + s.left[x];
      h[x] = static_cast<float>(a[0] * s.coeffs[2 * x] + a[1] * s.coeffs[2 * x + 1]);
    }
  } else {  // a one-column source window: every tap reads it
    for (; x < end; ++x) h[x] = static_cast<float>(p[0] * (s.coeffs[2 * x] + s.coeffs[2 * x + 1]));
  }
}

#if REID_DISPATCH
/// Both passes of resize_window compiled for AVX2 (the same integers). Horizontal: the eight
/// output columns of a group read at most 16 adjacent source bytes (at s = 1.2: 10), so one
/// 16-bit load, broadcast to both lanes, and one byte shuffle (precomputed per group) give
/// their eight (p0, p1) pairs as 16-bit words, and one multiply-add of 16-bit pairs the eight
/// sums p0 c0 + p1 c1. A group whose bytes would not fit, or whose load would pass the end of
/// the source buffer, takes the scalar rule. Vertical: the float rule eight lanes wide.
__attribute__((target("avx2"))) inline void resize_passes_avx2(const ResizePlan& q) noexcept {
  ResizeScratch& s = *q.s;
  const LevelWindow& src = *q.src;
  const auto uw = static_cast<std::size_t>(src.w);
  const std::uint8_t* end = src.px.data() + src.px.size();
  const std::size_t groups = (q.udw + 7) / 8;  // the last one padded (see resize_window)
  for (int r = 0; r < q.nrows; ++r) {
    const std::uint8_t* p = src.px.data() + static_cast<std::size_t>(q.r_lo + r - src.y0) * uw;
    float* h = s.rows.data() + static_cast<std::size_t>(r) * q.hstride;
    std::size_t g = 0;
    if (q.pairs)
      for (; g < groups; ++g) {
        const std::int32_t b = s.base[g];
        if (b < 0 || p + b + 16 > end) break;
        const __m256i v = _mm256_broadcastsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + b)));
        const __m256i m = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s.masks.data() + 32 * g));
        const __m256i c = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s.coeffs.data() + 16 * g));
        _mm256_storeu_ps(h + 8 * g, _mm256_cvtepi32_ps(_mm256_madd_epi16(_mm256_shuffle_epi8(v, m), c)));
      }
    resize_row_scalar(q, p, h, 8 * g, q.udw);
  }
  // Vertical: resize_vertical's rule eight columns per step over the padded width (hstride, a
  // multiple of 8; see resize_vertical for where the extra columns go), so there is no tail.
  const __m256i cap = _mm256_set1_epi32(255);
  const __m256 bias = _mm256_set1_ps(32768.f), inv = _mm256_set1_ps(1.f / 65536.f);
  const float* rows = s.rows.data();
  for (int y = 0; y < q.dh; ++y) {
    const LinearTap t = q.ty[y];
    const float* a = rows + static_cast<std::size_t>(t.i0 - q.r_lo) * q.hstride;
    const float* b = rows + static_cast<std::size_t>(t.i1 - q.r_lo) * q.hstride;
    const __m256 d0 = _mm256_set1_ps(static_cast<float>(t.c0)), d1 = _mm256_set1_ps(static_cast<float>(t.c1));
    std::uint8_t* o = q.dst->px.data() + static_cast<std::size_t>(y) * q.udw;
    for (std::size_t x = 0; x < q.hstride; x += 8) {
      // a d0 + b d1 + 2^15 as separate roundings (exact: integers below 2^24), then the shift
      const __m256 v = _mm256_add_ps(
          _mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(a + x), d0), _mm256_mul_ps(_mm256_loadu_ps(b + x), d1)), bias);
      const __m256i i = _mm256_min_epi32(_mm256_cvttps_epi32(_mm256_mul_ps(v, inv)), cap);
      const __m128i w = _mm_packus_epi32(_mm256_castsi256_si128(i), _mm256_extracti128_si256(i, 1));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(o + x), _mm_packus_epi16(w, w));
    }
  }
}
#endif

/// Both passes of resize_window for any target (SSE2 on x86-64; see there).
inline void resize_passes_portable(const ResizePlan& q) noexcept {
  ResizeScratch& s = *q.s;
  const LevelWindow& src = *q.src;
  const auto uw = static_cast<std::size_t>(src.w);
  for (int r = 0; r < q.nrows; ++r) {
    const std::uint8_t* p = src.px.data() + static_cast<std::size_t>(q.r_lo + r - src.y0) * uw;
    float* h = s.rows.data() + static_cast<std::size_t>(r) * q.hstride;
    std::size_t x = 0;
#if defined(__SSE2__)
    if (q.pairs) {
      const __m128i zero = _mm_setzero_si128();
      for (; x + 8 <= q.udw; x += 8) {
        const std::int32_t* l = s.left.data() + x;
        const auto pair = [&](int k) {
          std::int16_t v;
          std::memcpy(&v, p + l[k], 2);
          return v;
        };
        const __m128i v = _mm_set_epi16(pair(7), pair(6), pair(5), pair(4), pair(3), pair(2), pair(1), pair(0));
        const __m128i c_lo = _mm_loadu_si128(reinterpret_cast<const __m128i*>(s.coeffs.data() + 2 * x));
        const __m128i c_hi = _mm_loadu_si128(reinterpret_cast<const __m128i*>(s.coeffs.data() + 2 * x + 8));
        const __m128i lo = _mm_madd_epi16(_mm_unpacklo_epi8(v, zero), c_lo);
        const __m128i hi = _mm_madd_epi16(_mm_unpackhi_epi8(v, zero), c_hi);
        _mm_storeu_ps(h + x, _mm_cvtepi32_ps(lo));
        _mm_storeu_ps(h + x + 4, _mm_cvtepi32_ps(hi));
      }
    }
#endif
    resize_row_scalar(q, p, h, x, q.udw);
  }
  resize_vertical(q);
}

/// Output window [dx0, dx0 + dw) x [dy0, dy0 + dh) of the resize from a level of size
/// (sw, sh) to a level of size (dw_full, dh_full), read from `src`. `src` must cover the
/// source span of the output window. The rule is INTER_LINEAR_EXACT, 8-bit:
///   dst = (p00 c0 d0 + p01 c1 d0 + p10 c0 d1 + p11 c1 d1 + 2^15) >> 16,
/// which is exact integer arithmetic, so the pass order is free. Horizontal pass first, over
/// the source rows the window reads: every output column reads two adjacent source columns (a
/// clamped tap, weight 256 on one pixel, is given a neighbour of weight 0), so with SSE2 eight
/// of them are one 16-bit load each and two multiply-adds of 16-bit pairs (h = p0 c0 + p1 c1 <=
/// 65280). Vertical pass: h0 d0 + h1 d1 + 2^15 in float, exact (integers below 2^24), then the
/// shift as an exact multiplication by 2^-16 and truncation; it vectorises. On x86-64 an AVX2 copy
/// of both passes runs when the CPU has it and `allow_avx2` (resize_passes_avx2: the same
/// integers; false is for the tests that compare the copies). Scratch is per thread.
inline void resize_window(const LevelWindow& src, int sw, int sh, int dw_full, int dh_full, int dx0, int dy0, int dw,
                          int dh, LevelWindow& dst, bool allow_avx2 = true) {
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
  // (16 bytes of slack: the AVX2 pass of the next level reads 16 bytes from any pair's first byte)
  if (dst.px.size() < udw * static_cast<std::size_t>(dh) + 16) dst.px.resize(udw * static_cast<std::size_t>(dh) + 16);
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
  ResizePlan q;
  q.src = &src;
  q.dst = &dst;
  q.ty = ty.data() + dy0;
  q.s = &s;
  q.udw = udw;
  q.hstride = hstride;
  q.r_lo = r_lo;
  q.nrows = nrows;
  q.dh = dh;
  q.pairs = pairs;
#if REID_DISPATCH
  if (allow_avx2 && cpu_has_avx2()) {
    // each group of 8 output columns: its first source column and the shuffle of its pairs
    // The last group is padded to eight columns with copies of the window's last column (taps
    // and weights), so that it too is one vector step; its extra outputs land in the padding of
    // the row buffer (hstride) and in the next row, which overwrites them.
    const std::size_t groups = (udw + 7) / 8;
    for (std::size_t x = udw; x < 8 * groups; ++x) {
      s.left[x] = s.left[udw - 1];
      s.coeffs[2 * x] = s.coeffs[2 * (udw - 1)];
      s.coeffs[2 * x + 1] = s.coeffs[2 * (udw - 1) + 1];
    }
    if (s.masks.size() < 32 * groups) s.masks.resize(32 * groups);
    if (s.base.size() < groups) s.base.resize(groups);
    for (std::size_t g = 0; g < groups; ++g) {
      const std::int32_t* l = s.left.data() + 8 * g;
      const std::int32_t b = l[0];
      s.base[g] = pairs && b >= 0 && l[7] + 1 - b <= 15 ? b : -1;
      std::uint8_t* m = s.masks.data() + 32 * g;
      for (int j = 0; j < 8; ++j) {
        const int o = l[j] - b;
        std::uint8_t* e = m + static_cast<std::ptrdiff_t>(16 * (j / 4) + 4 * (j % 4));
        e[0] = static_cast<std::uint8_t>(o & 15);
        e[1] = 0x80;
        e[2] = static_cast<std::uint8_t>((o + 1) & 15);
        e[3] = 0x80;
      }
    }
    resize_passes_avx2(q);
    return;
  }
#else
  (void)allow_avx2;
#endif
  resize_passes_portable(q);
}

}  // namespace reid::detail
