// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// PFH, PFHRGB and FPFH at the joints (descriptors3d/pfh.hpp, fpfh.hpp): the pair feature on hand-made
// geometry, equality with PCL's estimators on the five real people of pcl-five-people, the issue's
// real-data claim (finite rows, same body place closer than other people), bad input, and the
// descriptors inside SpsPipeline on a demo frame.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "reid/core/joint_sets/kinect_v1.hpp"
#include "reid/descriptors3d/detail/pair_features.hpp"
#include "reid/descriptors3d/fpfh.hpp"
#include "reid/descriptors3d/frame_cloud.hpp"
#include "reid/descriptors3d/pfh.hpp"
#include "reid/pcl/pfh_reference.hpp"
#include "reid/pipeline/sps_pipeline.hpp"
#include "reid/synth/people.hpp"
#include "support/five_people.hpp"
#include "test_support.hpp"

namespace {

using reid::Cloud;
using reid::FrameCloud;
using reid::Status;
using reid::detail::PairFeature;
using reid::detail::to4;
using V3 = Eigen::Vector3f;
using V4 = Eigen::Vector4f;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::filesystem::path five_people_pcd() { return reid::test::data_dir() / "pcl-five-people" / "five_people.pcd"; }

// ---------------------------------------------------------------- pair feature on hand-made geometry

TEST(PairFeatures, ParallelNormalsAcrossALineGiveZeroAnglesAndTheDistance) {
  PairFeature f;
  ASSERT_TRUE(reid::detail::pair_features(to4(V3(0, 0, 0)), to4(V3(0, 0, 1)), to4(V3(2, 0, 0)), to4(V3(0, 0, 1)), f));
  EXPECT_FLOAT_EQ(f.f1, 0.f);
  EXPECT_FLOAT_EQ(f.f2, 0.f);
  EXPECT_FLOAT_EQ(f.f3, 0.f);
  EXPECT_FLOAT_EQ(f.f4, 2.f);
}

TEST(PairFeatures, ATiltedTargetNormalGivesItsTiltAsF1AndTheSourceIsTheNormalMorePerpendicularToTheLine) {
  for (const float theta : {0.3f, 0.9f, -0.6f}) {
    const V3 n2(std::sin(theta), 0.f, std::cos(theta));
    PairFeature f;
    ASSERT_TRUE(reid::detail::pair_features(to4(V3(0, 0, 0)), to4(V3(0, 0, 1)), to4(V3(1, 0, 0)), to4(n2), f));
    // n1 is perpendicular to the line, n2 is not: PCL takes point 2 as the source.
    EXPECT_NEAR(f.f1, theta, 1e-6f);
    EXPECT_NEAR(f.f2, 0.f, 1e-6f);
    EXPECT_NEAR(f.f3, -std::sin(theta), 1e-6f);
    EXPECT_FLOAT_EQ(f.f4, 1.f);
  }
}

TEST(PairFeatures, CoincidentPointsAndALineAlongTheSourceNormalHaveNoFeature) {
  PairFeature f;
  EXPECT_FALSE(reid::detail::pair_features(to4(V3(1, 2, 3)), to4(V3(0, 0, 1)), to4(V3(1, 2, 3)), to4(V3(0, 1, 0)), f));
  EXPECT_FALSE(reid::detail::pair_features(to4(V3(0, 0, 0)), to4(V3(0, 0, 1)), to4(V3(0, 0, 1)), to4(V3(0, 0, 1)), f));
}

TEST(PairFeatures, TheFeatureOfAPairDoesNotDependOnItsOrder) {
  std::mt19937 g(7);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  for (int i = 0; i < 10000; ++i) {
    const V4 p1 = to4(V3(u(g), u(g), u(g))), p2 = to4(V3(u(g), u(g), u(g)));
    const V4 n1 = to4(V3(u(g), u(g), u(g)).normalized()), n2 = to4(V3(u(g), u(g), u(g)).normalized());
    PairFeature a, b;
    ASSERT_EQ(reid::detail::pair_features(p1, n1, p2, n2, a), reid::detail::pair_features(p2, n2, p1, n1, b));
    EXPECT_EQ(a.f1, b.f1);
    EXPECT_EQ(a.f2, b.f2);
    EXPECT_EQ(a.f3, b.f3);
  }
}

TEST(PairFeatures, FastBinsEqualTheExactFeatureBinnedAsPclDoes) {
  std::mt19937 g(11);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  int checked = 0;
  for (int i = 0; i < 200000; ++i) {
    const V4 p1 = to4(V3(u(g), u(g), u(g)) * 0.1f), p2 = to4(V3(u(g), u(g), u(g)) * 0.1f);
    V3 m1(u(g), u(g), u(g)), m2(u(g), u(g), u(g));
    if (i % 4 == 0) m2 = m1;  // many near-ties and angles at bin edges (f1 = 0)
    const V4 n1 = to4(m1.normalized()), n2 = to4(m2.normalized());
    for (const int nbins : {5, 11}) {
      PairFeature f;
      int b[3];
      bool tie = false;
      const bool exact = reid::detail::pair_features(p1, n1, p2, n2, f);
      ASSERT_EQ(reid::detail::pair_bins(p1, n1, p2, n2, nbins, b, tie), exact);
      if (!exact) continue;
      EXPECT_EQ(b[0], reid::detail::angle_bin(f.f1, nbins));
      EXPECT_EQ(b[1], reid::detail::cos_bin(f.f2, nbins));
      EXPECT_EQ(b[2], reid::detail::cos_bin(f.f3, nbins));
      ++checked;
    }
  }
  EXPECT_GT(checked, 300000);
}

TEST(PairFeatures, RgbBinsEqualTheExactRgbFeatureAndColourRatiosMapIntoMinusOneToOne) {
  float f[7];
  ASSERT_TRUE(reid::detail::rgb_pair_features(to4(V3(0, 0, 0)), to4(V3(0, 0, 1)), Eigen::Vector3i(100, 50, 7),
                                              to4(V3(1, 0, 0)), to4(V3(0, 0, 1)), Eigen::Vector3i(50, 100, 0), f));
  EXPECT_FLOAT_EQ(f[4], -0.5f) << "100/50 = 2 > 1 maps to -1/2";
  EXPECT_FLOAT_EQ(f[5], 0.5f);
  EXPECT_FLOAT_EQ(f[6], 1.f) << "a zero denominator gives ratio 1";
  std::mt19937 g(5);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::uniform_int_distribution<int> c(0, 255);
  for (int i = 0; i < 50000; ++i) {
    const V4 p1 = to4(V3(u(g), u(g), u(g))), p2 = to4(V3(u(g), u(g), u(g)));
    const V4 n1 = to4(V3(u(g), u(g), u(g)).normalized()), n2 = to4(V3(u(g), u(g), u(g)).normalized());
    const Eigen::Vector3i c1(c(g), c(g), c(g)), c2(c(g), c(g), c(g));
    int b[6];
    const bool exact = reid::detail::rgb_pair_features(p1, n1, c1, p2, n2, c2, f);
    ASSERT_EQ(reid::detail::rgb_pair_bins(p1, n1, c1, p2, n2, c2, 5, b), exact);
    if (!exact) continue;
    EXPECT_EQ(b[0], reid::detail::angle_bin(f[0], 5));
    EXPECT_EQ(b[1], reid::detail::cos_bin_rgb(f[1], 5));
    EXPECT_EQ(b[2], reid::detail::cos_bin_rgb(f[2], 5));
    for (int k = 0; k < 3; ++k) EXPECT_EQ(b[3 + k], reid::detail::cos_bin_rgb(f[4 + k], 5));
  }
}

// ---------------------------------------------------------------- helpers for the real people

// A person with a normal per point (FrameCloud's estimate, radius 3 cm) and without the points that
// have none: the same cloud and normals go to PCL and to us.
Cloud with_normals(const Cloud& person) {
  FrameCloud fc;
  fc.adopt(person);
  if (fc.prepare() != Status::kOk) return {};
  Cloud out;
  for (std::size_t i = 0; i < person.size(); ++i) {
    const V3 n = fc.estimate_normal(person.points[i]);
    if (!n.allFinite()) continue;
    out.points.push_back(person.points[i]);
    out.colours.push_back(person.colours[i]);
    out.normals.push_back(n);
  }
  return out;
}

// 15 body points: cloud points at 15 heights from 0.25 to 1.65 m above the floor (the one nearest to
// the person's vertical axis at that height), every other one moved 3 cm away from the sensor
// (inside the body, where a skeleton's joint is).
std::vector<V3> body_points(const Cloud& person) {
  V3 mean = V3::Zero();
  for (const auto& p : person.points) mean += p;
  mean /= static_cast<float>(person.size());
  std::vector<V3> out;
  for (int k = 0; k < 15; ++k) {
    const float h = 0.25f + 0.1f * static_cast<float>(k);
    float best = 1e9f;
    V3 at = V3::Constant(kNaN);
    for (const auto& p : person.points) {
      const float dh = std::abs(reid::test::five_people_height(p) - h);
      if (dh > 0.02f) continue;
      const float off =
          std::hypot(p.x() - mean.x(), p.z() - mean.z()) + 0.2f * static_cast<float>(k % 3) * (p.x() - mean.x());
      if (off < best) {
        best = off;
        at = p;
      }
    }
    if (!at.allFinite()) continue;
    if (k % 2 == 1) at += at.normalized() * 0.03f;
    out.push_back(at);
  }
  return out;
}

std::vector<reid::Keypoint> keypoints_at(const std::vector<V3>& pts) {
  std::vector<reid::Keypoint> kps(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) kps[i].point = pts[i];
  return kps;
}

template <class D>
std::vector<float> ours(const D& d, const Cloud& cloud, const std::vector<V3>& pts,
                        std::vector<std::uint8_t>& described) {
  FrameCloud fc;
  fc.adopt(cloud);
  EXPECT_EQ(fc.prepare(), Status::kOk);
  std::vector<float> rows(pts.size() * static_cast<std::size_t>(D::dims), kNaN);
  described.assign(pts.size(), 0);
  d.compute(fc, keypoints_at(pts), rows.data(), described.data());
  return rows;
}

struct Compared {
  double max_abs = 0.0, max_rel = 0.0;
  int bad = 0;
};

// |ours - pcl| <= rel * |pcl| + abs_tol per bin; rows PCL leaves NaN are skipped.
Compared compare(const std::vector<float>& a, const std::vector<float>& b, double rel, double abs_tol) {
  Compared c;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(b[i])) continue;
    const double d = std::abs(static_cast<double>(a[i]) - b[i]);
    c.max_abs = std::max(c.max_abs, d);
    if (std::abs(b[i]) > 1e-3) c.max_rel = std::max(c.max_rel, d / std::abs(b[i]));
    if (d > rel * std::abs(b[i]) + abs_tol) ++c.bad;
  }
  return c;
}

const std::vector<Cloud>& people_with_normals() {
  static const std::vector<Cloud> people = [] {
    std::vector<Cloud> out;
    // Every k-th point, about 10,000 per person as in bench_pfh (PCL's estimators take seconds on the
    // 40,000-point originals), then the normals.
    for (const auto& p : reid::test::five_people_segmented(five_people_pcd())) {
      const std::size_t step = std::max<std::size_t>(1, p.size() / 10000);
      Cloud sub;
      for (std::size_t i = 0; i < p.size(); i += step) {
        sub.points.push_back(p.points[i]);
        sub.colours.push_back(p.colours[i]);
      }
      out.push_back(with_normals(sub));
    }
    return out;
  }();
  return people;
}

// ---------------------------------------------------------------- equality with PCL

// Tolerance: PFH and PFHRGB 1e-5 relative (+1e-6): they reproduce PCL's bins to the bit (same pair
// features, same binning, PCL's float sum of the increments; measured difference 0). FPFH 1e-4
// relative: it adds ~500 weighted SPFHs in float in the neighbours' distance order, and FLANN's and
// our squared distances may differ in the last bit, which reorders near-equal neighbours (measured
// up to 2.2e-5). One pair in another bin changes a PFH bin by a whole increment, an FPFH bin by
// about 4e-4 of the histogram, outside both bounds.
TEST(PfhVsPcl, PfhEqualsPclsEstimatorOnFiveRealPeopleAt15BodyPoints) {
  REID_REQUIRE_DATA(five_people_pcd());
  const auto& people = people_with_normals();
  ASSERT_EQ(people.size(), 5u);
  for (const auto& person : people) {
    const auto pts = body_points(person);
    ASSERT_GE(pts.size(), 12u);
    std::vector<std::uint8_t> described;
    const auto a = ours(reid::Pfh{}, person, pts, described);
    const auto b = reid::pcl::PfhReference(person).pfh(pts, 0.10f);
    for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_TRUE(described[i]) << i;
    const Compared c = compare(a, b, 1e-5, 1e-6);
    EXPECT_EQ(c.bad, 0) << "max abs " << c.max_abs << " max rel " << c.max_rel;
  }
}

TEST(PfhVsPcl, PfhRgbEqualsPclsEstimatorOnFiveRealPeopleAt15BodyPoints) {
  REID_REQUIRE_DATA(five_people_pcd());
  const auto& people = people_with_normals();
  ASSERT_EQ(people.size(), 5u);
  for (const auto& person : people) {
    const auto pts = body_points(person);
    std::vector<std::uint8_t> described;
    const auto a = ours(reid::PfhRgb{}, person, pts, described);
    const auto b = reid::pcl::PfhReference(person).pfhrgb(pts, 0.10f);
    for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_TRUE(described[i]) << i;
    const Compared c = compare(a, b, 1e-5, 1e-6);
    EXPECT_EQ(c.bad, 0) << "max abs " << c.max_abs << " max rel " << c.max_rel;
  }
}

TEST(PfhVsPcl, FpfhEqualsPclsEstimatorOnFiveRealPeopleAt15BodyPoints) {
  REID_REQUIRE_DATA(five_people_pcd());
  const auto& people = people_with_normals();
  ASSERT_EQ(people.size(), 5u);
  for (const auto& person : people) {
    const auto pts = body_points(person);
    std::vector<std::uint8_t> described;
    const auto a = ours(reid::Fpfh{}, person, pts, described);
    const auto b = reid::pcl::PfhReference(person).fpfh(pts, 0.10f);
    for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_TRUE(described[i]) << i;
    const Compared c = compare(a, b, 1e-4, 1e-6);
    EXPECT_EQ(c.bad, 0) << "max abs " << c.max_abs << " max rel " << c.max_rel;
  }
}

// ---------------------------------------------------------------- the real-data claim

template <class D>
void same_place_is_closer(const D& d) {
  const auto& people = people_with_normals();
  ASSERT_EQ(people.size(), 5u);
  // Per person: A at 1.3 m (chest) nearest to the vertical axis, B the cloud point nearest to 2.5 cm
  // beside it (the same body place).
  std::vector<std::vector<float>> at_a, at_b;
  for (const auto& person : people) {
    V3 mean = V3::Zero();
    for (const auto& p : person.points) mean += p;
    mean /= static_cast<float>(person.size());
    V3 a = V3::Zero();
    float best = 1e9f;
    for (const auto& p : person.points)
      if (std::abs(reid::test::five_people_height(p) - 1.3f) < 0.02f) {
        const float off = std::hypot(p.x() - mean.x(), p.z() - mean.z());
        if (off < best) best = off, a = p;
      }
    const V3 target = a + V3(0.025f, 0.f, 0.f);
    V3 b = a;
    best = 1e9f;
    for (const auto& p : person.points)
      if ((p - target).norm() < best) best = (p - target).norm(), b = p;
    std::vector<std::uint8_t> described;
    const auto rows = ours(d, person, {a, b}, described);
    ASSERT_TRUE(described[0] && described[1]);
    for (const float v : rows) ASSERT_TRUE(std::isfinite(v));
    at_a.emplace_back(rows.begin(), rows.begin() + D::dims);
    at_b.emplace_back(rows.begin() + D::dims, rows.end());
  }
  auto dist = [](const std::vector<float>& x, const std::vector<float>& y) {
    double s = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) s += (x[i] - y[i]) * static_cast<double>(x[i] - y[i]);
    return std::sqrt(s);
  };
  double same = 0.0, other = 0.0;
  int n_other = 0;
  for (std::size_t i = 0; i < at_a.size(); ++i)
    for (std::size_t j = 0; j < at_b.size(); ++j) {
      if (i == j) {
        same += dist(at_a[i], at_b[j]);
      } else {
        other += dist(at_a[i], at_b[j]);
        ++n_other;
      }
    }
  same /= static_cast<double>(at_a.size());
  other /= n_other;
  EXPECT_LT(same, other) << "mean distance, same person and place " << same << ", other people " << other;
}

TEST(PfhRealData, PfhIsFiniteOnBodiesAndOnePersonsNearbyPointsAreCloserThanOtherPeoples) {
  REID_REQUIRE_DATA(five_people_pcd());
  same_place_is_closer(reid::Pfh{});
}
TEST(PfhRealData, PfhRgbIsFiniteOnBodiesAndOnePersonsNearbyPointsAreCloserThanOtherPeoples) {
  REID_REQUIRE_DATA(five_people_pcd());
  same_place_is_closer(reid::PfhRgb{});
}
TEST(PfhRealData, FpfhIsFiniteOnBodiesAndOnePersonsNearbyPointsAreCloserThanOtherPeoples) {
  REID_REQUIRE_DATA(five_people_pcd());
  same_place_is_closer(reid::Fpfh{});
}

// ---------------------------------------------------------------- bad input

// A cap of a sphere (radius 0.15 m, centre 1 m in front of the sensor), 3 mm noise-free grid,
// outward normals.
Cloud sphere_cap() {
  Cloud c;
  const V3 centre(0.f, 0.f, 1.f);
  for (int i = -30; i <= 30; ++i)
    for (int j = -30; j <= 30; ++j) {
      const float x = 0.004f * static_cast<float>(i), y = 0.004f * static_cast<float>(j);
      const float r2 = 0.15f * 0.15f - x * x - y * y;
      if (r2 <= 0.f) continue;
      const V3 p = centre + V3(x, y, -std::sqrt(r2));
      c.points.push_back(p);
      c.normals.push_back((p - centre).normalized());
      c.colours.emplace_back(static_cast<std::uint8_t>(100 + i), static_cast<std::uint8_t>(100 + j), 40);
    }
  return c;
}

TEST(PfhBadInput, AnEmptyCloudOrAnUnpreparedFrameDescribesNoJoint) {
  const std::vector<reid::Keypoint> kps(3);
  std::vector<float> rows(3 * 250);
  std::vector<std::uint8_t> described(3, 1);
  FrameCloud empty;
  empty.adopt(Cloud{});
  EXPECT_EQ(empty.prepare(), Status::kEmptyCloud);
  reid::Pfh{}.compute(empty, kps, rows.data(), described.data());
  EXPECT_EQ(std::count(described.begin(), described.end(), 0), 3);
  described.assign(3, 1);
  reid::Fpfh{}.compute(empty, kps, rows.data(), described.data());
  EXPECT_EQ(std::count(described.begin(), described.end(), 0), 3);
  FrameCloud unprepared;
  unprepared.adopt(sphere_cap());
  described.assign(3, 1);
  reid::PfhRgb{}.compute(unprepared, kps, rows.data(), described.data());
  EXPECT_EQ(std::count(described.begin(), described.end(), 0), 3) << "compute before prepare(): nothing";
}

TEST(PfhBadInput, NaNJointsAndJointsWithTooFewNeighboursAreNotDescribedTheOthersAre) {
  const Cloud c = sphere_cap();
  const std::vector<V3> pts = {V3::Constant(kNaN), V3(0.f, 0.f, 0.85f), V3(5.f, 5.f, 5.f), V3(0.1f, 0.f, 0.92f)};
  std::vector<std::uint8_t> described;
  for (int which = 0; which < 3; ++which) {
    const auto rows = which == 0   ? ours(reid::Pfh{}, c, pts, described)
                      : which == 1 ? ours(reid::PfhRgb{}, c, pts, described)
                                   : ours(reid::Fpfh{}, c, pts, described);
    EXPECT_EQ(described, (std::vector<std::uint8_t>{0, 1, 0, 1})) << which;
  }
  reid::Pfh few;
  few.setting.min_neighbours = 100000;
  (void)ours(few, c, pts, described);
  EXPECT_EQ(std::count(described.begin(), described.end(), 0), 4) << "min_neighbours not reached";
}

TEST(PfhBadInput, NaNPointsInTheCloudChangeNothing) {
  const Cloud c = sphere_cap();
  Cloud holes;
  for (std::size_t i = 0; i < c.size(); ++i) {
    holes.points.push_back(c.points[i]);
    holes.normals.push_back(c.normals[i]);
    holes.colours.push_back(c.colours[i]);
    if (i % 3 == 0) {  // an organised cloud's invalid pixels
      holes.points.push_back(V3::Constant(kNaN));
      holes.normals.push_back(V3::Constant(kNaN));
      holes.colours.emplace_back(0, 0, 0);
    }
  }
  const std::vector<V3> pts = {V3(0.f, 0.f, 0.85f), V3(0.05f, 0.03f, 0.86f)};
  std::vector<std::uint8_t> d1, d2;
  EXPECT_EQ(ours(reid::Pfh{}, c, pts, d1), ours(reid::Pfh{}, holes, pts, d2));
  EXPECT_EQ(ours(reid::PfhRgb{}, c, pts, d1), ours(reid::PfhRgb{}, holes, pts, d2));
  EXPECT_EQ(ours(reid::Fpfh{}, c, pts, d1), ours(reid::Fpfh{}, holes, pts, d2));
  EXPECT_EQ(d2, (std::vector<std::uint8_t>{1, 1}));
}

TEST(PfhBadInput, PairsWithANaNNormalAreSkippedButCountInTheIncrement) {
  Cloud c = sphere_cap();
  for (auto& n : c.normals) n = V3::Constant(kNaN);
  std::vector<std::uint8_t> described;
  const auto rows = ours(reid::Pfh{}, c, {V3(0.f, 0.f, 0.85f)}, described);
  EXPECT_EQ(described[0], 1);
  EXPECT_EQ(std::count(rows.begin(), rows.end(), 0.f), reid::Pfh::dims) << "no pair binned: a histogram of zeros";
  const auto f = ours(reid::Fpfh{}, c, {V3(0.f, 0.f, 0.85f)}, described);
  EXPECT_EQ(std::count(f.begin(), f.end(), 0.f), reid::Fpfh::dims);
}

TEST(PfhBadInput, ZeroNormalsAndTiesGiveWhatPclGives) {
  Cloud c = sphere_cap();
  for (std::size_t i = 0; i < c.size(); i += 7) c.normals[i] = V3::Zero();
  // A flat patch: every pair's two angles tie (both normals perpendicular to the line).
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      c.points.emplace_back(0.3f + 0.004f * static_cast<float>(i), 0.004f * static_cast<float>(j), 0.9f);
      c.normals.emplace_back(0.f, 0.f, -1.f);
      c.colours.emplace_back(10, 200, 30);
    }
  // Joints off the grid's symmetry (no two neighbours at exactly equal distance: PFHRGB's pairs without
  // a feature take the colour ratios of the pair before them, so PCL's order among equal distances
  // would matter).
  const std::vector<V3> pts = {V3(0.0123f, 0.0071f, 0.86f), V3(0.0417f, 0.0213f, 0.87f), V3(0.3413f, 0.0437f, 0.9f)};
  const reid::pcl::PfhReference ref(c);
  std::vector<std::uint8_t> described;
  Compared k = compare(ours(reid::Pfh{}, c, pts, described), ref.pfh(pts, 0.10f), 1e-5, 1e-6);
  EXPECT_EQ(k.bad, 0) << "PFH max abs " << k.max_abs;
  k = compare(ours(reid::PfhRgb{}, c, pts, described), ref.pfhrgb(pts, 0.10f), 1e-5, 1e-6);
  EXPECT_EQ(k.bad, 0) << "PFHRGB max abs " << k.max_abs;
  k = compare(ours(reid::Fpfh{}, c, pts, described), ref.fpfh(pts, 0.10f), 1e-4, 1e-6);  // as on the real people
  EXPECT_EQ(k.bad, 0) << "FPFH max abs " << k.max_abs;
}

TEST(PfhBadInput, PfhRgbOnACloudWithoutColoursDescribesNoJoint) {
  Cloud c = sphere_cap();
  c.colours.clear();
  std::vector<std::uint8_t> described;
  (void)ours(reid::PfhRgb{}, c, {V3(0.f, 0.f, 0.85f)}, described);
  EXPECT_EQ(described[0], 0);
}

// ---------------------------------------------------------------- inside SpsPipeline

const reid::synth::Generator& demo() {
  static const reid::synth::Generator g([] {
    reid::synth::Setting s;
    s.identities = 2;
    s.frames = 2;
    return s;
  }());
  return g;
}

template <class D>
void describes_a_demo_frame() {
  const auto d = demo().frame(1, reid::synth::SequenceKind::kGallery, 1);
  reid::Frame<reid::KinectV1> f;
  f.colour = d.rgb.view();
  f.depth = reid::DepthView(d.depth);
  f.mask = d.mask.view();
  f.skeleton = &d.skeleton;
  f.camera = d.camera;
  reid::SpsPipeline<reid::SkeletonJoints<reid::KinectV1>, D, reid::Euclidean, reid::AllJoints> p;
  const auto ex = p.extract(f);
  ASSERT_EQ(ex.status, Status::kOk);
  EXPECT_GE(ex.signature.joints(), 8);
  for (int j = 0; j < ex.signature.joints(); ++j)
    for (int k = 0; k < D::dims; ++k) ASSERT_TRUE(std::isfinite(ex.signature.row(j)[k]));
  EXPECT_LT(ex.cloud.normals_computed(), ex.cloud.cloud().size()) << "normals for the joints' neighbourhoods only";
}

TEST(PfhPipeline, PfhDescribesTheJointsOfADemoFrame) { describes_a_demo_frame<reid::Pfh>(); }
TEST(PfhPipeline, PfhRgbDescribesTheJointsOfADemoFrame) { describes_a_demo_frame<reid::PfhRgb>(); }
TEST(PfhPipeline, FpfhDescribesTheJointsOfADemoFrame) { describes_a_demo_frame<reid::Fpfh>(); }

}  // namespace
