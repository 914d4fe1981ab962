// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// Matching one probe against galleries of 100, 1,000 and 10,000 signatures: brute force
// (reid::Gallery) against FLANN (reid::flann::FlannGallery).
// Float rows are SIFT-like: 20 joints x 128 dims, non-negative, identities as clusters.
// Binary rows are ORB-like: 20 joints x 32 bytes, each identity a centre with bits flipped.
// Ten signatures per identity. Index building is not timed in match/...; it has its own
// index_build/... entries. Counters:
//   agree = share of probes whose best identity equals brute force's,
//   rank1 = share whose best identity is the probe's own,
// both measured before the timed loop. match_into/... match into one reused IdentityScores (the
// overload that allocates nothing of reid's in the steady state).

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "reid/flann/flann_gallery.hpp"
#include "reid/matching/gallery.hpp"
#include "support/splitmix.hpp"

namespace {

using JS = reid::KinectV1;
constexpr int kPerIdentity = 10;
constexpr int kProbes = 64;

using Rng = reid::test::SplitMix64;

template <class T>
struct RowTraits;
template <>
struct RowTraits<float> {  // SIFT-like: exponential centre values (many small, few large), noise sigma 20 / 25
  static constexpr int kDims = 128;
  static constexpr double kGalleryNoise = 20.0, kProbeNoise = 25.0;
  static float centre(Rng& r) { return static_cast<float>(std::min(255.0, -30.0 * std::log(r.uniform() + 1e-12))); }
  static float perturb(float c, double noise, Rng& r) {
    return std::max(0.f, c + static_cast<float>(noise) * r.normal());
  }
};
template <>
struct RowTraits<std::uint8_t> {  // ORB-like: random bits, 15 % / 20 % of them flipped
  static constexpr int kDims = 32;
  static constexpr double kGalleryNoise = 0.15, kProbeNoise = 0.20;
  static std::uint8_t centre(Rng& r) { return static_cast<std::uint8_t>(r.next() & 255u); }
  static std::uint8_t perturb(std::uint8_t c, double p, Rng& r) {
    unsigned flip = 0;
    for (int b = 0; b < 8; ++b)
      if (r.uniform() < p) flip |= 1u << b;
    return static_cast<std::uint8_t>(c ^ flip);
  }
};

/// Gallery signatures (identity = index / kPerIdentity) and probes of one kind and size.
template <class T>
struct Dataset {
  std::vector<reid::Signature<T, JS>> gallery, probes;
  std::vector<reid::IdentityId> probe_ids;

  explicit Dataset(int n) {
    using R = RowTraits<T>;
    Rng rng{0xC0FFEEull + static_cast<std::uint64_t>(n)};
    const int identities = std::max(1, n / kPerIdentity);
    std::vector<std::vector<T>> centres(static_cast<std::size_t>(identities));
    for (auto& c : centres) {
      c.resize(static_cast<std::size_t>(JS::kCount * R::kDims));
      for (T& v : c) v = R::centre(rng);
    }
    auto sample = [&](int id, double noise) {
      reid::Signature<T, JS> s(R::kDims);
      std::vector<T> row(static_cast<std::size_t>(R::kDims));
      for (int j = 0; j < JS::kCount; ++j) {
        for (int e = 0; e < R::kDims; ++e)
          row[static_cast<std::size_t>(e)] =
              R::perturb(centres[static_cast<std::size_t>(id)][static_cast<std::size_t>(j * R::kDims + e)], noise, rng);
        s.push_row(j, row.data());
      }
      return s;
    };
    for (int i = 0; i < n; ++i) gallery.push_back(sample(i / kPerIdentity, R::kGalleryNoise));
    for (int p = 0; p < kProbes; ++p) {
      const int id = static_cast<int>(rng.next() % static_cast<std::uint64_t>(identities));
      probes.push_back(sample(id, R::kProbeNoise));
      probe_ids.push_back(id);
    }
  }

  /// One dataset per (type, n), made once: the 10,000-signature float set is 100 MB.
  static const Dataset& get(int n) {
    static std::map<int, std::unique_ptr<Dataset>> cache;
    auto& d = cache[n];
    if (!d) d = std::make_unique<Dataset>(n);
    return *d;
  }
};

template <class T>
using FlannSetting = typename reid::flann::FlannGallery<T, JS>::Setting;

template <class T>
FlannSetting<T> setting(bool exact, int checks) {
  FlannSetting<T> s;
  s.exact = exact;
  if (checks > 0) s.checks = checks;
  return s;
}

template <class G>
void fill(G& g, const Dataset<typename G::signature_type::value_type>& d) {
  for (std::size_t i = 0; i < d.gallery.size(); ++i)
    if (g.enrol(static_cast<reid::IdentityId>(i / kPerIdentity), d.gallery[i]) != reid::Status::kOk) std::abort();
}

/// Cached galleries, so that repeated runs of one benchmark do not rebuild 100 MB.
template <class G>
G& cached_gallery(int n, const std::string& key, const G& prototype) {
  static std::map<std::pair<int, std::string>, std::unique_ptr<G>> cache;
  auto& g = cache[{n, key}];
  if (!g) {
    g = std::make_unique<G>(prototype);
    fill(*g, Dataset<typename G::signature_type::value_type>::get(n));
    if constexpr (!std::is_same_v<G, reid::Gallery<typename G::signature_type::value_type, JS>>) g->build();
  }
  return *g;
}

template <class T>
void add_accuracy(benchmark::State& state, const Dataset<T>& d,
                  const std::vector<std::optional<reid::IdentityId>>& best) {
  reid::Gallery<T, JS> brute;
  const auto& ref = cached_gallery(static_cast<int>(d.gallery.size()), "brute", brute);
  int agree = 0, rank1 = 0;
  for (std::size_t p = 0; p < d.probes.size(); ++p) {
    agree += ref.match(d.probes[p]).best() == best[p];
    rank1 += best[p] == d.probe_ids[p];
  }
  state.counters["agree"] = static_cast<double>(agree) / static_cast<double>(d.probes.size());
  state.counters["rank1"] = static_cast<double>(rank1) / static_cast<double>(d.probes.size());
}

template <class G>
void bench_match(benchmark::State& state, const std::string& key, G prototype) {
  using T = typename G::signature_type::value_type;
  const int n = static_cast<int>(state.range(0));
  const Dataset<T>& d = Dataset<T>::get(n);
  const G& g = cached_gallery(n, key, prototype);
  std::vector<std::optional<reid::IdentityId>> best;
  for (const auto& p : d.probes) best.push_back(g.match(p).best());
  std::size_t p = 0;
  for (auto _ : state) {
    reid::IdentityScores s = g.match(d.probes[p]);
    benchmark::DoNotOptimize(s.scores.data());
    p = (p + 1) % d.probes.size();
  }
  add_accuracy(state, d, best);
  state.counters["signatures"] = n;
}

/// As bench_match, into one reused IdentityScores (the allocation-free overload).
template <class G>
void bench_match_into(benchmark::State& state, const std::string& key, G prototype) {
  using T = typename G::signature_type::value_type;
  const int n = static_cast<int>(state.range(0));
  const Dataset<T>& d = Dataset<T>::get(n);
  const G& g = cached_gallery(n, key, prototype);
  reid::IdentityScores s;
  std::vector<std::optional<reid::IdentityId>> best;
  for (const auto& p : d.probes) {
    (void)g.match(p, s);
    best.push_back(s.best());
  }
  std::size_t p = 0;
  for (auto _ : state) {
    (void)g.match(d.probes[p], s);
    benchmark::DoNotOptimize(s.scores.data());
    p = (p + 1) % d.probes.size();
  }
  add_accuracy(state, d, best);
  state.counters["signatures"] = n;
}

template <class T>
void bench_build(benchmark::State& state, FlannSetting<T> s) {
  const int n = static_cast<int>(state.range(0));
  const Dataset<T>& d = Dataset<T>::get(n);
  reid::flann::FlannGallery<T, JS> g(s);
  fill(g, d);
  for (auto _ : state) {
    state.PauseTiming();
    reid::flann::FlannGallery<T, JS> fresh = g;  // a copy has no index yet
    state.ResumeTiming();
    fresh.build();
    benchmark::DoNotOptimize(&fresh);
  }
  state.counters["signatures"] = n;
}

using FloatBrute = reid::Gallery<float, JS>;
using FloatFlann = reid::flann::FlannGallery<float, JS>;
using BinBrute = reid::Gallery<std::uint8_t, JS>;
using BinFlann = reid::flann::FlannGallery<std::uint8_t, JS>;

const int kRegistered = [] {
  auto sizes = [](benchmark::internal::Benchmark* b) {
    b->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
  };
  sizes(benchmark::RegisterBenchmark("match/reid-bruteforce", bench_match<FloatBrute>, "brute", FloatBrute{}));
  sizes(benchmark::RegisterBenchmark("match/flann-kdtree", bench_match<FloatFlann>, "kdtree",
                                     FloatFlann(setting<float>(false, 0))));
  sizes(benchmark::RegisterBenchmark("match/flann-exact", bench_match<FloatFlann>, "exact",
                                     FloatFlann(setting<float>(true, 0))));
  sizes(benchmark::RegisterBenchmark("match_binary/reid-bruteforce", bench_match<BinBrute>, "brute", BinBrute{}));
  sizes(benchmark::RegisterBenchmark("match_binary/flann-hc", bench_match<BinFlann>, "hc",
                                     BinFlann(setting<std::uint8_t>(false, 0))));
  sizes(benchmark::RegisterBenchmark("match_binary/flann-hc-checks256", bench_match<BinFlann>, "hc256",
                                     BinFlann(setting<std::uint8_t>(false, 256))));
  sizes(
      benchmark::RegisterBenchmark("match_into/reid-bruteforce", bench_match_into<FloatBrute>, "brute", FloatBrute{}));
  sizes(benchmark::RegisterBenchmark("match_into/flann-kdtree", bench_match_into<FloatFlann>, "kdtree",
                                     FloatFlann(setting<float>(false, 0))));
  sizes(benchmark::RegisterBenchmark("match_into/flann-exact", bench_match_into<FloatFlann>, "exact",
                                     FloatFlann(setting<float>(true, 0))));
  sizes(benchmark::RegisterBenchmark("match_into_binary/flann-hc", bench_match_into<BinFlann>, "hc",
                                     BinFlann(setting<std::uint8_t>(false, 0))));
  sizes(benchmark::RegisterBenchmark("index_build/flann-kdtree", bench_build<float>, setting<float>(false, 0)));
  sizes(
      benchmark::RegisterBenchmark("index_build/flann-hc", bench_build<std::uint8_t>, setting<std::uint8_t>(false, 0)));
  return 0;
}();

}  // namespace
