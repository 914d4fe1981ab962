// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// PCL's PFH, PFHRGB and FPFH estimators and its normal estimation, run the way reid's joint-only
// descriptors (descriptors3d/pfh.hpp, fpfh.hpp) are specified against: at given keypoints, with the
// person's cloud as search surface (pcl::search::KdTree), its given normals and radius R. The oracle
// of the equality tests and the reference of bench_pfh; links pcl_features, pcl_search, pcl_kdtree.
//
//   reid::pcl::PfhReference ref(cloud);                 // cloud with normals (one per point)
//   std::vector<float> rows = ref.fpfh(joints, 0.10f);  // 33 per joint, NaN rows where PCL gives NaN
//
// PCL's console output is silenced while an estimator runs (detail::QuietPcl of pcd.hpp).
// Thread safety: const member functions are safe to call concurrently as far as PCL's estimators are
// (each call builds its own estimator and search tree); construction needs exclusive access.

#include <pcl/features/fpfh.h>
#include <pcl/features/normal_3d.h>
#include <pcl/features/pfh.h>
#include <pcl/features/pfhrgb.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "reid/core/cloud.hpp"
#include "reid/pcl/convert.hpp"
#include "reid/pcl/pcd.hpp"

namespace reid::pcl {

/// The surface (cloud, colours, normals) converted once for PCL's estimators (see the top of this header).
/// Thread safety: const member functions may run concurrently; construction needs exclusive access.
class PfhReference {
 public:
  /// Converts `surface` (positions, colours if any, normals if any; a cloud without normals can only
  /// be used for normals()).
  explicit PfhReference(const Cloud& surface)
      : xyz_(to_pcl_xyz(surface.points)), rgb_(to_pcl_xyzrgb(surface)), normals_(to_pcl_normals(surface)) {}

  /// pcl::PFHEstimation<PointXYZ, Normal, PFHSignature125> at `keypoints` (radius R): 125 per keypoint.
  [[nodiscard]] std::vector<float> pfh(const std::vector<Eigen::Vector3f>& keypoints, float radius) const {
    ::pcl::PFHEstimation<::pcl::PointXYZ, ::pcl::Normal, ::pcl::PFHSignature125> est;
    return run<125>(est, xyz_, to_pcl_xyz(keypoints), radius);
  }

  /// pcl::PFHRGBEstimation<PointXYZRGB, Normal, PFHRGBSignature250> at `keypoints`: 250 per keypoint.
  [[nodiscard]] std::vector<float> pfhrgb(const std::vector<Eigen::Vector3f>& keypoints, float radius) const {
    ::pcl::PFHRGBEstimation<::pcl::PointXYZRGB, ::pcl::Normal, ::pcl::PFHRGBSignature250> est;
    auto kp = ::pcl::make_shared<::pcl::PointCloud<::pcl::PointXYZRGB>>();
    for (const auto& p : keypoints) {
      ::pcl::PointXYZRGB q;
      q.x = p.x();
      q.y = p.y();
      q.z = p.z();
      kp->push_back(q);
    }
    return run<250>(est, rgb_, kp, radius);
  }

  /// pcl::FPFHEstimation<PointXYZ, Normal, FPFHSignature33> at `keypoints`: 33 per keypoint.
  [[nodiscard]] std::vector<float> fpfh(const std::vector<Eigen::Vector3f>& keypoints, float radius) const {
    ::pcl::FPFHEstimation<::pcl::PointXYZ, ::pcl::Normal, ::pcl::FPFHSignature33> est;
    return run<33>(est, xyz_, to_pcl_xyz(keypoints), radius);
  }

  /// pcl::NormalEstimation (radius search, viewpoint at the origin) at the surface points `indices`
  /// (all points when empty), the whole surface searched: one normal per index (NaN where PCL has none).
  [[nodiscard]] std::vector<Eigen::Vector3f> normals(float radius, const std::vector<int>& indices = {}) const {
    detail::QuietPcl quiet;
    ::pcl::NormalEstimation<::pcl::PointXYZ, ::pcl::Normal> ne;
    ne.setInputCloud(xyz_);
    if (!indices.empty()) ne.setIndices(::pcl::make_shared<::pcl::Indices>(indices.begin(), indices.end()));
    ne.setSearchMethod(::pcl::make_shared<::pcl::search::KdTree<::pcl::PointXYZ>>());
    ne.setRadiusSearch(radius);
    ne.setViewPoint(0.f, 0.f, 0.f);
    ::pcl::PointCloud<::pcl::Normal> out;
    ne.compute(out);
    std::vector<Eigen::Vector3f> n;
    n.reserve(out.size());
    for (const auto& q : out.points) n.emplace_back(q.normal_x, q.normal_y, q.normal_z);
    return n;
  }

 private:
  template <int Dims, class Est, class CloudPtr>
  std::vector<float> run(Est& est, const CloudPtr& surface, const CloudPtr& keypoints, float radius) const {
    detail::QuietPcl quiet;
    using PointT = typename CloudPtr::element_type::PointType;
    est.setInputCloud(keypoints);
    est.setSearchSurface(surface);
    est.setInputNormals(normals_);
    est.setSearchMethod(::pcl::make_shared<::pcl::search::KdTree<PointT>>());
    est.setRadiusSearch(radius);
    typename Est::PointCloudOut out;
    est.compute(out);
    std::vector<float> rows;
    rows.reserve(out.size() * Dims);
    for (const auto& sig : out.points) rows.insert(rows.end(), sig.histogram, sig.histogram + Dims);
    return rows;
  }

  ::pcl::PointCloud<::pcl::PointXYZ>::Ptr xyz_;
  ::pcl::PointCloud<::pcl::PointXYZRGB>::Ptr rgb_;
  ::pcl::PointCloud<::pcl::Normal>::Ptr normals_;
};

}  // namespace reid::pcl
