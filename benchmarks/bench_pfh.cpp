// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// PFH, PFHRGB and FPFH at 15 joints, PCL's estimators beside ours (issue 10), single-threaded.
// Input: the largest person of pcl-five-people/five_people.pcd (real Kinect frame), every k-th point
// so that about 10,000 remain; normals estimated once (FrameCloud, radius 3 cm) and given to both;
// 15 body points (cloud points at 15 heights, every other one 3 cm inside the body); R = 0.10 m.
//   {pfh,pfhrgb,fpfh}_extract/pcl/15: pcl::PFHEstimation / PFHRGBEstimation / FPFHEstimation at the 15
//     points, the person as search surface, a new pcl::search::KdTree (built inside compute).
//   {pfh,pfhrgb,fpfh}_extract/reid/15: FrameCloud::adopt (a copy of the cloud) + prepare (our kd-tree)
//     + reid::Pfh / PfhRgb / Fpfh::compute. Same values as PCL (test_pfh).
//   normals/pcl/15: pcl::NormalEstimation (radius 3 cm, whole person as surface) at the points PCL's
//     FPFH reads normals of (the neighbours within R of the neighbours within R of the joints).
//   normals/pcl-whole/15: the same for every point of the person (what a user of PCL's FPFH usually
//     does, setInputNormals needing one per surface point).
//   normals/reid/15: FrameCloud::adopt + prepare + ensure_normal at the same points as normals/pcl/15.
// Counters: points (cloud size), needed (points whose normal FPFH needs).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "reid/descriptors3d/fpfh.hpp"
#include "reid/descriptors3d/frame_cloud.hpp"
#include "reid/descriptors3d/pfh.hpp"
#include "reid/pcl/pfh_reference.hpp"
#include "support/five_people.hpp"

namespace {

using V3 = Eigen::Vector3f;
constexpr float kRadius = 0.10f;

struct Input {
  reid::Cloud bare;   // positions and colours
  reid::Cloud cloud;  // with a normal per point (points without one dropped)
  std::vector<V3> joints;
  std::vector<reid::Keypoint> kps;
  std::vector<int> needed;  // indices (into cloud) of the normals FPFH reads
};

const Input& input() {
  static const Input in = [] {
    Input r;
    const auto path = std::filesystem::path(REID_DATA_DIR) / "pcl-five-people" / "five_people.pcd";
    auto people = reid::test::five_people_segmented(path);
    const auto largest = std::max_element(
        people.begin(), people.end(), [](const reid::Cloud& a, const reid::Cloud& b) { return a.size() < b.size(); });
    const std::size_t step = std::max<std::size_t>(1, largest->size() / 10000);
    reid::Cloud sub;
    for (std::size_t i = 0; i < largest->size(); i += step) {
      sub.points.push_back(largest->points[i]);
      sub.colours.push_back(largest->colours[i]);
    }
    reid::FrameCloud fc;
    fc.adopt(sub);
    (void)fc.prepare();
    for (std::size_t i = 0; i < sub.size(); ++i) {
      const V3 n = fc.estimate_normal(sub.points[i]);
      if (!n.allFinite()) continue;
      r.cloud.points.push_back(sub.points[i]);
      r.cloud.colours.push_back(sub.colours[i]);
      r.cloud.normals.push_back(n);
    }
    r.bare = r.cloud;
    r.bare.normals.clear();
    V3 mean = V3::Zero();
    for (const auto& p : r.cloud.points) mean += p;
    mean /= static_cast<float>(r.cloud.size());
    for (int k = 0; k < 15; ++k) {
      const float h = 0.25f + 0.1f * static_cast<float>(k);
      float best = 1e9f;
      V3 at = V3::Zero();
      for (const auto& p : r.cloud.points) {
        if (std::abs(reid::test::five_people_height(p) - h) > 0.02f) continue;
        const float off = std::hypot(p.x() - mean.x(), p.z() - mean.z());
        if (off < best) best = off, at = p;
      }
      if (k % 2 == 1) at += at.normalized() * 0.03f;
      r.joints.push_back(at);
      reid::Keypoint kp;
      kp.point = at;
      r.kps.push_back(kp);
    }
    const reid::search::KdTree tree(r.cloud.points);
    std::vector<reid::search::Neighbour> a, b;
    std::vector<std::uint8_t> need(r.cloud.size(), 0);
    for (const auto& j : r.joints) {
      tree.radius(j, kRadius, a);
      for (const auto& q : a) {
        tree.radius(r.cloud.points[q.index], kRadius, b);
        for (const auto& x : b) need[x.index] = 1;
      }
    }
    for (std::size_t i = 0; i < need.size(); ++i)
      if (need[i]) r.needed.push_back(static_cast<int>(i));
    return r;
  }();
  return in;
}

void counters(benchmark::State& state) {
  state.counters["points"] = static_cast<double>(input().cloud.size());
  state.counters["needed"] = static_cast<double>(input().needed.size());
}

template <class D>
void BM_Reid(benchmark::State& state) {
  const Input& in = input();
  const D d;
  std::vector<float> rows(in.kps.size() * static_cast<std::size_t>(D::dims));
  std::vector<std::uint8_t> described(in.kps.size());
  for (auto _ : state) {
    reid::FrameCloud fc;
    fc.adopt(in.cloud);
    (void)fc.prepare();
    d.compute(fc, in.kps, rows.data(), described.data());
    benchmark::DoNotOptimize(rows.data());
  }
  counters(state);
}

enum class Which { kPfh, kPfhRgb, kFpfh };

void BM_Pcl(benchmark::State& state, Which w) {
  const Input& in = input();
  const reid::pcl::PfhReference ref(in.cloud);
  for (auto _ : state) {
    std::vector<float> rows = w == Which::kPfh      ? ref.pfh(in.joints, kRadius)
                              : w == Which::kPfhRgb ? ref.pfhrgb(in.joints, kRadius)
                                                    : ref.fpfh(in.joints, kRadius);
    benchmark::DoNotOptimize(rows.data());
  }
  counters(state);
}

void BM_PclNormals(benchmark::State& state, bool whole) {
  const Input& in = input();
  const reid::pcl::PfhReference ref(in.bare);
  for (auto _ : state) {
    auto n = whole ? ref.normals(0.03f) : ref.normals(0.03f, in.needed);
    benchmark::DoNotOptimize(n.data());
  }
  counters(state);
}

void BM_ReidNormals(benchmark::State& state) {
  const Input& in = input();
  for (auto _ : state) {
    reid::FrameCloud fc;
    fc.adopt(in.bare);
    (void)fc.prepare();
    for (const int i : in.needed) benchmark::DoNotOptimize(fc.ensure_normal(static_cast<std::uint32_t>(i)).data());
  }
  counters(state);
}

}  // namespace

BENCHMARK_CAPTURE(BM_Pcl, pfh, Which::kPfh)->Name("pfh_extract/pcl/15")->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_Reid, reid::Pfh)->Name("pfh_extract/reid/15")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Pcl, pfhrgb, Which::kPfhRgb)->Name("pfhrgb_extract/pcl/15")->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_Reid, reid::PfhRgb)->Name("pfhrgb_extract/reid/15")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Pcl, fpfh, Which::kFpfh)->Name("fpfh_extract/pcl/15")->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_Reid, reid::Fpfh)->Name("fpfh_extract/reid/15")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PclNormals, needed, false)->Name("normals/pcl/15")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PclNormals, whole, true)->Name("normals/pcl-whole/15")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReidNormals)->Name("normals/reid/15")->Unit(benchmark::kMillisecond);
