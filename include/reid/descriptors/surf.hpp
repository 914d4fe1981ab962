// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// SURF descriptor (Bay, Tuytelaars, Van Gool, ECCV 2006; Bay, Ess, Tuytelaars, Van Gool,
// CVIU 2008) at given keypoints (the joints: no detector), on an integral image of the local
// window each keypoint needs, never of the whole frame.
//
// Per keypoint of scale s (2008, Sec. 4):
//  - orientation (Sec. 4.1; skipped by U-SURF): Haar responses of side 4s at the samples of
//    step s within radius 6s, weighted by a Gaussian of sigma 2s; a window of pi/3 slides
//    round the response angles in steps of 5 degrees (72 bins of 5 degrees, 12 per window),
//    and the longest summed vector (sum dx, sum dy) gives the orientation;
//  - descriptor (Sec. 4.2): a square window of side 20s along that orientation, split into
//    4 x 4 sub-regions of 5 x 5 samples (step s); at each sample the Haar responses of side
//    2s, taken along the image axes at the rotated sample position and then rotated into the
//    window's frame (as the authors' implementation does), weighted by a Gaussian of sigma
//    3.3s centred on the keypoint; per sub-region (sum dx, sum dy, sum |dx|, sum |dy|) = 64
//    elements, or in the extended variant (SURF-128) the sums of dx and |dx| split by the
//    sign of dy and those of dy and |dy| by the sign of dx = 128; the vector is scaled to
//    unit length.
// Positions are rounded to the nearest pixel corner and the Haar sides to even pixel counts
// (>= 2), as box filters on an integral image need.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "reid/core/assert.hpp"
#include "reid/core/image_view.hpp"
#include "reid/core/keypoint.hpp"
#include "reid/descriptors/detail/grey_patch.hpp"
#include "reid/descriptors/detail/integral_image.hpp"
#include "reid/descriptors/window_border.hpp"

namespace reid {

namespace detail::surf {

inline constexpr int kSamples = 20;       ///< samples per side of the 20s window (step s)
inline constexpr int kCell = 5;           ///< samples per side of a sub-region
inline constexpr int kOriRadius = 6;      ///< orientation samples: i^2 + j^2 < 6^2 (units of s)
inline constexpr int kOriBins = 72;       ///< 5-degree bins of the response angle
inline constexpr int kOriWindow = 12;     ///< pi / 3 = 12 bins
inline constexpr float kMinScale = 0.2f;  ///< smaller s (window below 4 px) is not described
inline constexpr float kPi = 3.14159265358979323846f;

/// Gaussian weights of the 20 x 20 descriptor samples (sigma 3.3s) and of the orientation
/// samples (sigma 2s), in units of s, computed once.
struct Weights {
  std::array<float, static_cast<std::size_t>(kSamples) * kSamples> descriptor{};
  std::array<float, static_cast<std::size_t>(2 * kOriRadius + 1) * (2 * kOriRadius + 1)> orientation{};
  Weights() {
    for (int j = 0; j < kSamples; ++j)
      for (int i = 0; i < kSamples; ++i) {
        const double u = i - 9.5, v = j - 9.5;
        const int idx = j * kSamples + i;
        descriptor[static_cast<std::size_t>(idx)] = static_cast<float>(std::exp(-(u * u + v * v) / (2.0 * 3.3 * 3.3)));
      }
    for (int j = -kOriRadius; j <= kOriRadius; ++j)
      for (int i = -kOriRadius; i <= kOriRadius; ++i) {
        const int idx = (j + kOriRadius) * (2 * kOriRadius + 1) + i + kOriRadius;
        orientation[static_cast<std::size_t>(idx)] = static_cast<float>(std::exp(-(i * i + j * j) / (2.0 * 2.0 * 2.0)));
      }
  }
};
inline const Weights& weights() {
  static const Weights w;
  return w;
}

/// What compute needs to know of one keypoint before reading pixels.
struct Plan {
  float x = 0.f, y = 0.f;  ///< centre (pixel-centre coordinates)
  float s = 0.f;           ///< SURF scale
  int size = 2;            ///< Haar side of the descriptor samples (2s, even)
  int ori_size = 4;        ///< Haar side of the orientation samples (4s, even)
  float angle = 0.f;       ///< window orientation in image coordinates (radians, y down), when upright
  PixelRect region;        ///< pixels every box filter reads (inclusive)
  bool outside = false;    ///< the region reaches past the image (read through the border model)
};

/// Per-thread scratch of reid::Surf: grown to the largest window seen, never shrunk.
struct Scratch {
  WindowBatch<Plan> batch;
};
inline Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

/// Even Haar side >= 2 closest to `side` pixels.
[[nodiscard]] inline int haar_side(float side) noexcept {
  return 2 * std::max(1, static_cast<int>(std::lrint(0.5f * side)));
}

}  // namespace detail::surf

/// SURF descriptor policy (Bay et al. 2006/2008; see the file comment): 64 floats (128 with
/// Setting::extended), unit length, Euclidean distance by default. dims = -1: the row length
/// is runtime_dims(), fixed by the setting.
/// Batch form: keypoints whose windows overlap share one integral image (Setting::share_windows).
///
/// Scale: the 20s window's half-width 10s covers the disc of radius grid_radius_factor * r
/// of the keypoint (r of SPS Eq. 1), as Sift's grid does: s = grid_radius_factor * r / 10.
///
/// Orientation: upright = false (SURF) estimates the dominant orientation and ignores the
/// keypoint's angle; upright = true (U-SURF) lays the window along the keypoint's angle
/// (Keypoint::angle, counter-clockwise degrees, 0 = upright person), like reid::Sift.
///
/// A keypoint is not described (ok = 0, row zeroed) when it is not usable(), its position,
/// radius or angle is not finite, its radius is not positive, s < 0.2 (a window below 4 px),
/// the image is empty, its centre is outside the image, the window (every box filter it
/// reads) leaves the image and Setting::border is kRefuse, the window is absurdly large (over
/// 2^23 pixels, the integral image's exact range), or its patch is featureless
/// (Setting::min_gradient). Grey input is used as is, colour input is converted with
/// OpenCV's weights (reid::gray_from_rgb), for every PixelFormat.
///
/// Thread safety: const member functions are safe to call concurrently (scratch buffers are
/// per thread); changing `setting` needs exclusive access.
struct Surf {
  using value_type = float;
  static constexpr int dims = -1;
  static constexpr std::string_view kName = "surf";

  struct Setting {
    /// Half-width of the 20s window in units of the keypoint radius r: s = factor * r / 10.
    float grid_radius_factor = 1.f;
    /// true: U-SURF (window along the keypoint's angle); false: dominant orientation.
    bool upright = false;
    /// true: SURF-128 (sums split by sign); false: SURF-64.
    bool extended = false;
    /// A window reaching past the image: kRefuse leaves the keypoint undescribed;
    /// kReflect101 / kReplicate read the missing pixels through that border model (the centre
    /// must still be inside the image). Windows inside the image give the same row either way.
    WindowBorder border = WindowBorder::kRefuse;
    /// Featureless-patch threshold: not described when the Gaussian-weighted mean of
    /// |dx| + |dy| over the descriptor samples, in grey levels per sample step s, is not above
    /// this (a uniform patch gives exactly 0). Negative: describe everything (a flat patch
    /// as a zero row).
    float min_gradient = 0.05f;
    /// Keypoints whose windows overlap share one integral image in compute() when the merged
    /// window is smaller than theirs together (detail::share_windows); the rows are the same.
    bool share_windows = true;
  };
  Setting setting;

  /// Elements per row: 64, or 128 when extended.
  [[nodiscard]] int runtime_dims() const noexcept { return setting.extended ? 128 : 64; }

  /// SURF scale s of a keypoint of radius r (pixels); empty when not a describable scale.
  [[nodiscard]] std::optional<float> scale(float radius) const noexcept {
    if (!std::isfinite(radius) || !(radius > 0.f) || !std::isfinite(setting.grid_radius_factor) ||
        !(setting.grid_radius_factor > 0.f))
      return std::nullopt;
    const float s = setting.grid_radius_factor * radius / 10.f;
    if (!std::isfinite(s) || !(s >= detail::surf::kMinScale)) return std::nullopt;
    return s;
  }

  /// Whether `kp` would be described in an image of width x height: compute's rule without
  /// the featureless-patch test, which needs the pixels.
  [[nodiscard]] bool describable(const Keypoint& kp, int width, int height) const noexcept {
    detail::surf::Plan p;
    return plan(kp, width, height, p);
  }

  /// Dominant orientation of `kp` (degrees counter-clockwise in [0, 360), the convention of
  /// Keypoint::angle), whatever Setting::upright says; empty when the keypoint is not
  /// describable or its responses are all zero.
  [[nodiscard]] std::optional<float> orientation(const ImageView& image, const Keypoint& kp) const {
    detail::surf::Plan p;
    if (image.empty() || !plan(kp, image.width, image.height, p)) return std::nullopt;
    const detail::IntegralImage ii = integral(image, p);
    const auto a = dominant(ii, p);
    if (!a) return std::nullopt;
    float deg = -*a * 180.f / detail::surf::kPi;
    deg = std::fmod(deg, 360.f);
    if (deg < 0.f) deg += 360.f;
    return deg >= 360.f ? 0.f : deg;
  }

  /// Descriptor of every keypoint: row i at rows + runtime_dims() * i, ok[i] = 1 when
  /// described (else the row is zero). Never throws for bad keypoints or images (only
  /// REID_CHECK on null output pointers); steady-state calls do not allocate.
  void compute(const ImageView& image, const std::vector<Keypoint>& kps, float* rows, std::uint8_t* ok) const {
    if (kps.empty()) return;
    REID_CHECK(rows != nullptr && ok != nullptr, "rows and ok must hold one entry per keypoint");
    using namespace detail::surf;
    const auto d = static_cast<std::size_t>(runtime_dims());
    std::fill(rows, rows + kps.size() * d, 0.f);
    std::fill(ok, ok + kps.size(), std::uint8_t{0});
    if (image.empty()) return;
    detail::describe_in_shared_windows(
        image, kps.data(), kps.size(), scratch().batch, setting.share_windows, detail::border_of(setting.border),
        [&](const Keypoint& kp, Plan& p) { return plan(kp, image.width, image.height, p); },
        [&](const detail::IntegralImage& ii, const Plan& p, std::size_t i) {
          ok[i] = describe(ii, p, rows + i * d) ? 1 : 0;
        });
  }

  /// Descriptor of one keypoint; false (row zeroed) when it cannot be described.
  bool operator()(const ImageView& image, const Keypoint& kp, float* row) const {
    REID_CHECK(row != nullptr, "row must hold runtime_dims() floats");
    return describe(image, kp, row);
  }

 private:
  bool describe(const ImageView& image, const Keypoint& kp, float* row) const {
    std::fill(row, row + runtime_dims(), 0.f);
    detail::surf::Plan p;
    if (image.empty() || !plan(kp, image.width, image.height, p)) return false;
    return describe(integral(image, p), p, row);
  }

  /// The row of planned keypoint p from an integral image holding its region; row zeroed first.
  bool describe(const detail::IntegralImage& ii, const detail::surf::Plan& p, float* row) const {
    using namespace detail::surf;
    const int d = runtime_dims();
    std::fill(row, row + d, 0.f);
    float angle = p.angle;
    if (!setting.upright) {
      const auto a = dominant(ii, p);
      if (!a) return false;  // no response at all: featureless
      angle = *a;
    }
    const float c = std::cos(angle), sn = std::sin(angle);
    const Weights& w = weights();
    float grad = 0.f, wsum = 0.f;
    for (int j = 0; j < kSamples; ++j) {
      const float v = (static_cast<float>(j) - 9.5f) * p.s;
      for (int i = 0; i < kSamples; ++i) {
        const float u = (static_cast<float>(i) - 9.5f) * p.s;
        // window axes in the image (y down): e_u = (c, sn), e_v = (-sn, c)
        const int cx = detail::nearest_corner(p.x + u * c - v * sn);
        const int cy = detail::nearest_corner(p.y + u * sn + v * c);
        const detail::HaarResponse r = detail::haar(ii, cx, cy, p.size);
        const int idx = j * kSamples + i;
        const float g = w.descriptor[static_cast<std::size_t>(idx)];
        grad += g * (std::fabs(r.dx) + std::fabs(r.dy));
        wsum += g;
        const float rx = g * (r.dx * c + r.dy * sn);
        const float ry = g * (-r.dx * sn + r.dy * c);
        const int cell = (j / kCell) * 4 + i / kCell;
        if (!setting.extended) {
          float* e = row + static_cast<std::ptrdiff_t>(cell) * 4;
          e[0] += rx;
          e[1] += ry;
          e[2] += std::fabs(rx);
          e[3] += std::fabs(ry);
        } else {
          float* e = row + static_cast<std::ptrdiff_t>(cell) * 8;
          if (ry < 0.f) {
            e[0] += rx;
            e[1] += std::fabs(rx);
          } else {
            e[2] += rx;
            e[3] += std::fabs(rx);
          }
          if (rx < 0.f) {
            e[4] += ry;
            e[5] += std::fabs(ry);
          } else {
            e[6] += ry;
            e[7] += std::fabs(ry);
          }
        }
      }
    }
    // featureless: mean |grad| per sample step s
    if (!(grad / wsum * p.s > setting.min_gradient)) {
      std::fill(row, row + d, 0.f);
      return false;
    }
    double n2 = 0.0;
    for (int k = 0; k < d; ++k) n2 += static_cast<double>(row[k]) * row[k];
    if (!(n2 > 0.0)) {
      std::fill(row, row + d, 0.f);
      return setting.min_gradient < 0.f;  // a flat row when everything is to be described
    }
    const float inv = static_cast<float>(1.0 / std::sqrt(n2));
    for (int k = 0; k < d; ++k) row[k] *= inv;
    return true;
  }

  /// Dominant orientation in image coordinates (radians, y down): Sec. 4.1 of the 2008 paper.
  [[nodiscard]] static std::optional<float> dominant(const detail::IntegralImage& ii, const detail::surf::Plan& p) {
    using namespace detail::surf;
    std::array<float, kOriBins> bx{}, by{};
    const Weights& w = weights();
    bool any = false;
    for (int j = -kOriRadius; j <= kOriRadius; ++j)
      for (int i = -kOriRadius; i <= kOriRadius; ++i) {
        if (i * i + j * j >= kOriRadius * kOriRadius) continue;
        const int cx = detail::nearest_corner(p.x + static_cast<float>(i) * p.s);
        const int cy = detail::nearest_corner(p.y + static_cast<float>(j) * p.s);
        const detail::HaarResponse r = detail::haar(ii, cx, cy, p.ori_size);
        if (r.dx == 0.f && r.dy == 0.f) continue;
        const int idx = (j + kOriRadius) * (2 * kOriRadius + 1) + i + kOriRadius;
        const float g = w.orientation[static_cast<std::size_t>(idx)];
        float a = std::atan2(r.dy, r.dx);  // (-pi, pi]
        if (a < 0.f) a += 2.f * kPi;
        int b = static_cast<int>(a * (static_cast<float>(kOriBins) / (2.f * kPi)));
        b = std::clamp(b, 0, kOriBins - 1);
        bx[static_cast<std::size_t>(b)] += g * r.dx;
        by[static_cast<std::size_t>(b)] += g * r.dy;
        any = true;
      }
    if (!any) return std::nullopt;
    // sliding window of pi/3 (12 bins) starting at every bin, circularly
    float sx = 0.f, sy = 0.f;
    for (int b = 0; b < kOriWindow; ++b) {
      sx += bx[static_cast<std::size_t>(b)];
      sy += by[static_cast<std::size_t>(b)];
    }
    float best = -1.f, ax = 0.f, ay = 0.f;
    for (int b0 = 0; b0 < kOriBins; ++b0) {
      const float len = sx * sx + sy * sy;
      if (len > best) {
        best = len;
        ax = sx;
        ay = sy;
      }
      const auto out = static_cast<std::size_t>(b0), in = static_cast<std::size_t>((b0 + kOriWindow) % kOriBins);
      sx += bx[in] - bx[out];
      sy += by[in] - by[out];
    }
    if (!(best > 0.f)) return std::nullopt;
    return std::atan2(ay, ax);
  }

  [[nodiscard]] detail::IntegralImage integral(const ImageView& image, const detail::surf::Plan& p) const {
    return detail::integral_window(image, p.region, detail::surf::scratch().batch.integral,
                                   p.outside ? detail::border_of(setting.border) : detail::Border::kReflect101);
  }

  /// Scale, Haar sides and the region the box filters read; false when not describable.
  bool plan(const Keypoint& kp, int width, int height, detail::surf::Plan& p) const noexcept {
    using namespace detail::surf;
    if (!kp.usable() || width <= 0 || height <= 0) return false;
    if (!std::isfinite(kp.x) || !std::isfinite(kp.y) || !std::isfinite(kp.angle)) return false;
    if (!(kp.x >= 0.f && kp.y >= 0.f && kp.x <= static_cast<float>(width - 1) &&
          kp.y <= static_cast<float>(height - 1)))
      return false;
    const auto s = scale(kp.radius);
    if (!s) return false;
    p.x = kp.x;
    p.y = kp.y;
    p.s = *s;
    p.size = haar_side(2.f * p.s);
    p.ori_size = haar_side(4.f * p.s);
    // reid's angle runs counter-clockwise on screen, i.e. clockwise in y-down coordinates
    p.angle = -std::fmod(kp.angle, 360.f) * (kPi / 180.f);
    // Reach of the samples from the centre: the rotated 19s x 19s sample square (upright: at
    // the keypoint's angle; oriented: any angle, so the describability of a keypoint does not
    // depend on the pixels), the orientation disc (5s), plus half a Haar box and rounding.
    const float half = 9.5f * p.s;
    float reach =
        setting.upright ? half * (std::fabs(std::cos(p.angle)) + std::fabs(std::sin(p.angle))) : half * 1.41421356f;
    reach += 0.5f * static_cast<float>(p.size);
    if (!setting.upright) reach = std::max(reach, 5.f * p.s + 0.5f * static_cast<float>(p.ori_size));
    reach += 2.f;
    if (!(reach < 4096.f)) return false;  // over the integral image's exact range anyway
    const int e = static_cast<int>(std::ceil(reach));
    const int fx = static_cast<int>(std::floor(kp.x)), fy = static_cast<int>(std::floor(kp.y));
    p.region = {fx - e, fy - e, fx + 1 + e, fy + 1 + e};
    if (p.region.area() > detail::kMaxIntegralArea) return false;
    p.outside = p.region.x0 < 0 || p.region.y0 < 0 || p.region.x1 > width - 1 || p.region.y1 > height - 1;
    if (p.outside && setting.border == WindowBorder::kRefuse) return false;
    return true;
  }
};

}  // namespace reid
