// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// PFH and PFHRGB at the joints (SPS Sec. II-B, Table I): the point feature histogram of Rusu et al.
// over every pair of cloud points within `radius` of a joint, with the values of PCL 1.13's
// pcl::PFHEstimation (PFHSignature125) and pcl::PFHRGBEstimation (PFHRGBSignature250) evaluated at
// the joint with the person's cloud as search surface, given the same cloud, normals and radius.
//
//   PFH:    neighbourhood N of the joint (n points, the joint itself not among them unless it is a
//           cloud point); each unordered pair {i, j} of N adds 100 / (n (n - 1) / 2) to bin
//           f1 + 5 f2 + 25 f3 of its three angle features binned into 5 (detail/pair_features.hpp).
//   PFHRGB: each ordered pair (i, j), i != j, adds the same increment to bin f1 + 5 f2 + 25 f3 of its
//           unswapped angle features (values 0..124) and to 125 + r + 5 g + 25 b of its colour
//           ratios (so each half sums to 200, as in PCL).
//
// A pair without a feature (coincident points, the line along the source normal, a zero source
// normal) is binned as PCL 1.13 bins it: f1 = f2 = f3 = 0 (its estimators ignore the false of
// pcl::computePairFeatures), and in PFHRGB with the colour ratios of the last pair that had a feature
// in the same compute() call, as PCL's stale tuple holds them (that pair depends on the neighbour
// order, by distance: among exactly equal distances PCL's FLANN order and ours may differ).
// Differences from PCL, all on input PCL handles by accident:
//   - a pair with a non-finite normal is skipped here (PCL bins NaN features by converting NaN to int,
//     undefined behaviour; x86 lands them in bin 0), but still counts in the increment's n as in PCL;
//   - a joint with fewer than `min_neighbours` points within `radius` is not described (PCL returns a
//     histogram of zeros, or NaN when no point is near); NaN joints are not described;
//   - PFHRGB needs colours: a cloud without them leaves every joint undescribed.
// Bin values are PCL's to the bit: PCL adds the increment once per pair in float, which drifts (a
// 2000-point neighbourhood's PFH sums to about 100.7, not 100); we count pairs and give the float
// sum of that many increments (detail::repeated_sum, a few steps per binade instead of one per pair).
//
// Normals come from the FrameCloud, estimated only for the points of the joints' neighbourhoods.
// Thread safety: const member functions are safe to call concurrently (each call uses its own
// scratch); the FrameCloud passed in needs exclusive access (normals are cached in it). Mutating the
// setting needs exclusive access.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "reid/core/keypoint.hpp"
#include "reid/descriptors3d/detail/pair_bins_span.hpp"
#include "reid/descriptors3d/detail/pair_features.hpp"
#include "reid/descriptors3d/frame_cloud.hpp"
#include "reid/search/kdtree.hpp"

namespace reid {

/// Settings of Pfh and PfhRgb. A plain value type.
struct PfhSetting {
  float radius = 0.10f;    ///< metres: the joint's neighbourhood (SPS: a fixed metric radius)
  int min_neighbours = 5;  ///< fewer cloud points within radius: the joint is not described
};

namespace detail {

/// The neighbourhood of one joint, gathered for the pair loops: positions and normals (only points
/// with a finite normal) as structure of arrays, their colours, and `total` = every point within the
/// radius (PCL's n of the increment).
struct PfhNeighbourhood {
  PairSoA a;
  std::vector<Eigen::Matrix<std::uint8_t, 3, 1>> c;
  std::size_t total = 0;
  std::vector<std::int32_t> b1, b2, b3;
  std::vector<std::uint8_t> out;

  /// Collects the points within `radius` of `at` (normals estimated as needed); false when fewer
  /// than `min_neighbours` (or 2) points are there.
  bool gather(FrameCloud& frame, const Eigen::Vector3f& at, const PfhSetting& s, bool colours,
              std::vector<search::Neighbour>& nb) {
    a.clear();
    c.clear();
    total = 0;
    if (!at.allFinite() || !(s.radius > 0.f)) return false;
    frame.tree().radius(at, s.radius, nb);
    total = nb.size();
    if (total < static_cast<std::size_t>(std::max(2, s.min_neighbours))) return false;
    const Cloud& cl = frame.cloud();
    for (const auto& x : nb) {
      const Eigen::Vector3f& nr = frame.ensure_normal(x.index);
      if (!nr.allFinite()) continue;
      a.push(to4(cl.points[x.index]), to4(nr));
      if (colours) c.push_back(cl.colours[x.index]);
    }
    b1.resize(a.size());
    b2.resize(a.size());
    b3.resize(a.size());
    out.resize(a.size());
    return true;
  }
  [[nodiscard]] Eigen::Vector4f p4(std::size_t i) const noexcept { return {a.px[i], a.py[i], a.pz[i], 0.f}; }
  [[nodiscard]] Eigen::Vector4f n4(std::size_t i) const noexcept { return {a.nx[i], a.ny[i], a.nz[i], 0.f}; }
  [[nodiscard]] Eigen::Vector3i c3(std::size_t i) const noexcept { return c[i].cast<int>(); }
};

}  // namespace detail

/// PFH at the joints, as pcl::PFHEstimation with 5 subdivisions (PFHSignature125); see the top of
/// this header. A 3D descriptor policy (compute(FrameCloud&, ...)).
/// Thread safety: const member functions are safe to call concurrently; mutation needs exclusive access.
struct Pfh {
  using value_type = float;
  static constexpr int kSubdivisions = 5;  ///< PCL's nr_subdiv (PFHSignature125 holds 5^3 bins)
  static constexpr int dims = kSubdivisions * kSubdivisions * kSubdivisions;
  using Setting = PfhSetting;
  Setting setting;

  /// Describes each keypoint's `point` on frame's cloud (prepare() done); row i at rows + i * dims,
  /// described[i] = 1 when described (0: NaN joint, too few neighbours, or no cloud).
  void compute(FrameCloud& frame, const std::vector<Keypoint>& kps, float* rows, std::uint8_t* described) const {
    std::fill(described, described + kps.size(), std::uint8_t{0});
    if (frame.status() != Status::kOk) return;
    constexpr int S = kSubdivisions;
    std::vector<search::Neighbour> nb;
    detail::PfhNeighbourhood h;
    std::array<std::uint32_t, dims> count{};
    for (std::size_t k = 0; k < kps.size(); ++k) {
      if (!h.gather(frame, kps[k].point, setting, false, nb)) continue;
      count.fill(0);
      // PCL's order: i over the neighbourhood, j < i, pair (i, j) (the order only matters at a tie).
      for (std::size_t i = 0; i < h.a.size(); ++i) {
        detail::pair_bins_span<true>(h.a, i, 0, i, S, h.b1.data(), h.b2.data(), h.b3.data(), h.out.data());
        for (std::size_t j = 0; j < i; ++j) {
          int b[3] = {h.b1[j], h.b2[j], h.b3[j]};
          bool tie = false;
          if (h.out[j] == 0 || (h.out[j] == 2 && !detail::pair_bins(h.p4(i), h.n4(i), h.p4(j), h.n4(j), S, b, tie)))
            b[0] = b[1] = b[2] = detail::zero_bin(S);  // PCL bins a pair without a feature as zeros
          ++count[static_cast<std::size_t>(b[0]) +
                  static_cast<std::size_t>(S) * static_cast<std::size_t>(b[1] + S * b[2])];
        }
      }
      // NOLINTNEXTLINE(bugprone-integer-division): PCL divides by the integer pair count, as here
      const float incr = 100.0f / static_cast<float>(h.total * (h.total - 1) / 2);
      float* row = rows + k * dims;
      for (int d = 0; d < dims; ++d) row[d] = detail::repeated_sum(incr, count[static_cast<std::size_t>(d)]);
      described[k] = 1;
    }
  }
};

/// PFHRGB at the joints, as pcl::PFHRGBEstimation (PFHRGBSignature250: 125 angle bins, then 125
/// colour-ratio bins); see the top of this header. Needs a cloud with colours.
/// Thread safety: const member functions are safe to call concurrently; mutation needs exclusive access.
struct PfhRgb {
  using value_type = float;
  static constexpr int kSubdivisions = 5;  ///< PCL's nr_subdiv
  static constexpr int kHalf = kSubdivisions * kSubdivisions * kSubdivisions;
  static constexpr int dims = 2 * kHalf;
  using Setting = PfhSetting;
  Setting setting;

  /// As Pfh::compute; a cloud without colours describes no joint.
  void compute(FrameCloud& frame, const std::vector<Keypoint>& kps, float* rows, std::uint8_t* described) const {
    std::fill(described, described + kps.size(), std::uint8_t{0});
    if (frame.status() != Status::kOk || !frame.has_colours()) return;
    constexpr int S = kSubdivisions;
    std::vector<search::Neighbour> nb;
    detail::PfhNeighbourhood h;
    std::array<std::uint32_t, dims> count{};
    int last[3] = {detail::cos_bin_rgb(0.f, S), detail::cos_bin_rgb(0.f, S), detail::cos_bin_rgb(0.f, S)};
    for (std::size_t k = 0; k < kps.size(); ++k) {
      if (!h.gather(frame, kps[k].point, setting, true, nb)) continue;
      count.fill(0);
      const std::size_t m = h.a.size();
      for (std::size_t i = 0; i < m; ++i) {
        detail::pair_bins_span<false>(h.a, i, 0, m, S, h.b1.data(), h.b2.data(), h.b3.data(), h.out.data());
        const auto& ci = h.c[i];
        for (std::size_t j = 0; j < m; ++j) {
          if (j == i) continue;
          int b[6] = {h.b1[j], h.b2[j], h.b3[j], 0, 0, 0};
          bool ok = h.out[j] == 1;
          if (h.out[j] == 2) {
            ok = detail::rgb_pair_bins(h.p4(i), h.n4(i), h.c3(i), h.p4(j), h.n4(j), h.c3(j), S, b);
          } else if (ok) {
            const auto& cj = h.c[j];
            for (int ch = 0; ch < 3; ++ch) b[3 + ch] = detail::colour_ratio_bin5(ci[ch], cj[ch]);
          }
          if (ok) {
            std::copy(b + 3, b + 6, last);
          } else {
            // PCL bins zeros and the colour ratios its tuple still holds from the last pair with a
            // feature (in this compute call; zeros at its start).
            b[0] = b[1] = b[2] = detail::zero_bin(S);
            std::copy(last, last + 3, b + 3);
          }
          ++count[static_cast<std::size_t>(b[0]) +
                  static_cast<std::size_t>(S) * static_cast<std::size_t>(b[1] + S * b[2])];
          ++count[static_cast<std::size_t>(kHalf + b[3]) +
                  static_cast<std::size_t>(S) * static_cast<std::size_t>(b[4] + S * b[5])];
        }
      }
      // NOLINTNEXTLINE(bugprone-integer-division): PCL divides by the integer pair count, as here
      const float incr = 100.0f / static_cast<float>(h.total * (h.total - 1) / 2);
      float* row = rows + k * dims;
      for (int d = 0; d < dims; ++d) row[d] = detail::repeated_sum(incr, count[static_cast<std::size_t>(d)]);
      described[k] = 1;
    }
  }
};

}  // namespace reid
