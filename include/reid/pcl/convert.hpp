// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// reid::Cloud <-> PCL point clouds, for the PCL reference estimators that tests and benchmarks run
// beside ours (3D descriptors, ICP, MLS). Copies; positions, colours and normals keep their order and
// index, so index i of a PCL cloud made here is point i of the reid::Cloud (NaN points included:
// PCL's estimators skip them as ours do).
//
// Thread safety: free functions of their arguments; safe to call concurrently.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "reid/core/cloud.hpp"

namespace reid::pcl {

/// Positions as pcl::PointXYZ.
[[nodiscard]] inline ::pcl::PointCloud<::pcl::PointXYZ>::Ptr to_pcl_xyz(const std::vector<Eigen::Vector3f>& pts) {
  auto out = ::pcl::make_shared<::pcl::PointCloud<::pcl::PointXYZ>>();
  out->reserve(pts.size());
  for (const auto& p : pts) out->push_back(::pcl::PointXYZ(p.x(), p.y(), p.z()));
  return out;
}

/// Positions and colours as pcl::PointXYZRGB (grey 0 when the cloud has no colours).
[[nodiscard]] inline ::pcl::PointCloud<::pcl::PointXYZRGB>::Ptr to_pcl_xyzrgb(const Cloud& c) {
  auto out = ::pcl::make_shared<::pcl::PointCloud<::pcl::PointXYZRGB>>();
  out->reserve(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    ::pcl::PointXYZRGB q;
    q.x = c.points[i].x();
    q.y = c.points[i].y();
    q.z = c.points[i].z();
    if (c.has_colours()) {
      q.r = c.colours[i].x();
      q.g = c.colours[i].y();
      q.b = c.colours[i].z();
    } else {
      q.r = q.g = q.b = 0;
    }
    q.a = 255;
    out->push_back(q);
  }
  return out;
}

/// Normals as pcl::Normal (curvature 0; NaN normals stay NaN). Empty when the cloud has none.
[[nodiscard]] inline ::pcl::PointCloud<::pcl::Normal>::Ptr to_pcl_normals(const Cloud& c) {
  auto out = ::pcl::make_shared<::pcl::PointCloud<::pcl::Normal>>();
  out->reserve(c.normals.size());
  for (const auto& n : c.normals) out->push_back(::pcl::Normal(n.x(), n.y(), n.z()));
  return out;
}

/// A pcl::PointXYZ / PointXYZRGB cloud's positions (and colours, for XYZRGB) as a reid::Cloud.
template <class PointT>
[[nodiscard]] Cloud from_pcl(const ::pcl::PointCloud<PointT>& in) {
  Cloud out;
  out.points.reserve(in.size());
  for (const auto& q : in.points) {
    out.points.emplace_back(q.x, q.y, q.z);
    if constexpr (std::is_same_v<PointT, ::pcl::PointXYZRGB> || std::is_same_v<PointT, ::pcl::PointXYZRGBA>)
      out.colours.emplace_back(q.r, q.g, q.b);
  }
  return out;
}

}  // namespace reid::pcl
