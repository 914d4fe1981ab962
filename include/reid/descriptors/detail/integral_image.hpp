// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Integral image (summed-area table) of a local grey window, its box sums and the Haar
// wavelet responses SURF is built from (Bay et al. 2008, Sec. 2.1 and 4). Only the window a
// keypoint needs is ever summed, never the whole frame.
//
// Layout: for a window of w x h pixels whose first pixel is image pixel (x0, y0), the table
// has (w + 1) x (h + 1) entries, entry (i, j) = sum of the grey values of window pixels
// [0, i) x [0, j), so row 0 and column 0 are zero and any box sum takes four reads. Grey
// values are the integers 0..255 of reid::gray_from_rgb, so the sums are exact in 32 bits
// as long as the window has at most kMaxIntegralArea pixels (255 * that < 2^31).
//
// Thread safety: plain functions over caller-owned buffers; a table may be read by any
// number of threads at once.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "reid/core/image_view.hpp"
#include "reid/core/keypoint.hpp"
#include "reid/descriptors/detail/dispatch.hpp"
#include "reid/descriptors/detail/grey_patch.hpp"
#if REID_DISPATCH
#include <immintrin.h>
#endif

namespace reid::detail {

/// Largest window (pixels) whose integral image is exact in std::int32_t (255 * 2^23 < 2^31).
inline constexpr double kMaxIntegralArea = 8388608.0;

/// A summed-area table over a window of the image (see the file comment). Valid while the
/// buffer it points into is not reused.
struct IntegralImage {
  const std::int32_t* table = nullptr;
  int x0 = 0, y0 = 0;         ///< image pixel of window pixel (0, 0)
  int width = 0, height = 0;  ///< window size in pixels

  /// Sum of the grey values of image pixels [xa, xb) x [ya, yb) (image coordinates; the box
  /// must lie inside the window; an empty box sums to 0).
  [[nodiscard]] std::int32_t box(int xa, int ya, int xb, int yb) const noexcept {
    const std::ptrdiff_t s = static_cast<std::ptrdiff_t>(width) + 1;
    const std::ptrdiff_t ax = xa - x0, bx = xb - x0, ay = ya - y0, by = yb - y0;
    return table[by * s + bx] - table[ay * s + bx] - table[by * s + ax] + table[ay * s + ax];
  }
  /// Whether the box [xa, xb) x [ya, yb) lies inside the window.
  [[nodiscard]] bool contains(int xa, int ya, int xb, int yb) const noexcept {
    return xa >= x0 && ya >= y0 && xb <= x0 + width && yb <= y0 + height && xa <= xb && ya <= yb;
  }
};

/// Summed-area table of a grey buffer (w x h, row stride `stride` elements) into `out`,
/// which must hold (w + 1) * (h + 1) entries. T: any integer type holding 0..255.
template <class T>
inline void integral_of(const T* grey, int w, int h, std::ptrdiff_t stride, std::int32_t* out) noexcept {
  const std::ptrdiff_t s = static_cast<std::ptrdiff_t>(w) + 1;
  std::fill(out, out + s, 0);
  for (int y = 0; y < h; ++y) {
    const T* src = grey + static_cast<std::ptrdiff_t>(y) * stride;
    const std::int32_t* up = out + static_cast<std::ptrdiff_t>(y) * s;
    std::int32_t* dst = out + static_cast<std::ptrdiff_t>(y + 1) * s;
    dst[0] = 0;
    std::int32_t run = 0;
    for (int x = 0; x < w; ++x) {
      run += static_cast<std::int32_t>(src[x]);
      dst[x + 1] = up[x + 1] + run;
    }
  }
}

/// Buffers of integral_window, grown to the largest window seen and never shrunk.
struct IntegralScratch {
  std::vector<std::uint8_t> line;
  std::vector<std::int32_t> table;
};

/// One row of a summed-area table: dst[0] = 0, dst[x + 1] = up[x + 1] + grey[0] + ... + grey[x].
/// The running sum is a serial chain; with SSE2 it advances eight pixels per step: their prefix
/// sums in 16-bit lanes (at most 8 x 255), widened to two 32-bit vectors, plus the carried total,
/// so the chain is one add and one shuffle per eight pixels. Without SSE2, one pixel per step.
inline void integral_row_portable(const std::uint8_t* grey, int w, const std::int32_t* up, std::int32_t* dst) noexcept {
  dst[0] = 0;
  int x = 0;
  std::int32_t run = 0;
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  __m128i carry = zero;
  for (; x + 8 <= w; x += 8) {
    std::int64_t eight = 0;
    std::memcpy(&eight, grey + x, 8);
    __m128i v = _mm_unpacklo_epi8(_mm_cvtsi64_si128(eight), zero);  // 8 x u16
    v = _mm_add_epi16(v, _mm_slli_si128(v, 2));
    v = _mm_add_epi16(v, _mm_slli_si128(v, 4));
    v = _mm_add_epi16(v, _mm_slli_si128(v, 8));
    const __m128i lo = _mm_add_epi32(_mm_unpacklo_epi16(v, zero), carry);
    const __m128i hi = _mm_add_epi32(_mm_unpackhi_epi16(v, zero), carry);
    carry = _mm_shuffle_epi32(hi, 0xFF);
    const __m128i u0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(up + x + 1));
    const __m128i u1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(up + x + 5));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + x + 1), _mm_add_epi32(lo, u0));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + x + 5), _mm_add_epi32(hi, u1));
  }
  run = _mm_cvtsi128_si32(carry);
#endif
  for (; x < w; ++x) {
    run += grey[x];
    dst[x + 1] = up[x + 1] + run;
  }
}

#if REID_DISPATCH
/// integral_row_portable compiled for AVX2 (the same exact integers), sixteen pixels per step:
/// their prefix sums within each half of eight in 16-bit lanes (at most 8 x 255), widened to
/// two vectors of eight 32-bit sums; the second half gets the first half's total and both the
/// carried total, so the serial chain is one add per sixteen pixels.
__attribute__((target("avx2"))) inline void integral_row_avx2(const std::uint8_t* grey, int w, const std::int32_t* up,
                                                              std::int32_t* dst) noexcept {
  dst[0] = 0;
  int x = 0;
  __m256i carry = _mm256_setzero_si256();
  const __m256i last = _mm256_set1_epi32(7);
  for (; x + 16 <= w; x += 16) {
    __m256i v = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(grey + x)));
    v = _mm256_add_epi16(v, _mm256_slli_si256(v, 2));
    v = _mm256_add_epi16(v, _mm256_slli_si256(v, 4));
    v = _mm256_add_epi16(v, _mm256_slli_si256(v, 8));
    const __m256i lo = _mm256_cvtepu16_epi32(_mm256_castsi256_si128(v));
    __m256i hi = _mm256_cvtepu16_epi32(_mm256_extracti128_si256(v, 1));
    hi = _mm256_add_epi32(hi, _mm256_permutevar8x32_epi32(lo, last));
    const __m256i total = _mm256_permutevar8x32_epi32(hi, last);
    const __m256i u0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(up + x + 1));
    const __m256i u1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(up + x + 9));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + x + 1), _mm256_add_epi32(_mm256_add_epi32(lo, carry), u0));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + x + 9), _mm256_add_epi32(_mm256_add_epi32(hi, carry), u1));
    carry = _mm256_add_epi32(carry, total);
  }
  std::int32_t run = _mm256_cvtsi256_si32(carry);
  for (; x < w; ++x) {
    run += grey[x];
    dst[x + 1] = up[x + 1] + run;
  }
}
#endif

/// One row of a summed-area table (integral_row_portable's values); the AVX2 copy runs when the
/// CPU has it.
inline void integral_row(const std::uint8_t* grey, int w, const std::int32_t* up, std::int32_t* dst) noexcept {
#if REID_DISPATCH
  if (cpu_has_avx2()) return integral_row_avx2(grey, w, up, dst);
#endif
  integral_row_portable(grey, w, up, dst);
}

/// The summed-area table of the image's grey values over `region` (inclusive bounds, image
/// pixels); pixels outside the image are read through `border`. Preconditions: the image is
/// not empty, the region is not empty and has at most kMaxIntegralArea pixels.
inline IntegralImage integral_window(const ImageView& im, const PixelRect& region, IntegralScratch& s,
                                     Border border = Border::kReflect101) {
  const int w = region.width(), h = region.height();
  const std::ptrdiff_t st = static_cast<std::ptrdiff_t>(w) + 1;
  std::uint8_t* line = sized(s.line, static_cast<std::size_t>(w));
  std::int32_t* out = sized(s.table, static_cast<std::size_t>(st) * (static_cast<std::size_t>(h) + 1));
  std::fill(out, out + st, 0);
  for (int y = 0; y < h; ++y) {
    load_grey_row_u8(im, region.y0 + y, region.x0, w, line, border);
    integral_row(line, w, out + static_cast<std::ptrdiff_t>(y) * st, out + static_cast<std::ptrdiff_t>(y + 1) * st);
  }
  return {out, region.x0, region.y0, w, h};
}

/// Windows of several keypoints that overlap, merged so that one integral image serves them
/// all: group[i] is the index of the window whose merged box (box[group[i]]) holds window i.
/// Two groups are merged while the bounding box of both is smaller than their two boxes
/// together (and within kMaxIntegralArea), and only windows with the same `outside` flag (they
/// read the image the same way). Box sums are exact integers, so a keypoint's row is the same
/// whichever window it is summed in. Cubic in the worst case: more than 256 windows are not
/// merged, and none when `merge` is false. The vectors are grown, never shrunk.
inline void share_windows(const PixelRect* regions, const std::uint8_t* outside, std::size_t n, std::vector<int>& group,
                          std::vector<PixelRect>& box, bool merge = true) {
  group.resize(n);
  box.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    group[i] = static_cast<int>(i);
    box[i] = regions[i];
  }
  if (!merge || n > 256) return;
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t a = 0; a < n && !merged; ++a) {
      if (group[a] != static_cast<int>(a)) continue;
      for (std::size_t b = a + 1; b < n && !merged; ++b) {
        if (group[b] != static_cast<int>(b) || outside[a] != outside[b]) continue;
        const PixelRect u = box[a].joined(box[b]);
        if (u.area() < box[a].area() + box[b].area() && u.area() <= kMaxIntegralArea) {
          box[a] = u;
          for (std::size_t c = 0; c < n; ++c)
            if (group[c] == static_cast<int>(b)) group[c] = static_cast<int>(a);
          merged = true;
        }
      }
    }
  }
}

/// Per-thread buffers of describe_in_shared_windows for one descriptor's Plan type (a struct with
/// `PixelRect region` and `bool outside`): grown to the largest batch and window seen, never shrunk.
template <class Plan>
struct WindowBatch {
  IntegralScratch integral;
  std::vector<Plan> plans;
  std::vector<std::size_t> index;  ///< keypoint of each plan
  std::vector<PixelRect> regions, boxes;
  std::vector<std::uint8_t> outside;
  std::vector<int> group;
};

/// The batch path BRIEF and SURF share: plans each of `count` keypoints with
/// `plan(const Keypoint&, Plan&) -> bool` (false: not described), groups the planned windows
/// that overlap (share_windows, when `share`), builds one integral image per group (pixels
/// outside the image through `border` for groups whose regions leave it) and calls
/// `describe(const IntegralImage&, const Plan&, std::size_t keypoint)` for each member. The
/// caller has cleared its rows and flags. Steady-state calls allocate nothing.
template <class Plan, class PlanFn, class DescribeFn>
inline void describe_in_shared_windows(const ImageView& image, const Keypoint* kps, std::size_t count,
                                       WindowBatch<Plan>& s, bool share, Border border, PlanFn&& plan,
                                       DescribeFn&& describe) {
  s.plans.clear();
  s.index.clear();
  s.regions.clear();
  s.outside.clear();
  for (std::size_t i = 0; i < count; ++i) {
    Plan p;
    if (!plan(kps[i], p)) continue;
    s.plans.push_back(p);
    s.index.push_back(i);
    s.regions.push_back(p.region);
    s.outside.push_back(p.outside ? 1 : 0);
  }
  // keypoints whose windows overlap share one integral image (same rows: box sums are exact)
  const std::size_t n = s.plans.size();
  share_windows(s.regions.data(), s.outside.data(), n, s.group, s.boxes, share);
  for (std::size_t g = 0; g < n; ++g) {
    if (s.group[g] != static_cast<int>(g)) continue;
    const IntegralImage ii =
        integral_window(image, s.boxes[g], s.integral, s.outside[g] ? border : Border::kReflect101);
    for (std::size_t i = 0; i < n; ++i)
      if (s.group[i] == static_cast<int>(g)) describe(ii, s.plans[i], s.index[i]);
  }
}

/// Haar wavelet responses of side `size` (even, >= 2) centred on the pixel corner (cx, cy)
/// (the corner between pixels cx - 1 and cx, rows cy - 1 and cy): dx = right half minus left
/// half, dy = lower half minus upper half (image y grows downwards), each divided by the
/// half-box area and by size / 2, so a ramp of g grey levels per pixel gives exactly g. The
/// box [cx - size/2, cx + size/2) x [cy - size/2, cy + size/2) must lie inside the window.
struct HaarResponse {
  float dx = 0.f, dy = 0.f;
};
[[nodiscard]] inline HaarResponse haar(const IntegralImage& ii, int cx, int cy, int size) noexcept {
  const int h = size / 2;
  const std::int32_t whole = ii.box(cx - h, cy - h, cx + h, cy + h);
  const std::int32_t right = ii.box(cx, cy - h, cx + h, cy + h), bottom = ii.box(cx - h, cy, cx + h, cy + h);
  const std::int32_t left = whole - right, top = whole - bottom;
  // half box: size * size / 2 pixels; the two halves' centres are size / 2 apart
  const float norm = 1.f / (static_cast<float>(size) * static_cast<float>(size) * 0.5f * static_cast<float>(h));
  return {static_cast<float>(right - left) * norm, static_cast<float>(bottom - top) * norm};
}

/// v rounded to the nearest integer, halves away from zero, without a libm call (std::lrint is
/// one unless SSE4.1 is enabled). |v| must be below 2^30.
[[nodiscard]] inline int round_to_int(float v) noexcept { return static_cast<int>(v + (v >= 0.f ? 0.5f : -0.5f)); }

/// The pixel corner nearest to a continuous position (pixel i's centre at i, so the corner
/// between pixels c - 1 and c sits at c - 0.5).
/// (Rounds half away from zero; |v| must be below 2^30.)
[[nodiscard]] inline int nearest_corner(float v) noexcept { return round_to_int(v + 0.5f); }

}  // namespace reid::detail
