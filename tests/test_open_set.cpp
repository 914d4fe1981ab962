// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// The open-set rule (matching/open_set.hpp): distance limit, relative margin, degenerate scores.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "reid/matching/open_set.hpp"

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

reid::IdentityScores scores(std::initializer_list<reid::IdentityId> ids, std::initializer_list<float> s) {
  reid::IdentityScores out;
  out.ids = ids;
  out.scores = s;
  return out;
}

TEST(OpenSet, DefaultRuleAcceptsTheNearestFiniteIdentityLikeBest) {
  const auto sc = scores({7, 3, 9}, {2.f, 1.f, 4.f});
  const auto a = reid::decide(sc);
  ASSERT_TRUE(a.known());
  EXPECT_EQ(*a.id, 3);
  EXPECT_EQ(*a.id, *sc.best());
  EXPECT_FLOAT_EQ(a.distance, 1.f);
  EXPECT_FLOAT_EQ(a.second, 2.f);
  EXPECT_FLOAT_EQ(a.margin, 0.5f);
}

TEST(OpenSet, DistanceAboveTheLimitIsUnknownButKeepsTheNearest) {
  reid::OpenSetRule rule;
  rule.max_distance = 0.9f;
  const auto a = reid::decide(scores({7, 3}, {2.f, 1.f}), rule);
  EXPECT_FALSE(a.known());
  EXPECT_FALSE(a.id.has_value());
  EXPECT_EQ(a.outcome, reid::OpenSetOutcome::kTooFar);
  ASSERT_TRUE(a.nearest.has_value());
  EXPECT_EQ(*a.nearest, 3);
  rule.max_distance = 1.f;  // the limit itself is accepted
  EXPECT_TRUE(reid::decide(scores({7, 3}, {2.f, 1.f}), rule).known());
}

TEST(OpenSet, SmallRelativeMarginIsAmbiguous) {
  reid::OpenSetRule rule;
  rule.min_margin = 0.2f;
  const auto close = reid::decide(scores({1, 2}, {1.f, 1.1f}), rule);  // margin 0.0909
  EXPECT_EQ(close.outcome, reid::OpenSetOutcome::kAmbiguous);
  EXPECT_NEAR(close.margin, 0.1f / 1.1f, 1e-6f);
  EXPECT_TRUE(reid::decide(scores({1, 2}, {1.f, 2.f}), rule).known());  // margin 0.5
}

TEST(OpenSet, MarginIsScaleFree) {
  // The same ratio at Euclidean (SIFT) and Hamming-count (ORB) scales gives the same margin.
  const auto a = reid::decide(scores({1, 2}, {0.3f, 0.4f}));
  const auto b = reid::decide(scores({1, 2}, {90.f, 120.f}));
  EXPECT_NEAR(a.margin, b.margin, 1e-6f);
}

TEST(OpenSet, OneComparableIdentityHasFullMarginAndTiesHaveNone) {
  EXPECT_FLOAT_EQ(reid::decide(scores({1, 2}, {3.f, kInf})).margin, 1.f);
  EXPECT_FLOAT_EQ(reid::decide(scores({5}, {3.f})).margin, 1.f);
  reid::OpenSetRule rule;
  rule.min_margin = 0.01f;
  const auto tie = reid::decide(scores({4, 2}, {1.f, 1.f}), rule);
  EXPECT_EQ(tie.outcome, reid::OpenSetOutcome::kAmbiguous);
  EXPECT_EQ(*tie.nearest, 4);  // ties go to the first, as IdentityScores::best
  EXPECT_FLOAT_EQ(reid::decide(scores({1, 2}, {0.f, 0.f})).margin, 1.f);
}

TEST(OpenSet, NanInfiniteEmptyAndFailedScoresAreNoComparableScore) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(reid::decide(scores({1, 2}, {nan, kInf})).outcome, reid::OpenSetOutcome::kNoComparableScore);
  EXPECT_EQ(reid::decide(reid::IdentityScores{}).outcome, reid::OpenSetOutcome::kNoComparableScore);
  auto failed = scores({1}, {0.5f});
  failed.status = reid::Status::kLengthMismatch;
  const auto a = reid::decide(failed);
  EXPECT_EQ(a.outcome, reid::OpenSetOutcome::kNoComparableScore);
  EXPECT_FALSE(a.nearest.has_value());
  // A NaN beside a finite score never wins and never counts as the second best.
  const auto b = reid::decide(scores({1, 2, 3}, {nan, 2.f, nan}));
  EXPECT_EQ(*b.id, 2);
  EXPECT_FLOAT_EQ(b.margin, 1.f);
  // Mismatched lengths: only the common prefix is read.
  reid::IdentityScores ragged;
  ragged.ids = {1, 2, 3};
  ragged.scores = {4.f};
  EXPECT_EQ(*reid::decide(ragged).id, 1);
}

TEST(OpenSet, RelativeMarginIsClampedAndNanSafe) {
  EXPECT_FLOAT_EQ(reid::relative_margin(2.f, 1.f), 0.f);  // not sorted: no margin
  EXPECT_FLOAT_EQ(reid::relative_margin(std::nanf(""), 1.f), 0.f);
  EXPECT_FLOAT_EQ(reid::relative_margin(-1.f, 1.f), 1.f);
  EXPECT_EQ(reid::to_string(reid::OpenSetOutcome::kAmbiguous), "unknown: ambiguous");
}

}  // namespace
