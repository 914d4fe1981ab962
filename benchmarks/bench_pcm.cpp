// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// PCM matching (Sec. IV) and model update (Sec. VI), single-threaded, on synthetic people in the
// standard pose (tests/support/synthetic_body.hpp: each identity its own body proportions):
//   models: 360-degree bodies, voxel grid 1 cm (about 20,000 points each);
//   probes: a front view of one identity, 3 mm noise, slightly off the standard pose (warping error),
//           voxel grid 1.6 cm (about 5,000 points).
// pcm_gallery/pcl/50: per model, pcl::IterativeClosestPoint (target tree built at enrolment, same
//   correspondence distance, iterations and epsilons as ours) on the 5,000-point probe, then
//   getFitnessScore(); the smallest wins.
// pcm_gallery/reid/N: reid::pcm::PcmGallery::match (probe voxel grid 4 cm inside, ICP, Eq. 1) against
//   N models. pcm_gallery/reid_abandon/N: the same with early abandonment (exact rank 1).
// Counters: agree = share of the probes whose winner equals PCL's (pcl/50 and reid/50, measured before
//   the timed loop on kProbes probes), rank1 = share whose winner is the probe's own identity,
//   probe_points / model_points = sizes.
// pcm_model_update/reid/1: ModelBuilder::add of one front view (by part) to a model of about 20,000
//   points (the builder's state is copied outside the timed region).

#include <benchmark/benchmark.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <vector>

#include "reid/pcm/model_builder.hpp"
#include "reid/pcm/pcm_gallery.hpp"
#include "reid/pcm/voxel_grid.hpp"
#include "support/synthetic_body.hpp"

namespace {

constexpr int kProbes = 6;

reid::Cloud model_of(int id) {
  const reid::Cloud m = reid::test::synthetic_body(reid::test::random_shape(static_cast<std::uint64_t>(id)), 60000,
                                                   1000 + static_cast<std::uint64_t>(id));
  reid::Cloud pos, v;  // positions only: 1,000 models must fit in memory
  pos.points = m.points;
  (void)reid::pcm::voxel_grid(pos, 0.01f, v);
  return v;
}

reid::Cloud probe_of(int id, std::uint64_t seed) {
  reid::Cloud p = reid::test::synthetic_body(reid::test::random_shape(static_cast<std::uint64_t>(id)), 40000, seed,
                                             true, nullptr, 0.003f);
  Eigen::Isometry3f off = Eigen::Isometry3f::Identity();
  off.linear() = Eigen::AngleAxisf(0.04f, Eigen::Vector3f(0.3f, -0.9f, 0.2f).normalized()).toRotationMatrix();
  off.translation() = Eigen::Vector3f(0.01f, -0.015f, 0.01f);
  reid::Cloud pos, v;
  for (auto& x : p.points) pos.points.push_back(off * x);
  (void)reid::pcm::voxel_grid(pos, 0.016f, v);
  return v;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const reid::Cloud& c) {
  auto out = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  out->reserve(c.size());
  for (const auto& p : c.points) out->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return out;
}

/// The shared inputs, built once per gallery size.
struct Fixture {
  std::vector<reid::Cloud> models;
  std::vector<reid::Cloud> probes;
  std::vector<int> truth;
};

const Fixture& fixture(int n) {
  static std::map<int, std::unique_ptr<Fixture>> cache;
  auto& f = cache[n];
  if (!f) {
    f = std::make_unique<Fixture>();
    for (int i = 0; i < n; ++i) f->models.push_back(model_of(i));
    for (int k = 0; k < kProbes; ++k) {
      const int id = (k * 7) % n;
      f->truth.push_back(id);
      f->probes.push_back(probe_of(id, 5000 + static_cast<std::uint64_t>(k)));
    }
  }
  return *f;
}

reid::pcm::PcmGallery::Setting reid_setting(bool abandon) {
  reid::pcm::PcmGallery::Setting s;
  s.early_abandonment = abandon;
  return s;
}

/// PCL's ICP with our settings (max correspondence distance, iterations, epsilons).
struct PclGallery {
  std::vector<std::unique_ptr<pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>> icp;
  explicit PclGallery(const std::vector<reid::Cloud>& models) {
    const reid::registration::IcpSetting s;
    for (const auto& m : models) {
      auto i = std::make_unique<pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>();
      i->setInputTarget(to_pcl(m));
      i->setMaxCorrespondenceDistance(s.max_correspondence_distance);
      i->setMaximumIterations(s.max_iterations);
      i->setTransformationEpsilon(static_cast<double>(s.translation_epsilon) * s.translation_epsilon);
      i->setTransformationRotationEpsilon(std::cos(static_cast<double>(s.rotation_epsilon)));
      icp.push_back(std::move(i));
    }
  }
  /// Index of the winning model for `probe`.
  int match(const pcl::PointCloud<pcl::PointXYZ>::Ptr& probe) {
    pcl::PointCloud<pcl::PointXYZ> aligned;
    double best = std::numeric_limits<double>::infinity();
    int arg = -1;
    for (std::size_t m = 0; m < icp.size(); ++m) {
      icp[m]->setInputSource(probe);
      icp[m]->align(aligned);
      const double f = icp[m]->getFitnessScore();
      if (f < best) {
        best = f;
        arg = static_cast<int>(m);
      }
    }
    return arg;
  }
};

std::vector<int> pcl_winners(int n) {
  static std::map<int, std::vector<int>> cache;
  auto& w = cache[n];
  if (w.empty()) {
    const Fixture& f = fixture(n);
    PclGallery g(f.models);
    for (const auto& p : f.probes) w.push_back(g.match(to_pcl(p)));
  }
  return w;
}

void BM_PclGallery(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Fixture& f = fixture(n);
  const std::vector<int> winners = pcl_winners(n);
  PclGallery g(f.models);
  std::vector<pcl::PointCloud<pcl::PointXYZ>::Ptr> probes;
  for (const auto& p : f.probes) probes.push_back(to_pcl(p));
  int rank1 = 0;
  for (std::size_t k = 0; k < winners.size(); ++k) rank1 += winners[k] == f.truth[k] ? 1 : 0;
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(g.match(probes[k]));
    k = (k + 1) % probes.size();
  }
  state.counters["rank1"] = static_cast<double>(rank1) / static_cast<double>(winners.size());
  state.counters["probe_points"] = static_cast<double>(f.probes[0].size());
  state.counters["model_points"] = static_cast<double>(f.models[0].size());
}

void BM_ReidGallery(benchmark::State& state, bool abandon) {
  const int n = static_cast<int>(state.range(0));
  const Fixture& f = fixture(n);
  reid::pcm::PcmGallery g(reid_setting(abandon));
  for (int i = 0; i < n; ++i) (void)g.enrol(i, f.models[static_cast<std::size_t>(i)]);
  reid::IdentityScores out;
  reid::pcm::PcmGallery::Workspace ws;  // reused, as a caller matching at frame rate does
  int rank1 = 0, agree = 0;
  std::vector<int> winners;
  for (std::size_t k = 0; k < f.probes.size(); ++k) {
    g.match(f.probes[k], out);
    const int w = out.best() ? static_cast<int>(*out.best()) : -1;
    winners.push_back(w);
    rank1 += w == f.truth[k] ? 1 : 0;
  }
  if (n == 50) {
    const std::vector<int> pw = pcl_winners(n);
    for (std::size_t k = 0; k < pw.size(); ++k) agree += pw[k] == winners[k] ? 1 : 0;
    state.counters["agree"] = static_cast<double>(agree) / static_cast<double>(pw.size());
  }
  std::size_t k = 0;
  for (auto _ : state) {
    g.match(f.probes[k], out, ws);
    benchmark::DoNotOptimize(out.scores.data());
    k = (k + 1) % f.probes.size();
  }
  state.counters["rank1"] = static_cast<double>(rank1) / static_cast<double>(f.probes.size());
  state.counters["probe_points"] = static_cast<double>(f.probes[0].size());
  state.counters["model_points"] = static_cast<double>(f.models[0].size());
}

void BM_ModelUpdate(benchmark::State& state) {
  const reid::test::BodyShape shape;
  reid::pcm::ModelBuilder base;
  (void)base.add(reid::test::synthetic_body(shape, 60000, 1));
  const reid::Cloud frame = reid::test::synthetic_body(shape, 25000, 2, true, nullptr, 0.003f);
  for (auto _ : state) {
    state.PauseTiming();
    reid::pcm::ModelBuilder b = base;
    state.ResumeTiming();
    benchmark::DoNotOptimize(b.add(frame));
  }
  state.counters["model_points"] = static_cast<double>(base.model().size());
  state.counters["frame_points"] = static_cast<double>(frame.size());
}

}  // namespace

BENCHMARK(BM_PclGallery)->Name("pcm_gallery/pcl")->Arg(50)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_ReidGallery, reid, false)
    ->Name("pcm_gallery/reid")
    ->Arg(10)
    ->Arg(50)
    ->Arg(200)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReidGallery, reid_abandon, true)
    ->Name("pcm_gallery/reid_abandon")
    ->Arg(50)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ModelUpdate)->Name("pcm_model_update/reid/1")->Unit(benchmark::kMillisecond);
