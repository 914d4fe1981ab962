// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// SHOT and SHOTRGB at 15 joints of a real person (pcl-five-people: the smallest person of at least
// 10,000 points, subsampled regularly to 10,000 points), R = 0.10 m, normals given (FrameCloud's estimate, the
// same for both sides), single-threaded. Each iteration is one frame's work:
// shot_extract/pcl/15, shotrgb_extract/pcl/15: pcl::SHOTEstimation / SHOTColorEstimation::compute at
//   the 15 points (clouds converted before the loop; compute builds its kd-tree over the surface and
//   its LRF estimator's).
// shot_extract/reid/15, shotrgb_extract/reid/15: reid::Shot / ShotRgb::compute after FrameCloud::adopt
//   (a copy of the cloud) and prepare() (our kd-tree).
// shot_normals_extract/reid/15, shotrgb_normals_extract/reid/15: the same without given normals:
//   FrameCloud estimates them for the 15 neighbourhoods only (what the pipeline does on a frame).
// shot_normals_extract/pcl/15, shotrgb_normals_extract/pcl/15: pcl::NormalEstimation (radius 3 cm, as
//   FrameCloud's default) over the whole cloud, then the estimator: PCL's way to the same result.
// Counters: points (cloud size), neighbours (mean points within R per joint), people (sizes of the
// five, for the record: person_k).

#include <benchmark/benchmark.h>
#include <pcl/features/normal_3d.h>
#include <pcl/features/shot.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include "reid/descriptors3d/frame_cloud.hpp"
#include "reid/descriptors3d/shot.hpp"
#include "reid/pcl/convert.hpp"
#include "reid/pcl/pcd.hpp"
#include "support/five_people.hpp"

namespace {

constexpr float kRadius = 0.10f;
constexpr int kJoints = 15;

struct Input {
  reid::Cloud cloud;                    // positions, colours, normals
  std::vector<Eigen::Vector3f> joints;  // 15 points inside the body
  std::vector<std::size_t> sizes;       // the five people's sizes, smallest first
  bool ok = false;
};

const Input& input() {
  static const Input in = [] {
    Input r;
    const auto path = std::filesystem::path(REID_DATA_DIR) / "pcl-five-people" / "five_people.pcd";
    if (!std::filesystem::exists(path)) return r;
    auto people = reid::test::five_people_segmented(path);
    if (people.empty()) return r;
    // The smallest person of at least 10,000 points (else the largest), subsampled below to ~10,000.
    std::sort(people.begin(), people.end(),
              [](const reid::Cloud& a, const reid::Cloud& b) { return a.size() < b.size(); });
    auto it = std::find_if(people.begin(), people.end(), [](const reid::Cloud& p) { return p.size() >= 10000; });
    if (it == people.end()) it = people.end() - 1;
    reid::Cloud c;
    const std::size_t n = std::min<std::size_t>(it->size(), 10000);
    for (std::size_t k = 0; k < n; ++k) {  // a regular subsample of exactly n points
      const std::size_t i = k * it->size() / n;
      c.points.push_back(it->points[i]);
      c.colours.push_back(it->colours[i]);
    }
    reid::FrameCloud fc;
    fc.adopt(c);
    if (fc.prepare() != reid::Status::kOk) return r;
    for (std::uint32_t i = 0; i < c.size(); ++i) (void)fc.ensure_normal(i);
    r.cloud = fc.cloud();
    // Joints: at height quantiles 0.08 .. 0.92 the point nearest the body's vertical axis, 3 cm deeper.
    std::vector<std::size_t> order(c.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return reid::test::five_people_height(c.points[a]) < reid::test::five_people_height(c.points[b]);
    });
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();
    for (const auto& p : c.points) mean += p;
    mean /= static_cast<float>(c.size());
    for (int k = 0; k < kJoints; ++k) {
      const float q = 0.08f + 0.84f * static_cast<float>(k) / static_cast<float>(kJoints - 1);
      const auto at = static_cast<std::size_t>(q * static_cast<float>(c.size() - 1));
      const std::size_t lo = at >= 100 ? at - 100 : 0, hi = std::min(c.size(), at + 100);
      std::size_t best = order[at];
      for (std::size_t i = lo; i < hi; ++i)
        if (std::abs(c.points[order[i]].x() - mean.x()) < std::abs(c.points[best].x() - mean.x())) best = order[i];
      r.joints.push_back(c.points[best] + Eigen::Vector3f(0.f, 0.f, 0.03f));
    }
    for (std::size_t k = 0; k < people.size(); ++k) r.sizes.push_back(people[k].size());
    r.ok = true;
    return r;
  }();
  return in;
}

std::vector<reid::Keypoint> keypoints() {
  std::vector<reid::Keypoint> kps(input().joints.size());
  for (std::size_t i = 0; i < kps.size(); ++i) {
    kps[i].joint = static_cast<int>(i);
    kps[i].point = input().joints[i];
  }
  return kps;
}

void counters(benchmark::State& state) {
  const reid::search::KdTree tree(input().cloud.points);
  std::vector<reid::search::Neighbour> nb;
  double n = 0;
  for (const auto& j : input().joints) n += static_cast<double>(tree.radius(j, kRadius, nb));
  state.counters["points"] = static_cast<double>(input().cloud.size());
  state.counters["neighbours"] = n / static_cast<double>(input().joints.size());
  for (std::size_t k = 0; k < input().sizes.size(); ++k)
    state.counters["person_" + std::to_string(k)] = static_cast<double>(input().sizes[k]);
}

template <class Estimator, class PointT, class Out>
void bench_pcl(benchmark::State& state, typename pcl::PointCloud<PointT>::Ptr surface, bool estimate_normals = false) {
  if (!input().ok) {
    state.SkipWithError("pcl-five-people/five_people.pcd is absent (REID_DATA_DIR)");
    return;
  }
  auto joints = pcl::make_shared<pcl::PointCloud<PointT>>();
  const reid::search::KdTree tree(input().cloud.points);
  for (const auto& j : input().joints) {
    PointT p;
    p.x = j.x();
    p.y = j.y();
    p.z = j.z();
    if constexpr (std::is_same_v<PointT, pcl::PointXYZRGB>) {
      const auto n = tree.nearest(j);
      const auto& col = input().cloud.colours[n ? n->index : 0];
      p.r = col.x();
      p.g = col.y();
      p.b = col.z();
    }
    joints->push_back(p);
  }
  const auto normals = reid::pcl::to_pcl_normals(input().cloud);
  Estimator est;
  est.setInputCloud(joints);
  est.setSearchSurface(surface);
  est.setInputNormals(normals);
  est.setSearchMethod(pcl::make_shared<pcl::search::KdTree<PointT>>(true));
  est.setRadiusSearch(static_cast<double>(kRadius));
  pcl::PointCloud<Out> out;
  const reid::pcl::detail::QuietPcl quiet;
  pcl::NormalEstimation<PointT, pcl::Normal> ne;
  ne.setInputCloud(surface);
  ne.setSearchMethod(pcl::make_shared<pcl::search::KdTree<PointT>>(false));
  ne.setRadiusSearch(0.03);
  ne.setViewPoint(0.f, 0.f, 0.f);
  auto estimated = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
  for (auto _ : state) {
    if (estimate_normals) {
      ne.compute(*estimated);
      est.setInputNormals(estimated);
    }
    est.compute(out);
    benchmark::DoNotOptimize(out.points.data());
  }
  counters(state);
}

template <class D>
void bench_reid(benchmark::State& state, bool given_normals) {
  if (!input().ok) {
    state.SkipWithError("pcl-five-people/five_people.pcd is absent (REID_DATA_DIR)");
    return;
  }
  reid::Cloud cloud = input().cloud;
  if (!given_normals) cloud.normals.clear();
  const auto kps = keypoints();
  std::vector<float> rows(kps.size() * D::dims);
  std::vector<std::uint8_t> described(kps.size());
  reid::FrameCloud fc;
  const D d;
  for (auto _ : state) {
    fc.adopt(cloud);
    (void)fc.prepare();
    d.compute(fc, kps, rows.data(), described.data());
    benchmark::DoNotOptimize(rows.data());
  }
  counters(state);
}

void shot_pcl(benchmark::State& s) {
  bench_pcl<pcl::SHOTEstimation<pcl::PointXYZ, pcl::Normal, pcl::SHOT352>, pcl::PointXYZ, pcl::SHOT352>(
      s, reid::pcl::to_pcl_xyz(input().cloud.points));
}
void shotrgb_pcl(benchmark::State& s) {
  bench_pcl<pcl::SHOTColorEstimation<pcl::PointXYZRGB, pcl::Normal, pcl::SHOT1344>, pcl::PointXYZRGB, pcl::SHOT1344>(
      s, reid::pcl::to_pcl_xyzrgb(input().cloud));
}
void shot_pcl_normals(benchmark::State& s) {
  bench_pcl<pcl::SHOTEstimation<pcl::PointXYZ, pcl::Normal, pcl::SHOT352>, pcl::PointXYZ, pcl::SHOT352>(
      s, reid::pcl::to_pcl_xyz(input().cloud.points), true);
}
void shotrgb_pcl_normals(benchmark::State& s) {
  bench_pcl<pcl::SHOTColorEstimation<pcl::PointXYZRGB, pcl::Normal, pcl::SHOT1344>, pcl::PointXYZRGB, pcl::SHOT1344>(
      s, reid::pcl::to_pcl_xyzrgb(input().cloud), true);
}
void shot_reid(benchmark::State& s) { bench_reid<reid::Shot>(s, true); }
void shotrgb_reid(benchmark::State& s) { bench_reid<reid::ShotRgb>(s, true); }
void shot_reid_normals(benchmark::State& s) { bench_reid<reid::Shot>(s, false); }
void shotrgb_reid_normals(benchmark::State& s) { bench_reid<reid::ShotRgb>(s, false); }

}  // namespace

BENCHMARK(shot_pcl)->Name("shot_extract/pcl/15")->Unit(benchmark::kMillisecond);
BENCHMARK(shot_reid)->Name("shot_extract/reid/15")->Unit(benchmark::kMillisecond);
BENCHMARK(shot_pcl_normals)->Name("shot_normals_extract/pcl/15")->Unit(benchmark::kMillisecond);
BENCHMARK(shot_reid_normals)->Name("shot_normals_extract/reid/15")->Unit(benchmark::kMillisecond);
BENCHMARK(shotrgb_pcl)->Name("shotrgb_extract/pcl/15")->Unit(benchmark::kMillisecond);
BENCHMARK(shotrgb_reid)->Name("shotrgb_extract/reid/15")->Unit(benchmark::kMillisecond);
BENCHMARK(shotrgb_pcl_normals)->Name("shotrgb_normals_extract/pcl/15")->Unit(benchmark::kMillisecond);
BENCHMARK(shotrgb_reid_normals)->Name("shotrgb_normals_extract/reid/15")->Unit(benchmark::kMillisecond);
