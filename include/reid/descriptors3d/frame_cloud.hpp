// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// What the 3D descriptors of one frame share: the person's point cloud, a kd-tree over it and the
// surface normals, built once per frame and only as far as a descriptor asks. SpsPipeline keeps one
// in its Extraction and hands it to a 3D descriptor policy together with the frame's keypoints:
//
//   struct My3D {
//     using value_type = float;
//     static constexpr int dims = 33;
//     void compute(reid::FrameCloud& frame, const std::vector<reid::Keypoint>& kps, float* rows,
//                  std::uint8_t* described) const;   // row i of kps at rows + i * dims
//   };
//
// A 3D descriptor reads `frame.cloud()` and `frame.tree()` (built by prepare(), which the pipeline
// calls before compute), evaluates at each keypoint's `point` (the joint in the depth camera frame,
// NaN when unknown: not described), and asks for normals only where it needs them
// (`ensure_normals`), so a frame described at 15 joints never estimates normals for the whole body.
//
// The cloud comes from the frame (person_cloud(): masked depth, back-projected, with colours) or is
// given as is (`adopt`, for a cloud from a PCD file or from the user's own segmentation; normals a
// given cloud carries are used as they are, which is how the PCL-equality tests feed both sides the
// same normals).
//
// Normals (as pcl::NormalEstimation with a radius search): the eigenvector of the smallest eigenvalue
// of the covariance of the points within `normal_radius` of the point (itself included), oriented
// towards the sensor at the origin of the depth frame (n . (0 - p) >= 0). Fewer than
// `min_normal_neighbours` points: NaN (a descriptor treats such a point as having no normal).
//
// Thread safety: one FrameCloud per thread (it caches per frame, and even estimate_normal uses its
// scratch); const members are safe to call concurrently, everything else needs exclusive access. Steady state:
// rebinding to a frame of a similar size allocates nothing (capacity is kept).

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "reid/core/cloud.hpp"
#include "reid/core/error.hpp"
#include "reid/core/frame.hpp"
#include "reid/core/person_cloud.hpp"
#include "reid/search/kdtree.hpp"

namespace reid {

/// Settings of FrameCloud. A plain value type.
struct FrameCloudSetting {
  PersonCloudSetting cloud;       ///< how the person's points are taken from the frame
  float normal_radius = 0.03f;    ///< metres: neighbourhood of a point's normal
  int min_normal_neighbours = 3;  ///< fewer points within normal_radius: the normal is NaN
  search::KdTreeSetting tree;     ///< the kd-tree's leaf size
};

/// The per-frame 3D data of the 3D descriptors (see the top of this header).
class FrameCloud {
 public:
  using Setting = FrameCloudSetting;
  Setting setting;

  FrameCloud() = default;
  explicit FrameCloud(Setting s) : setting(s) {}

  /// Takes frame `f` (its colour, depth, mask and camera, as views: they must outlive the use)
  /// and forgets what was built for the previous one. Builds nothing.
  template <class JS>
  void bind(const Frame<JS>& f) noexcept {
    colour_ = f.colour;
    depth_ = f.depth;
    mask_ = f.mask;
    camera_ = f.camera;
    adopted_ = false;
    reset_built();
  }

  /// Takes a cloud as it is (positions in the frame the keypoints' `point` use, colours and normals
  /// if it has them) instead of a frame's depth. Normals it carries are used as given.
  void adopt(Cloud c) {
    colour_ = ImageView{};
    depth_ = DepthView{};
    mask_ = ImageView{};
    adopted_ = true;
    reset_built();
    cloud_ = std::move(c);
  }

  /// Builds the cloud (from the bound frame, unless adopted) and the kd-tree, once per bind.
  /// kOk, or why there is no cloud: kNoDepth, kImageSizeMismatch, kEmptyCloud (person_cloud's
  /// outcomes), kCloudInconsistent (an adopted cloud whose channels differ in length).
  Status prepare() {
    if (prepared_) return status_;
    prepared_ = true;
    if (!adopted_) {
      Frame<NoJointsForCloud> f;
      f.colour = colour_;
      f.depth = depth_;
      f.mask = mask_;
      f.camera = camera_;
      status_ = person_cloud(f, cloud_, setting.cloud);
    } else if (!cloud_.consistent()) {
      status_ = Status::kCloudInconsistent;
    } else {
      status_ = cloud_.empty() ? Status::kEmptyCloud : Status::kOk;
    }
    if (status_ != Status::kOk) return status_;
    tree_.rebuild(cloud_.points, setting.tree);
    if (tree_.empty()) return status_ = Status::kEmptyCloud;
    const bool given = adopted_ && cloud_.has_normals();
    if (!given) cloud_.normals.assign(cloud_.size(), nan3());
    has_normal_.assign(cloud_.size(), given ? std::uint8_t{1} : std::uint8_t{0});
    normals_computed_ = 0;
    return status_;
  }

  /// The outcome of the last prepare() (kEmptyCloud before any).
  [[nodiscard]] Status status() const noexcept { return prepared_ ? status_ : Status::kEmptyCloud; }
  /// The person's cloud (after prepare() gave kOk): depth-frame metres, colours when the frame had
  /// colour, normals as far as computed (NaN elsewhere).
  [[nodiscard]] const Cloud& cloud() const noexcept { return cloud_; }
  /// The kd-tree over cloud().points (after prepare() gave kOk).
  [[nodiscard]] const search::KdTree& tree() const noexcept { return tree_; }
  /// Whether the cloud has a colour per point (what the RGB variants need).
  [[nodiscard]] bool has_colours() const noexcept { return cloud_.has_colours(); }

  /// Makes sure point i has its normal (computed at the first request). Returns it (NaN when the
  /// point has too few neighbours, or i is out of range or prepare() did not succeed).
  const Eigen::Vector3f& ensure_normal(std::uint32_t i) {
    static const Eigen::Vector3f kNan = nan3();
    if (status() != Status::kOk || i >= has_normal_.size()) return kNan;
    if (!has_normal_[i]) {
      cloud_.normals[i] = estimate_normal(cloud_.points[i]);
      has_normal_[i] = 1;
      ++normals_computed_;
    }
    return cloud_.normals[i];
  }
  /// ensure_normal for every neighbour in `nbrs`.
  void ensure_normals(const std::vector<search::Neighbour>& nbrs) {
    for (const auto& n : nbrs) (void)ensure_normal(n.index);
  }
  /// How many normals this frame has estimated so far (given normals not counted).
  [[nodiscard]] std::size_t normals_computed() const noexcept { return normals_computed_; }

  /// The normal at any position p (not necessarily a cloud point) from the cloud's points within
  /// normal_radius, oriented towards the sensor; NaN with too few points. Does not cache.
  [[nodiscard]] Eigen::Vector3f estimate_normal(const Eigen::Vector3f& p) {
    tree_.radius(p, setting.normal_radius, scratch_);
    if (scratch_.size() < static_cast<std::size_t>(std::max(3, setting.min_normal_neighbours))) return nan3();
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& n : scratch_) mean += cloud_.points[n.index].cast<double>();
    mean /= static_cast<double>(scratch_.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& n : scratch_) {
      const Eigen::Vector3d d = cloud_.points[n.index].cast<double>() - mean;
      cov.noalias() += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(cov);
    Eigen::Vector3f nrm = es.eigenvectors().col(0).cast<float>();
    const float len = nrm.norm();
    if (!(len > 0.f) || !nrm.allFinite()) return nan3();
    nrm /= len;
    if (nrm.dot(-p) < 0.f) nrm = -nrm;
    return nrm;
  }

 private:
  // Frame<JS> for person_cloud, which reads no skeleton: any joint set type will do.
  struct NoJointsForCloud {};

  static Eigen::Vector3f nan3() noexcept { return Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()); }
  void reset_built() noexcept {
    prepared_ = false;
    status_ = Status::kEmptyCloud;
    normals_computed_ = 0;
  }

  ImageView colour_, mask_;
  DepthView depth_;
  PinholeCamera camera_;
  bool adopted_ = false, prepared_ = false;
  Status status_ = Status::kEmptyCloud;
  Cloud cloud_;
  search::KdTree tree_;
  std::vector<std::uint8_t> has_normal_;
  std::size_t normals_computed_ = 0;
  std::vector<search::Neighbour> scratch_;
};

}  // namespace reid
