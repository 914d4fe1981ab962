// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// Galleries at scale (issue 11): one probe against 1,000 .. 1,000,000 signatures with TJ-style
// partial masks on both sides. scale_match/<impl>/<size>, impl =
//   bf    reid::Gallery (brute force, the oracle),
//   flann reid::flann::FlannGallery at its defaults (index mask = every joint),
//   ours  reid::JointIndexGallery at its defaults.
// Data (synthetic, deterministic, regenerated per signature so that no copy is held):
//   identities = size / 10, ten signatures each, 20 joints (Kinect v1);
//   float rows SIFT-like (bench_matching.cpp's model): an identity's centre per joint has
//     exponential values (mean 30, clipped at 255), a frame adds N(0, 20^2) per value (probes
//     N(0, 25^2)), clipped at 0; 128 values per row, 32 at 1,000,000 signatures (memory);
//   binary rows ORB-like: 32 random bytes per identity and joint, a frame flips each bit with
//     probability 0.15 (probes 0.20);
//   masks TJ-style: each signature (gallery or probe) tracks a share of U(0.6, 1.0) of the 20
//     joints; the dropped joints are drawn with hands, wrists, ankles and feet three times as
//     likely as the others.
// Probes: 300 (200 at 1,000,000), each a new frame of a random enrolled identity. Counters:
//   agree     share of probes whose best identity equals reid::Gallery's (measured before the
//             timed loop, on every probe);
//   reranked  mean signatures scored exactly per probe (ours), candidates: mean signatures the
//             index proposed (ours);
//   build_s   seconds to enrol the whole gallery (ours: including codebook training; flann:
//             including the index build);
//   bytes_per_sig  heap bytes per signature (rows + index), dims the row length.
// Galleries of one size are built once and dropped before the next size.

#include <benchmark/benchmark.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "reid/flann/flann_gallery.hpp"
#include "reid/matching/gallery.hpp"
#include "reid/matching/joint_index_gallery.hpp"
#include "support/splitmix.hpp"

namespace {

using JS = reid::KinectV1;
using Rng = reid::test::SplitMix64;
constexpr int kPerIdentity = 10;

[[nodiscard]] std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  Rng r{a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull)};
  return r.next();
}

template <class T>
struct Rows;
template <>
struct Rows<float> {
  static int dims(std::size_t n) { return n >= 1000000 ? 32 : 128; }
  static void centre(Rng& r, float* out, int d) {
    for (int k = 0; k < d; ++k) out[k] = static_cast<float>(std::min(255.0, -30.0 * std::log(r.uniform() + 1e-12)));
  }
  static void frame(Rng& r, const float* c, float* out, int d, bool probe) {
    const float noise = probe ? 25.f : 20.f;
    for (int k = 0; k < d; ++k) out[k] = std::max(0.f, c[k] + noise * r.normal());
  }
};
template <>
struct Rows<std::uint8_t> {
  static int dims(std::size_t) { return 32; }
  static void centre(Rng& r, std::uint8_t* out, int d) {
    for (int k = 0; k < d; ++k) out[k] = static_cast<std::uint8_t>(r.next() & 255u);
  }
  static void frame(Rng& r, const std::uint8_t* c, std::uint8_t* out, int d, bool probe) {
    const double p = probe ? 0.20 : 0.15;
    for (int k = 0; k < d; ++k) {
      unsigned flip = 0;
      for (unsigned b = 0; b < 8; ++b)
        if (r.uniform() < p) flip |= 1u << b;
      out[k] = static_cast<std::uint8_t>(c[k] ^ flip);
    }
  }
};

/// TJ-style mask: a share U(0.6, 1.0) of the joints, hands/wrists/ankles/feet dropped 3x as often.
[[nodiscard]] reid::JointMask tj_mask(Rng& r) {
  const int keep = static_cast<int>(std::lround((0.6 + 0.4 * r.uniform()) * JS::kCount));
  std::array<double, JS::kCount> w{};
  w.fill(1.0);
  for (const int j : JS::kHandsFeet) w[static_cast<std::size_t>(j)] = 3.0;
  reid::JointMask m = reid::JointMask::first(JS::kCount);
  for (int dropped = 0; dropped < JS::kCount - keep; ++dropped) {
    double total = 0;
    for (int j = 0; j < JS::kCount; ++j)
      if (m.test(j)) total += w[static_cast<std::size_t>(j)];
    double u = r.uniform() * total;
    for (int j = 0; j < JS::kCount; ++j) {
      if (!m.test(j)) continue;
      u -= w[static_cast<std::size_t>(j)];
      if (u <= 0 || j == JS::kCount - 1) {
        m.set(j, false);
        break;
      }
    }
  }
  return m;
}

/// Signature i of the gallery (identity i / kPerIdentity), or probe i when `probe`.
template <class T>
reid::Signature<T, JS> make(std::uint64_t i, std::size_t n, bool probe, reid::IdentityId* id_out = nullptr) {
  const int d = Rows<T>::dims(n);
  const std::uint64_t ids = std::max<std::uint64_t>(1, n / kPerIdentity);
  const std::uint64_t id = probe ? mix(i, 0xABCDu + n) % ids : i / kPerIdentity;
  if (id_out) *id_out = static_cast<reid::IdentityId>(id);
  Rng r{mix(i, probe ? 0x9999u : 0x1111u) ^ n};
  const reid::JointMask m = tj_mask(r);
  reid::Signature<T, JS> s(d);
  s.reserve(m.count());
  std::vector<T> c(static_cast<std::size_t>(d)), row(static_cast<std::size_t>(d));
  for (int j = 0; j < JS::kCount; ++j) {
    if (!m.test(j)) continue;
    Rng rc{mix(id * 64u + static_cast<std::uint64_t>(j), 0x7777u + n)};
    Rows<T>::centre(rc, c.data(), d);
    Rows<T>::frame(r, c.data(), row.data(), d, probe);
    s.push_row(j, row.data());
  }
  return s;
}

template <class T>
struct Bench {
  using D = typename reid::detail::default_distance<T>::type;
  std::size_t n = 0;
  std::vector<reid::Signature<T, JS>> probes;
  std::vector<std::optional<reid::IdentityId>> truth;  // reid::Gallery's best identity per probe
  std::unique_ptr<reid::Gallery<T, JS>> bf;
  std::unique_ptr<reid::flann::FlannGallery<T, JS>> fl;
  std::unique_ptr<reid::JointIndexGallery<T, JS>> ours;
  double build_bf = 0, build_fl = 0, build_ours = 0;
};

template <class T>
Bench<T>& bench_for(std::size_t n) {
  static Bench<T> b;
  if (b.n == n) return b;
  b = Bench<T>{};
  b.n = n;
  const std::size_t np = n >= 1000000 ? 200 : 300;
  for (std::size_t p = 0; p < np; ++p) b.probes.push_back(make<T>(p, n, true));
  return b;
}

template <class G>
double fill(G& g, std::size_t n) {
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < n; ++i)
    if (g.enrol(static_cast<reid::IdentityId>(i / kPerIdentity),
                make<typename G::signature_type::value_type>(i, n, false)) != reid::Status::kOk)
      std::abort();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <class G>
[[nodiscard]] std::size_t row_bytes(const G& g) {
  std::size_t b = 0;
  for (const auto& s : g.signatures())
    b += s.data().capacity() * sizeof(typename G::signature_type::value_type) + sizeof(s);
  return b;
}

enum class Impl { kBf, kFlann, kOurs };

template <class T, Impl I>
void scale_match(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Bench<T>& b = bench_for<T>(n);
  if (b.truth.empty()) {  // the oracle first, always
    b.bf = std::make_unique<reid::Gallery<T, JS>>();
    b.build_bf = fill(*b.bf, n);
    for (const auto& p : b.probes) b.truth.push_back(b.bf->match(p).best());
    if (n >= 1000000 && I != Impl::kBf) b.bf.reset();  // memory: not needed after the truth
  }
  reid::IdentityScores out;
  double agree = 0, reranked = 0, candidates = 0, build = 0, bytes = 0;
  auto run = [&](const auto& g, auto&& one) {
    for (std::size_t p = 0; p < b.probes.size(); ++p) {
      one(g, b.probes[p]);
      agree += out.best() == b.truth[p] ? 1.0 : 0.0;
    }
    agree /= static_cast<double>(b.probes.size());
    std::size_t p = 0;
    for (auto _ : state) {
      one(g, b.probes[p]);
      benchmark::DoNotOptimize(out.scores.data());
      if (++p == b.probes.size()) p = 0;
    }
  };
  if constexpr (I == Impl::kBf) {
    if (!b.bf) {
      b.bf = std::make_unique<reid::Gallery<T, JS>>();
      b.build_bf = fill(*b.bf, n);
    }
    build = b.build_bf;
    bytes = static_cast<double>(row_bytes(*b.bf) + b.bf->size() * sizeof(std::size_t));
    run(*b.bf, [&](const auto& g, const auto& probe) { (void)g.match(probe, out); });
    reranked = candidates = static_cast<double>(n) * static_cast<double>(b.probes.size());
  } else if constexpr (I == Impl::kFlann) {
    b.bf.reset();
    b.fl = std::make_unique<reid::flann::FlannGallery<T, JS>>();
    const auto t0 = std::chrono::steady_clock::now();
    fill(*b.fl, n);
    b.fl->build();
    build = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    bytes = static_cast<double>(row_bytes(*b.fl));  // FLANN's own index memory is not counted
    run(*b.fl, [&](const auto& g, const auto& probe) { (void)g.match(probe, out); });
    const auto st = b.fl->stats();
    state.counters["indexed_sigs"] = static_cast<double>(st.indexed_signatures);
    b.fl.reset();
  } else {
    b.bf.reset();
    b.ours = std::make_unique<reid::JointIndexGallery<T, JS>>();
    build = fill(*b.ours, n);
    bytes = static_cast<double>(row_bytes(*b.ours) + b.ours->index_bytes());
    reid::JointIndexMatchStats st;
    run(*b.ours, [&](const auto& g, const auto& probe) {
      (void)g.match(probe, out, st);
      reranked += static_cast<double>(st.reranked);
      candidates += static_cast<double>(st.candidates);
    });
    b.ours.reset();
  }
  const double calls = static_cast<double>(b.probes.size()) + static_cast<double>(state.iterations());
  state.counters["agree"] = agree;
  if constexpr (I == Impl::kOurs) {
    state.counters["reranked"] = reranked / calls;
    state.counters["candidates"] = candidates / calls;
  } else {
    state.counters["reranked"] = static_cast<double>(n);
  }
  state.counters["build_s"] = build;
  state.counters["bytes_per_sig"] = bytes / static_cast<double>(n);
  state.counters["dims"] = Rows<T>::dims(n);
}

// Order matters: per size, bf (the oracle) first, then flann, then ours, then the next size.
template <class T>
void register_all(const char* kind) {
  for (std::int64_t n = 1000; n <= 1000000; n *= 10) {
    const std::string s = std::string("/") + kind;  // Arg(n) appends "/<size>"
    benchmark::RegisterBenchmark(("scale_match/bf" + s).c_str(), scale_match<T, Impl::kBf>)
        ->Arg(n)
        ->Unit(benchmark::kMicrosecond);
    if (n <= 100000)
      benchmark::RegisterBenchmark(("scale_match/flann" + s).c_str(), scale_match<T, Impl::kFlann>)
          ->Arg(n)
          ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("scale_match/ours" + s).c_str(), scale_match<T, Impl::kOurs>)
        ->Arg(n)
        ->Unit(benchmark::kMicrosecond);
  }
}

const bool registered = [] {
  register_all<float>("float");
  register_all<std::uint8_t>("binary");
  return true;
}();

}  // namespace
