// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// JointIndexGallery (matching/joint_index_gallery.hpp) against reid::Gallery, its brute-force
// oracle: exhaustive search equals it, the defaults agree with it on clustered data with TJ-style
// masks, enrol / remove keep the index right, bad input gives the Gallery's statuses.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "reid/core/joint_sets/kinect_v1.hpp"
#include "reid/matching/gallery.hpp"
#include "reid/matching/joint_index_gallery.hpp"
#include "support/splitmix.hpp"

namespace {

using JS = reid::KinectV1;
using Rng = reid::test::SplitMix64;
constexpr float kInf = std::numeric_limits<float>::infinity();

/// Clustered rows of one element type: float (32 values, identity centre + noise) or binary
/// (32 bytes, identity centre with bits flipped).
template <class T>
struct Data {
  static constexpr int kDims = 32;
  int identities;
  std::vector<std::vector<T>> centres;  // identity -> joints x dims

  explicit Data(int ids, std::uint64_t seed = 7) : identities(ids), centres(static_cast<std::size_t>(ids)) {
    Rng r{seed};
    for (auto& c : centres) {
      c.resize(static_cast<std::size_t>(JS::kCount * kDims));
      for (T& v : c) {
        if constexpr (std::is_same_v<T, float>)
          v = static_cast<float>(-30.0 * std::log(r.uniform() + 1e-12));
        else
          v = static_cast<std::uint8_t>(r.next() & 255u);
      }
    }
  }

  /// A frame of identity `id`: TJ-style mask (60-100 % of the joints), noisy rows.
  reid::Signature<T, JS> frame(int id, Rng& r, double noise_scale = 1.0) const {
    reid::Signature<T, JS> s(kDims);
    const double keep = 0.6 + 0.4 * r.uniform();
    std::vector<T> row(static_cast<std::size_t>(kDims));
    for (int j = 0; j < JS::kCount; ++j) {
      if (r.uniform() > keep) continue;
      const T* c = centres[static_cast<std::size_t>(id)].data() + j * kDims;
      for (int k = 0; k < kDims; ++k) {
        if constexpr (std::is_same_v<T, float>) {
          row[static_cast<std::size_t>(k)] = std::max(0.f, c[k] + static_cast<float>(20.0 * noise_scale) * r.normal());
        } else {
          unsigned flip = 0;
          for (unsigned b = 0; b < 8; ++b)
            if (r.uniform() < 0.15 * noise_scale) flip |= 1u << b;
          row[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(c[k] ^ flip);
        }
      }
      s.push_row(j, row.data());
    }
    if (s.empty()) s.push_row(0, centres[static_cast<std::size_t>(id)].data());
    return s;
  }
};

template <class G, class T>
void fill(G& g, const Data<T>& d, int per_identity, Rng& r) {
  for (int id = 0; id < d.identities; ++id)
    for (int k = 0; k < per_identity; ++k) ASSERT_EQ(g.enrol(id, d.frame(id, r)), reid::Status::kOk);
}

template <class T>
class JointIndexGalleryTest : public ::testing::Test {};
using ElementTypes = ::testing::Types<float, std::uint8_t>;
/// Test names by element type (a name generator also keeps clang's -Wpedantic quiet about the
/// macro's empty variadic argument).
struct ElementName {
  template <class T>
  static std::string GetName(int) {
    return std::is_same_v<T, float> ? "float" : "binary";
  }
};
TYPED_TEST_SUITE(JointIndexGalleryTest, ElementTypes, ElementName);

TYPED_TEST(JointIndexGalleryTest, ExhaustiveSearchGivesTheGallerysScoresExactly) {
  using T = TypeParam;
  typename reid::JointIndexGallery<T, JS>::Setting s;
  s.min_indexed = 100;  // indexed, and retrained at 200 and 400 signatures
  s.cells = 16;
  s.probe_cells = 16;  // every cell
  s.rerank = 0;        // every candidate
  s.min_common_joints = 3;
  const Data<T> d(60);
  reid::JointIndexGallery<T, JS> ours(s);
  reid::Gallery<T, JS> bf(typename reid::Gallery<T, JS>::Setting{3});
  Rng r1{1}, r2{1};
  fill(ours, d, 8, r1);
  fill(bf, d, 8, r2);
  ASSERT_TRUE(ours.indexed());
  ASSERT_EQ(ours.size(), bf.size());
  Rng rp{99};
  for (int p = 0; p < 40; ++p) {
    const auto probe = d.frame(p % d.identities, rp, 1.25);
    const auto a = ours.match(probe);
    const auto b = bf.match(probe);
    ASSERT_EQ(a.status, reid::Status::kOk);
    ASSERT_EQ(a.ids, b.ids);
    for (std::size_t i = 0; i < a.scores.size(); ++i) EXPECT_EQ(a.scores[i], b.scores[i]) << "identity " << a.ids[i];
  }
}

TYPED_TEST(JointIndexGalleryTest, DefaultsAgreeWithBruteForceOnClusteredTjSignatures) {
  using T = TypeParam;
  const Data<T> d(400);
  reid::JointIndexGallery<T, JS> ours;  // defaults: indexed from 2,048 signatures
  reid::Gallery<T, JS> bf;
  Rng r1{2}, r2{2};
  fill(ours, d, 8, r1);  // 3,200 signatures
  fill(bf, d, 8, r2);
  ASSERT_TRUE(ours.indexed());
  Rng rp{77};
  int agree = 0;
  const int probes = 200;
  std::size_t reranked = 0;
  reid::IdentityScores out;
  reid::JointIndexMatchStats st;
  for (int p = 0; p < probes; ++p) {
    const auto probe = d.frame(static_cast<int>(rp.below(400)), rp, 1.25);
    ASSERT_EQ(ours.match(probe, out, st), reid::Status::kOk);
    reranked += st.reranked;
    EXPECT_LE(st.reranked, static_cast<std::size_t>(ours.setting().rerank));
    agree += out.best() == bf.match(probe).best() ? 1 : 0;
  }
  EXPECT_GE(agree, probes * 95 / 100) << "measured 200 of 200 for float and binary rows when written";
  EXPECT_LT(reranked, static_cast<std::size_t>(probes) * ours.size() / 20) << "the index re-ranks few signatures";
}

TYPED_TEST(JointIndexGalleryTest, SmallGalleriesMatchByBruteForce) {
  using T = TypeParam;
  const Data<T> d(20);
  reid::JointIndexGallery<T, JS> ours;
  reid::Gallery<T, JS> bf;
  Rng r1{3}, r2{3};
  fill(ours, d, 5, r1);
  fill(bf, d, 5, r2);
  EXPECT_FALSE(ours.indexed());
  Rng rp{5};
  const auto probe = d.frame(4, rp);
  EXPECT_EQ(ours.match(probe).scores, bf.match(probe).scores);
}

TYPED_TEST(JointIndexGalleryTest, SignaturesEnrolledAfterTrainingAreFound) {
  using T = TypeParam;
  typename reid::JointIndexGallery<T, JS>::Setting s;
  s.min_indexed = 200;
  const Data<T> d(101);
  reid::JointIndexGallery<T, JS> ours(s);
  Rng r{4};
  for (int id = 0; id < 100; ++id)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(ours.enrol(id, d.frame(id, r)), reid::Status::kOk);
  ASSERT_TRUE(ours.indexed());  // trained at 200, not yet again (300 < 400)
  const auto late = d.frame(100, r);
  ASSERT_EQ(ours.enrol(100, late), reid::Status::kOk);
  const auto out = ours.match(late);
  ASSERT_EQ(out.status, reid::Status::kOk);
  EXPECT_EQ(out.best(), std::optional<reid::IdentityId>(100));
  EXPECT_EQ(out.score_of(100), std::optional<float>(0.f));
}

TYPED_TEST(JointIndexGalleryTest, RemoveDropsTheIdentityAndKeepsTheIndexRight) {
  using T = TypeParam;
  typename reid::JointIndexGallery<T, JS>::Setting s;
  s.min_indexed = 100;
  s.probe_cells = 1000;
  s.rerank = 0;  // exhaustive: the scores must stay the Gallery's after the removal
  const Data<T> d(50);
  reid::JointIndexGallery<T, JS> ours(s);
  reid::Gallery<T, JS> bf;
  Rng r1{6}, r2{6};
  fill(ours, d, 4, r1);
  fill(bf, d, 4, r2);
  ASSERT_EQ(ours.remove(17), reid::Status::kOk);
  ASSERT_EQ(bf.remove(17), reid::Status::kOk);
  EXPECT_EQ(ours.remove(17), reid::Status::kUnknownIdentity);
  ASSERT_EQ(ours.size(), bf.size());
  Rng rp{8};
  for (int p = 0; p < 20; ++p) {
    const auto probe = d.frame(p, rp);
    const auto a = ours.match(probe);
    EXPECT_EQ(a.ids, bf.match(probe).ids);
    EXPECT_EQ(a.scores, bf.match(probe).scores);
    EXPECT_FALSE(a.score_of(17).has_value());
  }
  // Removing everyone empties the index; the gallery then takes rows of another length.
  for (int id = 0; id < 50; ++id) (void)ours.remove(id);
  EXPECT_EQ(ours.size(), 0u);
  EXPECT_FALSE(ours.indexed());
  EXPECT_EQ(ours.match(d.frame(0, rp)).status, reid::Status::kEmptyGallery);
  reid::Signature<T, JS> other(8);
  const std::vector<T> row(8, T{1});
  other.push_row(0, row.data());
  EXPECT_EQ(ours.enrol(5, other), reid::Status::kOk);
  EXPECT_EQ(ours.dims(), 8);
}

TYPED_TEST(JointIndexGalleryTest, AnIdentitySharingNoJointWithTheProbeScoresInfinity) {
  using T = TypeParam;
  typename reid::JointIndexGallery<T, JS>::Setting s;
  s.min_indexed = 10;
  s.cells = 4;
  const Data<T> d(12);
  reid::JointIndexGallery<T, JS> ours(s);
  Rng r{9};
  const std::vector<T>& c = d.centres[0];
  for (int id = 0; id < 12; ++id) {  // identity 11: only joint 19; the others: joints 0-9
    reid::Signature<T, JS> sig(Data<T>::kDims);
    if (id == 11) {
      sig.push_row(19, c.data() + 19 * Data<T>::kDims);
    } else {
      const auto f = d.frame(id, r);
      for (int j = 0; j < 10; ++j)
        if (f.has(j)) sig.push_row(j, f.row(j));
      if (sig.empty()) sig.push_row(0, d.centres[static_cast<std::size_t>(id)].data());
    }
    ASSERT_EQ(ours.enrol(id, sig), reid::Status::kOk);
  }
  ASSERT_TRUE(ours.indexed());
  const auto probe = d.frame(3, r).restricted(reid::JointMask::first(10));
  const auto out = ours.match(probe);
  ASSERT_EQ(out.status, reid::Status::kOk);
  EXPECT_EQ(out.score_of(11), std::optional<float>(kInf));
  EXPECT_EQ(out.best(), std::optional<reid::IdentityId>(3));
}

TYPED_TEST(JointIndexGalleryTest, BadInputGivesTheGallerysStatuses) {
  using T = TypeParam;
  typename reid::JointIndexGallery<T, JS>::Setting s;
  s.min_indexed = 20;
  reid::JointIndexGallery<T, JS> ours(s);
  const Data<T> d(10);
  Rng r{10};
  EXPECT_EQ(ours.match(d.frame(0, r)).status, reid::Status::kEmptyGallery);
  fill(ours, d, 3, r);
  ASSERT_TRUE(ours.indexed());
  const std::size_t n = ours.size();

  reid::Signature<T, JS> shorter(Data<T>::kDims / 2);
  shorter.push_row(0, d.centres[0].data());
  EXPECT_EQ(ours.enrol(1, shorter), reid::Status::kLengthMismatch);
  EXPECT_EQ(ours.match(shorter).status, reid::Status::kLengthMismatch);
  EXPECT_EQ(ours.enrol(1, reid::Signature<T, JS>(Data<T>::kDims)), reid::Status::kNoUsableJoints);
  const auto empty = ours.match(reid::Signature<T, JS>(Data<T>::kDims));
  EXPECT_EQ(empty.status, reid::Status::kNoUsableJoints);
  EXPECT_EQ(empty.ids.size(), ours.identities());
  if constexpr (std::is_same_v<T, float>) {
    std::vector<float> nan_row(d.centres[0].begin(), d.centres[0].begin() + Data<T>::kDims);
    nan_row[3] = std::numeric_limits<float>::quiet_NaN();
    reid::Signature<T, JS> bad(Data<T>::kDims);
    bad.push_row(2, nan_row.data());
    EXPECT_EQ(ours.enrol(1, bad), reid::Status::kNonFiniteDescriptor);
    const auto out = ours.match(bad);
    EXPECT_EQ(out.status, reid::Status::kNonFiniteDescriptor);
    for (const float v : out.scores) EXPECT_EQ(v, kInf);
  }
  EXPECT_EQ(ours.size(), n) << "refused signatures leave the gallery unchanged";
}

TYPED_TEST(JointIndexGalleryTest, ConcurrentMatchesGiveTheSingleThreadedScores) {
  using T = TypeParam;
  const Data<T> d(300);
  reid::JointIndexGallery<T, JS> ours;
  Rng r{11};
  fill(ours, d, 8, r);  // 2,400 signatures: indexed
  ASSERT_TRUE(ours.indexed());
  std::vector<reid::Signature<T, JS>> probes;
  std::vector<std::vector<float>> expected;
  for (int p = 0; p < 40; ++p) {
    probes.push_back(d.frame(p, r, 1.25));
    expected.push_back(ours.match(probes.back()).scores);
  }
  std::vector<int> mismatches(3, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 3; ++t)
    threads.emplace_back([&, t] {
      reid::IdentityScores out;
      for (int rep = 0; rep < 5; ++rep)
        for (std::size_t p = 0; p < probes.size(); ++p) {
          (void)ours.match(probes[p], out);
          if (out.scores != expected[p]) ++mismatches[static_cast<std::size_t>(t)];
        }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(mismatches, std::vector<int>(3, 0));
}

}  // namespace
