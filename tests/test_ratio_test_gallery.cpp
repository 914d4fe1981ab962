// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
//
// reid::RatioTestGallery (matching/ratio_test_gallery.hpp) on hand-made descriptors whose good
// matches are counted by hand, and reid::KeypointSet.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "reid/aggregators/aggregators.hpp"
#include "reid/core/keypoint_set.hpp"
#include "reid/matching/ratio_test_gallery.hpp"

namespace {

using reid::IdentityScores;
using reid::KeypointSet;
using reid::RatioPooling;
using reid::Status;
using Gallery = reid::RatioTestGallery<float>;
constexpr float kInf = std::numeric_limits<float>::infinity();

/// A set of 2-D rows.
KeypointSet<float> set2(const std::vector<std::vector<float>>& rows) {
  KeypointSet<float> s(2);
  for (const auto& r : rows) s.push({}, r.data());
  return s;
}

float score_of(const IdentityScores& s, reid::IdentityId id) { return s.score_of(id).value_or(-1.f); }

TEST(KeypointSet, RowsArePackedInOrderAndResetKeepsTheLength) {
  KeypointSet<float> s(3);
  const float a[3] = {1, 2, 3}, b[3] = {4, 5, 6};
  reid::FeaturePoint p;
  p.x = 7;
  s.push(p, a);
  s.push({}, b);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.row(1)[2], 6.f);
  EXPECT_EQ(s.point(0).x, 7.f);
  EXPECT_EQ(s.data().size(), 6u);
  s.reset(5);
  EXPECT_TRUE(s.empty());
  EXPECT_EQ(s.dims(), 5);
}

// Identity 1 holds descriptors near both probe rows (and far second neighbours): 2 good matches.
// Identity 2 holds two descriptors at equal distance from each probe row: ratio 1, no good match.
TEST(RatioTestGallery, IdentityWithMostGoodMatchesWinsAndScoresAreOneOverOnePlusCount) {
  Gallery g;
  ASSERT_EQ(g.enrol(1, set2({{0, 0}, {10, 0}, {50, 50}})), Status::kOk);
  ASSERT_EQ(g.enrol(2, set2({{0, 5}, {0, -5}})), Status::kOk);
  const auto probe = set2({{0.1f, 0}, {10, 0.1f}});
  EXPECT_EQ(g.good_matches(probe, 1), 2u);
  EXPECT_EQ(g.good_matches(probe, 2), 0u);
  const IdentityScores s = g.match(probe);
  ASSERT_EQ(s.status, Status::kOk);
  ASSERT_EQ(s.ids, (std::vector<reid::IdentityId>{1, 2}));
  EXPECT_FLOAT_EQ(score_of(s, 1), 1.f / 3.f);
  EXPECT_FLOAT_EQ(score_of(s, 2), 1.f);
  EXPECT_EQ(s.best(), 1);
}

// The ratio applies to distances (L2), not to Euclidean's squared row values: nearest 0.85, second
// 1.0 gives L2 ratio 0.85 (rejected at 0.8), squared ratio 0.72 (which would pass).
TEST(RatioTestGallery, RatioIsOnL2DistancesNotSquaredOnes) {
  Gallery g;
  ASSERT_EQ(g.enrol(7, set2({{0.85f, 0}, {-1, 0}})), Status::kOk);
  EXPECT_EQ(g.good_matches(set2({{0, 0}}), 7), 0u);
  Gallery loose(Gallery::Setting{0.9f, RatioPooling::kPerIdentity});
  ASSERT_EQ(loose.enrol(7, set2({{0.85f, 0}, {-1, 0}})), Status::kOk);
  EXPECT_EQ(loose.good_matches(set2({{0, 0}}), 7), 1u);
}

TEST(RatioTestGallery, EqualCountsTieWithEqualScores) {
  Gallery g;
  ASSERT_EQ(g.enrol(1, set2({{0, 0}, {9, 9}})), Status::kOk);
  ASSERT_EQ(g.enrol(2, set2({{0, 0}, {-9, -9}})), Status::kOk);
  const auto s = g.match(set2({{0, 0.5f}}));
  EXPECT_FLOAT_EQ(score_of(s, 1), 0.5f);
  EXPECT_FLOAT_EQ(score_of(s, 2), 0.5f);
}

TEST(RatioTestGallery, DuplicateNearestDescriptorsFailTheTest) {
  Gallery g;
  ASSERT_EQ(g.enrol(1, set2({{1, 1}, {1, 1}})), Status::kOk);
  EXPECT_EQ(g.good_matches(set2({{1, 1}}), 1), 0u);  // d1 = d2 = 0: not strictly below 0.8 * 0
}

TEST(RatioTestGallery, IdentityWithOneDescriptorHasNoSecondNeighbourAndNoGoodMatch) {
  Gallery g;
  ASSERT_EQ(g.enrol(1, set2({{0, 0}})), Status::kOk);
  ASSERT_EQ(g.enrol(2, set2({{0, 0}, {20, 20}})), Status::kOk);
  const auto probe = set2({{0, 0}});
  EXPECT_EQ(g.good_matches(probe, 1), 0u);
  EXPECT_EQ(g.good_matches(probe, 2), 1u);
  const auto s = g.match(probe);
  EXPECT_FLOAT_EQ(score_of(s, 1), 1.f);
  EXPECT_EQ(s.best(), 2);
}

TEST(RatioTestGallery, ProbeWithoutAnyGoodMatchGivesInfinityForEveryIdentityAndVoteSkipsIt) {
  Gallery g;
  ASSERT_EQ(g.enrol(1, set2({{0, 5}, {0, -5}})), Status::kOk);
  ASSERT_EQ(g.enrol(2, set2({{5, 0}, {-5, 0}})), Status::kOk);
  const auto s = g.match(set2({{0, 0}}));
  ASSERT_EQ(s.status, Status::kOk);
  EXPECT_EQ(score_of(s, 1), kInf);
  EXPECT_EQ(score_of(s, 2), kInf);
  EXPECT_FALSE(s.best().has_value());
  auto acc = reid::Vote{}.start();
  acc.add(s);
  EXPECT_EQ(acc.result().status, Status::kNoUsableJoints);  // no frame voted
}

// Per identity, two frames of the same point make the nearest and second nearest equal; per set,
// each frame alone has the point and a far second neighbour.
TEST(RatioTestGallery, PerSetPoolingKeepsMatchesThatRepeatedGalleryFramesHideInPerIdentity) {
  const auto frame = set2({{0, 0}, {30, 30}});
  Gallery per_identity;
  Gallery per_set(Gallery::Setting{0.8f, RatioPooling::kPerSet});
  for (Gallery* g : {&per_identity, &per_set}) {
    ASSERT_EQ(g->enrol(4, frame), Status::kOk);
    ASSERT_EQ(g->enrol(4, frame), Status::kOk);
  }
  const auto probe = set2({{0.5f, 0}});
  EXPECT_EQ(per_identity.good_matches(probe, 4), 0u);
  EXPECT_EQ(per_set.good_matches(probe, 4), 1u);
  EXPECT_EQ(per_set.size(), 4u);
  EXPECT_EQ(per_set.identities(), 1u);
}

TEST(RatioTestGallery, EmptyProbeAndEmptyGalleryAreStatusesWithInfiniteScores) {
  Gallery g;
  auto s = g.match(set2({{0, 0}}));
  EXPECT_EQ(s.status, Status::kEmptyGallery);
  EXPECT_TRUE(s.ids.empty());
  ASSERT_EQ(g.enrol(1, set2({{0, 0}, {1, 1}})), Status::kOk);
  s = g.match(KeypointSet<float>(2));
  EXPECT_EQ(s.status, Status::kNoKeypoints);
  EXPECT_EQ(score_of(s, 1), kInf);
  EXPECT_EQ(g.enrol(2, KeypointSet<float>(2)), Status::kNoKeypoints);
  EXPECT_EQ(g.enrol(2, KeypointSet<float>()), Status::kNoKeypoints);
  EXPECT_EQ(g.identities(), 1u);
}

TEST(RatioTestGallery, MismatchedRowLengthsAreRefusedAtEnrolAndMatch) {
  Gallery g;
  ASSERT_EQ(g.enrol(1, set2({{0, 0}, {1, 1}})), Status::kOk);
  KeypointSet<float> three(3);
  const float r[3] = {0, 0, 0};
  three.push({}, r);
  three.push({}, r);
  EXPECT_EQ(g.enrol(2, three), Status::kLengthMismatch);
  EXPECT_EQ(g.identities(), 1u);
  const auto s = g.match(three);
  EXPECT_EQ(s.status, Status::kLengthMismatch);
  EXPECT_EQ(score_of(s, 1), kInf);
  EXPECT_EQ(g.good_matches(three, 1), 0u);
}

TEST(RatioTestGallery, NonFiniteRowsAreRefusedAtEnrol) {
  Gallery g;
  EXPECT_EQ(g.enrol(1, set2({{0, std::nanf("")}, {1, 1}})), Status::kNonFiniteDescriptor);
  EXPECT_EQ(g.enrol(1, set2({{0, kInf}, {1, 1}})), Status::kNonFiniteDescriptor);
  EXPECT_EQ(g.identities(), 0u);
  EXPECT_EQ(g.dims(), 0);
}

TEST(RatioTestGallery, RemoveDropsTheIdentityAndItsDescriptors) {
  Gallery g;
  ASSERT_EQ(g.enrol(1, set2({{0, 0}, {9, 9}})), Status::kOk);
  ASSERT_EQ(g.enrol(2, set2({{5, 5}, {-9, -9}, {3, 3}})), Status::kOk);
  EXPECT_EQ(g.size(), 5u);
  EXPECT_EQ(g.remove(1), Status::kOk);
  EXPECT_EQ(g.remove(1), Status::kUnknownIdentity);
  EXPECT_EQ(g.size(), 3u);
  EXPECT_EQ(g.identity_ids(), (std::vector<reid::IdentityId>{2}));
  EXPECT_EQ(g.good_matches(set2({{5, 5.2f}}), 2), 1u);
}

TEST(RatioTestGallery, BinaryRowsMatchWithHammingBits) {
  reid::RatioTestGallery<std::uint8_t> g;  // default distance: Hamming
  KeypointSet<std::uint8_t> gal(1), probe(1);
  const std::uint8_t a = 0b00000000, b = 0b11111111, p = 0b00000001;
  gal.push({}, &a);
  gal.push({}, &b);
  probe.push({}, &p);
  ASSERT_EQ(g.enrol(3, gal), Status::kOk);
  EXPECT_EQ(g.good_matches(probe, 3), 1u);  // 1 bit against 7 bits: ratio 0.14
}

TEST(RatioTestGallery, ReusedScoresDoNotGrowOnceTheyHoldEveryIdentity) {
  Gallery g;
  ASSERT_EQ(g.enrol(1, set2({{0, 0}, {9, 9}})), Status::kOk);
  ASSERT_EQ(g.enrol(2, set2({{5, 5}, {-9, -9}})), Status::kOk);
  IdentityScores out;
  ASSERT_EQ(g.match(set2({{0, 0}}), out), Status::kOk);
  const auto* ids = out.ids.data();
  const auto* scores = out.scores.data();
  ASSERT_EQ(g.match(set2({{5, 5}}), out), Status::kOk);
  EXPECT_EQ(out.ids.data(), ids);
  EXPECT_EQ(out.scores.data(), scores);
  EXPECT_EQ(out.best(), 2);
}

}  // namespace
