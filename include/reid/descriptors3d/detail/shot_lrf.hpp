// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The local reference frame of SHOT (Tombari et al., ECCV 2010, Sec. 4), as
// pcl::SHOTLocalReferenceFrameEstimation (PCL 1.13) computes it, so that our SHOT equals PCL's:
//   - the covariance of the neighbours p_k within the LRF radius R of the centre c, each weighted by
//     (R - |p_k - c|) and normalised by the sum of the weights (points equal to c are left out);
//   - x = eigenvector of the largest eigenvalue, z = of the smallest, y = z x x;
//   - sign disambiguation: x (and z) point where most of the vectors p_k - c point (dot >= 0); on a
//     tie, the five neighbours around the median of the distance-sorted list decide (dot > 0, a
//     majority of 3 keeps the sign).
// Fewer than 5 neighbours (after leaving out points equal to c) or a non-finite eigenvalue: no frame.
// Arithmetic follows PCL's (float differences, double covariance, Eigen's iterative solver) so the
// eigenvectors, and hence the signs, are the same given the same neighbours in the same order.
//
// Thread safety: free functions; safe to call concurrently with distinct scratch vectors.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "reid/search/kdtree.hpp"

namespace reid::detail {

/// Fewest neighbours (other than the centre itself) SHOT's local reference frame needs (PCL's rule).
inline constexpr int kShotLrfMinNeighbours = 5;

/// The SHOT local reference frame at `centre` from `nbrs` (indices into `points` with their squared
/// distances to the centre, nearest first, all within `radius`). Writes the axes as the rows of `rf`
/// (x, y, z) and returns true; false (rf NaN) with too few neighbours or a degenerate covariance.
/// `scratch` holds the difference vectors (reused; grows only when it must).
inline bool shot_lrf(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& centre,
                     const std::vector<search::Neighbour>& nbrs, double radius, Eigen::Matrix3f& rf,
                     std::vector<Eigen::Vector3d>& scratch) {
  scratch.clear();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double sum = 0.0;
  for (const auto& nb : nbrs) {
    const Eigen::Vector3f& p = points[nb.index];
    if (p == centre) continue;
    const Eigen::Vector3d v = (p - centre).cast<double>();
    const double w = radius - std::sqrt(static_cast<double>(nb.squared_distance));
    cov += w * (v * v.transpose());
    sum += w;
    scratch.push_back(v);
  }
  const int n = static_cast<int>(scratch.size());
  if (n < kShotLrfMinNeighbours) {
    rf.setConstant(std::numeric_limits<float>::quiet_NaN());
    return false;
  }
  cov /= sum;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  const Eigen::Vector3d& ev = solver.eigenvalues();
  if (!std::isfinite(ev[0]) || !std::isfinite(ev[1]) || !std::isfinite(ev[2])) {
    rf.setConstant(std::numeric_limits<float>::quiet_NaN());
    return false;
  }
  Eigen::Vector3d x = solver.eigenvectors().col(2);
  Eigen::Vector3d z = solver.eigenvectors().col(0);
  // Sequential dot products, as PCL's (a row of a column-major matrix is not vectorised).
  auto dot = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  auto disambiguate = [&](Eigen::Vector3d& axis) {
    int plus = 0;
    for (const auto& v : scratch)
      if (dot(v, axis) >= 0) ++plus;
    plus = 2 * plus - n;
    if (plus == 0) {  // a tie: the five neighbours around the median vote (strictly positive dot)
      constexpr int kVoters = 5;
      const int median = n / 2;
      for (int i = -kVoters / 2; i <= kVoters / 2; ++i)
        if (dot(scratch[static_cast<std::size_t>(median - i)], axis) > 0) ++plus;
      if (plus < kVoters / 2 + 1) axis = -axis;
    } else if (plus < 0) {
      axis = -axis;
    }
  };
  disambiguate(x);
  disambiguate(z);
  rf.row(0) = x.cast<float>().transpose();
  rf.row(2) = z.cast<float>().transpose();
  rf.row(1) = rf.row(2).cross(rf.row(0));
  return true;
}

}  // namespace reid::detail
