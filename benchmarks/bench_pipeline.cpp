// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// The per-frame path of a robot, by value (a new result every call) against the reusing
// overloads (extract into an Extraction, match into IdentityScores, result into a reused
// object). Counter `allocs` = heap allocations per iteration (replaced operator new).
//   build/benchmarks/bench_pipeline --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include "reid/descriptors/sift.hpp"
#include "reid/pipeline/sps_pipeline.hpp"
#include "reid/synth/people.hpp"
#include "support/allocation_counter.hpp"

namespace {

using Sps = reid::SpsPipeline<reid::SkeletonJoints<reid::KinectV1>, reid::Sift, reid::Euclidean, reid::TrackedJoints,
                              reid::Vote>;

struct Scene {
  Sps sps;
  std::vector<reid::synth::Frame> frames;
  Sps::gallery_type gallery;
  std::vector<Sps::signature_type> probes;
  static const Scene& get() {
    static const Scene s = [] {
      Scene sc;
      reid::synth::Setting st;
      st.identities = 10;
      const reid::synth::Generator g(st);
      for (int id = 0; id < 10; ++id)
        for (int i = 0; i < 10; ++i) {
          auto f = g.frame(id, reid::synth::SequenceKind::kGallery, i);
          const auto ex = sc.sps.extract(f.rgb.view(), f.skeleton, f.camera);
          if (ex.ok()) (void)sc.gallery.enrol(id, ex.signature);
          if (i == 5) sc.frames.push_back(std::move(f));
        }
      for (const auto& f : sc.frames) {
        const auto ex = sc.sps.extract(f.rgb.view(), f.skeleton, f.camera);
        if (ex.ok()) sc.probes.push_back(ex.signature);
      }
      return sc;
    }();
    return s;
  }
};

template <class F>
void run_counted(benchmark::State& state, F&& f) {
  std::size_t allocs = 0, iterations = 0;
  for (auto _ : state) {
    allocs += reid::test::allocations_of(f);
    ++iterations;
  }
  state.counters["allocs"] = iterations ? static_cast<double>(allocs) / static_cast<double>(iterations) : 0.0;
}

void extract_by_value(benchmark::State& state) {
  const Scene& s = Scene::get();
  std::size_t i = 0;
  run_counted(state, [&] {
    const auto& f = s.frames[i++ % s.frames.size()];
    auto ex = s.sps.extract(f.rgb.view(), f.skeleton, f.camera);
    benchmark::DoNotOptimize(ex.signature.data().data());
  });
}
void extract_reused(benchmark::State& state) {
  const Scene& s = Scene::get();
  Sps::Extraction ex;
  std::size_t i = 0;
  run_counted(state, [&] {
    const auto& f = s.frames[i++ % s.frames.size()];
    benchmark::DoNotOptimize(s.sps.extract(f.rgb.view(), f.skeleton, f.camera, ex));
  });
}
void match_by_value(benchmark::State& state) {
  const Scene& s = Scene::get();
  std::size_t i = 0;
  run_counted(state, [&] {
    auto r = s.gallery.match(s.probes[i++ % s.probes.size()]);
    benchmark::DoNotOptimize(r.scores.data());
  });
}
void match_reused(benchmark::State& state) {
  const Scene& s = Scene::get();
  reid::IdentityScores r;
  std::size_t i = 0;
  run_counted(state, [&] { benchmark::DoNotOptimize(s.gallery.match(s.probes[i++ % s.probes.size()], r)); });
}
void vote_by_value(benchmark::State& state) {
  const Scene& s = Scene::get();
  const auto scores = s.gallery.match(s.probes[0]);
  auto acc = s.sps.aggregator.start();
  acc.add(scores);
  run_counted(state, [&] {
    acc.add(scores);
    auto r = acc.result();
    benchmark::DoNotOptimize(r.scores.data());
  });
}
void vote_reused(benchmark::State& state) {
  const Scene& s = Scene::get();
  const auto scores = s.gallery.match(s.probes[0]);
  auto acc = s.sps.aggregator.start();
  acc.add(scores);
  reid::IdentityScores r;
  run_counted(state, [&] {
    acc.add(scores);
    acc.result(r);
    benchmark::DoNotOptimize(r.scores.data());
  });
}

}  // namespace

BENCHMARK(extract_by_value)->Name("pipeline_extract/sift/by_value")->Unit(benchmark::kMicrosecond);
BENCHMARK(extract_reused)->Name("pipeline_extract/sift/reused")->Unit(benchmark::kMicrosecond);
BENCHMARK(match_by_value)->Name("gallery_match/brute_100/by_value")->Unit(benchmark::kMicrosecond);
BENCHMARK(match_reused)->Name("gallery_match/brute_100/reused")->Unit(benchmark::kMicrosecond);
BENCHMARK(vote_by_value)->Name("vote_add_result/10/by_value")->Unit(benchmark::kMicrosecond);
BENCHMARK(vote_reused)->Name("vote_add_result/10/reused")->Unit(benchmark::kMicrosecond);
