// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// BRIEF descriptor (Calonder, Lepetit, Strecha, Fua, ECCV 2010) at given keypoints (the
// joints: no detector), on the local window each keypoint needs, never the whole frame.
//
// Bits binary tests tau(p; x, y) = 1 if p(x) < p(y) on a smoothed patch of side S = 48
// (paper's size), the pairs (x, y) drawn once from the paper's sampling strategy G II: x
// and y i.i.d. isotropic Gaussian, sigma^2 = S^2 / 25, kept inside the patch.
//
// The pattern is generated deterministically by our own documented generator, so it is the
// same on every platform and standard library (std:: distributions are not): splitmix64
// seeded with kBriefSeed, Gaussian pairs by Marsaglia's polar method on 53-bit uniforms,
// each coordinate times sigma = 48 / 5, a point outside [-24, 24]^2 drawn again, and the
// coordinates rounded to 1/16 of a patch pixel (so the stored pattern is integers, and a
// last-bit difference of std::log cannot move a point). Points are drawn in the order
// x1, y1 (= point x), x2, y2 (= point y) of pair 0, pair 1, ...: one stream, so the first
// 128 pairs of Brief<256> and Brief<512> are Brief<128>'s. tests/test_surf_brief.cpp pins the
// pattern by a hash.
//
// Bit packing: test i goes to bit (i % 8) of byte i / 8, least significant bit first.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "reid/core/assert.hpp"
#include "reid/core/image_view.hpp"
#include "reid/core/keypoint.hpp"
#include "reid/descriptors/detail/dispatch.hpp"
#include "reid/descriptors/detail/gaussian.hpp"
#include "reid/descriptors/detail/grey_patch.hpp"
#include "reid/descriptors/detail/integral_image.hpp"
#include "reid/descriptors/window_border.hpp"

namespace reid {

/// How BRIEF smooths its patch before the tests (Calonder et al. 2010, Sec. 3.1).
enum class BriefSmoothing : std::uint8_t {
  kBox,       ///< box of side 9k around each test point, from an integral image (fast; the default)
  kGaussian,  ///< Gaussian of sigma 2k over the patch (the paper's 9 x 9, sigma = 2 at k = 1)
};

namespace detail::brief {

inline constexpr int kPatch = 48;                              ///< S, the paper's patch side
inline constexpr int kSubpixel = 16;                           ///< pattern coordinates in 1/16 patch pixel
inline constexpr std::uint64_t kSeed = 0x42524945465F3031ull;  ///< "BRIEF_01"
inline constexpr int kMaxBits = 512;

/// One test: points (x1, y1) and (x2, y2), in 1/16 pixels of the 48 x 48 patch, centre 0.
struct Pair {
  std::int16_t x1 = 0, y1 = 0, x2 = 0, y2 = 0;
};

/// splitmix64 (Steele, Lea, Flood 2014): the pattern's generator.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() noexcept {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in (-1, 1), 53 bits.
  double symmetric() noexcept { return static_cast<double>(next() >> 11) * (2.0 / 9007199254740992.0) - 1.0; }
};

/// The pattern generator (see the file comment): `count` pairs of G II.
inline std::vector<Pair> generate_pattern(int count, std::uint64_t seed = kSeed) {
  SplitMix64 rng{seed};
  const double sigma = kPatch / 5.0;
  constexpr long kLim = static_cast<long>(kPatch / 2) * kSubpixel;
  double spare = 0.0;
  bool has_spare = false;
  const auto normal = [&]() {  // Marsaglia's polar method
    if (has_spare) {
      has_spare = false;
      return spare;
    }
    double u = 0.0, v = 0.0, q = 0.0;
    do {
      u = rng.symmetric();
      v = rng.symmetric();
      q = u * u + v * v;
    } while (!(q > 0.0 && q < 1.0));
    const double m = std::sqrt(-2.0 * std::log(q) / q);
    spare = v * m;
    has_spare = true;
    return u * m;
  };
  const auto point = [&](std::int16_t& x, std::int16_t& y) {
    for (;;) {
      const double a = normal() * sigma, b = normal() * sigma;
      const long qa = std::lrint(a * kSubpixel), qb = std::lrint(b * kSubpixel);
      if (std::labs(qa) <= kLim && std::labs(qb) <= kLim) {
        x = static_cast<std::int16_t>(qa);
        y = static_cast<std::int16_t>(qb);
        return;
      }
    }
  };
  std::vector<Pair> out(static_cast<std::size_t>(count));
  for (Pair& p : out) {
    point(p.x1, p.y1);
    point(p.x2, p.y2);
  }
  return out;
}

/// The first 512 pairs, generated once (Brief<N> uses the first N).
inline const std::vector<Pair>& pattern() {
  static const std::vector<Pair> p = generate_pattern(kMaxBits);
  return p;
}

/// The first 512 pairs as columns (x1, y1, x2, y2), for the vectorised index pass of box_tests.
struct PatternColumns {
  alignas(32) std::int16_t x1[kMaxBits], y1[kMaxBits], x2[kMaxBits], y2[kMaxBits];
};
inline const PatternColumns& pattern_columns() {
  static const PatternColumns c = [] {
    PatternColumns t{};
    const std::vector<Pair>& p = pattern();
    for (std::size_t i = 0; i < static_cast<std::size_t>(kMaxBits); ++i) {
      t.x1[i] = p[i].x1;
      t.y1[i] = p[i].y1;
      t.x2[i] = p[i].x2;
      t.y2[i] = p[i].y2;
    }
    return t;
  }();
  return c;
}

/// The body of box_indices (compiled into each copy).
REID_DISPATCH_INLINE void box_indices_body(const PatternColumns& c, int bits, float step, std::int32_t stride,
                                           std::int32_t* __restrict ia, std::int32_t* __restrict ib) noexcept {
  const auto off = [step](int q) { return detail::round_to_int(static_cast<float>(q) * step); };
  for (int i = 0; i < bits; ++i) {
    ia[i] = off(c.y1[i]) * stride + off(c.x1[i]);
    ib[i] = off(c.y2[i]) * stride + off(c.x2[i]);
  }
}
/// box_indices for any target.
inline void box_indices_portable(const PatternColumns& c, int bits, float step, std::int32_t stride, std::int32_t* ia,
                                 std::int32_t* ib) noexcept {
  box_indices_body(c, bits, step, stride, ia, ib);
}
#if REID_DISPATCH
/// box_indices compiled for AVX2 (the same integers; 32-bit multiplies eight lanes wide).
__attribute__((target("avx2"))) inline void box_indices_avx2(const PatternColumns& c, int bits, float step,
                                                             std::int32_t stride, std::int32_t* ia,
                                                             std::int32_t* ib) noexcept {
  box_indices_body(c, bits, step, stride, ia, ib);
}
#endif
/// Table offsets (relative to the keypoint's box corner) of the first `bits` test pairs: the
/// pattern scaled by `step` image pixels per 1/16 patch pixel and rounded half away from zero,
/// row offset times the table's row stride plus column offset. The AVX2 copy runs when the CPU
/// has it (same values).
inline void box_indices(int bits, float step, std::int32_t stride, std::int32_t* ia, std::int32_t* ib) noexcept {
  const PatternColumns& c = pattern_columns();
#if REID_DISPATCH
  if (cpu_has_avx2()) return box_indices_avx2(c, bits, step, stride, ia, ib);
#endif
  box_indices_portable(c, bits, step, stride, ia, ib);
}

/// What compute needs to know of one keypoint before reading pixels.
struct Plan {
  int cx = 0, cy = 0;        ///< centre pixel
  float k = 0.f;             ///< image pixels per patch pixel
  int box_half = 0;          ///< box smoothing: half side
  int blur = 0;              ///< Gaussian smoothing: kernel half-width
  detail::PixelRect patch;   ///< the test points' pixels (inclusive)
  detail::PixelRect region;  ///< what the smoothing reads (inclusive)
  bool outside = false;
};

/// Per-thread scratch of reid::Brief: grown to the largest window seen, never shrunk.
struct Scratch {
  WindowBatch<Plan> batch;
  GreyPatchScratch patch;
};
inline Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

/// The name of Brief<Bits>.
template <int Bits>
inline constexpr std::string_view kName = Bits == 128   ? "brief128"
                                          : Bits == 256 ? "brief256"
                                                        : "brief512";

}  // namespace detail::brief

/// BRIEF descriptor policy (Calonder et al. 2010; see the file comment) of Bits = 128, 256
/// or 512 tests: Bits / 8 bytes, Hamming distance by default.
/// Batch form: with box smoothing, keypoints whose patches overlap share one integral image
/// (Setting::share_windows).
///
/// Scale: the patch side S = 48 and the smoothing scale with the keypoint radius r (SPS
/// Eq. 1): the patch's half-side 24 covers patch_radius_factor * r, i.e. one patch pixel is
/// k = patch_radius_factor * r / 24 image pixels; test points sit at the nearest image pixel
/// to centre + k * pattern point (rounded half away from zero); the smoothing is a box of side 2 round(4.5k - 0.5) + 1
/// (9 at k = 1) or a Gaussian of sigma 2k (the paper's sigma = 2 at S = 48).
///
/// Orientation: none. BRIEF is upright by design (the paper's claim is robustness to small
/// rotations only); Keypoint::angle is ignored (it must still be finite).
///
/// A keypoint is not described (ok = 0, row zeroed) when it is not usable(), its position,
/// radius or angle is not finite, its radius is not positive, k < 1/24 (a patch below 2 px),
/// the image is empty, its centre is outside the image, the patch (with the smoothing's
/// support) leaves the image and Setting::border is kRefuse, the patch is absurdly large
/// (over 2^23 pixels), or the patch is featureless (Setting::min_contrast). Grey input is
/// used as is, colour input converted with OpenCV's weights (reid::gray_from_rgb).
///
/// Thread safety: const member functions are safe to call concurrently (scratch buffers are
/// per thread); changing `setting` needs exclusive access.
template <int Bits>
struct Brief {
  static_assert(Bits == 128 || Bits == 256 || Bits == 512, "reid: Brief<Bits> needs Bits = 128, 256 or 512");
  using value_type = std::uint8_t;
  static constexpr int dims = Bits / 8;
  static constexpr int bits = Bits;
  static constexpr std::string_view kName = detail::brief::kName<Bits>;

  struct Setting {
    /// Half-side of the patch in units of the keypoint radius r (see above).
    float patch_radius_factor = 1.f;
    /// Box (integral image, default) or Gaussian smoothing.
    BriefSmoothing smoothing = BriefSmoothing::kBox;
    /// A patch reaching past the image: kRefuse leaves the keypoint undescribed;
    /// kReflect101 / kReplicate read the missing pixels through that border model (the centre
    /// must still be inside). Patches inside the image give the same row either way.
    WindowBorder border = WindowBorder::kRefuse;
    /// Featureless-patch threshold: not described when the smoothed values at the test points
    /// span no more than this many grey levels (a uniform patch spans 0, and its row would be
    /// all zero, at distance 0 from every other flat patch). Negative: describe everything.
    float min_contrast = 0.5f;
    /// Keypoints whose windows overlap share one integral image in compute() when the merged
    /// window is smaller than theirs together (detail::share_windows); the rows are the same.
    bool share_windows = true;
  };
  Setting setting;

  /// Image pixels per patch pixel for radius r; 0 when r gives no describable patch.
  [[nodiscard]] float patch_scale(float radius) const noexcept {
    if (!std::isfinite(radius) || !(radius > 0.f) || !std::isfinite(setting.patch_radius_factor) ||
        !(setting.patch_radius_factor > 0.f))
      return 0.f;
    const float k = setting.patch_radius_factor * radius / (0.5f * detail::brief::kPatch);
    return std::isfinite(k) && k >= 1.f / 24.f ? k : 0.f;
  }

  /// Whether `kp` would be described in an image of width x height: compute's rule without
  /// the featureless-patch test.
  [[nodiscard]] bool describable(const Keypoint& kp, int width, int height) const noexcept {
    detail::brief::Plan p;
    return plan(kp, width, height, p);
  }

  /// Rows of every keypoint: row i at rows + dims * i, ok[i] = 1 when described (else a zero
  /// row). Never throws for bad keypoints or images (only REID_CHECK on null output
  /// pointers); steady-state calls do not allocate.
  void compute(const ImageView& image, const std::vector<Keypoint>& kps, std::uint8_t* rows, std::uint8_t* ok) const {
    if (kps.empty()) return;
    REID_CHECK(rows != nullptr && ok != nullptr, "rows and ok must hold one entry per keypoint");
    constexpr auto d = static_cast<std::size_t>(dims);
    if (setting.smoothing != BriefSmoothing::kBox) {
      for (std::size_t i = 0; i < kps.size(); ++i) ok[i] = describe(image, kps[i], rows + i * d) ? 1 : 0;
      return;
    }
    std::fill(rows, rows + kps.size() * d, std::uint8_t{0});
    std::fill(ok, ok + kps.size(), std::uint8_t{0});
    if (image.empty()) return;
    detail::describe_in_shared_windows(
        image, kps.data(), kps.size(), detail::brief::scratch().batch, setting.share_windows,
        detail::border_of(setting.border),
        [&](const Keypoint& kp, detail::brief::Plan& p) { return plan(kp, image.width, image.height, p); },
        [&](const detail::IntegralImage& ii, const detail::brief::Plan& p, std::size_t i) {
          ok[i] = box_tests(ii, p, rows + i * d) ? 1 : 0;
        });
  }

  /// Row of one keypoint; false (row zeroed) when it cannot be described.
  bool operator()(const ImageView& image, const Keypoint& kp, std::uint8_t* row) const {
    REID_CHECK(row != nullptr, "row must hold Bits / 8 bytes");
    return describe(image, kp, row);
  }

 private:
  bool plan(const Keypoint& kp, int width, int height, detail::brief::Plan& p) const noexcept {
    if (!kp.usable() || width <= 0 || height <= 0) return false;
    if (!std::isfinite(kp.x) || !std::isfinite(kp.y) || !std::isfinite(kp.angle)) return false;
    if (!(kp.x >= 0.f && kp.y >= 0.f && kp.x <= static_cast<float>(width - 1) &&
          kp.y <= static_cast<float>(height - 1)))
      return false;
    p.k = patch_scale(kp.radius);
    if (!(p.k > 0.f)) return false;
    const float reach = 0.5f * static_cast<float>(detail::brief::kPatch) * p.k;  // pattern points: |x|, |y| <= 24
    if (!(reach < 4096.f)) return false;
    p.cx = static_cast<int>(std::lrint(kp.x));
    p.cy = static_cast<int>(std::lrint(kp.y));
    const int e = static_cast<int>(std::ceil(reach)) + 1;
    p.patch = {p.cx - e, p.cy - e, p.cx + e, p.cy + e};
    if (setting.smoothing == BriefSmoothing::kBox) {
      p.box_half = std::max(0, static_cast<int>(std::lrint(4.5f * p.k - 0.5f)));
      p.blur = 0;
      p.region = p.patch.grown(p.box_half);
    } else {
      p.box_half = 0;
      p.blur = detail::gaussian_radius(2.0 * static_cast<double>(p.k));
      p.region = p.patch.grown(p.blur);
    }
    if (p.region.area() > detail::kMaxIntegralArea) return false;
    p.outside = p.region.x0 < 0 || p.region.y0 < 0 || p.region.x1 > width - 1 || p.region.y1 > height - 1;
    if (p.outside && setting.border == WindowBorder::kRefuse) return false;
    return true;
  }

  /// Box-smoothed tests of planned keypoint p on an integral image holding its region. Two
  /// passes: the table index of every test point's box (the pattern scaled and rounded, as
  /// centre + round(k q / 16)), then each box sum as four reads at fixed corner offsets.
  bool box_tests(const detail::IntegralImage& ii, const detail::brief::Plan& p, std::uint8_t* row) const {
    std::fill(row, row + dims, std::uint8_t{0});
    const float step = p.k / static_cast<float>(detail::brief::kSubpixel);
    const int h = p.box_half;
    // table entries < kMaxIntegralArea + width + height + 1: 32-bit offsets
    const auto S = static_cast<std::int32_t>(ii.width + 1);
    // box [x - h, x + h + 1) x [y - h, y + h + 1): top-left table entry and the other corners
    const std::ptrdiff_t base = static_cast<std::ptrdiff_t>(p.cy - h - ii.y0) * S + (p.cx - h - ii.x0);
    const std::ptrdiff_t right = 2 * h + 1, down = right * S, diag = right + down;
    alignas(32) std::int32_t ia[Bits], ib[Bits];
    detail::brief::box_indices(Bits, step, S, ia, ib);
    const std::int32_t* T = ii.table + base;
    const auto sum = [&](std::int32_t i) { return T[i + diag] - T[i + right] - T[i + down] + T[i]; };
    std::int32_t mn = sum(ia[0]), mx = mn;
    for (int i = 0; i < Bits; ++i) {
      const std::int32_t a = sum(ia[i]), b = sum(ib[i]);
      mn = std::min(mn, std::min(a, b));
      mx = std::max(mx, std::max(a, b));
      row[i >> 3] = static_cast<std::uint8_t>(row[i >> 3] | ((a < b ? 1u : 0u) << (i & 7)));
    }
    const float area = static_cast<float>((2 * h + 1) * (2 * h + 1));
    if (!((static_cast<float>(mx) - static_cast<float>(mn)) / area > setting.min_contrast)) {
      std::fill(row, row + dims, std::uint8_t{0});
      return false;
    }
    return true;
  }

  bool describe(const ImageView& image, const Keypoint& kp, std::uint8_t* row) const {
    std::fill(row, row + dims, std::uint8_t{0});
    detail::brief::Plan p;
    if (image.empty() || !plan(kp, image.width, image.height, p)) return false;
    detail::brief::Scratch& s = detail::brief::scratch();
    const detail::Border rule = p.outside ? detail::border_of(setting.border) : detail::Border::kReflect101;
    if (setting.smoothing == BriefSmoothing::kBox)
      return box_tests(detail::integral_window(image, p.region, s.batch.integral, rule), p, row);
    // Gaussian: the smoothed patch itself, read at the test points
    const std::vector<detail::brief::Pair>& pat = detail::brief::pattern();
    const float step = p.k / static_cast<float>(detail::brief::kSubpixel);
    const auto at = [&](int q, int c) { return c + detail::round_to_int(static_cast<float>(q) * step); };
    const detail::GreyPatch g = detail::grey_patch(image, 0, p.patch, 2.0 * static_cast<double>(p.k), s.patch, rule);
    float lo = 0.f, hi = 0.f;
    for (int i = 0; i < Bits; ++i) {
      const detail::brief::Pair& t = pat[static_cast<std::size_t>(i)];
      const float a = g.at(at(t.x1, p.cx), at(t.y1, p.cy)), b = g.at(at(t.x2, p.cx), at(t.y2, p.cy));
      if (i == 0) lo = hi = a;
      lo = std::min({lo, a, b});
      hi = std::max({hi, a, b});
      row[i >> 3] = static_cast<std::uint8_t>(row[i >> 3] | ((a < b ? 1u : 0u) << (i & 7)));
    }
    if (!(hi - lo > setting.min_contrast)) {
      std::fill(row, row + dims, std::uint8_t{0});
      return false;
    }
    return true;
  }
};

}  // namespace reid
