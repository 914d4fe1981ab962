// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Discrete Gaussian smoothing for the 2D descriptors: a kernel whose variance is exactly the
// one asked for (so blur bookkeeping across pyramid levels stays exact), and a separable
// "valid" convolution over a float patch.

#include <cmath>
#include <cstddef>
#include <vector>

#include "reid/descriptors/detail/dispatch.hpp"

namespace reid::detail {

/// Default truncation of the sampled Gaussian, in standard deviations.
inline constexpr double kGaussianSupport = 3.0;

/// Half-width m of the kernel gaussian_kernel builds for `sigma` (taps -m..m); 0, the
/// identity, for a negligible sigma.
[[nodiscard]] inline int gaussian_radius(double sigma, double support = kGaussianSupport) noexcept {
  return sigma > 0.05 ? static_cast<int>(std::ceil(support * sigma)) : 0;
}

/// Normalised Gaussian taps k[0..2m] (k[m] the centre, m = gaussian_radius(sigma)) whose
/// variance is sigma^2 (in taps^2): the width of the sampled continuous Gaussian is adjusted
/// until the discrete kernel's variance is exactly sigma^2, so truncation and sampling do not
/// change the blur. `work` is scratch. Both vectors are grown, never shrunk. Returns m.
inline int gaussian_kernel(double sigma, std::vector<float>& k, std::vector<double>& work,
                           double support = kGaussianSupport) {
  const int m = gaussian_radius(sigma, support);
  const std::size_t taps = 2 * static_cast<std::size_t>(m) + 1;
  if (k.size() < taps) k.resize(taps);
  if (m == 0) {
    k[0] = 1.f;
    return 0;
  }
  if (work.size() < taps) work.resize(taps);
  double* t = work.data();
  double width = sigma;  // of the sampled continuous Gaussian
  for (int iter = 0; iter < 6; ++iter) {
    double sum = 0.0, var = 0.0;
    for (int i = -m; i <= m; ++i) {
      t[i + m] = std::exp(-0.5 * i * i / (width * width));
      sum += t[i + m];
      var += static_cast<double>(i) * i * t[i + m];
    }
    for (int i = 0; i <= 2 * m; ++i) t[i] /= sum;
    var /= sum;
    if (std::fabs(var - sigma * sigma) < 1e-6 * sigma * sigma || var <= 0.0) break;
    width *= std::sqrt(sigma * sigma / var);
  }
  for (int i = 0; i <= 2 * m; ++i) k[static_cast<std::size_t>(i)] = static_cast<float>(t[i]);
  return m;
}

/// The body of blur_separable (below), compiled into each of its copies.
REID_DISPATCH_INLINE void blur_separable_body(const float* in, int w_in, int h_in, const float* k, int m, float* tmp,
                                              float* out) noexcept {
  const int w = w_in - 2 * m, h = h_in - 2 * m;
  const float* kc = k + m;  // centre tap
  for (int y = 0; y < h_in; ++y) {
    const float* src = in + static_cast<std::ptrdiff_t>(y) * w_in + m;
    float* dst = tmp + static_cast<std::ptrdiff_t>(y) * w;
    for (int x = 0; x < w; ++x) dst[x] = kc[0] * src[x];
    for (int t = 1; t <= m; ++t) {
      const float kt = kc[t];
      const float* a = src - t;
      const float* b = src + t;
      for (int x = 0; x < w; ++x) dst[x] += kt * (a[x] + b[x]);
    }
  }
  for (int y = 0; y < h; ++y) {
    const float* src = tmp + static_cast<std::ptrdiff_t>(y + m) * w;
    float* dst = out + static_cast<std::ptrdiff_t>(y) * w;
    for (int x = 0; x < w; ++x) dst[x] = kc[0] * src[x];
    for (int t = 1; t <= m; ++t) {
      const float kt = kc[t];
      const float* a = src - static_cast<std::ptrdiff_t>(t) * w;
      const float* b = src + static_cast<std::ptrdiff_t>(t) * w;
      for (int x = 0; x < w; ++x) dst[x] += kt * (a[x] + b[x]);
    }
  }
}

#if REID_DISPATCH
/// blur_separable compiled for AVX2 (no FMA: the same operations in the same order, eight lanes).
__attribute__((target("avx2"))) inline void blur_separable_avx2(const float* in, int w_in, int h_in, const float* k,
                                                                int m, float* tmp, float* out) noexcept {
  blur_separable_body(in, w_in, h_in, k, m, tmp, out);
}
#endif

/// Separable Gaussian of `in` (w_in x h_in, row-major: the output region grown by m on every
/// side) into `out` ((w_in - 2m) x (h_in - 2m)). `k` holds 2m + 1 taps, `tmp` at least
/// h_in x (w_in - 2m) floats for the horizontal pass. The AVX2 copy runs when the CPU has it
/// (the same values; detail/dispatch.hpp).
inline void blur_separable(const float* in, int w_in, int h_in, const float* k, int m, float* tmp,
                           float* out) noexcept {
#if REID_DISPATCH
  if (cpu_has_avx2()) return blur_separable_avx2(in, w_in, h_in, k, m, tmp, out);
#endif
  blur_separable_body(in, w_in, h_in, k, m, tmp, out);
}

}  // namespace reid::detail
