// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// Saving and loading galleries of 100 and 1,000 identities (issue 11, persistent galleries):
//   gallery_save/<kind>/<identities>: save_gallery to a file in the temporary folder, durable
//     (write, fsync of the data, rename, fsync of the folder: the fsyncs are in the time);
//   gallery_load/<kind>/<identities>: load_gallery_as from that file (read, checksum, checks,
//     enrolment again: PCM models rebuild their kd-trees, the skeleton gallery learns again).
// Kinds, with realistic content per identity:
//   sift: reid::Gallery<float, NITE> of 5 signatures of 15 joints x 128 floats (SIFT);
//   orb:  reid::Gallery<uint8_t, NITE> of 5 signatures of 15 joints x 32 bytes (ORB);
//   ratio: RatioTestGallery<float> of 5 keypoint sets of 20 SIFT rows;
//   pcm: PcmGallery of one body model of 1,500 points;
//   skeleton: SkeletonGallery<13> of one sequence of 20 frames (discriminant metric).
// Counter bytes = the file's size. Real time (the fsyncs wait for the disk).

#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "reid/core/joint_sets/nite.hpp"
#include "reid/io/gallery_file.hpp"

namespace {

namespace fs = std::filesystem;
using JS = reid::Nite;
constexpr int kPer = 5;

template <class T>
reid::Gallery<T, JS> make_rows(int identities, int dims) {
  std::mt19937 rng(1);
  reid::Gallery<T, JS> g;
  std::vector<T> row(static_cast<std::size_t>(dims));
  for (int k = 0; k < kPer; ++k)
    for (int i = 0; i < identities; ++i) {
      reid::Signature<T, JS> s(dims);
      for (int j = 0; j < JS::kCount; ++j) {
        for (auto& v : row) v = static_cast<T>(rng() % 256u);
        s.push_row(j, row.data());
      }
      (void)g.enrol(i, std::move(s));
    }
  return g;
}

reid::RatioTestGallery<float> make_ratio(int identities) {
  std::mt19937 rng(2);
  reid::RatioTestGallery<float> g;
  std::vector<float> row(128);
  for (int k = 0; k < kPer; ++k)
    for (int i = 0; i < identities; ++i) {
      reid::KeypointSet<float> s(128);
      for (int r = 0; r < 20; ++r) {
        for (auto& v : row) v = static_cast<float>(rng() % 256u);
        s.push(reid::FeaturePoint{}, row.data());
      }
      (void)g.enrol(i, s);
    }
  return g;
}

reid::pcm::PcmGallery make_pcm(int identities) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  reid::pcm::PcmGallery g;
  for (int i = 0; i < identities; ++i) {
    reid::Cloud c;
    for (int p = 0; p < 1500; ++p) c.points.emplace_back(0.25f * u(rng), 0.85f * u(rng), 0.15f * u(rng));
    (void)g.enrol(i, std::move(c));
  }
  return g;
}

reid::pcm::SkeletonGallery<13> make_skeleton(int identities) {
  std::mt19937 rng(4);
  std::normal_distribution<float> n(0.f, 0.01f);
  reid::pcm::SkeletonGallery<13> g;
  for (int i = 0; i < identities; ++i) {
    std::vector<reid::pcm::SkeletonGallery<13>::Vector> seq(20);
    for (auto& f : seq)
      for (int k = 0; k < 13; ++k) f[k] = 0.2f + 0.001f * static_cast<float>((i * 13 + k) % 997) + n(rng);
    (void)g.enrol(i, seq);
  }
  return g;
}

/// One gallery per (kind, size), built once.
template <class G, class Make>
const G& cached(int identities, Make make) {
  static std::map<int, G> galleries;
  auto it = galleries.find(identities);
  if (it == galleries.end()) it = galleries.emplace(identities, make(identities)).first;
  return it->second;
}

fs::path file_of(const char* kind, int identities) {
  return fs::temp_directory_path() / ("reid_bench_gallery_" + std::string(kind) + "_" + std::to_string(identities));
}

template <class G, class Make>
void save(benchmark::State& state, const char* kind, Make make) {
  const int n = static_cast<int>(state.range(0));
  const G& g = cached<G>(n, make);
  const fs::path p = file_of(kind, n);
  for (auto _ : state) reid::io::save_gallery(p, g, kind);
  state.counters["bytes"] = static_cast<double>(fs::file_size(p));
}

template <class G, class Make>
void load(benchmark::State& state, const char* kind, Make make) {
  const int n = static_cast<int>(state.range(0));
  const fs::path p = file_of(kind, n);
  reid::io::save_gallery(p, cached<G>(n, make), kind);
  for (auto _ : state) {
    G h = reid::io::load_gallery_as<G>(p, kind);
    benchmark::DoNotOptimize(h);
  }
  state.counters["bytes"] = static_cast<double>(fs::file_size(p));
  fs::remove(p);
}

using Sift = reid::Gallery<float, JS>;
using Orb = reid::Gallery<std::uint8_t, JS>;
const auto make_sift = [](int n) { return make_rows<float>(n, 128); };
const auto make_orb = [](int n) { return make_rows<std::uint8_t>(n, 32); };

template <class G, class Make>
void register_kind(const char* kind, Make make) {
  benchmark::RegisterBenchmark((std::string("gallery_save/") + kind).c_str(),
                               [kind, make](benchmark::State& st) { save<G>(st, kind, make); })
      ->Arg(100)
      ->Arg(1000)
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark((std::string("gallery_load/") + kind).c_str(),
                               [kind, make](benchmark::State& st) { load<G>(st, kind, make); })
      ->Arg(100)
      ->Arg(1000)
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
}

const int registered = [] {
  register_kind<Sift>("sift", make_sift);
  register_kind<Orb>("orb", make_orb);
  register_kind<reid::RatioTestGallery<float>>("ratio", make_ratio);
  register_kind<reid::pcm::PcmGallery>("pcm", make_pcm);
  register_kind<reid::pcm::SkeletonGallery<13>>("skeleton", make_skeleton);
  return 0;
}();

}  // namespace
