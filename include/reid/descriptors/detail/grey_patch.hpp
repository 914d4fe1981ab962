// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The local grey window every 2D descriptor starts from (SIFT today; SURF, BRIEF, FREAK next):
// the grey values (reid::gray_row: OpenCV's weights, any PixelFormat) of a rectangle around a
// keypoint, at scale 2^-octave, optionally smoothed by a Gaussian, with pixels outside the
// image read through a border rule. Only the window is ever computed, never the whole image
// or its pyramid, so the cost follows the keypoints, not the image area.
//
// Scale: octave o is made by o binomial [1 2 1] / 4 reductions by 2, each centred on the kept
// (even) sample, so octave pixel (u, v) is full-resolution pixel (2^o u, 2^o v), as in
// OpenCV's pyramids (nearest-neighbour sampling of a blurred level). Each reduction adds a
// variance of 1/2 (in the finer level's pixels^2): (4^o - 1) / 6 full-resolution px^2 after o
// of them, which a caller that needs an exact blur accounts for (see sift_scale_space.hpp).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "reid/descriptors/detail/dispatch.hpp"
#if REID_DISPATCH
#include <immintrin.h>
#endif

#include "reid/core/image_view.hpp"
#include "reid/descriptors/detail/gaussian.hpp"

namespace reid::detail {

/// A rectangle of pixels, bounds inclusive.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  [[nodiscard]] int width() const noexcept { return x1 - x0 + 1; }
  [[nodiscard]] int height() const noexcept { return y1 - y0 + 1; }
  [[nodiscard]] PixelRect grown(int m) const noexcept { return {x0 - m, y0 - m, x1 + m, y1 + m}; }
  [[nodiscard]] PixelRect joined(const PixelRect& o) const noexcept {
    return {std::min(x0, o.x0), std::min(y0, o.y0), std::max(x1, o.x1), std::max(y1, o.y1)};
  }
  [[nodiscard]] double area() const noexcept { return static_cast<double>(width()) * static_cast<double>(height()); }
};

/// How a pixel outside the image is read.
enum class Border : std::uint8_t {
  kReflect101,  ///< ... 2 1 | 0 1 2 ... n-1 | n-2 ... (OpenCV's BORDER_REFLECT_101, its filters' default)
  kReplicate,   ///< ... 0 0 | 0 1 2 ... n-1 | n-1 ... (OpenCV's BORDER_REPLICATE)
};

/// Reflect-101 index: ... 2 1 | 0 1 2 ... n-1 | n-2 ... (any i, n >= 1).
[[nodiscard]] inline int reflect101(int i, int n) noexcept {
  if (n <= 1) return 0;
  const int period = 2 * n - 2;
  i %= period;
  if (i < 0) i += period;
  return i < n ? i : period - i;
}

/// Index i of a row of n pixels under `border`.
[[nodiscard]] inline int border_index(int i, int n, Border border) noexcept {
  if (border == Border::kReplicate) return std::clamp(i, 0, std::max(n - 1, 0));
  return reflect101(i, n);
}

/// Grey values of full-resolution pixels x0 .. x0 + w - 1 of row y into out[0..w) (T:
/// float or std::uint8_t); pixels (and rows) outside the image are read through `border`.
/// The image must not be empty.
template <class T>
inline void load_grey_row(const ImageView& im, int y, int x0, int w, T* out, Border border = Border::kReflect101) {
  const int yr = border_index(y, im.height, border);
  const int lo = std::max(x0, 0), hi = std::min(x0 + w, im.width);  // directly readable [lo, hi)
  for (int x = x0; x < std::min(lo, x0 + w); ++x)
    out[x - x0] = static_cast<T>(im.gray(border_index(x, im.width, border), yr));
  if (hi > lo) im.gray_row(yr, lo, hi - lo, out + (lo - x0));
  for (int x = std::max(hi, x0); x < x0 + w; ++x)
    out[x - x0] = static_cast<T>(im.gray(border_index(x, im.width, border), yr));
}

/// Grey values (reid::gray_from_rgb, exactly) of n pixels of format F whose first byte is at p.
/// On x86-64 (GCC, Clang) an AVX2 copy is chosen at run time when the CPU has it: the same
/// integer grey, 16 pixels per step (grey_span_avx2); elsewhere the portable loop runs.
template <int Ch, int R, int G, int B>
inline void grey_span_portable(const std::uint8_t* p, int n, std::uint8_t* out) noexcept {
  for (int k = 0; k < n; ++k, p += Ch) out[k] = gray_from_rgb(p[R], p[G], p[B]);
}
#if REID_DISPATCH
/// Greys of pixels 0..3 and 4..7 at q as 8 x int32 (the step of grey_span_avx2).
template <int Ch>
__attribute__((target("avx2"), always_inline)) inline __m256i grey_8(const std::uint8_t* q, __m256i shuf_bg,
                                                                     __m256i shuf_r, __m256i w_bg, __m256i w_r,
                                                                     __m256i half) noexcept {
  const __m256i v =
      _mm256_inserti128_si256(_mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(q))),
                              _mm_loadu_si128(reinterpret_cast<const __m128i*>(q + std::ptrdiff_t{4} * Ch)), 1);
  const __m256i s = _mm256_add_epi32(_mm256_madd_epi16(_mm256_shuffle_epi8(v, shuf_bg), w_bg),
                                     _mm256_madd_epi16(_mm256_shuffle_epi8(v, shuf_r), w_r));
  return _mm256_srli_epi32(_mm256_add_epi32(s, half), 15);
}
/// The AVX2 copy of grey_span_portable (same values). Each 128-bit lane takes four pixels
/// (12 or 16 bytes of one load); a byte shuffle spreads them into 16-bit words (b, g) and
/// 32-bit words r, two multiply-adds of 16-bit pairs give b 3735 + g 19235 and r 9798 exactly
/// in 32 bits, and the sum plus 2^14, shifted by 15, is gray_from_rgb. The loads never read
/// past pixel n - 1 (a 3-channel step stops two pixels early, its last load reads 4 bytes
/// beyond its 16 pixels); the rest goes through the scalar rule.
template <int Ch, int R, int G, int B>
__attribute__((target("avx2"))) inline void grey_span_avx2(const std::uint8_t* p, int n, std::uint8_t* out) noexcept {
  static_assert(Ch == 3 || Ch == 4, "grey_span_avx2 is for 3- and 4-channel layouts");
  constexpr char z = -1;  // shuffle index that writes 0
  const __m128i bg =
      _mm_setr_epi8(B, z, G, z, B + Ch, z, G + Ch, z, B + 2 * Ch, z, G + 2 * Ch, z, B + 3 * Ch, z, G + 3 * Ch, z);
  const __m128i rr = _mm_setr_epi8(R, z, z, z, R + Ch, z, z, z, R + 2 * Ch, z, z, z, R + 3 * Ch, z, z, z);
  const __m256i shuf_bg = _mm256_broadcastsi128_si256(bg), shuf_r = _mm256_broadcastsi128_si256(rr);
  const __m256i w_bg = _mm256_set1_epi32(static_cast<int>((19235u << 16) | 3735u));  // words: b, g
  const __m256i w_r = _mm256_set1_epi32(9798);
  const __m256i half = _mm256_set1_epi32(1 << 14);
  int k = 0;
  constexpr int kStop = Ch == 3 ? 18 : 16;  // pixels that must remain for one step
  for (; k + kStop <= n; k += 16) {
    const std::uint8_t* q = p + static_cast<std::ptrdiff_t>(k) * Ch;
    // words: pixels 0-3, 8-11 | 4-7, 12-15; the qword permute puts them in order
    const __m256i w = _mm256_permute4x64_epi64(
        _mm256_packs_epi32(grey_8<Ch>(q, shuf_bg, shuf_r, w_bg, w_r, half),
                           grey_8<Ch>(q + std::ptrdiff_t{8} * Ch, shuf_bg, shuf_r, w_bg, w_r, half)),
        0xD8);
    const __m256i b = _mm256_packus_epi16(w, w);  // bytes 0-7 | 8-15 in each lane's low half
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + k), _mm256_castsi256_si128(_mm256_permute4x64_epi64(b, 0x08)));
  }
  for (p += static_cast<std::ptrdiff_t>(k) * Ch; k < n; ++k, p += Ch) out[k] = gray_from_rgb(p[R], p[G], p[B]);
}
template <int Ch, int R, int G, int B>
inline void grey_span_of(const std::uint8_t* p, int n, std::uint8_t* out) noexcept {
  if (cpu_has_avx2())
    grey_span_avx2<Ch, R, G, B>(p, n, out);
  else
    grey_span_portable<Ch, R, G, B>(p, n, out);
}
#else
template <int Ch, int R, int G, int B>
inline void grey_span_of(const std::uint8_t* p, int n, std::uint8_t* out) noexcept {
  grey_span_portable<Ch, R, G, B>(p, n, out);
}
#endif

/// Grey values of pixels x0 .. x0 + n - 1 of row y (all inside the image), like
/// ImageView::gray_row (same values), faster for colour input (see grey_span_of).
inline void grey_span(const ImageView& im, int y, int x0, int n, std::uint8_t* out) noexcept {
  const std::uint8_t* p = im.pixel(x0, y);
  constexpr auto kRgb = rgb_offsets(PixelFormat::kRGB8);
  constexpr auto kBgr = rgb_offsets(PixelFormat::kBGR8);
  switch (im.format) {
    case PixelFormat::kGray8:
      std::copy(p, p + n, out);
      return;
    case PixelFormat::kRGB8:
      return grey_span_of<3, kRgb.r, kRgb.g, kRgb.b>(p, n, out);
    case PixelFormat::kBGR8:
      return grey_span_of<3, kBgr.r, kBgr.g, kBgr.b>(p, n, out);
    case PixelFormat::kRGBA8:
      return grey_span_of<4, kRgb.r, kRgb.g, kRgb.b>(p, n, out);
    case PixelFormat::kBGRA8:
      return grey_span_of<4, kBgr.r, kBgr.g, kBgr.b>(p, n, out);
  }
}

/// load_grey_row (same values and border rule) for 8-bit output, through grey_span.
inline void load_grey_row_u8(const ImageView& im, int y, int x0, int w, std::uint8_t* out, Border border) noexcept {
  const int yr = border_index(y, im.height, border);
  const int lo = std::max(x0, 0), hi = std::min(x0 + w, im.width);
  for (int x = x0; x < std::min(lo, x0 + w); ++x) out[x - x0] = im.gray(border_index(x, im.width, border), yr);
  if (hi > lo) grey_span(im, yr, lo, hi - lo, out + (lo - x0));
  for (int x = std::max(hi, x0); x < x0 + w; ++x) out[x - x0] = im.gray(border_index(x, im.width, border), yr);
}

/// load_grey_row for float output through the 8-bit path (same values): `bytes` is scratch
/// of at least w entries.
inline void load_grey_row_float(const ImageView& im, int y, int x0, int w, float* out, Border border,
                                std::uint8_t* bytes) noexcept {
  load_grey_row_u8(im, y, x0, w, bytes, border);
  for (int x = 0; x < w; ++x) out[x] = static_cast<float>(bytes[x]);
}

/// out[u] = (in[2u] + 2 in[2u+1] + in[2u+2]) / 4, u < n: the binomial [1 2 1] / 4, kept only
/// at the samples that survive the decimation by 2.
inline void reduce_row(const float* in, int n, float* out) noexcept {
  const auto count = static_cast<std::size_t>(n);
  for (std::size_t u = 0; u < count; ++u) out[u] = 0.25f * (in[2 * u] + in[2 * u + 2]) + 0.5f * in[2 * u + 1];
}

/// Buffers of grey_patch, grown to the largest window seen and never shrunk, so that a
/// caller keeping one per thread makes no allocation in its steady state.
struct GreyPatchScratch {
  std::vector<float> line, tmp, level_a, level_b, patch, kernel;
  std::vector<std::uint8_t> bytes;
  std::vector<double> taps;
  std::vector<PixelRect> levels;
};

/// `v` holding at least n elements (grown, never shrunk); its data.
template <class T>
inline T* sized(std::vector<T>& v, std::size_t n) {
  if (v.size() < n) v.resize(n);
  return v.data();
}

/// A grey window: pixel (x, y) of `region` (octave pixels) at data[(y - y0) * width + x - x0].
/// Valid until the scratch it came from is used again.
struct GreyPatch {
  const float* data = nullptr;
  PixelRect region;
  [[nodiscard]] int stride() const noexcept { return region.width(); }
  [[nodiscard]] float at(int x, int y) const noexcept {
    return data[static_cast<std::ptrdiff_t>(y - region.y0) * region.width() + (x - region.x0)];
  }
};

/// Centre of a full-resolution coordinate at octave o, rounded to the nearest octave pixel
/// (OpenCV's rule for keypoints described at a pyramid level).
[[nodiscard]] inline int octave_pixel(float full_res, int octave) noexcept {
  return static_cast<int>(std::lrint(std::ldexp(full_res, -octave)));
}

/// The grey window over `region` (octave pixels; it may reach past the image, whose pixels
/// come through `border`) at octave `octave` (0 = full resolution; see the file comment),
/// then smoothed by a Gaussian of `sigma` octave pixels (0: none; the blur's margins are
/// read from outside the region, so the window equals the same region of the whole smoothed
/// image). Preconditions: the image is not empty, 0 <= octave <= 30, the region not empty.
inline GreyPatch grey_patch(const ImageView& im, int octave, const PixelRect& region, double sigma, GreyPatchScratch& s,
                            Border border = Border::kReflect101) {
  const int o = octave;
  const int m = gaussian_kernel(sigma, s.kernel, s.taps);
  // Region of each level, from the octave down to full resolution: level k+1 pixel u needs
  // level-k pixels 2u-1 .. 2u+1.
  const PixelRect r = region.grown(m);
  std::vector<PixelRect>& levels = s.levels;
  levels.resize(static_cast<std::size_t>(o) + 1);
  levels[static_cast<std::size_t>(o)] = r;
  for (int k = o - 1; k >= 0; --k) {
    const PixelRect& up = levels[static_cast<std::size_t>(k) + 1];
    levels[static_cast<std::size_t>(k)] = {2 * up.x0 - 1, 2 * up.y0 - 1, 2 * up.x1 + 1, 2 * up.y1 + 1};
  }
  const PixelRect& r0 = levels[0];
  std::uint8_t* bytes = sized(s.bytes, static_cast<std::size_t>(r0.width()));
  float* level = nullptr;
  if (o == 0) {
    level = sized(s.level_a, static_cast<std::size_t>(r0.area()));
    for (int y = 0; y < r0.height(); ++y)
      load_grey_row_float(im, r0.y0 + y, r0.x0, r0.width(), level + static_cast<std::ptrdiff_t>(y) * r0.width(), border,
                          bytes);
  } else {
    // Full resolution -> level 1, fused with the grey conversion: each full-res row is
    // converted and reduced horizontally at once, then columns are reduced.
    const PixelRect& r1 = levels[1];
    const int w1 = r1.width(), h1 = r1.height();
    float* line = sized(s.line, static_cast<std::size_t>(r0.width()));
    float* tmp = sized(s.tmp, static_cast<std::size_t>(r0.height()) * static_cast<std::size_t>(w1));
    for (int y = 0; y < r0.height(); ++y) {
      load_grey_row_float(im, r0.y0 + y, r0.x0, r0.width(), line, border, bytes);
      reduce_row(line, w1, tmp + static_cast<std::ptrdiff_t>(y) * w1);
    }
    level = sized(s.level_a, static_cast<std::size_t>(w1) * static_cast<std::size_t>(h1));
    for (int v = 0; v < h1; ++v) {
      const float* a = tmp + static_cast<std::ptrdiff_t>(2 * v) * w1;
      const float* b = a + w1;
      const float* c = b + w1;
      float* dst = level + static_cast<std::ptrdiff_t>(v) * w1;
      for (int u = 0; u < w1; ++u) dst[u] = 0.25f * (a[u] + c[u]) + 0.5f * b[u];
    }
    // Level k -> k+1 for the remaining octaves, ping-ponging between two buffers.
    std::vector<float>* cur = &s.level_a;
    std::vector<float>* nxt = &s.level_b;
    for (int k = 1; k < o; ++k) {
      const PixelRect& rk = levels[static_cast<std::size_t>(k)];
      const PixelRect& rn = levels[static_cast<std::size_t>(k) + 1];
      const int wk = rk.width(), wn = rn.width(), hn = rn.height();
      float* t = sized(s.tmp, static_cast<std::size_t>(rk.height()) * static_cast<std::size_t>(wn));
      const float* src = cur->data();
      for (int y = 0; y < rk.height(); ++y)
        reduce_row(src + static_cast<std::ptrdiff_t>(y) * wk, wn, t + static_cast<std::ptrdiff_t>(y) * wn);
      float* dst0 = sized(*nxt, static_cast<std::size_t>(wn) * static_cast<std::size_t>(hn));
      for (int v = 0; v < hn; ++v) {
        const float* a = t + static_cast<std::ptrdiff_t>(2 * v) * wn;
        const float* b = a + wn;
        const float* c = b + wn;
        float* dst = dst0 + static_cast<std::ptrdiff_t>(v) * wn;
        for (int u = 0; u < wn; ++u) dst[u] = 0.25f * (a[u] + c[u]) + 0.5f * b[u];
      }
      std::swap(cur, nxt);
    }
    level = cur->data();
  }
  float* out = sized(s.patch, static_cast<std::size_t>(region.area()));
  if (m == 0) {
    std::memcpy(out, level, static_cast<std::size_t>(region.area()) * sizeof(float));
  } else {
    float* tmp = sized(s.tmp, static_cast<std::size_t>(r.height()) * static_cast<std::size_t>(region.width()));
    blur_separable(level, r.width(), r.height(), s.kernel.data(), m, tmp, out);
  }
  return {out, region};
}

}  // namespace reid::detail
