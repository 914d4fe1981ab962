// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// PCL's SHOT, SHOTRGB and SHOT local reference frame at given points: pcl::SHOTEstimation (SHOT352) and
// pcl::SHOTColorEstimation (SHOT1344) with the person cloud as search surface, its normals as given,
// radius R and PCL's own local reference frame (pcl::SHOTLocalReferenceFrameEstimation, radius
// lrf_radius or R). The reference our reid::Shot / reid::ShotRgb are tested and benchmarked against
// (link pcl_features, pcl_kdtree and pcl_search). PCL's warnings (NaN normals, small neighbourhoods)
// are silenced while it runs.
//
// PCL takes the reference colour of SHOTRGB from the input point; a joint is no cloud point, so each
// point is given the colour of its nearest surface point (ties: the lower index), as reid::ShotRgb
// does. Points that are not finite get a NaN row without being handed to PCL (its kd-tree is not
// asked about NaN queries).
//
// Thread safety: free functions; safe to call concurrently (PCL's verbosity is a process-wide
// setting guarded by a counted lock, see reid/pcl/pcd.hpp).

#include <pcl/features/shot.h>
#include <pcl/features/shot_lrf.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "reid/core/cloud.hpp"
#include "reid/pcl/convert.hpp"
#include "reid/pcl/pcd.hpp"

namespace reid::pcl {

namespace detail {

template <class PointT>
void mark_density(::pcl::PointCloud<PointT>& c) {
  c.is_dense = true;
  for (const auto& p : c.points)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) c.is_dense = false;
}

/// Index of the nearest finite point of `pts` to q (ties: lower index); pts.size() when none.
inline std::size_t nearest_point(const std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3f& q) {
  std::size_t best = pts.size();
  float bd = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!pts[i].allFinite()) continue;
    const float d = (pts[i] - q).squaredNorm();
    if (d < bd) {
      bd = d;
      best = i;
    }
  }
  return best;
}

template <class Estimator, class PointT, class Descriptor, int kDims>
std::vector<float> run_shot(Estimator& est, const typename ::pcl::PointCloud<PointT>::Ptr& surface, const Cloud& cloud,
                            const std::vector<Eigen::Vector3f>& at, float radius, float lrf_radius) {
  std::vector<float> rows(at.size() * static_cast<std::size_t>(kDims), std::numeric_limits<float>::quiet_NaN());
  if (!cloud.has_normals() || cloud.normals.size() != cloud.size() || cloud.empty()) return rows;
  auto input = ::pcl::make_shared<::pcl::PointCloud<PointT>>();
  std::vector<std::size_t> slot;
  for (std::size_t i = 0; i < at.size(); ++i) {
    if (!at[i].allFinite()) continue;
    PointT p;
    p.x = at[i].x();
    p.y = at[i].y();
    p.z = at[i].z();
    if constexpr (std::is_same_v<PointT, ::pcl::PointXYZRGB>) {
      const std::size_t n = nearest_point(cloud.points, at[i]);
      p.r = p.g = p.b = 0;
      if (n < cloud.size() && cloud.has_colours()) {
        p.r = cloud.colours[n].x();
        p.g = cloud.colours[n].y();
        p.b = cloud.colours[n].z();
      }
      p.a = 255;
    }
    input->push_back(p);
    slot.push_back(i);
  }
  if (input->empty()) return rows;
  mark_density(*surface);
  const auto normals = to_pcl_normals(cloud);
  ::pcl::PointCloud<Descriptor> out;
  {
    const reid::pcl::detail::QuietPcl quiet;
    est.setInputCloud(input);
    est.setSearchSurface(surface);
    est.setInputNormals(normals);
    est.setSearchMethod(::pcl::make_shared<::pcl::search::KdTree<PointT>>(true));
    est.setRadiusSearch(static_cast<double>(radius));
    if (lrf_radius > 0.f) est.setLRFRadius(lrf_radius);
    est.compute(out);
  }
  for (std::size_t k = 0; k < slot.size() && k < out.size(); ++k)
    for (int d = 0; d < kDims; ++d)
      rows[slot[k] * static_cast<std::size_t>(kDims) + static_cast<std::size_t>(d)] =
          out[k].descriptor[static_cast<std::size_t>(d)];
  return rows;
}

}  // namespace detail

/// pcl::SHOTEstimation at each point of `at` on `cloud` (positions and normals; a cloud without
/// normals gives NaN rows): at.size() rows of 352, NaN where PCL describes nothing.
[[nodiscard]] inline std::vector<float> shot_reference(const Cloud& cloud, const std::vector<Eigen::Vector3f>& at,
                                                       float radius, float lrf_radius = 0.f) {
  ::pcl::SHOTEstimation<::pcl::PointXYZ, ::pcl::Normal, ::pcl::SHOT352> est;
  return detail::run_shot<decltype(est), ::pcl::PointXYZ, ::pcl::SHOT352, 352>(est, to_pcl_xyz(cloud.points), cloud, at,
                                                                               radius, lrf_radius);
}

/// pcl::SHOTColorEstimation at each point of `at` on `cloud` (positions, colours and normals; without
/// normals, NaN rows): at.size() rows of 1344, NaN where PCL describes nothing.
[[nodiscard]] inline std::vector<float> shot_rgb_reference(const Cloud& cloud, const std::vector<Eigen::Vector3f>& at,
                                                           float radius, float lrf_radius = 0.f) {
  ::pcl::SHOTColorEstimation<::pcl::PointXYZRGB, ::pcl::Normal, ::pcl::SHOT1344> est;
  return detail::run_shot<decltype(est), ::pcl::PointXYZRGB, ::pcl::SHOT1344, 1344>(est, to_pcl_xyzrgb(cloud), cloud,
                                                                                    at, radius, lrf_radius);
}

/// pcl::SHOTLocalReferenceFrameEstimation at each point of `at` on `cloud` (positions only), radius
/// `radius`: the axes x, y, z as the rows of each matrix (NaN where PCL finds no frame, and for points
/// that are not finite).
[[nodiscard]] inline std::vector<Eigen::Matrix3f> shot_lrf_reference(const Cloud& cloud,
                                                                     const std::vector<Eigen::Vector3f>& at,
                                                                     float radius) {
  std::vector<Eigen::Matrix3f> out(at.size(), Eigen::Matrix3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  auto input = ::pcl::make_shared<::pcl::PointCloud<::pcl::PointXYZ>>();
  std::vector<std::size_t> slot;
  for (std::size_t i = 0; i < at.size(); ++i)
    if (at[i].allFinite()) {
      input->push_back(::pcl::PointXYZ(at[i].x(), at[i].y(), at[i].z()));
      slot.push_back(i);
    }
  if (input->empty() || cloud.empty()) return out;
  auto surface = to_pcl_xyz(cloud.points);
  detail::mark_density(*surface);
  ::pcl::SHOTLocalReferenceFrameEstimation<::pcl::PointXYZ, ::pcl::ReferenceFrame> est;
  ::pcl::PointCloud<::pcl::ReferenceFrame> frames;
  {
    const reid::pcl::detail::QuietPcl quiet;
    est.setInputCloud(input);
    est.setSearchSurface(surface);
    est.setRadiusSearch(static_cast<double>(radius));
    est.compute(frames);
  }
  for (std::size_t k = 0; k < slot.size() && k < frames.size(); ++k)
    for (int d = 0; d < 3; ++d) {
      const auto u = static_cast<std::size_t>(d);
      out[slot[k]](0, d) = frames[k].x_axis[u];
      out[slot[k]](1, d) = frames[k].y_axis[u];
      out[slot[k]](2, d) = frames[k].z_axis[u];
    }
  return out;
}

}  // namespace reid::pcl
