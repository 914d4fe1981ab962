// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// Matching while another thread enrols: reid::SharedGallery against a plain reid::Gallery.
//
// shared_gallery_match/<threads>/<enrolling>: probes matched against a SharedGallery of 1,000
//   SIFT-like signatures (100 identities x 10, 20 joints x 128 floats) by <threads> threads (the
//   benchmark's own and threads-1 helpers), while one more thread enrols a new identity and
//   removes the previous one: enrolling = 1 back to back, as fast as it can (it takes a core of
//   its own), 2 a hundred times a second (a robot's rate), 0 not at all. Counters: qps = probes
//   matched per second by all reader threads together (wall clock), enrols_per_s = enrol+remove
//   pairs per second of the writer, p99_us / max_us = latency of one match on the benchmark thread.
// gallery_match/<threads>/0: the same probes on a plain Gallery, nobody enrolling (the reference:
//   a plain Gallery cannot be enrolled into while it is matched).
// locked_gallery_match/<threads>/<enrolling>: a plain Gallery behind a std::shared_mutex (readers
//   shared, the writer exclusive), the usual alternative: readers wait for every enrolment.
// shared_gallery_enrol/<n>, shared_gallery_snapshot/<n>: the cost of one enrolment (derive and
//   publish a snapshot; the identity is removed again outside the timing) and of taking one
//   snapshot, at n = 1,000 and 100,000 ORB-like signatures (20 joints x 32 bytes, 10 per identity).
// gallery_copy_enrol/<n>: copy-on-write of a plain Gallery (copy it, enrol one signature), what
//   sharing a Gallery by copying would cost per enrolment.
// shared_gallery_to_gallery/<n>: a snapshot converted to a Gallery (what saving it starts with).
//
// The machine's other load matters here (2 cores shared): note `uptime` beside the numbers.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <shared_mutex>
#include <thread>
#include <vector>

#include "reid/core/joint_sets/kinect_v1.hpp"
#include "reid/matching/gallery.hpp"
#include "reid/matching/shared_gallery.hpp"
#include "support/splitmix.hpp"

namespace {

using JS = reid::KinectV1;
constexpr int kPerIdentity = 10;

template <class T>
reid::Signature<T, JS> make_sig(reid::test::SplitMix64& r, int dims) {
  reid::Signature<T, JS> s(dims);
  std::vector<T> row(static_cast<std::size_t>(dims));
  for (int j = 0; j < JS::kCount; ++j) {
    if (r.below(5) == 0) continue;  // about 80 % of the joints, as tracked skeletons give
    for (auto& v : row) {
      if constexpr (std::is_floating_point_v<T>)
        v = 255.f * r.uniformf();
      else
        v = static_cast<T>(r.next() & 0xffu);
    }
    s.push_row(j, row.data());
  }
  if (s.empty()) s.push_row(0, row.data());
  return s;
}

using FloatGallery = reid::Gallery<float, JS>;
using Shared = reid::SharedGallery<FloatGallery>;
constexpr int kFloatDims = 128;
constexpr int kQueryIdentities = 100;

struct QueryData {
  std::vector<reid::Signature<float, JS>> gallery, probes, extra;
  QueryData() {
    reid::test::SplitMix64 r{42};
    for (int i = 0; i < kQueryIdentities * kPerIdentity; ++i) gallery.push_back(make_sig<float>(r, kFloatDims));
    for (int i = 0; i < 64; ++i) probes.push_back(make_sig<float>(r, kFloatDims));
    for (int i = 0; i < 64; ++i) extra.push_back(make_sig<float>(r, kFloatDims));
  }
};
const QueryData& query_data() {
  static const QueryData d;
  return d;
}

// Runs `match(probe_index)` on the benchmark thread and threads-1 helpers, and `write(i)` on one
// more thread when enrolling (1: back to back, 2: 100 times a second); reports probes per second
// of all readers, writes per second, and the benchmark thread's 99th-percentile and worst
// latency of one match (what a reader waiting on a writer shows up in).
template <class Match, class Write>
void run_readers(benchmark::State& state, Match match, Write write) {
  using Clock = std::chrono::steady_clock;
  const auto threads = static_cast<int>(state.range(0));
  const auto enrolling = state.range(1);
  std::atomic<bool> stop{false};
  std::atomic<long> helper_queries{0}, writes{0};
  std::vector<std::thread> helpers;
  for (int t = 1; t < threads; ++t)
    helpers.emplace_back([&, t] {
      long n = 0;
      for (std::size_t i = static_cast<std::size_t>(t); !stop.load(std::memory_order_relaxed); ++i, ++n) match(i);
      helper_queries += n;
    });
  std::thread writer;
  if (enrolling != 0)
    writer = std::thread([&] {
      long n = 0;
      for (std::size_t i = 0; !stop.load(std::memory_order_relaxed); ++i, ++n) {
        write(i);
        if (enrolling == 2) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      writes += n;
    });
  std::vector<double> latency;
  latency.reserve(1 << 16);
  const auto t0 = Clock::now();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto a = Clock::now();
    match(i++);
    latency.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  stop = true;
  for (auto& h : helpers) h.join();
  if (writer.joinable()) writer.join();
  std::sort(latency.begin(), latency.end());
  state.counters["qps"] = static_cast<double>(static_cast<long>(i) + helper_queries.load()) / seconds;
  state.counters["enrols_per_s"] = static_cast<double>(writes.load()) / seconds;
  if (!latency.empty()) {
    state.counters["p99_us"] = latency[latency.size() * 99 / 100];
    state.counters["max_us"] = latency.back();
  }
}

void BM_SharedGalleryMatch(benchmark::State& state) {
  const auto& d = query_data();
  Shared g;
  g.update([&](Shared::Builder& b) {
    for (std::size_t i = 0; i < d.gallery.size(); ++i)
      (void)b.enrol(static_cast<reid::IdentityId>(i / kPerIdentity), d.gallery[i]);
  });
  run_readers(
      state,
      [&](std::size_t i) {
        thread_local reid::IdentityScores out;
        benchmark::DoNotOptimize(g.match(d.probes[i % d.probes.size()], out));
      },
      [&](std::size_t i) {  // a new identity in, the previous new one out: the size stays put
        const auto id = static_cast<reid::IdentityId>(kQueryIdentities + i);
        (void)g.enrol(id, d.extra[i % d.extra.size()]);
        if (i > 0) (void)g.remove(id - 1);
      });
}

void BM_GalleryMatch(benchmark::State& state) {
  const auto& d = query_data();
  FloatGallery g;
  for (std::size_t i = 0; i < d.gallery.size(); ++i)
    (void)g.enrol(static_cast<reid::IdentityId>(i / kPerIdentity), d.gallery[i]);
  run_readers(
      state,
      [&](std::size_t i) {
        thread_local reid::IdentityScores out;
        benchmark::DoNotOptimize(g.match(d.probes[i % d.probes.size()], out));
      },
      [](std::size_t) {});
}

void BM_LockedGalleryMatch(benchmark::State& state) {
  const auto& d = query_data();
  FloatGallery g;
  std::shared_mutex m;
  for (std::size_t i = 0; i < d.gallery.size(); ++i)
    (void)g.enrol(static_cast<reid::IdentityId>(i / kPerIdentity), d.gallery[i]);
  run_readers(
      state,
      [&](std::size_t i) {
        thread_local reid::IdentityScores out;
        const std::shared_lock<std::shared_mutex> lock(m);
        benchmark::DoNotOptimize(g.match(d.probes[i % d.probes.size()], out));
      },
      [&](std::size_t i) {
        const auto id = static_cast<reid::IdentityId>(kQueryIdentities + i);
        const std::unique_lock<std::shared_mutex> lock(m);
        (void)g.enrol(id, d.extra[i % d.extra.size()]);
        if (i > 0) (void)g.remove(id - 1);
      });
}

// Large galleries of ORB-like rows for the cost of one change.
using BinaryGallery = reid::Gallery<std::uint8_t, JS>;
using SharedBinary = reid::SharedGallery<BinaryGallery>;
constexpr int kBinaryDims = 32;

std::vector<reid::Signature<std::uint8_t, JS>> binary_signatures(std::size_t n) {
  reid::test::SplitMix64 r{7};
  std::vector<reid::Signature<std::uint8_t, JS>> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(make_sig<std::uint8_t>(r, kBinaryDims));
  return out;
}

BinaryGallery binary_gallery(std::size_t n) {
  const auto sigs = binary_signatures(n);
  BinaryGallery g;
  for (std::size_t i = 0; i < n; ++i) (void)g.enrol(static_cast<reid::IdentityId>(i / kPerIdentity), sigs[i]);
  return g;
}

void BM_SharedGalleryEnrol(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  SharedBinary g(binary_gallery(n));
  reid::test::SplitMix64 r{9};
  const auto sig = make_sig<std::uint8_t>(r, kBinaryDims);
  const auto id = static_cast<reid::IdentityId>(n);  // a new identity
  for (auto _ : state) {
    benchmark::DoNotOptimize(g.enrol(id, sig));
    state.PauseTiming();
    (void)g.remove(id);
    state.ResumeTiming();
  }
  state.counters["segments"] = static_cast<double>(g.snapshot()->segments());
}

void BM_SharedGallerySnapshot(benchmark::State& state) {
  const SharedBinary g(binary_gallery(static_cast<std::size_t>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(g.snapshot());
}

void BM_SharedGalleryToGallery(benchmark::State& state) {
  const SharedBinary g(binary_gallery(static_cast<std::size_t>(state.range(0))));
  const auto snap = g.snapshot();
  for (auto _ : state) benchmark::DoNotOptimize(snap->to_gallery());
}

void BM_GalleryCopyEnrol(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const BinaryGallery g = binary_gallery(n);
  const auto sig = g.signatures()[0];
  for (auto _ : state) {
    auto copy = std::make_shared<BinaryGallery>(g);
    benchmark::DoNotOptimize(copy->enrol(static_cast<reid::IdentityId>(n), sig));
  }
}

}  // namespace

BENCHMARK(BM_SharedGalleryMatch)
    ->Name("shared_gallery_match")
    ->ArgsProduct({{1, 2}, {0, 1, 2}})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK(BM_GalleryMatch)
    ->Name("gallery_match")
    ->Args({1, 0})
    ->Args({2, 0})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK(BM_LockedGalleryMatch)
    ->Name("locked_gallery_match")
    ->ArgsProduct({{1, 2}, {0, 1, 2}})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK(BM_SharedGalleryEnrol)->Name("shared_gallery_enrol")->Arg(1000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SharedGallerySnapshot)->Name("shared_gallery_snapshot")->Arg(1000)->Arg(100000);
BENCHMARK(BM_GalleryCopyEnrol)->Name("gallery_copy_enrol")->Arg(1000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SharedGalleryToGallery)
    ->Name("shared_gallery_to_gallery")
    ->Arg(1000)
    ->Arg(100000)
    ->Unit(benchmark::kMicrosecond);
