// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The people of the real Kinect frame `pcl-five-people/five_people.pcd`, cut out without a
// skeleton (the frame has none): points 0.15..2.3 m above the README's ground plane and nearer than
// 8 m, voxel grid 3 cm, Euclidean clusters (8 cm links, our kd-tree), kept when 1.2..2.3 m tall,
// at most 1.2 m wide and deep, and of at least 150 voxels. Each person is returned at full
// resolution (the finite points whose 3 cm voxel is in the cluster) with the points' colours.
// Used by the PCM and 3D-descriptor tests against PCL and by their benchmarks. No GoogleTest
// dependency (benchmarks include it); a file that cannot be read throws reid::Error.

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <vector>

#include "reid/core/cloud.hpp"
#include "reid/pcl/pcd.hpp"
#include "reid/pcm/voxel_grid.hpp"
#include "reid/search/kdtree.hpp"

namespace reid::test {

/// The ground plane of five_people.pcd (its README; PCL's people test): n . p + d = 0, camera y down.
inline const Eigen::Vector3f kFivePeopleFloorNormal(-0.0103586f, 0.997011f, 0.0765573f);
inline constexpr float kFivePeopleFloorD = -1.26614f;

/// Height of p above the five-people floor (metres).
inline float five_people_height(const Eigen::Vector3f& p) {
  return -(kFivePeopleFloorNormal.dot(p) + kFivePeopleFloorD);
}

/// The five people of `pcd_file`, in the order their clusters were found (points and colours).
inline std::vector<reid::Cloud> five_people_segmented(const std::filesystem::path& pcd_file) {
  const auto pcd = reid::pcl::read_pcd(pcd_file);
  reid::Cloud band;
  for (std::size_t i = 0; i < pcd.points.size(); ++i) {
    const Eigen::Vector3f& p = pcd.points[i];
    if (!p.allFinite()) continue;
    const float h = five_people_height(p);
    if (h > 0.15f && h < 2.3f && p.z() < 8.f) {
      band.points.push_back(p);
      if (pcd.has_colour()) band.colours.push_back(pcd.colours[i]);
    }
  }
  reid::Cloud vox;
  if (reid::pcm::voxel_grid(band, 0.03f, vox) != reid::Status::kOk) return {};
  const reid::search::KdTree tree(vox.points);
  std::vector<int> cluster(vox.size(), -1);
  std::vector<reid::search::Neighbour> nb;
  int clusters = 0;
  for (std::size_t seed = 0; seed < vox.size(); ++seed) {
    if (cluster[seed] >= 0) continue;
    std::vector<std::size_t> queue{seed};
    cluster[seed] = clusters;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      tree.radius(vox.points[queue[q]], 0.08f, nb);
      for (const auto& x : nb)
        if (cluster[x.index] < 0) {
          cluster[x.index] = clusters;
          queue.push_back(x.index);
        }
    }
    ++clusters;
  }
  std::vector<int> keep(static_cast<std::size_t>(clusters), -1);
  int people = 0;
  for (int c = 0; c < clusters; ++c) {
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
    float hlo = 1e9f, hhi = -1e9f;
    std::size_t count = 0;
    for (std::size_t i = 0; i < vox.size(); ++i)
      if (cluster[i] == c) {
        lo = lo.cwiseMin(vox.points[i]);
        hi = hi.cwiseMax(vox.points[i]);
        const float h = five_people_height(vox.points[i]);
        hlo = std::min(hlo, h);
        hhi = std::max(hhi, h);
        ++count;
      }
    const float tall = hhi - hlo;
    if (count >= 150 && tall > 1.2f && tall < 2.3f && hi.x() - lo.x() < 1.2f && hi.z() - lo.z() < 1.2f)
      keep[static_cast<std::size_t>(c)] = people++;
  }
  std::vector<reid::Cloud> out(static_cast<std::size_t>(people));
  for (std::size_t i = 0; i < band.points.size(); ++i) {
    const auto v = tree.nearest(band.points[i], 0.03f);
    if (!v) continue;
    const int k = keep[static_cast<std::size_t>(cluster[v->index])];
    if (k < 0) continue;
    out[static_cast<std::size_t>(k)].points.push_back(band.points[i]);
    if (band.has_colours()) out[static_cast<std::size_t>(k)].colours.push_back(band.colours[i]);
  }
  return out;
}

}  // namespace reid::test
