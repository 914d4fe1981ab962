// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// FREAK descriptor (Fast Retina Keypoint; Alahi, Ortiz, Vandergheynst, CVPR 2012) at given
// keypoints, core only, on local patches.
//
// The retina pattern (detail/freak_pattern.hpp: 43 overlapping receptive fields, 7 rings of 6 and
// the centre) is scaled so that its outer fields reach pattern_radius_factor * r, r the keypoint's
// radius (SPS Eq. 1). Each field's smoothed intensity (Sec. 4.1, Gaussian of its sigma) is
// approximated, as in the authors' reference code, by the mean over the square of half-width sigma
// around the field's centre, from an integral image of the keypoint's window only; fields whose
// square is below one pixel (sigma < 0.5 px) are read by bilinear interpolation. Row bit n
// (byte n / 8, bit n % 8) is I(P_i) >= I(P_j) for the n-th published pair (i, j) (Sec. 4.2, Eq. 2).
// (The authors' SSE code stores the same 512 tests in a permuted bit order; Hamming distances do
// not depend on a fixed permutation.)
//
// Orientation (Sec. 4.4, Eq. 9): on the upright pattern,
//   O = (1/M) sum over the 45 orientation pairs (I(P_r1) - I(P_r2)) (P_r1 - P_r2) / |P_r1 - P_r2|,
// angle = atan2(O_y, O_x), and the pattern is turned by it (continuously, not on the reference's 256
// steps). So the rows are rotation invariant without a given angle. Settings: that estimate
// (default), the keypoint's own angle, or upright (angle 0).
//
// Allocations: the window's integral image is per thread, grown and never shrunk.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "reid/core/image_view.hpp"
#include "reid/core/keypoint.hpp"
#include "reid/descriptors/detail/freak_pattern.hpp"
#include "reid/descriptors/detail/guarded_compute.hpp"
#include "reid/descriptors/window_border.hpp"

namespace reid {

/// Where reid::Freak takes a keypoint's orientation from.
enum class FreakOrientation : std::uint8_t {
  kEstimated,  ///< from the 45 long-distance pairs (the paper's; rotation invariant)
  kKeypoint,   ///< Keypoint.angle (counter-clockwise degrees, e.g. the limb direction)
  kUpright,    ///< none: the pattern is never turned
};

/// FREAK descriptor policy: 512-bit rows (64 bytes, Hamming distance), one per keypoint.
///
/// A keypoint is described (ok = 1) when it is usable, its position, radius and angle are finite,
/// its pattern radius R = pattern_radius_factor * radius is at least min_pattern_radius_px and its
/// window (the square of half-width R + 2 around it, at most kMaxWindow pixels wide) lies inside
/// the image. With `border` other than kRefuse, a keypoint whose centre is in the image but whose
/// window is not is described from the image extended by that border model. Otherwise the row is
/// zero and ok = 0. Grey or colour images of any PixelFormat; the call never throws, prints,
/// aborts or reads outside the image.
///
/// Thread safety: const member functions are safe to call concurrently (buffers are per thread);
/// changing `setting` needs exclusive access.
class Freak {
 public:
  using value_type = std::uint8_t;
  static constexpr int dims = 64;
  static constexpr std::string_view kName = "freak";
  /// Widest window a keypoint may need (pixels); larger patterns are not described.
  static constexpr int kMaxWindow = 4000;

  struct Setting {
    /// Radius of the pattern (outer fields' outer edge) in units of the keypoint radius: 1
    /// describes the neighbourhood of radius r of SPS Eq. 1.
    float pattern_radius_factor = 1.f;
    /// Smallest pattern radius described (pixels): below it the 43 fields cover only a few pixels.
    float min_pattern_radius_px = 3.f;
    FreakOrientation orientation = FreakOrientation::kEstimated;  ///< see FreakOrientation
    WindowBorder border = WindowBorder::kRefuse;                  ///< windows leaving the image
  };
  Setting setting;

  Freak() = default;
  explicit Freak(Setting s) : setting(s) {}

  /// Pattern radius R (pixels) of a keypoint of radius r; 0 when not finite and positive.
  [[nodiscard]] float pattern_radius(float radius) const noexcept {
    const float R = setting.pattern_radius_factor * radius;
    return std::isfinite(R) && R > 0.f ? R : 0.f;
  }

  /// Rows of all keypoints: row i at rows + 64 i, ok[i] = 1 when described (else a zero row).
  /// Null pointers or no keypoints: nothing is written.
  void compute(const ImageView& image, const std::vector<Keypoint>& kps, std::uint8_t* rows,
               std::uint8_t* ok) const noexcept {
    compute(image, kps.data(), kps.size(), rows, ok);
  }

  /// Row of one keypoint; false (row zeroed) when it cannot be described.
  bool operator()(const ImageView& image, const Keypoint& kp, std::uint8_t* row) const noexcept {
    std::uint8_t ok = 0;
    compute(image, &kp, 1, row, &ok);
    return ok != 0;
  }

  /// Pointer form of compute (count keypoints at kps).
  void compute(const ImageView& image, const Keypoint* kps, std::size_t count, std::uint8_t* rows,
               std::uint8_t* ok) const noexcept {
    detail::guarded_compute(image, kps, count, rows, ok, static_cast<std::size_t>(dims), true, [&] {
      detail::freak::LocalIntegral& ii = integral();
      for (std::size_t i = 0; i < count; ++i)
        ok[i] = describe(image, kps[i], ii, rows + i * static_cast<std::size_t>(dims)) ? 1 : 0;
    });
  }

  /// Orientation estimate of Eq. 9 (radians, image coordinates: x right, y down, positive
  /// towards +y) from the 43 upright field intensities.
  [[nodiscard]] static double estimated_angle(const float* intensity, const detail::freak::Field* unit) noexcept {
    double ox = 0.0, oy = 0.0;
    for (const detail::freak::Pair& p : detail::freak::orientation_pairs()) {
      const double dx = unit[p.i].x - unit[p.j].x, dy = unit[p.i].y - unit[p.j].y;
      const double norm = std::sqrt(dx * dx + dy * dy);
      const double d = static_cast<double>(intensity[p.i]) - static_cast<double>(intensity[p.j]);
      ox += d * dx / norm;
      oy += d * dy / norm;
    }
    return ox == 0.0 && oy == 0.0 ? 0.0 : std::atan2(oy, ox);
  }

  /// Mean grey value of the field at (px, py) with sigma `sg` (pixels) from the table (see the
  /// file comment); the field's square must be inside the table.
  [[nodiscard]] static float field_intensity(const detail::freak::LocalIntegral& ii, double px, double py,
                                             double sg) noexcept {
    if (sg < 0.5) {
      const double fx = std::floor(px), fy = std::floor(py);
      const int x = static_cast<int>(fx), y = static_cast<int>(fy);
      const double ax = px - fx, ay = py - fy;
      const double v = (1 - ax) * (1 - ay) * ii.pixel(x, y) + ax * (1 - ay) * ii.pixel(x + 1, y) +
                       (1 - ax) * ay * ii.pixel(x, y + 1) + ax * ay * ii.pixel(x + 1, y + 1);
      return static_cast<float>(v);
    }
    const int xa = static_cast<int>(std::lround(px - sg)), xb = static_cast<int>(std::lround(px + sg));
    const int ya = static_cast<int>(std::lround(py - sg)), yb = static_cast<int>(std::lround(py + sg));
    const double area = static_cast<double>(xb - xa + 1) * static_cast<double>(yb - ya + 1);
    return static_cast<float>(static_cast<double>(ii.box(xa, ya, xb, yb)) / area);
  }

 private:
  static detail::freak::LocalIntegral& integral() {
    thread_local detail::freak::LocalIntegral ii;
    return ii;
  }

  bool describe(const ImageView& image, const Keypoint& k, detail::freak::LocalIntegral& ii, std::uint8_t* row) const {
    using namespace detail::freak;
    if (!k.usable() || !std::isfinite(k.x) || !std::isfinite(k.y) || !std::isfinite(k.radius) ||
        !std::isfinite(k.angle) || !(k.radius > 0.f))
      return false;
    const float R = pattern_radius(k.radius);
    if (!(R >= setting.min_pattern_radius_px) || !(2.f * R + 6.f <= static_cast<float>(kMaxWindow))) return false;
    // Window: the square of half-width R + 2 around the centre (each field's square reaches R
    // and rounding one more pixel; bilinear reads one to the right and below).
    const double cx = k.x, cy = k.y;
    if (!(std::fabs(cx) < 1e8 && std::fabs(cy) < 1e8)) return false;  // far outside any image (and int-safe)
    const int x0 = static_cast<int>(std::floor(cx - R)) - 2, y0 = static_cast<int>(std::floor(cy - R)) - 2;
    const int x1 = static_cast<int>(std::ceil(cx + R)) + 2, y1 = static_cast<int>(std::ceil(cy + R)) + 2;
    const bool inside = x0 >= 0 && y0 >= 0 && x1 < image.width && y1 < image.height;
    if (!inside) {
      if (setting.border == WindowBorder::kRefuse) return false;
      if (!(cx >= 0.0 && cy >= 0.0 && cx <= image.width - 1 && cy <= image.height - 1)) return false;
    }
    ii.build(image, x0, y0, x1 - x0 + 1, y1 - y0 + 1,
             inside ? detail::Border::kReflect101 : detail::border_of(setting.border));
    const std::array<Field, kPoints>& unit = unit_pattern();
    float intensity[kPoints];
    auto sample = [&](double angle) {
      const double c = std::cos(angle), s = std::sin(angle);
      for (int i = 0; i < kPoints; ++i) {
        const Field& f = unit[static_cast<std::size_t>(i)];
        const double px = cx + R * (c * f.x - s * f.y), py = cy + R * (s * f.x + c * f.y);
        intensity[i] = field_intensity(ii, px, py, R * f.sigma);
      }
    };
    double angle = 0.0;
    switch (setting.orientation) {
      case FreakOrientation::kUpright:
        break;
      case FreakOrientation::kKeypoint:
        // counter-clockwise on screen is negative in image coordinates (y down)
        angle = -static_cast<double>(k.angle) * (3.14159265358979323846 / 180.0);
        break;
      case FreakOrientation::kEstimated:
        sample(0.0);
        angle = estimated_angle(intensity, unit.data());
        break;
    }
    sample(angle);
    const std::array<Pair, kPairs>& pairs = selected_pairs();
    for (int n = 0; n < kPairs; ++n) {
      const Pair p = pairs[static_cast<std::size_t>(n)];
      if (intensity[p.i] >= intensity[p.j]) row[n / 8] = static_cast<std::uint8_t>(row[n / 8] | (1u << (n % 8)));
    }
    return true;
  }
};

}  // namespace reid
