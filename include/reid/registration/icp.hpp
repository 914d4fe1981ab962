// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Point-to-point ICP (Besl & McKay; PCM Sec. IV refines the rough alignment with it, Sec. VI registers
// each body part to the model so far). Each iteration pairs every finite source point, moved by the
// current transform, with its nearest target point within `max_correspondence_distance` (kd-tree built
// once in IcpTarget), then solves the rigid step that best aligns the pairs in the least-squares sense
// in closed form (Kabsch/Umeyama without scale: SVD of the 3x3 cross-covariance, reflection excluded).
//
// It stops when converged: the step moves less than `translation_epsilon` and turns less than
// `rotation_epsilon`, or the mean squared pair distance changes by less than `relative_mse_epsilon` of
// itself. After `max_iterations` without that the result SAYS so (converged = false, Status::kNotConverged),
// with the transform reached; fewer than `min_correspondences` pairs gives kTooFewPoints, an empty source
// kEmptyCloud. It never returns a transform it did not compute (non-finite steps are refused).
//
// The source is used as given: downsample it first (pcm/voxel_grid.hpp) to bound the cost.
//
//   const reid::registration::IcpTarget model(model_cloud.points);          // once
//   const auto r = reid::registration::icp(probe.points, model, initial);   // per probe
//   if (r.converged) use(r.transform);                                        // T_target_source

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/search/kdtree.hpp"

namespace reid::registration {

namespace detail {
inline constexpr std::uint32_t kNoPair = 0xFFFFFFFFu;
}  // namespace detail

/// Settings of icp(). A flat value type with the defaults used by PCM.
struct IcpSetting {
  int max_iterations = 30;                    ///< iterations at most (>= 1)
  float max_correspondence_distance = 0.05f;  ///< metres; farther pairs are ignored
  float translation_epsilon = 1e-4f;          ///< metres: a smaller step (and rotation) has converged
  float rotation_epsilon = 1e-4f;             ///< radians
  float relative_mse_epsilon = 1e-5f;         ///< |mse change| <= this * mse has converged too
  std::size_t min_correspondences = 10;       ///< fewer pairs: kTooFewPoints (>= 3 is needed for a rotation)
};

/// What icp() found.
/// Thread safety: a plain value type.
struct IcpResult {
  Eigen::Isometry3f transform = Eigen::Isometry3f::Identity();     ///< T_target_source reached
  float fitness = std::numeric_limits<float>::infinity();          ///< mean squared pair distance (m^2), last iteration
  float initial_fitness = std::numeric_limits<float>::infinity();  ///< the same at `initial` (first iteration)
  int iterations = 0;                                              ///< iterations run
  bool converged = false;                                          ///< a convergence criterion was met
  std::size_t correspondences = 0;                                 ///< pairs in the last iteration
  Status status = Status::kNotConverged;                           ///< kOk when converged
};

/// The target of ICP: its points and the kd-tree over them, built once (a model at enrolment).
/// Thread safety: immutable after construction; const members are safe to call concurrently.
class IcpTarget {
 public:
  IcpTarget() = default;
  /// Takes the target points (non-finite ones are ignored by the search).
  explicit IcpTarget(std::vector<Eigen::Vector3f> points, search::KdTree::Setting setting = {})
      : points_(std::move(points)), tree_(points_, setting) {}

  [[nodiscard]] const std::vector<Eigen::Vector3f>& points() const noexcept { return points_; }
  [[nodiscard]] const search::KdTree& tree() const noexcept { return tree_; }
  [[nodiscard]] bool empty() const noexcept { return tree_.empty(); }

 private:
  std::vector<Eigen::Vector3f> points_;
  search::KdTree tree_;
};

/// The rigid transform T minimising sum |T * src_i - dst_i|^2 from the sums of the pairs (closed form,
/// see the top). `n` pairs, `sum_src`/`sum_dst` the sums of the points, `cross` = sum src_i dst_i^T.
/// Returns false when the pairs do not determine a finite transform.
[[nodiscard]] inline bool rigid_from_sums(double n, const Eigen::Vector3d& sum_src, const Eigen::Vector3d& sum_dst,
                                          const Eigen::Matrix3d& cross, Eigen::Isometry3f& out) {
  if (!(n > 0.0)) return false;
  const Eigen::Vector3d cs = sum_src / n, cd = sum_dst / n;
  const Eigen::Matrix3d h = cross - n * cs * cd.transpose();  // sum (src - cs)(dst - cd)^T
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0) d(2, 2) = -1.0;  // no reflection
  const Eigen::Matrix3d r = svd.matrixV() * d * svd.matrixU().transpose();
  const Eigen::Vector3d t = cd - r * cs;
  if (!r.allFinite() || !t.allFinite()) return false;
  out = Eigen::Isometry3f::Identity();
  out.linear() = r.cast<float>();
  out.translation() = t.cast<float>();
  return true;
}

/// Scratch memory of icp() (each source point's previous pair), reused across calls so that matching in
/// a loop allocates nothing once it has held as many source points.
/// Thread safety: one per thread.
struct IcpScratch {
  std::vector<std::uint32_t> previous;
};

/// Aligns `source` to `target` starting from `initial` (T_target_source; the rough alignment, e.g. the
/// identity between two standard-pose clouds), with reused `scratch`. See the top for the stopping rules
/// and the statuses.
[[nodiscard]] inline IcpResult icp(const std::vector<Eigen::Vector3f>& source, const IcpTarget& target,
                                   const Eigen::Isometry3f& initial, const IcpSetting& setting, IcpScratch& scratch) {
  IcpResult r;
  r.transform = initial;
  if (source.empty() || target.empty()) {
    r.status = Status::kEmptyCloud;
    return r;
  }
  if (!initial.matrix().allFinite()) {
    r.status = Status::kNotConverged;
    return r;
  }
  const float max_d = setting.max_correspondence_distance;
  // Warm start: each source point's pair of the previous iteration bounds its search (the nearest point
  // is at most as far as the previous pair, moved by the new transform): same pairs, far fewer nodes.
  std::vector<std::uint32_t>& previous = scratch.previous;
  previous.assign(source.size(), detail::kNoPair);
  const std::size_t min_pairs = setting.min_correspondences < 3 ? 3 : setting.min_correspondences;
  double prev_mse = std::numeric_limits<double>::infinity();
  const int iterations = setting.max_iterations < 1 ? 1 : setting.max_iterations;
  for (int it = 1; it <= iterations; ++it) {
    r.iterations = it;
    double n = 0.0, sq = 0.0;
    Eigen::Vector3d sum_src = Eigen::Vector3d::Zero(), sum_dst = Eigen::Vector3d::Zero();
    Eigen::Matrix3d cross = Eigen::Matrix3d::Zero();
    const Eigen::Matrix3f rot = r.transform.linear();
    const Eigen::Vector3f tr = r.transform.translation();
    for (std::size_t i = 0; i < source.size(); ++i) {
      const Eigen::Vector3f& p = source[i];
      if (!p.allFinite()) continue;
      const Eigen::Vector3f q = rot * p + tr;
      float bound = max_d;
      if (previous[i] != detail::kNoPair) {
        const float d = (target.points()[previous[i]] - q).norm();
        if (d < bound) bound = d * (1.f + 1e-6f);  // rounded up: the previous pair stays inside
      }
      const auto nb = target.tree().nearest(q, bound);
      if (!nb) {
        previous[i] = detail::kNoPair;
        continue;
      }
      previous[i] = nb->index;
      const Eigen::Vector3d a = q.cast<double>(), b = target.points()[nb->index].cast<double>();
      n += 1.0;
      sq += nb->squared_distance;
      sum_src += a;
      sum_dst += b;
      cross += a * b.transpose();
    }
    r.correspondences = static_cast<std::size_t>(n);
    if (r.correspondences < min_pairs) {
      r.converged = false;
      r.status = Status::kTooFewPoints;
      r.fitness = r.correspondences ? static_cast<float>(sq / n) : std::numeric_limits<float>::infinity();
      return r;
    }
    const double mse = sq / n;
    r.fitness = static_cast<float>(mse);
    if (it == 1) r.initial_fitness = r.fitness;
    Eigen::Isometry3f step;
    if (!rigid_from_sums(n, sum_src, sum_dst, cross, step)) {
      r.converged = false;
      r.status = Status::kNotConverged;
      return r;
    }
    r.transform = step * r.transform;
    const float angle = Eigen::AngleAxisf(step.linear()).angle();
    const bool small_step =
        step.translation().norm() <= setting.translation_epsilon && std::abs(angle) <= setting.rotation_epsilon;
    const bool flat_mse = std::abs(prev_mse - mse) <= static_cast<double>(setting.relative_mse_epsilon) * mse;
    prev_mse = mse;
    if (small_step || flat_mse) {
      r.converged = true;
      r.status = Status::kOk;
      return r;
    }
  }
  r.converged = false;
  r.status = Status::kNotConverged;
  return r;
}

/// icp() with its own scratch (allocates one index per source point).
[[nodiscard]] inline IcpResult icp(const std::vector<Eigen::Vector3f>& source, const IcpTarget& target,
                                   const Eigen::Isometry3f& initial = Eigen::Isometry3f::Identity(),
                                   const IcpSetting& setting = {}) {
  IcpScratch scratch;
  return icp(source, target, initial, setting, scratch);
}

}  // namespace reid::registration
