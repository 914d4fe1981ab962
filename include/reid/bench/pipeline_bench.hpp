// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// A Google Benchmark fixture for any SpsPipeline: one line registers, for one pipeline type, the
// per-frame extraction, the per-probe matching against galleries of chosen sizes and the per-sequence
// aggregation, each with counters, and the accuracy of the configuration (rank-1, nAUC) measured once
// on labelled data as counters of the same rows, so speed and accuracy come out of one run:
//
//   #include "reid/bench/pipeline_bench.hpp"
//   using Mine = reid::SpsPipeline<reid::SkeletonJoints<reid::KinectV1>, MyDescriptor>;
//   REID_BENCH_PIPELINE("mine-tj-bf-vote", Mine);                       // brute-force gallery
//   REID_BENCH_PIPELINE("mine-tj-flann-vote", Mine, MyFlannGalleryTag);  // any gallery maker
//
// Benchmark names are `<stage>/<config>[/<gallery size>]`: extract/<config>, match/<config>/<n>
// (n signatures, `all` for the whole gallery of the data), aggregate/<config>. Frames come from the
// demo generator (reid/synth) by default, or from any dataset of reid/datasets/dataset.hpp through
// dataset_data(). A configuration that cannot run on the data (a 3D descriptor without depth, a
// colour descriptor on grey images, no frame that gives a signature, an empty data set, a gallery
// size larger than the data) is skipped with the reason as the benchmark's error message.
//
// Counters (all per iteration unless said):
//   extract:   ms_per_frame, joints (rows described per frame), bytes_per_signature (rows x dims x
//              element size + the joint mask: the payload, not the vector's capacity), ok_fraction
//              (frames that gave a signature), allocs_per_frame (only with an allocation hook);
//   match:     ms_per_probe, gallery_signatures, identities, allocs_per_probe (hook);
//   aggregate: us_per_sequence, frames_per_sequence, allocs_per_sequence (hook);
//   every row: rank1 and nauc (sequence decisions by the pipeline's aggregator, per-subject CMC),
//              rank1_frame and nauc_frame (single-frame CMC), all fractions in [0, 1].
// Allocations are counted only through allocation_hook(): counting them needs a replaced global
// operator new, a whole-program decision a header must not take (tests/support/allocation_counter.hpp
// is one; examples/bench_configs.cpp installs it).
//
// Only the benchmark programs include this header; the core never includes Google Benchmark.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "reid/bench/bench_data.hpp"
#include "reid/core/error.hpp"
#include "reid/core/frame.hpp"
#include "reid/core/identity_scores.hpp"
#include "reid/core/joint_set.hpp"
#include "reid/datasets/dataset.hpp"
#include "reid/eval/cmc.hpp"
#include "reid/synth/people.hpp"

namespace reid::bench {

/// How the fixture counts heap allocations, when the program can: `start` begins counting on this
/// thread, `stop` ends it and returns the count. Both null (the default): no allocation counters.
/// Thread safety: set it once before the benchmarks run; reading it is then safe from any thread.
struct AllocationHook {
  void (*start)() = nullptr;
  std::size_t (*stop)() = nullptr;
  [[nodiscard]] bool enabled() const noexcept { return start && stop; }
};

/// The program's allocation hook (one per program).
[[nodiscard]] inline AllocationHook& allocation_hook() noexcept {
  static AllocationHook h;
  return h;
}

/// The gallery maker of the pipeline's own brute-force gallery (reid::Gallery). A gallery maker is a
/// struct with a `kName` (the config name's gallery part) and `make(pipeline)` returning an empty
/// gallery with enrol(id, signature) and match(probe, IdentityScores&).
/// Thread safety: stateless.
struct BruteForce {
  static constexpr std::string_view kName = "bf";
  template <class P>
  [[nodiscard]] static auto make(const P& p) {
    return p.make_gallery();
  }
};

/// What a registration may change. `data` is called once, on the first benchmark of the
/// configuration that runs (not at registration, so a filtered-out configuration costs nothing); the
/// default renders the demo data (synth:easy, 10 people, 10 frames a sequence) once per program.
/// Thread safety: a plain value type.
template <class JS>
struct Options {
  /// Gallery sizes (signatures) of the match benchmarks; 0 = every gallery signature of the data.
  std::vector<std::size_t> gallery_sizes{0};
  /// The labelled data; null result: the data set is missing (the benchmarks say so).
  std::function<std::shared_ptr<const Data<JS>>()> data;
};

/// The default data of Options<KinectV1>: the demo, rendered once per program.
[[nodiscard]] inline std::shared_ptr<const Data<KinectV1>> default_demo_data() {
  static const std::shared_ptr<const Data<KinectV1>> d = std::make_shared<const Data<KinectV1>>(demo_data());
  return d;
}

namespace detail {
/// "12 x no depth, 3 x person too far" for the statuses of the frames that gave no signature.
inline std::string status_counts(const std::map<Status, std::size_t>& m) {
  std::string out;
  for (const auto& [s, n] : m) {
    if (!out.empty()) out += ", ";
    out += std::to_string(n) + " x " + to_string(s);
  }
  return out;
}
}  // namespace detail

/// The fixture of one configuration: pipeline type P, gallery maker G. Holds the pipeline (a public
/// member, to be configured before the benchmarks run), prepares once (extracts every frame of the
/// data, untimed, for the accuracy counters and the matching inputs) and runs the three stages.
/// Thread safety: not thread-safe (Google Benchmark runs it from one thread; do not use ->Threads()).
template <class P, class G = BruteForce>
class PipelineBench {
 public:
  using pipeline_type = P;
  using joint_set = typename P::joint_set;
  using signature_type = typename P::signature_type;
  using gallery_type = decltype(G::make(std::declval<const P&>()));

  /// What preparation found: the reason the configuration cannot run (empty when it can), the
  /// accuracy and the per-frame figures.
  struct Prepared {
    std::string skip_reason;
    double rank1 = 0, nauc = 0, rank1_frame = 0, nauc_frame = 0;
    double joints = 0, bytes_per_signature = 0, ok_fraction = 0;
    std::size_t frames = 0, gallery_signatures = 0, probe_sequences = 0;
    std::vector<std::pair<IdentityId, signature_type>> gallery;  // round-robin over identities
    std::vector<signature_type> probes;                          // every probe frame's signature
    std::vector<std::vector<IdentityScores>> sequences;          // per probe sequence, per frame
  };

  PipelineBench(std::string name, Options<joint_set> o) : name_(std::move(name)), options_(std::move(o)) {}

  P pipeline;  ///< the configuration; change its settings before the first benchmark runs
  /// Called on every Extraction before use (e.g. a 3D descriptor's cloud stride); may be empty.
  std::function<void(typename P::Extraction&)> configure_extraction;

  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] const Options<joint_set>& options() const noexcept { return options_; }

  /// Prepares on first call (extraction of every frame, gallery, accuracy); later calls return it.
  const Prepared& prepared() {
    if (!prepared_) prepared_ = prepare();
    return *prepared_;
  }

  /// Benchmark: one iteration extracts one frame (all frames in turn, gallery and probe).
  void extract(benchmark::State& state) {
    const Prepared& pr = prepared();
    if (!pr.skip_reason.empty()) return state.SkipWithError(pr.skip_reason.c_str());
    typename P::Extraction ex;
    if (configure_extraction) configure_extraction(ex);
    const auto& frames = data_->frames;
    std::size_t i = 0, allocs = 0, n = 0;
    const AllocationHook hook = allocation_hook();
    const auto t0 = std::chrono::steady_clock::now();
    for (auto _ : state) {
      const Frame<joint_set> f = frames[i].data.view();
      if (hook.enabled()) hook.start();
      benchmark::DoNotOptimize(pipeline.extract(f, ex));
      if (hook.enabled()) allocs += hook.stop();
      i = i + 1 == frames.size() ? 0 : i + 1;
      ++n;
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    state.counters["ms_per_frame"] = n ? ms / static_cast<double>(n) : 0.0;
    state.counters["joints"] = pr.joints;
    state.counters["bytes_per_signature"] = pr.bytes_per_signature;
    state.counters["ok_fraction"] = pr.ok_fraction;
    if (hook.enabled())
      state.counters["allocs_per_frame"] = n ? static_cast<double>(allocs) / static_cast<double>(n) : 0.0;
    accuracy_counters(state, pr);
  }

  /// Benchmark: one iteration matches one probe signature (all in turn) against a gallery of the
  /// first `size` gallery signatures (round-robin over identities; 0 = all of them).
  void match(benchmark::State& state, std::size_t size) {
    const Prepared& pr = prepared();
    if (!pr.skip_reason.empty()) return state.SkipWithError(pr.skip_reason.c_str());
    if (size > pr.gallery.size()) {
      const std::string why = "gallery size " + std::to_string(size) + " > the " + std::to_string(pr.gallery.size()) +
                              " gallery signatures of " + data_->name + " (use more identities or frames)";
      return state.SkipWithError(why.c_str());
    }
    if (pr.probes.empty()) return state.SkipWithError("no probe frame gave a signature");
    const gallery_type& g = gallery_of(size == 0 ? pr.gallery.size() : size, pr.gallery);
    IdentityScores out;
    (void)g.match(pr.probes.front(), out);  // builds a lazy index (FLANN) outside the timing
    std::size_t i = 0, allocs = 0, n = 0;
    const AllocationHook hook = allocation_hook();
    const auto t0 = std::chrono::steady_clock::now();
    for (auto _ : state) {
      if (hook.enabled()) hook.start();
      benchmark::DoNotOptimize(g.match(pr.probes[i], out));
      if (hook.enabled()) allocs += hook.stop();
      i = i + 1 == pr.probes.size() ? 0 : i + 1;
      ++n;
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    state.counters["ms_per_probe"] = n ? ms / static_cast<double>(n) : 0.0;
    state.counters["gallery_signatures"] = static_cast<double>(g.size());
    state.counters["identities"] = static_cast<double>(g.identities());
    if (hook.enabled())
      state.counters["allocs_per_probe"] = n ? static_cast<double>(allocs) / static_cast<double>(n) : 0.0;
    accuracy_counters(state, pr);
  }

  /// Benchmark: one iteration aggregates one probe sequence's per-frame scores (all in turn).
  void aggregate(benchmark::State& state) {
    const Prepared& pr = prepared();
    if (!pr.skip_reason.empty()) return state.SkipWithError(pr.skip_reason.c_str());
    if (pr.sequences.empty()) return state.SkipWithError("no probe sequence");
    IdentityScores out;
    std::size_t i = 0, allocs = 0, n = 0, frames = 0;
    const AllocationHook hook = allocation_hook();
    const auto t0 = std::chrono::steady_clock::now();
    for (auto _ : state) {
      const auto& seq = pr.sequences[i];
      if (hook.enabled()) hook.start();
      auto acc = pipeline.aggregator.start();
      for (const IdentityScores& s : seq) acc.add(s);
      acc.result(out);
      benchmark::DoNotOptimize(out.scores.data());
      if (hook.enabled()) allocs += hook.stop();
      frames += seq.size();
      i = i + 1 == pr.sequences.size() ? 0 : i + 1;
      ++n;
    }
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    const double dn = static_cast<double>(n ? n : 1);
    state.counters["us_per_sequence"] = us / dn;
    state.counters["frames_per_sequence"] = static_cast<double>(frames) / dn;
    if (hook.enabled()) state.counters["allocs_per_sequence"] = static_cast<double>(allocs) / dn;
    accuracy_counters(state, pr);
  }

 private:
  static void accuracy_counters(benchmark::State& state, const Prepared& pr) {
    state.counters["rank1"] = pr.rank1;
    state.counters["nauc"] = pr.nauc;
    state.counters["rank1_frame"] = pr.rank1_frame;
    state.counters["nauc_frame"] = pr.nauc_frame;
  }

  /// The gallery of the first `size` signatures of `from` (kept for later calls).
  const gallery_type& gallery_of(std::size_t size, const std::vector<std::pair<IdentityId, signature_type>>& from) {
    auto it = galleries_.find(size);
    if (it != galleries_.end()) return it->second;
    gallery_type g = G::make(pipeline);
    for (std::size_t k = 0; k < size; ++k) (void)g.enrol(from[k].first, from[k].second);
    return galleries_.emplace(size, std::move(g)).first->second;
  }

  Prepared prepare() {
    Prepared pr;
    data_ = options_.data ? options_.data() : nullptr;
    if (!data_) {
      pr.skip_reason = "no data set (Options::data gave none)";
      return pr;
    }
    const Data<joint_set>& d = *data_;
    if (d.frames.empty()) {
      pr.skip_reason = "data set '" + d.name + "' is empty (no frames)";
      return pr;
    }
    if constexpr (P::kDescribesCloud) {
      if (!d.has_depth()) {
        pr.skip_reason = "a 3D descriptor needs depth; data set '" + d.name + "' has none";
        return pr;
      }
    }
    typename P::Extraction ex;
    if (configure_extraction) configure_extraction(ex);
    std::map<Status, std::size_t> failed;
    std::vector<std::optional<signature_type>> sigs(d.frames.size());
    double joints = 0, bytes = 0;
    std::size_t ok = 0;
    for (std::size_t i = 0; i < d.frames.size(); ++i) {
      const Status s = pipeline.extract(d.frames[i].data.view(), ex);
      if (s != Status::kOk) {
        ++failed[s];
        continue;
      }
      ++ok;
      joints += static_cast<double>(ex.signature.joints());
      bytes += static_cast<double>(ex.signature.data().size() * sizeof(typename signature_type::value_type) +
                                   sizeof(JointMask));
      sigs[i] = ex.signature;
    }
    pr.frames = d.frames.size();
    pr.ok_fraction = static_cast<double>(ok) / static_cast<double>(d.frames.size());
    if (ok > 0) {
      pr.joints = joints / static_cast<double>(ok);
      pr.bytes_per_signature = bytes / static_cast<double>(ok);
    }
    if (ok == 0) {
      pr.skip_reason = "no frame of '" + d.name + "' gave a signature (" + detail::status_counts(failed) + ")";
      if (!P::kDescribesCloud && !d.has_colour())
        pr.skip_reason += "; '" + d.name + "' is grey: a colour descriptor cannot run on it";
      return pr;
    }
    // The gallery, round-robin over identities (so a smaller gallery still holds many of them).
    std::map<IdentityId, std::vector<std::size_t>> by_id;
    for (std::size_t i = 0; i < d.frames.size(); ++i)
      if (d.frames[i].gallery && sigs[i]) by_id[d.frames[i].identity].push_back(i);
    for (std::size_t round = 0;; ++round) {
      bool any = false;
      for (const auto& [id, idx] : by_id)
        if (round < idx.size()) {
          pr.gallery.emplace_back(id, *sigs[idx[round]]);
          any = true;
        }
      if (!any) break;
    }
    pr.gallery_signatures = pr.gallery.size();
    if (pr.gallery.empty()) {
      pr.skip_reason = "no gallery frame of '" + d.name + "' gave a signature (" + detail::status_counts(failed) + ")";
      return pr;
    }
    const gallery_type& g = gallery_of(pr.gallery.size(), pr.gallery);
    // Probe frames, grouped by sequence in order of appearance.
    std::vector<eval::Query> frame_queries, sequence_queries;
    std::map<std::size_t, std::size_t> seq_index;
    std::vector<IdentityId> seq_truth;
    for (std::size_t i = 0; i < d.frames.size(); ++i) {
      const LabelledFrame<joint_set>& f = d.frames[i];
      if (f.gallery) continue;
      const auto [it, created] = seq_index.try_emplace(f.sequence, pr.sequences.size());
      if (created) {
        pr.sequences.emplace_back();
        seq_truth.push_back(f.identity);
      }
      if (!sigs[i]) continue;
      eval::Query q;
      q.truth = f.identity;
      (void)g.match(*sigs[i], q.scores);
      pr.probes.push_back(*sigs[i]);
      pr.sequences[it->second].push_back(q.scores);
      frame_queries.push_back(std::move(q));
    }
    pr.probe_sequences = pr.sequences.size();
    if (pr.sequences.empty()) {
      pr.skip_reason = "data set '" + d.name + "' has no probe frames";
      return pr;
    }
    if (frame_queries.empty()) {
      pr.skip_reason = "no probe frame of '" + d.name + "' gave a signature (" + detail::status_counts(failed) + ")";
      return pr;
    }
    for (std::size_t s = 0; s < pr.sequences.size(); ++s) {
      auto acc = pipeline.aggregator.start();
      for (const IdentityScores& sc : pr.sequences[s]) acc.add(sc);
      eval::Query q;
      q.truth = seq_truth[s];
      acc.result(q.scores);
      sequence_queries.push_back(std::move(q));
    }
    const eval::Cmc fc = eval::cmc(frame_queries), sc = eval::cmc(sequence_queries);
    pr.rank1_frame = fc.rank1;
    pr.nauc_frame = fc.nauc;
    pr.rank1 = sc.rank1;
    pr.nauc = sc.nauc;
    return pr;
  }

  std::string name_;
  Options<joint_set> options_;
  std::shared_ptr<const Data<joint_set>> data_;
  std::optional<Prepared> prepared_;
  std::map<std::size_t, gallery_type> galleries_;
};

/// Registers the benchmarks of configuration `name` (pipeline P, gallery maker G): extract/<name>,
/// match/<name>/<size> for every size of `o.gallery_sizes` (`all` for 0) and aggregate/<name>.
/// Options<KinectV1> without data get the demo. Returns the fixture (configure its pipeline before
/// the benchmarks run). Call before benchmark::RunSpecifiedBenchmarks (at static initialisation
/// through REID_BENCH_PIPELINE, or from main).
template <class P, class G = BruteForce>
std::shared_ptr<PipelineBench<P, G>> register_pipeline(const std::string& name, Options<typename P::joint_set> o = {}) {
  if constexpr (std::is_same_v<typename P::joint_set, KinectV1>) {
    if (!o.data) o.data = default_demo_data;
  }
  auto b = std::make_shared<PipelineBench<P, G>>(name, std::move(o));
  benchmark::RegisterBenchmark(("extract/" + name).c_str(), [b](benchmark::State& s) {
    b->extract(s);
  })->Unit(benchmark::kMillisecond);
  for (const std::size_t size : b->options().gallery_sizes)
    benchmark::RegisterBenchmark(
        ("match/" + name + "/" + (size == 0 ? std::string("all") : std::to_string(size))).c_str(),
        [b, size](benchmark::State& s) { b->match(s, size); })
        ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("aggregate/" + name).c_str(), [b](benchmark::State& s) {
    b->aggregate(s);
  })->Unit(benchmark::kMicrosecond);
  return b;
}

}  // namespace reid::bench

#define REID_BENCH_CAT_INNER(a, b) a##b
#define REID_BENCH_CAT(a, b) REID_BENCH_CAT_INNER(a, b)
/// Registers configuration `name` (a string) of pipeline type `...` (then optionally a gallery maker,
/// reid::bench::BruteForce by default) with the default options: one line per pipeline type.
#define REID_BENCH_PIPELINE(name, ...)                                                     \
  [[maybe_unused]] static const auto REID_BENCH_CAT(reid_bench_registered_, __COUNTER__) = \
      ::reid::bench::register_pipeline<__VA_ARGS__>(name)
