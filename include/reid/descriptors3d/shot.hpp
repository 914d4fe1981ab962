// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// SHOT and SHOTRGB at the joints (SPS Sec. II-B, Table I): the Signature of Histograms of
// OrienTations (Tombari, Salti, Di Stefano, ECCV 2010) and its colour variant (ICIP 2011), with the
// values of PCL 1.13's pcl::SHOTEstimation (SHOT352) and pcl::SHOTColorEstimation (SHOT1344) given
// the same cloud, normals and radius, computed only at the keypoints.
//
// At a keypoint c (the joint in the depth frame) with the cloud points p_k within R:
//   1. the local reference frame of detail/shot_lrf.hpp (its own radius, R by default);
//   2. a spherical grid of 32 volumes in that frame: 8 azimuth sectors x 2 elevations (z > 0 or not)
//      x 2 radial shells (|p_k - c| > R/2 or not);
//   3. per volume an 11-entry histogram of cos(n_k . z) over 10 bins (SHOT) and, for SHOTRGB, a
//      31-entry histogram over 30 bins of the CIELab L1 colour difference to the keypoint
//      ((|dL| + (|da| + |db|)/2) / 3 on L/100, a/120, b/120), after the shape part;
//   4. quadrilinear interpolation (histogram bin, radial shell, elevation, azimuth), each
//      neighbour spread over the neighbouring bins and volumes by its distance to their centres;
//   5. L2 normalisation of the whole row.
// Row layout and arithmetic follow PCL's (double interpolation weights, float histogram), so rows
// equal PCL's to float rounding (tests/test_shot.cpp measures it).
//
// Outcomes at a keypoint (`described` 0, row contents unspecified): the keypoint is not finite; fewer than
// max(5, min_neighbours) points within R (PCL: NaN row under 5); fewer than 5 points other than the
// keypoint itself within the LRF radius, or a degenerate frame (PCL: NaN frame, NaN row); every
// neighbour's normal NaN (NaN points, too few points for a normal, given NaN or zero normals: PCL
// leaves such neighbours out, and its row is 0/0); ShotRgb on a cloud without colours. Neighbours
// with a NaN normal are left out of the histogram, as in PCL; NaN points are never neighbours.
// The keypoint's own colour (SHOTRGB's reference) is that of its nearest cloud point (a joint is
// not a cloud point; ties: the lower index). Normals are estimated by the FrameCloud only for the
// neighbourhoods described (given normals are used as they are).
//
// Known difference from PCL: PCL's CIELab look-up reads one past its table for the brightest colours
// (an RGB whose XYZ Y, X/Xn or Z/Zn reaches 1, such as pure white); we clamp to the table's last entry.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "reid/core/cloud.hpp"
#include "reid/core/keypoint.hpp"
#include "reid/descriptors3d/detail/shot_lrf.hpp"
#include "reid/descriptors3d/frame_cloud.hpp"
#include "reid/search/kdtree.hpp"

namespace reid {

/// Settings of Shot and ShotRgb. A plain value type.
struct ShotSetting {
  float radius = 0.10f;    ///< R, metres: the support of the descriptor (SPS: 10 cm)
  float lrf_radius = 0.f;  ///< metres: the local reference frame's support; <= 0: R (PCL's default)
  int min_neighbours = 5;  ///< fewer points within R: the keypoint is not described (PCL's 5; lower means 5)
};

namespace detail {

/// CIELab (L/100, a/120, b/120) of an 8-bit sRGB colour, as pcl::SHOTColorEstimation::RGB2CIELAB
/// (look-up tables of PCL's pcl/common/colors.h, D65 white), clamped to the table's range.
class ShotLab {
 public:
  [[nodiscard]] static const ShotLab& instance() {
    static const ShotLab lab;
    return lab;
  }
  /// Writes the normalised L, a, b of (r, g, b).
  void convert(std::uint8_t r, std::uint8_t g, std::uint8_t b, float& L, float& A, float& B) const noexcept {
    const float fr = srgb_[r], fg = srgb_[g], fb = srgb_[b];
    const float x = fr * 0.412453f + fg * 0.357580f + fb * 0.180423f;
    const float y = fr * 0.212671f + fg * 0.715160f + fb * 0.072169f;
    const float z = fr * 0.019334f + fg * 0.119193f + fb * 0.950227f;
    const float vx = f_[index(x / 0.95047f)], vy = f_[index(y)], vz = f_[index(z / 1.08883f)];
    L = std::min(116.0f * vy - 16.0f, 100.0f) / 100.0f;
    A = std::clamp(500.0f * (vx - vy), -120.0f, 120.0f) / 120.0f;
    B = std::clamp(200.0f * (vy - vz), -120.0f, 120.0f) / 120.0f;
  }

 private:
  static constexpr int kSteps = 4000;
  ShotLab() {
    for (std::size_t i = 0; i < srgb_.size(); ++i) {
      const float f = static_cast<float>(i) / 255.f;
      srgb_[i] = f > 0.04045 ? std::pow((f + 0.055f) / 1.055f, 2.4f) : f / 12.92f;
    }
    for (std::size_t i = 0; i < f_.size(); ++i) {
      const float f = static_cast<float>(i) / static_cast<float>(kSteps);
      f_[i] = f > 0.008856f ? std::pow(f, 1.f / 3.f) : 7.87f * f + 16.f / 116.f;
    }
  }
  static std::size_t index(float v) noexcept {
    const int i = static_cast<int>(v * static_cast<float>(kSteps));
    return static_cast<std::size_t>(std::clamp(i, 0, kSteps - 1));
  }
  std::array<float, 256> srgb_{};
  std::array<float, kSteps> f_{};
};

/// Per-thread scratch of the SHOT computation (reused across calls: steady state allocates nothing).
struct ShotScratch {
  std::vector<search::Neighbour> nbrs, lrf_nbrs;
  std::vector<Eigen::Vector3d> lrf;
};

/// a . b summed as Eigen's SSE reduction of a 4-float packet with a zero fourth lane sums it in PCL
/// ((a0 b0 + a2 b2) + a1 b1), so that the frame coordinates round as PCL's do.
inline float shot_dot(const Eigen::Vector3f& a, const Eigen::Vector3f& b) noexcept {
  return (a[0] * b[0] + a[2] * b[2]) + a[1] * b[1];
}

/// SHOT (kColour false: 352 values) or SHOTRGB (true: 1344) of `frame` at `c` into `row`.
/// False when the keypoint is not described (see the top of shot.hpp).
template <bool kColour>
bool shot_at(FrameCloud& frame, const Eigen::Vector3f& c, const ShotSetting& s, float* row, ShotScratch& sc) {
  constexpr int kShapeBins = 10, kColourBins = 30, kVolumes = 32;
  constexpr int kShapeLength = kVolumes * (kShapeBins + 1);
  constexpr int kLength = kColour ? kShapeLength + kVolumes * (kColourBins + 1) : kShapeLength;
  constexpr double kRad45 = 0.78539816339744830961566084581988, kRad90 = 1.5707963267948966192313216916398;
  constexpr double kRad135 = 2.3561944901923449288469825374596, kRadPi78 = 2.7488935718910690836548129603691;
  if (!c.allFinite() || !(s.radius > 0.f) || !std::isfinite(s.radius)) return false;
  if constexpr (kColour) {
    if (!frame.has_colours()) return false;
  }
  const search::KdTree& tree = frame.tree();
  tree.radius(c, s.radius, sc.nbrs);
  if (sc.nbrs.size() < static_cast<std::size_t>(std::max(kShotLrfMinNeighbours, s.min_neighbours))) return false;
  const bool own_lrf = s.lrf_radius > 0.f && s.lrf_radius != s.radius;
  if (own_lrf) tree.radius(c, s.lrf_radius, sc.lrf_nbrs);
  const double lrf_radius = static_cast<double>(own_lrf ? s.lrf_radius : s.radius);
  Eigen::Matrix3f rf;
  if (!shot_lrf(frame.cloud().points, c, own_lrf ? sc.lrf_nbrs : sc.nbrs, lrf_radius, rf, sc.lrf)) return false;
  frame.ensure_normals(sc.nbrs);
  const Cloud& cloud = frame.cloud();
  const Eigen::Vector3f fx = rf.row(0).transpose(), fy = rf.row(1).transpose(), fz = rf.row(2).transpose();

  float ref_l = 0.f, ref_a = 0.f, ref_b = 0.f;
  const ShotLab& lab = ShotLab::instance();
  if constexpr (kColour) {
    const PointColour& rc = cloud.colours[sc.nbrs.front().index];  // the nearest point's colour
    lab.convert(rc[0], rc[1], rc[2], ref_l, ref_a, ref_b);
  }

  const double radius = static_cast<double>(s.radius);
  const double r12 = radius / 2, r14 = radius / 4, r34 = (radius * 3) / 4;
  std::fill(row, row + kLength, 0.f);
  // Adds w at bin `bin` of volume `vol` in the shape histogram and, for SHOTRGB, w at bin `cbin` of
  // the colour histogram: every interpolation step below votes in both with the same weight.
  auto vote = [&](int vol, int bin, int cbin, double w) {
    row[vol * (kShapeBins + 1) + bin] += static_cast<float>(w);
    if constexpr (kColour) row[kShapeLength + vol * (kColourBins + 1) + cbin] += static_cast<float>(w);
  };

  for (const auto& nb : sc.nbrs) {
    const Eigen::Vector3f& n = cloud.normals[nb.index];
    if (!n.allFinite()) continue;  // PCL: NaN bin distance, left out
    const double distance = std::sqrt(static_cast<double>(nb.squared_distance));
    if (std::abs(distance) < 1e-15) continue;
    const double cosine = std::clamp(static_cast<double>(shot_dot(n, fz)), -1.0, 1.0);
    double bin_shape = ((1.0 + cosine) * kShapeBins) / 2;
    double bin_colour = 0.0;
    if constexpr (kColour) {
      const PointColour& pc = cloud.colours[nb.index];
      float l, a, b;
      lab.convert(pc[0], pc[1], pc[2], l, a, b);
      const double d = (std::fabs(ref_l - l) + ((std::fabs(ref_a - a) + std::fabs(ref_b - b)) / 2)) / 3;
      bin_colour = std::clamp(d, 0.0, 1.0) * kColourBins;
    }

    const Eigen::Vector3f delta = cloud.points[nb.index] - c;
    double x = static_cast<double>(shot_dot(delta, fx));
    double y = static_cast<double>(shot_dot(delta, fy));
    double z = static_cast<double>(shot_dot(delta, fz));
    if (std::abs(y) < 1e-30) y = 0;
    if (std::abs(x) < 1e-30) x = 0;
    if (std::abs(z) < 1e-30) z = 0;

    // The volume: azimuth sector (bits 3 and 4 pick the quadrant, +4 the half of it), elevation (+1),
    // radial shell (+2); PCL's numbering.
    const int bit4 = ((y > 0) || ((y == 0.0) && (x < 0))) ? 1 : 0;
    const int bit3 = ((x > 0) || ((x == 0.0) && (y > 0))) ? 1 - bit4 : bit4;
    int vol = ((bit4 << 3) + (bit3 << 2)) << 1;
    if ((x * y > 0) || (x == 0.0))
      vol += (std::abs(x) >= std::abs(y)) ? 0 : 4;
    else
      vol += (std::abs(x) > std::abs(y)) ? 4 : 0;
    vol += z > 0 ? 1 : 0;
    vol += (distance > r12) ? 2 : 0;

    // Interpolation on the histogram bin (the neighbouring bin, cyclically over the first 10).
    const int step_shape = static_cast<int>(std::floor(bin_shape + 0.5));
    bin_shape -= step_shape;
    double weight = 1 - std::abs(bin_shape);
    row[vol * (kShapeBins + 1) +
        (bin_shape > 0 ? (step_shape + 1) % kShapeBins : (step_shape - 1 + kShapeBins) % kShapeBins)] +=
        static_cast<float>(std::abs(bin_shape));
    int step_colour = 0;
    double weight_colour = 0.0;
    if constexpr (kColour) {
      step_colour = static_cast<int>(std::floor(bin_colour + 0.5));
      bin_colour -= step_colour;
      weight_colour = 1 - std::abs(bin_colour);
      row[kShapeLength + vol * (kColourBins + 1) +
          (bin_colour > 0 ? (step_colour + 1) % kColourBins : (step_colour - 1 + kColourBins) % kColourBins)] +=
          static_cast<float>(std::abs(bin_colour));
    }
    // What the shell, elevation and azimuth steps add to the own volume's weight, in PCL's order.
    auto extra = [&](double t) {
      weight += t;
      weight_colour += t;
    };

    // Interpolation on the distance (the neighbouring shell).
    if (distance > r12) {
      const double rd = (distance - r34) / r12;
      if (distance > r34) {
        extra(1 - rd);
      } else {
        extra(1 + rd);
        vote(vol - 2, step_shape, step_colour, -rd);
      }
    } else {
      const double rd = (distance - r14) / r12;
      if (distance < r14) {
        extra(1 + rd);
      } else {
        extra(1 - rd);
        vote(vol + 2, step_shape, step_colour, rd);
      }
    }

    // Interpolation on the elevation (the neighbouring volume above or below).
    const double inclination = std::acos(std::clamp(z / distance, -1.0, 1.0));
    if (inclination > kRad90 || (std::abs(inclination - kRad90) < 1e-30 && z <= 0)) {
      const double id = (inclination - kRad135) / kRad90;
      if (inclination > kRad135) {
        extra(1 - id);
      } else {
        extra(1 + id);
        vote(vol + 1, step_shape, step_colour, -id);
      }
    } else {
      const double id = (inclination - kRad45) / kRad90;
      if (inclination < kRad45) {
        extra(1 + id);
      } else {
        extra(1 - id);
        vote(vol - 1, step_shape, step_colour, id);
      }
    }

    // Interpolation on the azimuth (the neighbouring sector).
    if (y != 0.0 || x != 0.0) {
      const double azimuth = std::atan2(y, x);
      const int sel = vol >> 2;
      const double ad = std::clamp((azimuth - (-kRadPi78 + kRad45 * sel)) / kRad45, -0.5, 0.5);
      if (ad > 0) {
        extra(1 - ad);
        vote((vol + 4) % kVolumes, step_shape, step_colour, ad);
      } else {
        extra(1 + ad);
        vote((vol - 4 + kVolumes) % kVolumes, step_shape, step_colour, -ad);
      }
    }

    row[vol * (kShapeBins + 1) + step_shape] += static_cast<float>(weight);
    if constexpr (kColour)
      row[kShapeLength + vol * (kColourBins + 1) + step_colour] += static_cast<float>(weight_colour);
  }

  // L2 normalisation (PCL: float squares summed in double).
  double norm = 0;
  for (int j = 0; j < kLength; ++j) norm += row[j] * row[j];
  norm = std::sqrt(norm);
  if (!(norm > 0.0) || !std::isfinite(norm)) return false;  // PCL: 0/0, a NaN row
  const auto inv = static_cast<float>(norm);
  for (int j = 0; j < kLength; ++j) row[j] /= inv;
  return true;
}

/// The batch call both policies share: one row per keypoint, scratch per thread.
template <bool kColour>
void shot_compute(FrameCloud& frame, const std::vector<Keypoint>& kps, float* rows, std::uint8_t* described,
                  const ShotSetting& s) {
  constexpr std::size_t kDims = kColour ? 1344 : 352;
  thread_local ShotScratch scratch;
  const bool ready = frame.status() == Status::kOk;
  for (std::size_t i = 0; i < kps.size(); ++i)
    described[i] = ready && shot_at<kColour>(frame, kps[i].point, s, rows + i * kDims, scratch) ? 1 : 0;
}

}  // namespace detail

/// SHOT (352 values: 32 volumes x 11 cosine bins) at each keypoint's 3D point, equal to
/// pcl::SHOTEstimation<..., pcl::SHOT352> given the same cloud, normals and radius (see the top of
/// this header for what is not described). A 3D descriptor policy of SpsPipeline.
/// Thread safety: compute is const and safe to call concurrently (each call on its own FrameCloud;
/// scratch is per thread); changing `setting` needs exclusive access.
struct Shot {
  using value_type = float;
  static constexpr int dims = 352;
  using Setting = ShotSetting;
  Setting setting;

  /// Row i of `rows` (dims floats) and described[i] for kps[i], evaluated at kps[i].point.
  void compute(FrameCloud& frame, const std::vector<Keypoint>& kps, float* rows, std::uint8_t* described) const {
    detail::shot_compute<false>(frame, kps, rows, described, setting);
  }
};

/// SHOTRGB (1344 values: SHOT's 352, then 32 volumes x 31 CIELab colour-difference bins) at each
/// keypoint's 3D point, equal to pcl::SHOTColorEstimation<..., pcl::SHOT1344> given the same cloud,
/// colours, normals and radius. A cloud without colours describes no keypoint. A 3D descriptor
/// policy of SpsPipeline.
/// Thread safety: compute is const and safe to call concurrently (each call on its own FrameCloud;
/// scratch is per thread); changing `setting` needs exclusive access.
struct ShotRgb {
  using value_type = float;
  static constexpr int dims = 1344;
  using Setting = ShotSetting;
  Setting setting;

  /// Row i of `rows` (dims floats) and described[i] for kps[i], evaluated at kps[i].point.
  void compute(FrameCloud& frame, const std::vector<Keypoint>& kps, float* rows, std::uint8_t* described) const {
    detail::shot_compute<true>(frame, kps, rows, described, setting);
  }
};

}  // namespace reid
