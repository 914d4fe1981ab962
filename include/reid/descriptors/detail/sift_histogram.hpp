// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// SIFT's descriptor histogram on a local octave patch: a port of the math of OpenCV 4.6's
// calcSIFTDescriptor (4x4 cells x 8 orientations, Gaussian weighting, trilinear
// interpolation, 0.2 clip, scaled to 512 and rounded to 0..255), plus the featureless-patch
// test of reid::Sift::Setting::min_gradient.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "reid/descriptors/detail/dispatch.hpp"
#include "reid/descriptors/detail/grey_patch.hpp"
#include "reid/descriptors/detail/sift_scale_space.hpp"

namespace reid::detail::sift {

/// Buffers of describe(), grown to the largest window seen and never shrunk.
struct HistogramScratch {
  std::vector<float> hist, weights;
  std::vector<float> sample_dx, sample_dy, sample_w, sample_r, sample_c, sample_o;
};

/// The bits of a float, as a signed integer (ordered like the float for non-negative ones).
[[nodiscard]] inline std::int32_t float_bits(float f) noexcept {
  std::int32_t i;
  std::memcpy(&i, &f, sizeof i);
  return i;
}

/// out[k] = atan2(y[k], x[k]) in degrees, in [0, 360], to about 1e-3 degrees (the minimax
/// polynomial of Abramowitz & Stegun 4.4.49 on [0, 1], folded into the octants). Inputs are
/// finite. The octant tests are integer tests on the bit patterns, blended arithmetically:
/// with the default -ftrapping-math GCC will not vectorise float comparisons that pick a
/// value, and this loop runs once per descriptor sample. A signed zero picks the same angle
/// either way, and 360 is folded by the caller's circular binning, as OpenCV's is.
REID_DISPATCH_INLINE void atan2_deg_body(const float* __restrict y, const float* __restrict x, float* __restrict out,
                                         std::size_t count) noexcept {
  for (std::size_t k = 0; k < count; ++k) {
    const float ax = std::fabs(x[k]), ay = std::fabs(y[k]);
    const auto bit = [](std::int32_t v) {
      return static_cast<float>(static_cast<std::int32_t>(static_cast<std::uint32_t>(v) >> 31));
    };
    const float steep = bit(float_bits(ax) - float_bits(ay));  // 1 when |y| > |x|
    const float x_neg = bit(float_bits(x[k])), y_neg = bit(float_bits(y[k]));
    const float c = std::min(ax, ay) / (std::max(ax, ay) + std::numeric_limits<float>::min());
    const float c2 = c * c;
    float a =
        ((((0.0208351f * c2 - 0.0851330f) * c2 + 0.1801410f) * c2 - 0.3302995f) * c2 + 0.9998660f) * c * 57.2957795f;
    a += steep * (90.f - 2.f * a);   // steep: 90 - a
    a += x_neg * (180.f - 2.f * a);  // x < 0: 180 - a
    a += y_neg * (360.f - 2.f * a);  // y < 0: 360 - a
    out[k] = a;
  }
}

/// atan2_deg_body for any target.
inline void atan2_deg_portable(const float* y, const float* x, float* out, std::size_t count) noexcept {
  atan2_deg_body(y, x, out, count);
}
#if REID_DISPATCH
/// atan2_deg_body compiled for AVX2 (no FMA: the same operations in the same order, eight lanes).
__attribute__((target("avx2"))) inline void atan2_deg_avx2(const float* y, const float* x, float* out,
                                                           std::size_t count) noexcept {
  atan2_deg_body(y, x, out, count);
}
#endif

/// out[k] = atan2(y[k], x[k]) in degrees (atan2_deg_body); the AVX2 copy runs when the CPU has it
/// (same values).
inline void atan2_deg(const float* y, const float* x, float* out, std::size_t count) noexcept {
#if REID_DISPATCH
  if (cpu_has_avx2()) return atan2_deg_avx2(y, x, out, count);
#endif
  atan2_deg_portable(y, x, out, count);
}

/// Mean gradient magnitude below which a patch counts as featureless (see
/// reid::Sift::Setting::min_gradient): the Gaussian-weighted mean of |grad I| over the
/// descriptor's samples, grey levels per octave pixel (central differences halved).
/// weighted_mag[k] = w_k |(dx_k, dy_k)| with central differences dx = I(x+1) - I(x-1), so the
/// mean is halved; weight_sum = sum of w_k.
[[nodiscard]] inline float mean_gradient(const float* weighted_mag, std::size_t count, float weight_sum) noexcept {
  const float sum = Eigen::Map<const Eigen::ArrayXf>(weighted_mag, static_cast<Eigen::Index>(count)).sum();
  return weight_sum > 0.f ? 0.5f * sum / weight_sum : 0.f;
}

/// Samples per chunk of the histogram update (describe): its bins and weights stay in L1.
inline constexpr std::size_t kChunk = 128;

/// The body of trilinear_weights (compiled into each copy).
REID_DISPATCH_INLINE void trilinear_weights_body(const float* __restrict sr, const float* __restrict sc,
                                                 const float* __restrict so, const float* __restrict sm,
                                                 std::size_t count, float ori, float bins_per_deg,
                                                 std::int32_t* __restrict base, float* __restrict w) noexcept {
  constexpr int d = kCells, n = kBins;
  constexpr int col = n + 2, row_stride = (d + 2) * col;
  for (std::size_t k = 0; k < count; ++k) {
    float rbin = sr[k], cbin = sc[k], obin = (so[k] - ori) * bins_per_deg;
    // rbin + 1 can round up to d + 1 for rbin just below d; keep such a sample in the last
    // cell (OpenCV would spill it into the neighbouring row of its histogram buffer)
    const int r0 = std::min(static_cast<int>(rbin + 1.f) - 1, d - 1);
    const int c0 = std::min(static_cast<int>(cbin + 1.f) - 1, d - 1);
    int o0 = static_cast<int>(obin + static_cast<float>(n)) - n;
    rbin -= static_cast<float>(r0);
    cbin -= static_cast<float>(c0);
    obin -= static_cast<float>(o0);
    o0 += n & -static_cast<int>(o0 < 0);  // circular: branch-free, so the loop vectorises
    o0 -= n & -static_cast<int>(o0 >= n);
    const float mag = sm[k];
    const float v_r1 = mag * rbin, v_r0 = mag - v_r1;
    const float v_rc11 = v_r1 * cbin, v_rc10 = v_r1 - v_rc11;
    const float v_rc01 = v_r0 * cbin, v_rc00 = v_r0 - v_rc01;
    const float v_rco111 = v_rc11 * obin, v_rco110 = v_rc11 - v_rco111;
    const float v_rco101 = v_rc10 * obin, v_rco100 = v_rc10 - v_rco101;
    const float v_rco011 = v_rc01 * obin, v_rco010 = v_rc01 - v_rco011;
    const float v_rco001 = v_rc00 * obin, v_rco000 = v_rc00 - v_rco001;
    base[k] = (r0 + 1) * row_stride + (c0 + 1) * col + o0;
    w[0 * kChunk + k] = v_rco000;
    w[1 * kChunk + k] = v_rco001;
    w[2 * kChunk + k] = v_rco010;
    w[3 * kChunk + k] = v_rco011;
    w[4 * kChunk + k] = v_rco100;
    w[5 * kChunk + k] = v_rco101;
    w[6 * kChunk + k] = v_rco110;
    w[7 * kChunk + k] = v_rco111;
  }
}

/// trilinear_weights for any target.
inline void trilinear_weights_portable(const float* sr, const float* sc, const float* so, const float* sm,
                                       std::size_t count, float ori, float bins_per_deg, std::int32_t* base,
                                       float* w) noexcept {
  trilinear_weights_body(sr, sc, so, sm, count, ori, bins_per_deg, base, w);
}
#if REID_DISPATCH
/// trilinear_weights compiled for AVX2 (no FMA: the same operations in the same order, eight lanes).
__attribute__((target("avx2"))) inline void trilinear_weights_avx2(const float* sr, const float* sc, const float* so,
                                                                   const float* sm, std::size_t count, float ori,
                                                                   float bins_per_deg, std::int32_t* base,
                                                                   float* w) noexcept {
  trilinear_weights_body(sr, sc, so, sm, count, ori, bins_per_deg, base, w);
}
#endif

/// Trilinear interpolation of `count` (<= kChunk) samples (OpenCV's calcSIFTDescriptor): row and
/// column bins sr, sc, orientations so (degrees), weighted magnitudes sm. On return
/// base[k] is the histogram index of sample k's (r0, c0, o0) bin and w[j * kChunk + k] its weight
/// for neighbour j = 4 dr + 2 dc + do. The AVX2 copy runs when the CPU has it (same values).
inline void trilinear_weights(const float* sr, const float* sc, const float* so, const float* sm, std::size_t count,
                              float ori, float bins_per_deg, std::int32_t* base, float* w) noexcept {
#if REID_DISPATCH
  if (cpu_has_avx2()) return trilinear_weights_avx2(sr, sc, so, sm, count, ori, bins_per_deg, base, w);
#endif
  trilinear_weights_portable(sr, sc, so, sm, count, ori, bins_per_deg, base, w);
}

/// OpenCV's descriptor math on a local octave patch. `patch` covers at least job.need
/// (octave pixels); the octave image is oct_w x oct_h (samples on its outermost rows and
/// columns are skipped, as OpenCV does). Writes the 128 rounded values to `row` and returns
/// true, or returns false (row untouched) when the patch is featureless: its mean gradient
/// (mean_gradient) is not above `min_gradient`. Three passes, like OpenCV's: gather the
/// samples inside the rotated grid, then gradient magnitude and orientation over all of them
/// (vectorisable), then the trilinear histogram update.
/// `clip_to_image` false: every sample of the window is used (the patch covers job.need, pixels
/// outside the image already read through a border model).
inline bool describe(const GreyPatch& patch, int oct_w, int oct_h, const Job& job, float min_gradient,
                     HistogramScratch& s, float* row, bool clip_to_image = true) {
  constexpr int d = kCells, n = kBins;
  const float ori = job.ori;
  const float deg2rad = static_cast<float>(3.14159265358979323846 / 180.0);
  const float hist_width = kCellFactor * job.scl;
  const float cos_t = std::cos(ori * deg2rad) / hist_width;
  const float sin_t = std::sin(ori * deg2rad) / hist_width;
  const float bins_per_deg = static_cast<float>(n) / 360.f;
  // The Gaussian weight exp(-(c_rot^2 + r_rot^2) / (d^2 / 2)) depends on the distance only,
  // so it factors into a row and a column term (rotation keeps the distance).
  const float exp_scale = -1.f / (static_cast<float>(d * d) * 0.5f * hist_width * hist_width);
  const int e = job.extent;
  const std::size_t side = 2 * static_cast<std::size_t>(e) + 1;
  float* wr = sized(s.weights, side);
  for (int t = -e; t <= e; ++t) wr[t + e] = std::exp(static_cast<float>(t * t) * exp_scale);
  const std::size_t cap = side * side;
  float* sx = sized(s.sample_dx, cap);
  float* sy = sized(s.sample_dy, cap);
  float* sw = sized(s.sample_w, cap);
  float* sr = sized(s.sample_r, cap);
  float* sc = sized(s.sample_c, cap);

  // 1. samples whose rotated cell coordinates fall in the grid (one cell of interpolation
  //    margin: rbin, cbin in (-1, d)); the -0.5 puts a sample at a cell centre entirely
  //    into that cell
  const int pw = patch.stride();
  const Rect& region = patch.region;
  constexpr float half = static_cast<float>(d) / 2.f - 0.5f;  // d/2 - 0.5, d even
  const int jlo = clip_to_image ? std::max(-e, 1 - job.cx) : -e;
  const int jhi = clip_to_image ? std::min(e, oct_w - 2 - job.cx) : e;
  std::size_t count = 0;
  for (int i = -e; i <= e; ++i) {
    const int r = job.cy + i;
    if (clip_to_image && (r <= 0 || r >= oct_h - 1)) continue;
    const float* prow = patch.data + static_cast<std::ptrdiff_t>(r - region.y0) * pw + (job.cx - region.x0);
    const float* pup = prow - pw;
    const float* pdown = prow + pw;
    const float wi = wr[i + e];
    const float fi = static_cast<float>(i);
    // Only the columns near the rotated grid's chord through this row can pass the test below:
    // -1 < j sin_t + fi cos_t + half < d and the same for cbin; the interval is widened by two
    // columns for rounding, and the exact test still decides.
    int lo = jlo, hi = jhi;
    const auto narrow = [&](float a, float b) {
      if (a == 0.f) {
        if (!(b > -1.f && b < static_cast<float>(d))) hi = lo - 1;
        return;
      }
      float t0 = (-1.f - b) / a, t1 = (static_cast<float>(d) - b) / a;
      if (t0 > t1) std::swap(t0, t1);
      t0 = std::clamp(t0, -1e6f, 1e6f);
      t1 = std::clamp(t1, -1e6f, 1e6f);
      lo = std::max(lo, static_cast<int>(t0) - 2);
      hi = std::min(hi, static_cast<int>(t1) + 2);
    };
    narrow(sin_t, fi * cos_t + half);
    narrow(cos_t, -fi * sin_t + half);
    for (int j = lo; j <= hi; ++j) {
      const float fj = static_cast<float>(j);
      const float rbin = (fj * sin_t + fi * cos_t) + half;
      const float cbin = (fj * cos_t - fi * sin_t) + half;
      if (!(rbin > -1.f && rbin < static_cast<float>(d) && cbin > -1.f && cbin < static_cast<float>(d))) continue;
      sx[count] = prow[j + 1] - prow[j - 1];
      sy[count] = pup[j] - pdown[j];
      sw[count] = wi * wr[j + e];
      sr[count] = rbin;
      sc[count] = cbin;
      ++count;
    }
  }
  // 2. weighted gradient magnitude into sw, orientation (degrees) into so
  float weight_sum = 0.f;
  {
    // Eigen's packet sqrt: a plain loop would not vectorise under math-errno
    using Arr = Eigen::Map<Eigen::ArrayXf>;
    const Eigen::Index cnt = static_cast<Eigen::Index>(count);
    weight_sum = Arr(sw, cnt).sum();
    Arr(sw, cnt) *= (Arr(sx, cnt).square() + Arr(sy, cnt).square()).sqrt();
  }
  // A featureless patch has no orientation to histogram: its row would be all zero (or, for
  // rounding-level gradients, noise scaled up to a full-norm row).
  if (!(mean_gradient(sw, count, weight_sum) > min_gradient)) return false;
  float* so = sized(s.sample_o, cap);
  atan2_deg(sy, sx, so, count);
  // 3. trilinear interpolation into the 8 neighbouring (row, column, orientation) bins of a
  //    (d+2) x (d+2) x (n+2) histogram. Bins are > -1 (rows, columns) and > -n
  //    (orientation), so truncation of the shifted value is the floor.
  //    Neighbouring samples hit the same bins, so consecutive updates of one histogram would wait
  //    on each other's stores: even and odd samples go to two copies, summed afterwards.
  constexpr int hist_len = (d + 2) * (d + 2) * (n + 2);
  constexpr std::size_t pair_len = 2 * static_cast<std::size_t>(hist_len);
  float* hist_pair = sized(s.hist, pair_len);
  std::fill(hist_pair, hist_pair + pair_len, 0.f);
  // The bins and eight weights of a chunk of samples first (vectorised, trilinear_weights), then
  // their updates: four adds of adjacent orientation pairs per sample.
  alignas(32) std::int32_t base[kChunk];
  alignas(32) float w[8 * kChunk];
  for (std::size_t k0 = 0; k0 < count; k0 += kChunk) {
    const std::size_t m = std::min(count - k0, kChunk);
    trilinear_weights(sr + k0, sc + k0, so + k0, sw + k0, m, ori, bins_per_deg, base, w);
    constexpr std::ptrdiff_t col = n + 2, row_stride = static_cast<std::ptrdiff_t>(d + 2) * col;
    for (std::size_t t = 0; t < m; ++t) {
      float* h = hist_pair + ((k0 + t) & 1) * hist_len + base[t];
      const float* v = w + t;
      h[0] += v[0 * kChunk];
      h[1] += v[1 * kChunk];
      h[col] += v[2 * kChunk];
      h[col + 1] += v[3 * kChunk];
      h[row_stride] += v[4 * kChunk];
      h[row_stride + 1] += v[5 * kChunk];
      h[row_stride + col] += v[6 * kChunk];
      h[row_stride + col + 1] += v[7 * kChunk];
    }
  }
  float* hist = hist_pair;
  for (int i = 0; i < hist_len; ++i) hist[i] += hist_pair[hist_len + i];
  // Orientation is circular: fold the two wrap-around bins back, drop the border cells.
  float raw[d * d * n];
  for (int a = 0; a < d; ++a)
    for (int b = 0; b < d; ++b) {
      float* h = hist + (static_cast<std::ptrdiff_t>(a + 1) * (d + 2) + (b + 1)) * (n + 2);
      h[0] += h[n];
      h[1] += h[n + 1];
      for (int k = 0; k < n; ++k) raw[(a * d + b) * n + k] = h[k];
    }
  // L2-normalise, clip at 0.2 of the norm (Lowe's illumination robustness), renormalise
  // to 512 and round into 0..255, as OpenCV's float rows hold.
  float nrm2 = 0.f;
  for (float v : raw) nrm2 += v * v;
  const float thr = std::sqrt(nrm2) * kMagThreshold;
  nrm2 = 0.f;
  for (float& v : raw) {
    v = std::min(v, thr);
    nrm2 += v * v;
  }
  const float scale = kIntFactor / std::max(std::sqrt(nrm2), std::numeric_limits<float>::epsilon());
  for (int k = 0; k < d * d * n; ++k) {
    const long q = std::lrint(raw[k] * scale);
    row[k] = static_cast<float>(std::clamp(q, 0L, 255L));
  }
  return true;
}

}  // namespace reid::detail::sift
