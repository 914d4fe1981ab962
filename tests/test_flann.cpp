// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// reid::flann::FlannGallery against the brute-force oracle reid::Gallery. This TU replaces the
// global operator new (tests/support/allocation_counter.hpp) to count the allocations of the
// calling thread, to measure the steady state of match().

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <optional>
#include <thread>
#include <type_traits>
#include <vector>

#include "reid/flann/flann_gallery.hpp"
#include "reid/matching/gallery.hpp"
#include "support/allocation_counter.hpp"  // replaces operator new in this program
#include "support/splitmix.hpp"

namespace {

using JS = reid::KinectV1;
using reid::IdentityId;
using reid::IdentityScores;
using reid::JointMask;
using reid::Status;
using reid::flann::FlannGallery;

using Rng = reid::test::SplitMix64;

/// Identities as clusters: one centre row per joint, signatures are centre + noise (float) or
/// centre with a fraction of its bits flipped (binary).
template <class T>
struct ClusteredData {
  int dims;
  std::vector<std::vector<T>> centres;  // per identity: JS::kCount * dims
  Rng rng;

  ClusteredData(int identities, int d, std::uint64_t seed) : dims(d), rng{seed} {
    for (int i = 0; i < identities; ++i) {
      std::vector<T> c(static_cast<std::size_t>(JS::kCount * dims));
      for (T& v : c) {
        if constexpr (std::is_same_v<T, float>)
          v = static_cast<float>(rng.uniform() * 100.0);
        else
          v = static_cast<T>(rng.next() & 255u);
      }
      centres.push_back(std::move(c));
    }
  }

  /// A signature of identity `id` on joints `mask`; `noise` is the normal sigma (float) or
  /// the bit-flip probability (binary).
  reid::Signature<T, JS> sample(std::size_t id, double noise, JointMask mask = JointMask::first(JS::kCount)) {
    reid::Signature<T, JS> s(dims);
    std::vector<T> row(static_cast<std::size_t>(dims));
    for (int j = 0; j < JS::kCount; ++j) {
      if (!mask.test(j)) continue;
      for (int e = 0; e < dims; ++e) {
        const T c = centres[id][static_cast<std::size_t>(j * dims + e)];
        if constexpr (std::is_same_v<T, float>) {
          row[static_cast<std::size_t>(e)] = c + static_cast<float>(noise) * rng.normal();
        } else {
          unsigned flip = 0;
          for (int b = 0; b < 8; ++b)
            if (rng.uniform() < noise) flip |= 1u << b;
          row[static_cast<std::size_t>(e)] = static_cast<T>(c ^ flip);
        }
      }
      s.push_row(j, row.data());
    }
    return s;
  }

  /// A random joint subset with at least `min` joints.
  JointMask random_mask(int min = 3) {
    for (;;) {
      JointMask m(static_cast<std::uint32_t>(rng.next()) & JointMask::first(JS::kCount).bits());
      if (m.count() >= min) return m;
    }
  }
};

template <class T, class G>
void enrol_both(G& flann, reid::Gallery<T, JS>& brute, IdentityId id, const reid::Signature<T, JS>& s) {
  ASSERT_EQ(flann.enrol(id, s), Status::kOk);
  ASSERT_EQ(brute.enrol(id, s), Status::kOk);
}

/// Same ids in the same order and the same scores (relative tolerance for float rows, whose
/// FLANN sum runs in another order; Hamming scores are integers over n, so exact).
void expect_same_scores(const IdentityScores& got, const IdentityScores& want, float rel_tol) {
  ASSERT_EQ(got.status, want.status);
  ASSERT_EQ(got.ids, want.ids);
  ASSERT_EQ(got.scores.size(), want.scores.size());
  for (std::size_t i = 0; i < got.scores.size(); ++i) {
    if (std::isinf(want.scores[i])) {
      EXPECT_TRUE(std::isinf(got.scores[i])) << "identity " << want.ids[i];
    } else if (rel_tol == 0.f) {
      EXPECT_EQ(got.scores[i], want.scores[i]) << "identity " << want.ids[i];
    } else {
      EXPECT_NEAR(got.scores[i], want.scores[i], rel_tol * std::max(1.f, want.scores[i])) << "identity " << want.ids[i];
    }
  }
}

template <class T>
void exact_mode_equals_brute_force(int dims, double gallery_noise, double probe_noise, float tol) {
  ClusteredData<T> data(40, dims, 1234);
  typename FlannGallery<T, JS>::Setting s;
  s.exact = true;
  s.knn = 1 << 20;  // >= size: every signature is looked at
  FlannGallery<T, JS> flann(s);
  reid::Gallery<T, JS> brute;
  for (std::size_t id = 0; id < 40; ++id)
    for (int k = 0; k < 4; ++k)
      enrol_both(flann, brute, static_cast<IdentityId>(100 + id), data.sample(id, gallery_noise));
  for (int p = 0; p < 25; ++p) {
    const auto probe = data.sample(static_cast<std::size_t>(p) % 40, probe_noise);
    const IdentityScores got = flann.match(probe), want = brute.match(probe);
    expect_same_scores(got, want, tol);
    EXPECT_EQ(got.best(), want.best());
  }
  EXPECT_EQ(flann.stats().index_builds, 1u);
  EXPECT_EQ(flann.stats().probes_fallback, 0u);
  EXPECT_EQ(flann.stats().fallback_signatures, 0u);
}

TEST(FlannGallery, ExactModeEqualsBruteForceOnFloatRows) {
  exact_mode_equals_brute_force<float>(32, 20.0, 25.0, 1e-5f);
}

TEST(FlannGallery, ExactModeEqualsBruteForceOnBinaryRows) {
  exact_mode_equals_brute_force<std::uint8_t>(32, 0.10, 0.15, 0.f);
}

TEST(FlannGallery, ExactModeEqualsBruteForceWithRowLengthsThatNeedPadding) {
  exact_mode_equals_brute_force<std::uint8_t>(3, 0.10, 0.15, 0.f);  // 60 bytes per vector
  exact_mode_equals_brute_force<float>(5, 20.0, 25.0, 1e-5f);
}

/// Approximate mode: share of probes whose best identity is the brute-force one.
template <class T>
double rank1_agreement(int dims, double gallery_noise, double probe_noise, int identities, int per_identity,
                       int probes) {
  ClusteredData<T> data(identities, dims, 99);
  FlannGallery<T, JS> flann;  // approximate, checks 32, knn 32
  reid::Gallery<T, JS> brute;
  for (int id = 0; id < identities; ++id)
    for (int k = 0; k < per_identity; ++k)
      enrol_both(flann, brute, id, data.sample(static_cast<std::size_t>(id), gallery_noise));
  int agree = 0;
  for (int p = 0; p < probes; ++p) {
    const auto probe = data.sample(static_cast<std::size_t>(p % identities), probe_noise);
    const IdentityScores got = flann.match(probe), want = brute.match(probe);
    EXPECT_EQ(got.status, Status::kOk);
    // Every finite score is a true distance of that identity, so it is never below brute force.
    for (std::size_t i = 0; i < got.scores.size(); ++i) EXPECT_GE(got.scores[i], want.scores[i] * (1.f - 1e-5f));
    agree += got.best() == want.best();
  }
  return static_cast<double>(agree) / probes;
}

TEST(FlannGallery, ApproximateKdTreeAgreesWithBruteForceOnRankOneForClusteredSiftLikeRows) {
  const double rate = rank1_agreement<float>(128, 15.0, 20.0, 100, 10, 200);  // 20 joints x 128 dims
  RecordProperty("rank1_agreement_x1000", static_cast<int>(std::lround(rate * 1000)));
  EXPECT_GE(rate, 0.90);
}

TEST(FlannGallery, ApproximateHierarchicalClusteringAgreesWithBruteForceOnRankOneForClusteredOrbLikeRows) {
  const double rate = rank1_agreement<std::uint8_t>(32, 0.12, 0.18, 100, 10, 200);  // 20 joints x 32 bytes
  RecordProperty("rank1_agreement_x1000", static_cast<int>(std::lround(rate * 1000)));
  EXPECT_GE(rate, 0.90);
}

TEST(FlannGallery, IdentitiesOutsideTheKNearestScoreInfinity) {
  ClusteredData<float> data(10, 8, 5);
  typename FlannGallery<float, JS>::Setting s;
  s.exact = true;
  s.knn = 1;
  FlannGallery<float, JS> flann(s);
  reid::Gallery<float, JS> brute;
  for (int id = 0; id < 10; ++id) enrol_both(flann, brute, id, data.sample(static_cast<std::size_t>(id), 5.0));
  const auto probe = data.sample(3, 5.0);
  const IdentityScores got = flann.match(probe), want = brute.match(probe);
  int finite = 0;
  for (std::size_t i = 0; i < got.scores.size(); ++i) {
    if (std::isinf(got.scores[i])) continue;
    ++finite;
    EXPECT_NEAR(got.scores[i], want.scores[i], 1e-5f * want.scores[i]);
  }
  EXPECT_EQ(finite, 1);
  EXPECT_EQ(got.best(), want.best());
}

TEST(FlannGallery, EnrolAndRemoveRebuildTheIndexLazilyAndStayEqualToBruteForce) {
  ClusteredData<std::uint8_t> data(12, 32, 77);
  typename FlannGallery<std::uint8_t, JS>::Setting s;
  s.exact = true;
  s.knn = 1000;
  FlannGallery<std::uint8_t, JS> flann(s);
  reid::Gallery<std::uint8_t, JS> brute;
  for (int id = 0; id < 8; ++id)
    for (int k = 0; k < 3; ++k) enrol_both(flann, brute, id, data.sample(static_cast<std::size_t>(id), 0.1));
  EXPECT_EQ(flann.stats().index_builds, 0u);  // nothing built until it is needed
  const auto probe = data.sample(5, 0.15);
  expect_same_scores(flann.match(probe), brute.match(probe), 0.f);
  EXPECT_EQ(flann.stats().index_builds, 1u);
  (void)flann.match(probe);
  EXPECT_EQ(flann.stats().index_builds, 1u);  // unchanged gallery, same index

  EXPECT_EQ(flann.remove(5), Status::kOk);
  EXPECT_EQ(brute.remove(5), Status::kOk);
  EXPECT_EQ(flann.remove(5), Status::kUnknownIdentity);
  expect_same_scores(flann.match(probe), brute.match(probe), 0.f);
  EXPECT_EQ(flann.stats().index_builds, 2u);
  EXPECT_EQ(flann.identities(), 7u);
  EXPECT_EQ(flann.size(), 21u);

  for (int id = 8; id < 12; ++id) enrol_both(flann, brute, id, data.sample(static_cast<std::size_t>(id), 0.1));
  enrol_both(flann, brute, 5, data.sample(5, 0.1));  // back again, now last in the id order
  for (int p = 0; p < 12; ++p) {
    const auto q = data.sample(static_cast<std::size_t>(p), 0.15);
    expect_same_scores(flann.match(q), brute.match(q), 0.f);
  }
  EXPECT_EQ(flann.stats().index_builds, 3u);
  EXPECT_EQ(flann.identity_ids(), brute.identity_ids());
  for (std::size_t i = 0; i < flann.size(); ++i) EXPECT_EQ(flann.owner(i), brute.owner(i));

  // Removing everyone empties the gallery; enrolling again works.
  for (IdentityId id : std::vector<IdentityId>(flann.identity_ids())) EXPECT_EQ(flann.remove(id), Status::kOk);
  EXPECT_EQ(flann.match(probe).status, Status::kEmptyGallery);
  ASSERT_EQ(flann.enrol(42, data.sample(0, 0.1)), Status::kOk);
  EXPECT_EQ(flann.match(probe).best(), 42);
}

TEST(FlannGallery, PartialMasksGoThroughTheBruteForceFallbackAndStillEqualBruteForce) {
  ClusteredData<float> data(20, 16, 31);
  typename FlannGallery<float, JS>::Setting s;
  s.exact = true;
  s.knn = 1000;
  FlannGallery<float, JS> flann(s);
  reid::Gallery<float, JS> brute;
  std::size_t partial = 0;
  for (int id = 0; id < 20; ++id)
    for (int k = 0; k < 4; ++k) {
      const bool full = (id + k) % 3 != 0;
      partial += !full;
      enrol_both(
          flann, brute, id,
          data.sample(static_cast<std::size_t>(id), 10.0, full ? JointMask::first(JS::kCount) : data.random_mask()));
    }
  for (int p = 0; p < 30; ++p) {
    const bool full = p % 2 == 0;
    const auto q =
        data.sample(static_cast<std::size_t>(p % 20), 12.0, full ? JointMask::first(JS::kCount) : data.random_mask());
    expect_same_scores(flann.match(q), brute.match(q), 1e-5f);
  }
  const auto st = flann.stats();
  EXPECT_EQ(st.fallback_signatures, partial);
  EXPECT_EQ(st.indexed_signatures, 80u - partial);
  EXPECT_EQ(st.probes_indexed, 15u);
  EXPECT_EQ(st.probes_fallback, 15u);
  EXPECT_EQ(st.fallback_pairs, 15u * partial + 15u * 80u);
}

TEST(FlannGallery, AnIndexMaskSmallerThanTheSignaturesStillScoresOnAllSharedJoints) {
  // Index only the torso; every signature is full, so every retrieved pair shares more joints
  // than the index and is scored again on all of them: scores stay reid::Gallery's.
  ClusteredData<std::uint8_t> data(15, 32, 8);
  typename FlannGallery<std::uint8_t, JS>::Setting s;
  s.exact = true;
  s.knn = 1000;
  s.index_mask = JointMask((1u << JS::kHipCenter) | (1u << JS::kSpine) | (1u << JS::kShoulderCenter));
  FlannGallery<std::uint8_t, JS> flann(s);
  reid::Gallery<std::uint8_t, JS> brute;
  for (int id = 0; id < 15; ++id)
    for (int k = 0; k < 2; ++k) enrol_both(flann, brute, id, data.sample(static_cast<std::size_t>(id), 0.1));
  for (int p = 0; p < 10; ++p) {
    const auto q = data.sample(static_cast<std::size_t>(p), 0.15);
    expect_same_scores(flann.match(q), brute.match(q), 0.f);
  }
  EXPECT_EQ(flann.stats().probes_indexed, 10u);
  EXPECT_EQ(flann.stats().fallback_signatures, 0u);
}

TEST(FlannGallery, AnEmptyIndexMaskMeansBruteForceForEverything) {
  ClusteredData<float> data(5, 8, 2);
  typename FlannGallery<float, JS>::Setting s;
  s.index_mask = JointMask{};
  FlannGallery<float, JS> flann(s);
  reid::Gallery<float, JS> brute;
  for (int id = 0; id < 5; ++id) enrol_both(flann, brute, id, data.sample(static_cast<std::size_t>(id), 1.0));
  const auto q = data.sample(2, 1.0);
  expect_same_scores(flann.match(q), brute.match(q), 0.f);
  EXPECT_EQ(flann.stats().probes_fallback, 1u);
  EXPECT_EQ(flann.stats().indexed_signatures, 0u);
}

TEST(FlannGallery, MinCommonJointsIsHonouredAsInTheBruteForceGallery) {
  ClusteredData<float> data(6, 8, 4);
  typename FlannGallery<float, JS>::Setting s;
  s.exact = true;
  s.knn = 100;
  s.min_common_joints = 5;
  FlannGallery<float, JS> flann(s);
  reid::Gallery<float, JS> brute(reid::Gallery<float, JS>::Setting{5});
  for (int id = 0; id < 6; ++id) {
    enrol_both(flann, brute, id, data.sample(static_cast<std::size_t>(id), 1.0));
    enrol_both(flann, brute, id, data.sample(static_cast<std::size_t>(id), 1.0, JointMask(0x7u)));  // 3 joints
  }
  const auto partial = data.sample(1, 1.0, JointMask(0xfu));
  const auto full = data.sample(1, 1.0);
  expect_same_scores(flann.match(partial), brute.match(partial), 1e-5f);
  expect_same_scores(flann.match(full), brute.match(full), 1e-5f);
  const auto tiny = data.sample(1, 1.0, JointMask(0x3u));  // 2 joints: below the minimum everywhere
  const auto r = flann.match(tiny);
  for (float v : r.scores) EXPECT_TRUE(std::isinf(v));
}

TEST(FlannGallery, BadInputIsRefusedWithAStatus) {
  using Sig = reid::Signature<float, JS>;
  ClusteredData<float> data(2, 4, 1);
  FlannGallery<float, JS> g;
  EXPECT_EQ(g.match(data.sample(0, 1.0)).status, Status::kEmptyGallery);
  EXPECT_EQ(g.enrol(1, Sig(4)), Status::kNoUsableJoints);
  ASSERT_EQ(g.enrol(1, data.sample(0, 1.0)), Status::kOk);
  ClusteredData<float> other(1, 8, 1);
  EXPECT_EQ(g.enrol(2, other.sample(0, 1.0)), Status::kLengthMismatch);
  EXPECT_EQ(g.size(), 1u);
  const auto mismatch = g.match(other.sample(0, 1.0));
  EXPECT_EQ(mismatch.status, Status::kLengthMismatch);
  EXPECT_EQ(mismatch.ids.size(), 1u);
  EXPECT_EQ(g.match(Sig(4)).status, Status::kNoUsableJoints);
  EXPECT_EQ(g.remove(7), Status::kUnknownIdentity);
  // A one-signature gallery works in both modes.
  EXPECT_EQ(g.match(data.sample(0, 1.0)).best(), 1);
  typename FlannGallery<float, JS>::Setting s;
  s.checks = 0;  // unlimited
  s.knn = 0;     // at least one neighbour
  FlannGallery<float, JS> h(s);
  ASSERT_EQ(h.enrol(3, data.sample(1, 1.0)), Status::kOk);
  EXPECT_EQ(h.match(data.sample(1, 1.0)).best(), 3);
}

/// Runs body(t) on `threads` threads released together (so that their first matches race for
/// the lazy build) while this thread reads stats(); returns the largest probes_indexed seen.
template <class G, class F>
std::uint64_t run_together(const G& g, int threads, F body) {
  std::atomic<int> ready{0};
  std::atomic<bool> go{false};
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      ready.fetch_add(1);
      while (!go.load(std::memory_order_acquire)) std::this_thread::yield();
      body(t);
    });
  while (ready.load() < threads) std::this_thread::yield();
  go.store(true, std::memory_order_release);
  std::uint64_t seen = 0;
  for (int i = 0; i < 200; ++i) seen = std::max(seen, g.stats().probes_indexed);  // reads during the matches
  for (auto& th : pool) th.join();
  return seen;
}

TEST(FlannGallery, ConcurrentMatchesBuildTheIndexOnceLazilyAfterEachEnrolAndAgreeWithBruteForce) {
  ClusteredData<float> data(31, 32, 12);
  FlannGallery<float, JS> flann;  // approximate KD-trees
  reid::Gallery<float, JS> brute;
  for (int id = 0; id < 30; ++id)
    for (int k = 0; k < 3; ++k) enrol_both(flann, brute, id, data.sample(static_cast<std::size_t>(id), 5.0));
  std::vector<reid::Signature<float, JS>> probes;
  for (int p = 0; p < 8; ++p) probes.push_back(data.sample(static_cast<std::size_t>(p), 6.0));
  probes.push_back(data.sample(30, 6.0));  // identity 30, enrolled between the two rounds
  constexpr int kThreads = 4;
  std::vector<std::optional<IdentityId>> best(probes.size() * kThreads);
  std::uint64_t matches = 0;

  // No build(): the first matches of each round find no index and race to build it.
  auto round = [&](std::size_t n_probes, std::uint64_t builds) {
    const std::uint64_t seen = run_together(flann, kThreads, [&](int t) {
      IdentityScores out;  // reused: the allocation-free overload
      for (std::size_t p = 0; p < n_probes; ++p) {
        EXPECT_EQ(flann.match(probes[p], out), Status::kOk);
        best[static_cast<std::size_t>(t) * probes.size() + p] = out.best();
      }
    });
    matches += kThreads * n_probes;
    EXPECT_LE(seen, matches);
    EXPECT_EQ(flann.stats().index_builds, builds);
    EXPECT_EQ(flann.stats().probes_indexed, matches);
    for (std::size_t p = 0; p < n_probes; ++p)
      for (int t = 0; t < kThreads; ++t)
        EXPECT_EQ(best[static_cast<std::size_t>(t) * probes.size() + p], brute.match(probes[p]).best())
            << "probe " << p << ", thread " << t;
  };
  round(8, 1);
  for (int k = 0; k < 3; ++k) enrol_both(flann, brute, 30, data.sample(30, 5.0));  // exclusive access
  round(probes.size(), 2);
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(best[static_cast<std::size_t>(t) * probes.size() + 8], 30);
}

TEST(FlannGallery, ConcurrentMatchReadsAnIndexBuiltByAnotherThreadThroughThePublishedPointerAlone) {
  // Thread A builds the index lazily; thread B waits (through stats(), relaxed counters that
  // synchronise nothing) until it is built and then matches: B reads the index through the
  // published pointer alone, never through the mutex, so under ThreadSanitizer a publication
  // without release/acquire would be reported as a race on the index.
  ClusteredData<float> data(20, 16, 9);
  FlannGallery<float, JS> flann;
  reid::Gallery<float, JS> brute;
  for (int id = 0; id < 20; ++id)
    for (int k = 0; k < 3; ++k) enrol_both(flann, brute, id, data.sample(static_cast<std::size_t>(id), 4.0));
  const auto probe = data.sample(7, 5.0);
  std::optional<IdentityId> from_a, from_b;
  std::thread b([&] {
    while (flann.stats().index_builds == 0) std::this_thread::yield();
    IdentityScores out;
    (void)flann.match(probe, out);
    from_b = out.best();
  });
  std::thread a([&] { from_a = flann.match(probe).best(); });
  a.join();
  b.join();
  EXPECT_EQ(flann.stats().index_builds, 1u);
  EXPECT_EQ(from_a, brute.match(probe).best());
  EXPECT_EQ(from_b, from_a);
}

TEST(FlannGallery, CopiesBuildTheirOwnIndexAndMovesKeepTheBuiltOne) {
  ClusteredData<std::uint8_t> data(10, 32, 3);
  typename FlannGallery<std::uint8_t, JS>::Setting s;
  s.exact = true;
  s.knn = 100;
  FlannGallery<std::uint8_t, JS> a(s);
  for (int id = 0; id < 10; ++id) ASSERT_EQ(a.enrol(id, data.sample(static_cast<std::size_t>(id), 0.1)), Status::kOk);
  const auto q = data.sample(4, 0.15);
  const IdentityScores want = a.match(q);
  FlannGallery<std::uint8_t, JS> b = a;
  EXPECT_EQ(b.stats().index_builds, 0u);
  expect_same_scores(b.match(q), want, 0.f);
  EXPECT_EQ(b.stats().index_builds, 1u);
  FlannGallery<std::uint8_t, JS> c = std::move(b);
  expect_same_scores(c.match(q), want, 0.f);
  EXPECT_EQ(c.stats().index_builds, 1u);  // the moved index, not a new one
  EXPECT_EQ(c.stats().probes_indexed, 2u);
  FlannGallery<std::uint8_t, JS> d;
  d = c;
  expect_same_scores(d.match(q), want, 0.f);
  EXPECT_EQ(d.setting().knn, 100);
  FlannGallery<std::uint8_t, JS> e;
  e = std::move(d);
  expect_same_scores(e.match(q), want, 0.f);
  EXPECT_EQ(e.stats().index_builds, 1u);
}

TEST(FlannGallery, EnrolRefusesNonFiniteRowsAndKeepsTheGalleryAndItsIndex) {
  ClusteredData<float> data(5, 8, 21);
  typename FlannGallery<float, JS>::Setting s;
  s.exact = true;
  s.knn = 100;
  FlannGallery<float, JS> flann(s);
  reid::Gallery<float, JS> brute;
  for (int id = 0; id < 5; ++id) enrol_both(flann, brute, id, data.sample(static_cast<std::size_t>(id), 1.0));
  const auto probe = data.sample(2, 1.0);
  expect_same_scores(flann.match(probe), brute.match(probe), 1e-5f);
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                          -std::numeric_limits<float>::infinity()}) {
    reid::Signature<float, JS> sig(8);
    std::vector<float> row(8, 1.f);
    for (int j = 0; j < JS::kCount; ++j) {
      row[3] = j == 7 ? bad : 1.f;
      sig.push_row(j, row.data());
    }
    EXPECT_EQ(flann.enrol(9, sig), Status::kNonFiniteDescriptor);
  }
  EXPECT_EQ(flann.size(), 5u);
  EXPECT_EQ(flann.identities(), 5u);
  expect_same_scores(flann.match(probe), brute.match(probe), 1e-5f);
  EXPECT_EQ(flann.stats().index_builds, 1u);  // a refused signature does not drop the index
}

TEST(FlannGallery, MatchIntoAReusedResultEqualsAFreshMatchWhateverItHeldBefore) {
  using Sig = reid::Signature<float, JS>;
  ClusteredData<float> data(20, 8, 17);
  typename FlannGallery<float, JS>::Setting s;
  s.exact = true;
  s.knn = 1000;
  FlannGallery<float, JS> big(s), small(s), empty(s);
  reid::Gallery<float, JS> brute_big, brute_small;
  for (int id = 0; id < 20; ++id)
    for (int k = 0; k < 2; ++k) enrol_both(big, brute_big, id, data.sample(static_cast<std::size_t>(id), 2.0));
  for (int id = 0; id < 3; ++id)
    enrol_both(small, brute_small, 50 + id, data.sample(static_cast<std::size_t>(id), 2.0));
  const auto full = data.sample(1, 2.5);
  const auto partial = data.sample(2, 2.5, JointMask(0xf0fu));
  IdentityScores out;
  EXPECT_EQ(empty.match(full, out), Status::kEmptyGallery);
  EXPECT_TRUE(out.ids.empty());
  EXPECT_EQ(big.match(full, out), Status::kOk);
  expect_same_scores(out, brute_big.match(full), 1e-5f);
  EXPECT_EQ(small.match(partial, out), Status::kOk);  // fewer identities, brute-force fallback
  expect_same_scores(out, brute_small.match(partial), 1e-5f);
  EXPECT_EQ(small.match(Sig(4), out), Status::kNoUsableJoints);
  EXPECT_EQ(out.ids.size(), 3u);
  ClusteredData<float> other(1, 4, 1);
  EXPECT_EQ(small.match(other.sample(0, 1.0), out), Status::kLengthMismatch);
  EXPECT_EQ(big.match(full, out), Status::kOk);  // status reset after an error
  expect_same_scores(out, brute_big.match(full), 1e-5f);
  EXPECT_EQ(out.best(), big.match(full).best());
}

/// Allocations of this thread per match(probe, out) into a reused `out`, after a warm-up pass
/// (which builds the index and grows the per-thread scratch and `out`).
template <class G, class Sig>
double allocations_per_match(const G& g, const std::vector<Sig>& probes) {
  IdentityScores out;
  for (const auto& p : probes) EXPECT_EQ(g.match(p, out), Status::kOk);
  constexpr int kRounds = 5;
  const std::size_t n = reid::test::allocations_of([&] {
    for (int r = 0; r < kRounds; ++r)
      for (const auto& p : probes) (void)g.match(p, out);
  });
  return static_cast<double>(n) / static_cast<double>(kRounds * probes.size());
}

/// A gallery of 50 identities x 4 signatures and 10 probes (on `probe_mask`) for allocation counts.
template <class T>
struct AllocationCase {
  ClusteredData<T> data{50, 32, 4242};
  FlannGallery<T, JS> gallery;
  std::vector<reid::Signature<T, JS>> probes;

  AllocationCase(typename FlannGallery<T, JS>::Setting s, JointMask probe_mask, JointMask some_gallery_mask)
      : gallery(s) {
    const double noise = std::is_same_v<T, float> ? 10.0 : 0.1;
    for (int id = 0; id < 50; ++id)
      for (int k = 0; k < 4; ++k)
        EXPECT_EQ(gallery.enrol(id, data.sample(static_cast<std::size_t>(id), noise,
                                                k == 0 ? some_gallery_mask : JointMask::first(JS::kCount))),
                  Status::kOk);
    for (int p = 0; p < 10; ++p) probes.push_back(data.sample(static_cast<std::size_t>(p), 1.5 * noise, probe_mask));
  }
};

template <class T>
typename FlannGallery<T, JS>::Setting alloc_setting(bool exact, int checks) {
  typename FlannGallery<T, JS>::Setting s;
  s.exact = exact;
  s.checks = checks;
  return s;
}

const JointMask kAll = JointMask::first(JS::kCount);

TEST(FlannGallery, TheAllocationCounterSeesTheAllocationsOfAMatchReturningANewResult) {
  AllocationCase<float> c(alloc_setting<float>(true, 32), kAll, kAll);
  (void)c.gallery.match(c.probes[0]);
  IdentityScores fresh;
  const std::size_t n = reid::test::allocations_of([&] { fresh = c.gallery.match(c.probes[0]); });
  EXPECT_GE(n, 2u);  // its ids and its scores
  EXPECT_EQ(fresh.ids.size(), 50u);
}

TEST(FlannGallery, MatchIntoAReusedResultAllocatesNothingInExactMode) {
  AllocationCase<float> f(alloc_setting<float>(true, 32), kAll, kAll);
  EXPECT_EQ(allocations_per_match(f.gallery, f.probes), 0.0);
  AllocationCase<std::uint8_t> b(alloc_setting<std::uint8_t>(true, 32), kAll, kAll);
  EXPECT_EQ(allocations_per_match(b.gallery, b.probes), 0.0);
  EXPECT_EQ(f.gallery.stats().probes_fallback + b.gallery.stats().probes_fallback, 0u);
}

TEST(FlannGallery, MatchIntoAReusedResultAllocatesNothingThroughAKdTreeWithUnlimitedChecks) {
  AllocationCase<float> f(alloc_setting<float>(false, 0), kAll, kAll);
  EXPECT_EQ(allocations_per_match(f.gallery, f.probes), 0.0);
  EXPECT_EQ(f.gallery.stats().probes_fallback, 0u);
}

TEST(FlannGallery, MatchIntoAReusedResultAllocatesNothingOnTheBruteForceFallbacks) {
  // Probes that do not cover the index mask: the whole gallery by brute force.
  AllocationCase<float> partial_probes(alloc_setting<float>(true, 32), JointMask(0xff0fu), kAll);
  EXPECT_EQ(allocations_per_match(partial_probes.gallery, partial_probes.probes), 0.0);
  EXPECT_EQ(partial_probes.gallery.stats().probes_indexed, 0u);
  // Gallery signatures outside the index, compared with every indexed probe.
  AllocationCase<std::uint8_t> partial_gallery(alloc_setting<std::uint8_t>(true, 32), kAll, JointMask(0x3ffu));
  EXPECT_EQ(allocations_per_match(partial_gallery.gallery, partial_gallery.probes), 0.0);
  EXPECT_EQ(partial_gallery.gallery.stats().fallback_signatures, 50u);
  EXPECT_EQ(partial_gallery.gallery.stats().probes_fallback, 0u);
}

TEST(FlannGallery, ApproximateSearchesAllocateOnlyInsideFlannsBestBinFirstSearch) {
  // FLANN 1.9's KD-tree search with limited checks allocates a branch heap (the object and its
  // storage) and a visited-point bitset per query: three allocations, none of them reid's.
  AllocationCase<float> kd(alloc_setting<float>(false, 32), kAll, kAll);
  const double kd_per_match = allocations_per_match(kd.gallery, kd.probes);
  RecordProperty("kdtree_allocations_per_match_x100", static_cast<int>(std::lround(kd_per_match * 100)));
  EXPECT_LE(kd_per_match, 3.0);
  // Hierarchical clustering allocates the same three plus one array per visited inner node.
  AllocationCase<std::uint8_t> hc(alloc_setting<std::uint8_t>(false, 32), kAll, kAll);
  const double hc_per_match = allocations_per_match(hc.gallery, hc.probes);
  RecordProperty("hc_allocations_per_match_x100", static_cast<int>(std::lround(hc_per_match * 100)));
  EXPECT_GE(hc_per_match, 3.0);
  EXPECT_EQ(kd.gallery.stats().probes_fallback + hc.gallery.stats().probes_fallback, 0u);
  std::printf("[ measured ] allocations per match: KD-tree (checks 32) %.2f, hierarchical clustering %.2f\n",
              kd_per_match, hc_per_match);
}

TEST(FlannGallery, TheDeprecatedFlannAdapterNamespaceStillNamesTheGallery) {
  static_assert(std::is_same_v<reid::flann_adapter::FlannGallery<float, JS>, reid::flann::FlannGallery<float, JS>>);
  static_assert(std::is_same_v<reid::flann_adapter::FlannGalleryStats, reid::flann::FlannGalleryStats>);
  reid::flann_adapter::FlannGallery<float, JS> g;
  EXPECT_EQ(g.size(), 0u);
}

}  // namespace
