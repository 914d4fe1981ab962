// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// SHOT and SHOTRGB at the joints (descriptors3d/shot.hpp, detail/shot_lrf.hpp): the local reference
// frame on hand-made geometry, equality with pcl::SHOTEstimation / SHOTColorEstimation on the five
// real people of pcl-five-people (same cloud, normals and R), the real-data claim of issue 10, bad
// input, and the policies inside SpsPipeline on a demo frame.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iostream>
#include <limits>
#include <numeric>
#include <vector>

#include "reid/core/joint_sets/kinect_v1.hpp"
#include "reid/descriptors3d/frame_cloud.hpp"
#include "reid/descriptors3d/shot.hpp"
#include "reid/pcl/shot_reference.hpp"
#include "reid/pipeline/sps_pipeline.hpp"
#include "reid/synth/people.hpp"
#include "support/five_people.hpp"
#include "test_support.hpp"

namespace {

using reid::Cloud;
using reid::FrameCloud;
using reid::Shot;
using reid::ShotRgb;
using reid::Status;
using V3 = Eigen::Vector3f;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::filesystem::path five_people_pcd() { return reid::test::data_dir() / "pcl-five-people" / "five_people.pcd"; }

/// The five people with a normal at every point (FrameCloud's estimate, the same for both sides).
const std::vector<Cloud>& people_with_normals() {
  static const std::vector<Cloud> people = [] {
    std::vector<Cloud> out;
    if (!std::filesystem::exists(five_people_pcd())) return out;
    for (const Cloud& c : reid::test::five_people_segmented(five_people_pcd())) {
      FrameCloud fc;
      fc.adopt(c);
      if (fc.prepare() != Status::kOk) continue;
      for (std::uint32_t i = 0; i < c.size(); ++i) (void)fc.ensure_normal(i);
      out.push_back(fc.cloud());
    }
    return out;
  }();
  return people;
}

/// `count` places on a person: the cloud point at height quantiles 0.08 .. 0.92 nearest the cloud's
/// vertical axis (x of its centroid), pushed 3 cm away from the sensor (a joint lies inside the body).
std::vector<V3> body_points(const Cloud& c, int count, float along_x = 0.f) {
  std::vector<std::size_t> order(c.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return reid::test::five_people_height(c.points[a]) < reid::test::five_people_height(c.points[b]);
  });
  V3 mean = V3::Zero();
  for (const auto& p : c.points) mean += p;
  mean /= static_cast<float>(c.size());
  std::vector<V3> out;
  for (int k = 0; k < count; ++k) {
    const float q = 0.08f + 0.84f * static_cast<float>(k) / static_cast<float>(std::max(1, count - 1));
    const std::size_t at = static_cast<std::size_t>(q * static_cast<float>(c.size() - 1));
    // Among the 200 points of that height, the one nearest x = mean.x + along_x.
    const std::size_t lo = at >= 100 ? at - 100 : 0, hi = std::min(c.size(), at + 100);
    std::size_t best = order[at];
    for (std::size_t i = lo; i < hi; ++i)
      if (std::abs(c.points[order[i]].x() - mean.x() - along_x) < std::abs(c.points[best].x() - mean.x() - along_x))
        best = order[i];
    out.push_back(c.points[best] + V3(0.f, 0.f, 0.03f));
  }
  return out;
}

std::vector<reid::Keypoint> keypoints_at(const std::vector<V3>& pts) {
  std::vector<reid::Keypoint> kps(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    kps[i].joint = static_cast<int>(i);
    kps[i].point = pts[i];
  }
  return kps;
}

/// Rows of policy D on cloud c at pts (NaN rows where not described).
template <class D>
std::vector<float> ours(const Cloud& c, const std::vector<V3>& pts, const D& d = D{}) {
  FrameCloud fc;
  fc.adopt(c);
  (void)fc.prepare();
  const auto kps = keypoints_at(pts);
  std::vector<float> rows(pts.size() * D::dims, -7.f);
  std::vector<std::uint8_t> described(pts.size(), 2);
  d.compute(fc, kps, rows.data(), described.data());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_LE(described[i], 1) << "every keypoint's flag is written";
    if (!described[i]) std::fill_n(rows.begin() + static_cast<std::ptrdiff_t>(i * D::dims), D::dims, kNaN);
  }
  return rows;
}

bool row_finite(const std::vector<float>& rows, std::size_t i, int dims) {
  for (int d = 0; d < dims; ++d)
    if (!std::isfinite(rows[i * static_cast<std::size_t>(dims) + static_cast<std::size_t>(d)])) return false;
  return true;
}

float row_distance(const std::vector<float>& a, std::size_t i, const std::vector<float>& b, std::size_t j, int dims) {
  double s = 0;
  for (int d = 0; d < dims; ++d) {
    const double x = a[i * static_cast<std::size_t>(dims) + static_cast<std::size_t>(d)] -
                     b[j * static_cast<std::size_t>(dims) + static_cast<std::size_t>(d)];
    s += x * x;
  }
  return static_cast<float>(std::sqrt(s));
}

// ---------------------------------------------------------------------------------------------
// Local reference frame on hand-made geometry.

/// Points z = k (x^2 + y^2) on a 1 cm grid, x in [-xl, xr], y in [-6, 6] cm, centred at `centre`.
std::vector<V3> bowl(float k, int xl, int xr, const V3& centre = V3::Zero()) {
  std::vector<V3> pts;
  for (int i = -xl; i <= xr; ++i)
    for (int j = -6; j <= 6; ++j) {
      const float x = 0.01f * static_cast<float>(i), y = 0.01f * static_cast<float>(j);
      pts.push_back(centre + V3(x, y, k * (x * x + y * y)));
    }
  return pts;
}

bool lrf_of(const std::vector<V3>& pts, const V3& c, double r, Eigen::Matrix3f& rf) {
  std::vector<reid::search::Neighbour> nb;
  reid::search::KdTree(pts).radius(c, static_cast<float>(r), nb);
  std::vector<Eigen::Vector3d> scratch;
  return reid::detail::shot_lrf(pts, c, nb, r, rf, scratch);
}

TEST(ShotLrf, AnElongatedBowlHasXAlongItsLengthZAlongItsAxisAndARightHandedFrame) {
  // Longer in x than in y; more points at +x than -x; opening towards +z.
  const auto pts = bowl(2.f, 8, 12);
  Eigen::Matrix3f rf;
  ASSERT_TRUE(lrf_of(pts, V3::Zero(), 0.2, rf));
  EXPECT_GT(rf(0, 0), 0.95f) << "x: the direction of largest spread, signed towards the majority (+x)";
  EXPECT_GT(rf(2, 2), 0.95f) << "z: the direction of least spread, signed towards the majority (+z: the bowl's rim)";
  EXPECT_NEAR(rf.determinant(), 1.f, 1e-5f);
  EXPECT_TRUE((rf * rf.transpose()).isApprox(Eigen::Matrix3f::Identity(), 1e-5f));
}

TEST(ShotLrf, MirroringTheNeighbourhoodFlipsTheAxesBySign) {
  auto pts = bowl(2.f, 8, 12);
  for (auto& p : pts) p = V3(-p.x(), p.y(), -p.z());  // majority now at -x, rim at -z
  Eigen::Matrix3f rf;
  ASSERT_TRUE(lrf_of(pts, V3::Zero(), 0.2, rf));
  EXPECT_LT(rf(0, 0), -0.95f);
  EXPECT_LT(rf(2, 2), -0.95f);
  EXPECT_NEAR(rf.determinant(), 1.f, 1e-5f) << "y = z x x keeps the frame right-handed";
}

TEST(ShotLrf, ACornerOfTwoPlanesHasZAlongItsBisectorTowardsTheOpenSide) {
  // Two half-planes z = |x| / 2 (a V-shaped groove along y): the spread about the centre is least along
  // the bisector z (a quarter of that along x), largest along the groove, and most points lie at z > 0.
  std::vector<V3> pts;
  for (int i = -6; i <= 6; ++i)
    for (int j = -10; j <= 10; ++j) {
      const float x = 0.01f * static_cast<float>(i), y = 0.01f * static_cast<float>(j);
      pts.emplace_back(x, y, 0.5f * std::abs(x));
    }
  Eigen::Matrix3f rf;
  ASSERT_TRUE(lrf_of(pts, V3::Zero(), 0.15, rf));
  EXPECT_GT(std::abs(rf(0, 1)), 0.95f) << "x along the groove (largest spread)";
  EXPECT_GT(rf(2, 2), 0.95f);
}

TEST(ShotLrf, FewerThanFiveNeighboursOtherThanTheCentreGiveNoFrame) {
  const std::vector<V3> pts{V3::Zero(), V3(0.01f, 0, 0), V3(0, 0.01f, 0), V3(-0.01f, 0, 0), V3(0, -0.01f, 0.001f)};
  Eigen::Matrix3f rf;
  EXPECT_FALSE(lrf_of(pts, V3::Zero(), 0.1, rf)) << "4 neighbours besides the centre itself";
  EXPECT_FALSE(rf.allFinite());
  auto more = pts;
  more.emplace_back(0.01f, 0.01f, 0.f);
  EXPECT_TRUE(lrf_of(more, V3::Zero(), 0.1, rf));
}

TEST(ShotLrf, OnATiedVoteTheFiveNeighboursAroundTheMedianDecideTheSignAsInPcl) {
  // Three neighbours at +x, three at -x: the majority rule ties (3 - 3) for the x axis. Sorted by
  // distance they alternate -, +, -, +, -, + (all distances distinct, so both sides sort alike): the
  // five around the median (ranks 1..5) hold three at +x, so x points to +x; mirrored, to -x.
  std::vector<V3> pts{V3(0.05f, 0.001f, 0.f),       V3(0.04f, -0.002f, 0.001f),     V3(0.03f, 0.003f, -0.001f),
                      V3(-0.045f, 0.002f, 0.0005f), V3(-0.035f, -0.001f, -0.0005f), V3(-0.025f, -0.003f, 0.001f)};
  Eigen::Matrix3f rf;
  ASSERT_TRUE(lrf_of(pts, V3::Zero(), 0.1, rf));
  EXPECT_GT(rf(0, 0), 0.99f);
  Cloud c;
  c.points = pts;
  const auto pcl_rf = reid::pcl::shot_lrf_reference(c, {V3::Zero()}, 0.1f);
  EXPECT_TRUE(rf.isApprox(pcl_rf[0], 1e-5f)) << "ours\n" << rf << "\nPCL\n" << pcl_rf[0];
  for (auto& p : pts) p.x() = -p.x();
  ASSERT_TRUE(lrf_of(pts, V3::Zero(), 0.1, rf));
  EXPECT_LT(rf(0, 0), -0.99f);
  c.points = pts;
  EXPECT_TRUE(rf.isApprox(reid::pcl::shot_lrf_reference(c, {V3::Zero()}, 0.1f)[0], 1e-5f));
}

// ---------------------------------------------------------------------------------------------
// Equality with PCL on the five real people.

/// Compares ours and PCL's rows: both NaN or both finite, and the largest absolute difference.
template <class D>
void expect_equal_to_pcl(bool colour) {
  REID_REQUIRE_DATA(five_people_pcd());
  const auto& people = people_with_normals();
  ASSERT_EQ(people.size(), 5u);
  float worst = 0.f;
  int described = 0;
  for (std::size_t p = 0; p < people.size(); ++p) {
    const auto pts = body_points(people[p], 15);
    const auto mine = ours<D>(people[p], pts);
    const auto ref = colour ? reid::pcl::shot_rgb_reference(people[p], pts, 0.10f)
                            : reid::pcl::shot_reference(people[p], pts, 0.10f);
    ASSERT_EQ(mine.size(), ref.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const bool a = row_finite(mine, i, D::dims), b = row_finite(ref, i, D::dims);
      ASSERT_EQ(a, b) << "person " << p << " point " << i << ": described by one side only";
      if (!a) continue;
      ++described;
      for (int d = 0; d < D::dims; ++d) {
        const std::size_t k = i * D::dims + static_cast<std::size_t>(d);
        worst = std::max(worst, std::abs(mine[k] - ref[k]));
      }
    }
  }
  EXPECT_GE(described, 70) << "nearly every body point is described";
  // Float tolerance 1e-6: both sides sum the same double weights into float bins in the same
  // neighbour order and normalise alike; what may remain is the order of neighbours at equal distance
  // (the kd-trees break ties differently) and float rounding, a few ulps of values below 1. No LRF sign
  // flip occurs on these 75 neighbourhoods (it would show as a difference of order 0.1).
  // Measured: 1.2e-7 (SHOT) and 9e-8 (SHOTRGB), a float ulp of the largest bins.
  EXPECT_LT(worst, 1e-6f) << "largest |ours - PCL| over all rows";
  ::testing::Test::RecordProperty("max_abs_difference", std::to_string(worst));
  std::cout << "[ measured ] " << D::dims << " values: " << described
            << " rows described by both, max |ours - PCL| = " << worst << "\n";
}

TEST(ShotVsPcl, EqualsPclShotOnFivePeopleAtFifteenBodyPoints) { expect_equal_to_pcl<Shot>(false); }
TEST(ShotVsPcl, EqualsPclShotColorOnFivePeopleAtFifteenBodyPoints) { expect_equal_to_pcl<ShotRgb>(true); }

TEST(ShotVsPcl, TheLocalReferenceFrameEqualsPclsOnFivePeopleAtFifteenBodyPoints) {
  REID_REQUIRE_DATA(five_people_pcd());
  const auto& people = people_with_normals();
  ASSERT_EQ(people.size(), 5u);
  float worst = 0.f;
  int frames = 0;
  for (const auto& c : people) {
    const auto pts = body_points(c, 15);
    const auto ref = reid::pcl::shot_lrf_reference(c, pts, 0.10f);
    const reid::search::KdTree tree(c.points);
    std::vector<reid::search::Neighbour> nb;
    std::vector<Eigen::Vector3d> scratch;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      tree.radius(pts[i], 0.10f, nb);
      Eigen::Matrix3f rf;
      const bool ok = reid::detail::shot_lrf(c.points, pts[i], nb, 0.10, rf, scratch);
      ASSERT_EQ(ok, ref[i].allFinite());
      if (!ok) continue;
      ++frames;
      worst = std::max(worst, (rf - ref[i]).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_GE(frames, 70);
  EXPECT_LT(worst, 1e-6f) << "no sign flip (a flip differs by up to 2)";
  std::cout << "[ measured ] LRF: " << frames << " frames, max |ours - PCL| = " << worst << "\n";
}

TEST(ShotVsPcl, AnLrfRadiusOfItsOwnEqualsPclsLrfRadius) {
  REID_REQUIRE_DATA(five_people_pcd());
  const auto& people = people_with_normals();
  ASSERT_FALSE(people.empty());
  const auto pts = body_points(people[0], 8);
  Shot s;
  s.setting.lrf_radius = 0.06f;
  const auto mine = ours(people[0], pts, s);
  const auto ref = reid::pcl::shot_reference(people[0], pts, 0.10f, 0.06f);
  int described = 0;
  for (std::size_t k = 0; k < mine.size(); ++k) {
    if (std::isnan(mine[k]) || std::isnan(ref[k])) {
      EXPECT_EQ(std::isnan(mine[k]), std::isnan(ref[k]));
      continue;
    }
    ++described;
    EXPECT_NEAR(mine[k], ref[k], 1e-5f);
  }
  EXPECT_GT(described, 0);
}

TEST(ShotVsPcl, NaNAndZeroNormalsAreTreatedAsPclTreatsThem) {
  REID_REQUIRE_DATA(five_people_pcd());
  const auto& people = people_with_normals();
  ASSERT_FALSE(people.empty());
  Cloud c = people[1];
  for (std::size_t i = 0; i < c.size(); i += 3) c.normals[i] = V3::Constant(kNaN);  // left out
  for (std::size_t i = 1; i < c.size(); i += 7) c.normals[i] = V3::Zero();          // cosine 0
  const auto pts = body_points(c, 6);
  const auto mine = ours<Shot>(c, pts);
  const auto ref = reid::pcl::shot_reference(c, pts, 0.10f);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ASSERT_TRUE(row_finite(mine, i, Shot::dims));
    ASSERT_TRUE(row_finite(ref, i, Shot::dims));
    for (int d = 0; d < Shot::dims; ++d) {
      const std::size_t k = i * Shot::dims + static_cast<std::size_t>(d);
      EXPECT_NEAR(mine[k], ref[k], 1e-5f);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The real-data claim of issue 10.

template <class D>
void expect_same_place_closer() {
  REID_REQUIRE_DATA(five_people_pcd());
  const auto& people = people_with_normals();
  ASSERT_EQ(people.size(), 5u);
  constexpr int kPlaces = 12;
  std::vector<std::vector<float>> a, b;  // per person: rows at the places, and 3 cm to the side
  for (const auto& c : people) {
    a.push_back(ours<D>(c, body_points(c, kPlaces, 0.f)));
    b.push_back(ours<D>(c, body_points(c, kPlaces, 0.03f)));
  }
  double same = 0, other = 0;
  int n_same = 0, n_other = 0;
  for (std::size_t p = 0; p < people.size(); ++p)
    for (std::size_t i = 0; i < kPlaces; ++i) {
      EXPECT_TRUE(row_finite(a[p], i, D::dims)) << "person " << p << " place " << i;
      if (!row_finite(a[p], i, D::dims)) continue;
      for (std::size_t q = 0; q < people.size(); ++q) {
        if (!row_finite(b[q], i, D::dims)) continue;
        const float d = row_distance(a[p], i, b[q], i, D::dims);
        if (p == q) {
          same += d;
          ++n_same;
        } else {
          other += d;
          ++n_other;
        }
      }
    }
  ASSERT_GT(n_same, 0);
  ASSERT_GT(n_other, 0);
  same /= n_same;
  other /= n_other;
  EXPECT_LT(same, other) << "mean distance, same person and place: " << same << ", other people's: " << other;
  ::testing::Test::RecordProperty("same_person", std::to_string(same));
  ::testing::Test::RecordProperty("other_people", std::to_string(other));
  std::cout << "[ measured ] " << D::dims << " values: mean distance same person/place " << same << ", other people "
            << other << "\n";
}

TEST(ShotRealData, RowsAreFiniteOnTheBodiesAndOnePersonsNearbyPointsAreCloserThanOtherPeoples) {
  expect_same_place_closer<Shot>();
}
TEST(ShotRealData, RgbRowsAreFiniteOnTheBodiesAndOnePersonsNearbyPointsAreCloserThanOtherPeoples) {
  expect_same_place_closer<ShotRgb>();
}

// ---------------------------------------------------------------------------------------------
// Bad input: a documented outcome (the keypoint is not described), never a crash.

/// A 20 x 20 cm patch of a sphere of radius 0.3 m on a 5 mm grid, with colours and normals.
Cloud patch() {
  Cloud c;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) {
      const float x = 0.005f * static_cast<float>(i), y = 0.005f * static_cast<float>(j);
      const float z = 2.f - std::sqrt(0.09f - x * x - y * y);
      c.points.emplace_back(x, y, z);
      c.normals.push_back((V3(x, y, z) - V3(0, 0, 2.f)).normalized());
      c.colours.emplace_back(static_cast<std::uint8_t>(100 + 3 * i), static_cast<std::uint8_t>(120 + 2 * j),
                             std::uint8_t{60});
    }
  return c;
}
const V3 kOnPatch(0.f, 0.f, 1.72f);

TEST(ShotBadInput, AKeypointWithFewerThanFiveNeighboursIsNotDescribed) {
  Cloud c;
  for (int i = 0; i < 4; ++i) c.points.emplace_back(0.01f * static_cast<float>(i), 0.f, 2.f);
  c.points.emplace_back(1.f, 1.f, 2.f);  // far away
  const auto rows = ours<Shot>(c, {V3(0.f, 0.f, 2.f)});
  EXPECT_TRUE(std::isnan(rows[0]));
  Shot strict;
  strict.setting.min_neighbours = 100000;
  EXPECT_TRUE(std::isnan(ours(patch(), {kOnPatch}, strict)[0])) << "min_neighbours raises the bar";
  EXPECT_FALSE(std::isnan(ours<Shot>(patch(), {kOnPatch})[0]));
}

TEST(ShotBadInput, NaNPointsAreNeverNeighboursAndChangeNothing) {
  const Cloud c = patch();
  Cloud holes;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (i % 5 == 0) {
      holes.points.push_back(V3::Constant(kNaN));
      holes.normals.push_back(V3::Constant(kNaN));
      holes.colours.emplace_back(255, 255, 255);
    }
    holes.points.push_back(c.points[i]);
    holes.normals.push_back(c.normals[i]);
    holes.colours.push_back(c.colours[i]);
  }
  EXPECT_EQ(ours<Shot>(holes, {kOnPatch}), ours<Shot>(c, {kOnPatch}));
  EXPECT_EQ(ours<ShotRgb>(holes, {kOnPatch}), ours<ShotRgb>(c, {kOnPatch}));
}

TEST(ShotBadInput, AllNormalsNaNDescribesNothingAndMissingNormalsAreEstimated) {
  Cloud c = patch();
  c.normals.assign(c.size(), V3::Constant(kNaN));
  EXPECT_TRUE(std::isnan(ours<Shot>(c, {kOnPatch})[0])) << "no neighbour has a normal (PCL: 0/0)";
  c.normals.clear();  // none given: FrameCloud estimates them for the neighbourhood only
  FrameCloud fc;
  fc.adopt(c);
  ASSERT_EQ(fc.prepare(), Status::kOk);
  std::vector<float> row(Shot::dims);
  std::uint8_t described = 0;
  Shot{}.compute(fc, keypoints_at({kOnPatch}), row.data(), &described);
  EXPECT_EQ(described, 1);
  EXPECT_GT(fc.normals_computed(), 0u);
  EXPECT_LT(fc.normals_computed(), c.size());
}

TEST(ShotBadInput, ANaNKeypointABadRadiusAndAnUnpreparedOrEmptyCloudDescribeNothing) {
  EXPECT_TRUE(std::isnan(ours<Shot>(patch(), {V3(kNaN, 0.f, 2.f)})[0]));
  Shot zero;
  zero.setting.radius = 0.f;
  EXPECT_TRUE(std::isnan(ours(patch(), {kOnPatch}, zero)[0]));
  Shot nan_r;
  nan_r.setting.radius = kNaN;
  EXPECT_TRUE(std::isnan(ours(patch(), {kOnPatch}, nan_r)[0]));
  EXPECT_TRUE(std::isnan(ours<ShotRgb>(Cloud{}, {kOnPatch})[0]));
  FrameCloud unprepared;  // compute before prepare(): nothing to search
  std::vector<float> row(Shot::dims);
  std::uint8_t described = 1;
  Shot{}.compute(unprepared, keypoints_at({kOnPatch}), row.data(), &described);
  EXPECT_EQ(described, 0);
}

TEST(ShotBadInput, ShotRgbOnACloudWithoutColoursDescribesNothingWhileShotDoes) {
  Cloud c = patch();
  c.colours.clear();
  EXPECT_TRUE(std::isnan(ours<ShotRgb>(c, {kOnPatch})[0]));
  EXPECT_FALSE(std::isnan(ours<Shot>(c, {kOnPatch})[0]));
}

TEST(ShotBadInput, PureWhiteColoursStayInsideTheLabTable) {
  Cloud c = patch();
  for (auto& col : c.colours) col = reid::PointColour(255, 255, 255);
  const auto rows = ours<ShotRgb>(c, {kOnPatch});
  ASSERT_TRUE(row_finite(rows, 0, ShotRgb::dims));
  // Every neighbour has the reference's colour: the whole colour weight is in bin 0 of its volumes.
  float beyond = 0.f;
  for (int v = 0; v < 32; ++v)
    for (int b = 2; b < 30; ++b) beyond += rows[352 + static_cast<std::size_t>(v * 31 + b)];
  EXPECT_EQ(beyond, 0.f);
}

TEST(ShotRows, AreUnitLengthAndShotIsTheShapeHalfOfShotRgbUpToScale) {
  const auto s = ours<Shot>(patch(), {kOnPatch});
  const auto rgb = ours<ShotRgb>(patch(), {kOnPatch});
  double n = 0, nr = 0;
  for (float v : s) n += double(v) * v;
  for (float v : rgb) nr += double(v) * v;
  EXPECT_NEAR(n, 1.0, 1e-5);
  EXPECT_NEAR(nr, 1.0, 1e-5);
  // Same shape histogram, normalised together with the colour part in SHOTRGB: one common ratio.
  float scale = 0.f;
  int checked = 0;
  for (std::size_t d = 0; d < 352; ++d) {
    if (rgb[d] < 1e-3f) continue;
    if (scale == 0.f) scale = s[d] / rgb[d];
    EXPECT_NEAR(s[d] / rgb[d], scale, 1e-3f * scale) << "bin " << d;
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

// ---------------------------------------------------------------------------------------------
// Inside SpsPipeline on a demo frame.

const reid::synth::Generator& demo() {
  static const reid::synth::Generator g([] {
    reid::synth::Setting s;
    s.identities = 2;
    s.frames = 2;
    return s;
  }());
  return g;
}

reid::Frame<reid::KinectV1> view_of(const reid::synth::Frame& d) {
  reid::Frame<reid::KinectV1> f;
  f.colour = d.rgb.view();
  f.depth = reid::DepthView(d.depth);
  f.mask = d.mask.view();
  f.skeleton = &d.skeleton;
  f.camera = d.camera;
  return f;
}

template <class D>
void expect_pipeline_describes_demo_frame() {
  using P = reid::SpsPipeline<reid::SkeletonJoints<reid::KinectV1>, D, reid::Euclidean, reid::AllJoints>;
  const auto d = demo().frame(0, reid::synth::SequenceKind::kGallery, 1);
  P p;
  typename P::Extraction ex;
  ASSERT_EQ(p.extract(view_of(d), ex), Status::kOk);
  EXPECT_GE(ex.signature.joints(), 8);
  for (int j = 0; j < ex.signature.joints(); ++j) {
    const float* row = ex.signature.row(j);
    double n = 0;
    for (int k = 0; k < D::dims; ++k) {
      ASSERT_TRUE(std::isfinite(row[k]));
      n += double(row[k]) * row[k];
    }
    EXPECT_NEAR(n, 1.0, 1e-4);
  }
  EXPECT_LT(ex.cloud.normals_computed(), ex.cloud.cloud().size()) << "normals of the joints' neighbourhoods only";
}

TEST(ShotPipeline, ShotDescribesTheJointsOfADemoFrameWithUnitRows) { expect_pipeline_describes_demo_frame<Shot>(); }
TEST(ShotPipeline, ShotRgbDescribesTheJointsOfADemoFrameWithUnitRows) {
  expect_pipeline_describes_demo_frame<ShotRgb>();
}

static_assert(reid::is_descriptor_v<Shot>, "Shot is a 3D descriptor policy");
static_assert(reid::is_descriptor_v<ShotRgb>, "ShotRgb is a 3D descriptor policy");

}  // namespace
