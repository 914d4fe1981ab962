// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// Open-set evaluation (eval/open_set.hpp): DIR against FAR on hand-made scores, ties, unreachable
// targets, degenerate probe sets, and every point checked against decide() probe by probe.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "reid/eval/open_set.hpp"

namespace {

using reid::eval::OpenSetSweep;
using reid::eval::Query;
constexpr float kInf = std::numeric_limits<float>::infinity();

Query probe(reid::IdentityId truth, std::initializer_list<float> s) {
  Query q;
  q.truth = truth;
  q.scores.ids = {1, 2};
  q.scores.scores = s;
  return q;
}

// Gallery {1, 2}; held out: 3 and 4.
//   a: 1 -> 1 at 0.2 (identified)     b: 2 -> 2 at 0.4 (identified)   c: 1 -> 2 at 0.6 (misidentified)
//   d: 3 -> 1 at 0.3 (false accept)   e: 4 -> 2 at 0.7 (false accept)
std::vector<Query> five() {
  return {probe(1, {0.2f, 0.9f}), probe(2, {0.5f, 0.4f}), probe(1, {0.8f, 0.6f}), probe(3, {0.3f, 0.7f}),
          probe(4, {0.9f, 0.7f})};
}
const std::vector<reid::IdentityId> kGallery = {1, 2};

TEST(OpenSetEval, DistanceCurveHasOnePointPerDistinctDistanceWithKnownRates) {
  const auto c = reid::eval::open_set_curve(five(), kGallery);
  EXPECT_EQ(c.enrolled_probes, 3u);
  EXPECT_EQ(c.held_out_probes, 2u);
  ASSERT_EQ(c.points.size(), 6u);
  const float thr[] = {std::nextafter(0.2f, -kInf), 0.2f, 0.3f, 0.4f, 0.6f, 0.7f};
  const double dir[] = {0, 1. / 3, 1. / 3, 2. / 3, 2. / 3, 2. / 3};
  const double far[] = {0, 0, 0.5, 0.5, 0.5, 1};
  const std::size_t mis[] = {0, 0, 0, 0, 1, 1};
  for (std::size_t i = 0; i < 6; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(c.points[i].rule.max_distance, thr[i]);
    EXPECT_EQ(c.points[i].rule.min_margin, 0.f);
    EXPECT_DOUBLE_EQ(c.points[i].dir, dir[i]);
    EXPECT_DOUBLE_EQ(c.points[i].far, far[i]);
    EXPECT_EQ(c.points[i].misidentified, mis[i]);
  }
}

TEST(OpenSetEval, DirAtFarTakesTheMostLenientThresholdWhoseFarIsAtMostTheTarget) {
  const auto c = reid::eval::open_set_curve(five(), kGallery);
  const auto at0 = reid::eval::dir_at_far(c, 0.0);
  ASSERT_TRUE(at0);
  EXPECT_FLOAT_EQ(at0->point.rule.max_distance, 0.2f);  // the stranger at 0.3 comes next
  EXPECT_DOUBLE_EQ(at0->point.dir, 1. / 3);
  EXPECT_FALSE(at0->rejects_all);
  // FAR = 0.5 exactly is "at most 0.5": the last point before the second stranger (0.7).
  const auto at50 = reid::eval::dir_at_far(c, 0.5);
  ASSERT_TRUE(at50);
  EXPECT_FLOAT_EQ(at50->point.rule.max_distance, 0.6f);
  EXPECT_DOUBLE_EQ(at50->point.dir, 2. / 3);
  EXPECT_DOUBLE_EQ(at50->point.far, 0.5);
  const auto at49 = reid::eval::dir_at_far(c, 0.49);
  ASSERT_TRUE(at49);
  EXPECT_FLOAT_EQ(at49->point.rule.max_distance, 0.2f);
  const auto all = reid::eval::dir_at_far(c, 1.0);
  ASSERT_TRUE(all);
  EXPECT_FLOAT_EQ(all->point.rule.max_distance, 0.7f);
}

TEST(OpenSetEval, TiedEnrolledAndHeldOutProbesAreAcceptedTogether) {
  const std::vector<Query> q = {probe(1, {0.5f, 0.9f}), probe(3, {0.9f, 0.5f}), probe(2, {0.9f, 0.5f})};
  const auto c = reid::eval::open_set_curve(q, kGallery);
  ASSERT_EQ(c.points.size(), 2u);  // one distinct distance: the reject-all point and 0.5
  EXPECT_DOUBLE_EQ(c.points[1].dir, 1.0);
  EXPECT_DOUBLE_EQ(c.points[1].far, 1.0);
  // No threshold identifies the enrolled probes without accepting the tied stranger.
  const auto op = reid::eval::dir_at_far(c, 0.5);
  ASSERT_TRUE(op);
  EXPECT_TRUE(op->rejects_all);
  EXPECT_DOUBLE_EQ(op->point.dir, 0.0);
  EXPECT_LT(op->point.rule.max_distance, 0.5f);
}

TEST(OpenSetEval, UnreachableTargetGivesARuleThatRejectsEveryProbe) {
  // The nearest probe of all is a stranger: FAR 1 % is reachable only by refusing everyone.
  const std::vector<Query> q = {probe(3, {0.1f, 0.8f}), probe(1, {0.2f, 0.8f}), probe(4, {0.9f, 0.3f})};
  const auto c = reid::eval::open_set_curve(q, kGallery);
  const auto op = reid::eval::dir_at_far(c, 0.01);
  ASSERT_TRUE(op);
  EXPECT_TRUE(op->rejects_all);
  EXPECT_DOUBLE_EQ(op->point.dir, 0.0);
  EXPECT_DOUBLE_EQ(op->point.far, 0.0);
  for (const auto& p : q) EXPECT_FALSE(reid::decide(p.scores, op->point.rule).known());
}

TEST(OpenSetEval, WithoutHeldOutProbesFarIsUndefinedAndNoOperatingPoint) {
  const std::vector<Query> q = {probe(1, {0.2f, 0.9f}), probe(2, {0.5f, 0.4f})};
  const auto c = reid::eval::open_set_curve(q, kGallery);
  EXPECT_EQ(c.held_out_probes, 0u);
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_TRUE(std::isnan(c.points.back().far));
  EXPECT_DOUBLE_EQ(c.points.back().dir, 1.0);
  EXPECT_FALSE(reid::eval::dir_at_far(c, 0.1));
}

TEST(OpenSetEval, WithOnlyHeldOutProbesDirIsUndefinedButTheThresholdIsStillChosen) {
  const std::vector<Query> q = {probe(3, {0.2f, 0.9f}), probe(4, {0.5f, 0.4f}), probe(5, {0.6f, 0.9f}),
                                probe(6, {0.8f, 0.9f})};
  const auto c = reid::eval::open_set_curve(q, kGallery);
  EXPECT_EQ(c.enrolled_probes, 0u);
  const auto op = reid::eval::dir_at_far(c, 0.5);
  ASSERT_TRUE(op);
  EXPECT_TRUE(std::isnan(op->point.dir));
  EXPECT_DOUBLE_EQ(op->point.far, 0.5);
  EXPECT_FLOAT_EQ(op->point.rule.max_distance, 0.4f);
}

TEST(OpenSetEval, EmptyProbeSetGivesOnlyTheRejectAllPoint) {
  const auto c = reid::eval::open_set_curve({}, kGallery);
  ASSERT_EQ(c.points.size(), 1u);
  EXPECT_EQ(c.points[0].rule.max_distance, -kInf);
  EXPECT_TRUE(std::isnan(c.points[0].dir));
  EXPECT_FALSE(reid::eval::dir_at_far(c, 0.1));
}

TEST(OpenSetEval, ProbesWithoutAFiniteScoreStayInTheDenominatorsAndAreNeverAccepted) {
  std::vector<Query> q = {probe(1, {0.2f, 0.9f}), probe(1, {kInf, kInf}), probe(3, {std::nanf(""), kInf})};
  q.push_back(probe(2, {0.1f, 0.1f}));
  q.back().scores.status = reid::Status::kNoUsableJoints;  // a failed match
  const auto c = reid::eval::open_set_curve(q, kGallery);
  EXPECT_EQ(c.enrolled_probes, 3u);
  EXPECT_EQ(c.held_out_probes, 1u);
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_DOUBLE_EQ(c.points.back().dir, 1. / 3);
  EXPECT_DOUBLE_EQ(c.points.back().far, 0.0);
}

TEST(OpenSetEval, NegativeOrNanTargetGivesNoOperatingPoint) {
  const auto c = reid::eval::open_set_curve(five(), kGallery);
  EXPECT_FALSE(reid::eval::dir_at_far(c, -0.01));
  EXPECT_FALSE(reid::eval::dir_at_far(c, std::nan("")));
}

TEST(OpenSetEval, FixedMinMarginRefusesAmbiguousProbesAtEveryThreshold) {
  // b's margin is (0.5 - 0.4) / 0.5 = 0.2, d's (0.7 - 0.3) / 0.7 = 0.57: a limit of 0.3 refuses b.
  reid::OpenSetRule fixed;
  fixed.min_margin = 0.3f;
  const auto c = reid::eval::open_set_curve(five(), kGallery, OpenSetSweep::kDistance, fixed);
  for (const auto& p : c.points) EXPECT_EQ(p.rule.min_margin, 0.3f);
  // a (0.78), d (0.57) pass; b (0.2), c (0.25), e (0.22) do not.
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_DOUBLE_EQ(c.points.back().dir, 1. / 3);
  EXPECT_DOUBLE_EQ(c.points.back().far, 0.5);
}

TEST(OpenSetEval, MarginSweepGoesFromTheLargestMarginDownAtAFixedDistanceLimit) {
  reid::OpenSetRule fixed;
  fixed.max_distance = 0.5f;  // refuses c (0.6) and e (0.7)
  const auto c = reid::eval::open_set_curve(five(), kGallery, OpenSetSweep::kMargin, fixed);
  // Margins: a (0.9 - 0.2) / 0.9, d (0.7 - 0.3) / 0.7, b (0.5 - 0.4) / 0.5.
  ASSERT_EQ(c.points.size(), 4u);
  EXPECT_GT(c.points[0].rule.min_margin, 0.7f / 0.9f);
  EXPECT_FLOAT_EQ(c.points[1].rule.min_margin, 0.7f / 0.9f);
  EXPECT_FLOAT_EQ(c.points[3].rule.min_margin, reid::relative_margin(0.4f, 0.5f));
  for (const auto& p : c.points) EXPECT_EQ(p.rule.max_distance, 0.5f);
  EXPECT_DOUBLE_EQ(c.points[1].dir, 1. / 3);
  EXPECT_DOUBLE_EQ(c.points[2].far, 0.5);
  EXPECT_DOUBLE_EQ(c.points[3].dir, 2. / 3);
  const auto op = reid::eval::dir_at_far(c, 0.0);
  ASSERT_TRUE(op);
  EXPECT_FLOAT_EQ(op->point.rule.min_margin, 0.7f / 0.9f);
}

// The oracle: every point's counts are what decide() under the point's rule gives probe by probe.
TEST(OpenSetEval, EveryPointMatchesDecideProbeByProbeOnRandomScores) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> level(0, 12);  // coarse values: many ties
  std::uniform_int_distribution<reid::IdentityId> who(1, 6);
  const std::vector<reid::IdentityId> gallery = {1, 2, 3, 4};
  std::vector<Query> q(200);
  for (auto& p : q) {
    p.truth = who(rng);
    p.scores.ids = gallery;
    for (std::size_t i = 0; i < gallery.size(); ++i) p.scores.scores.push_back(0.1f * static_cast<float>(level(rng)));
  }
  for (const auto sweep : {OpenSetSweep::kDistance, OpenSetSweep::kMargin}) {
    reid::OpenSetRule fixed;
    if (sweep == OpenSetSweep::kDistance)
      fixed.min_margin = 0.1f;
    else
      fixed.max_distance = 0.8f;
    const auto c = reid::eval::open_set_curve(q, gallery, sweep, fixed);
    ASSERT_GT(c.points.size(), 3u);
    for (std::size_t k = 0; k < c.points.size(); ++k) {
      std::size_t id = 0, mis = 0, fa = 0, known = 0;
      for (const auto& p : q) {
        const bool enrolled = p.truth <= 4;
        known += enrolled;
        const auto a = reid::decide(p.scores, c.points[k].rule);
        if (!a.known()) continue;
        ++(!enrolled ? fa : (*a.id == p.truth ? id : mis));
      }
      SCOPED_TRACE(k);
      EXPECT_EQ(c.points[k].identified, id);
      EXPECT_EQ(c.points[k].misidentified, mis);
      EXPECT_EQ(c.points[k].false_accepts, fa);
      EXPECT_DOUBLE_EQ(c.points[k].dir, static_cast<double>(id) / static_cast<double>(known));
      if (k > 0) {
        EXPECT_GE(c.points[k].dir, c.points[k - 1].dir);
        EXPECT_GE(c.points[k].far, c.points[k - 1].far);
      }
    }
  }
}

}  // namespace
