// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// PCM search, registration, models and matching: the kd-tree against brute force, ICP on known rigid
// motions, the fitness of Eq. 1-2 on hand-made clouds, the voxel grid and MLS properties, the model
// builder on synthetic part-labelled bodies, the gallery's winner and every bad-input case.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <vector>

#include "reid/pcm/fitness.hpp"
#include "reid/pcm/mls.hpp"
#include "reid/pcm/model_builder.hpp"
#include "reid/pcm/pcm_gallery.hpp"
#include "reid/pcm/voxel_grid.hpp"
#include "reid/registration/icp.hpp"
#include "reid/search/kdtree.hpp"
#include "support/splitmix.hpp"
#include "support/synthetic_body.hpp"

using reid::Cloud;
using reid::Status;
using reid::search::KdTree;
using reid::search::Neighbour;

namespace {

std::vector<Eigen::Vector3f> random_points(std::size_t n, std::uint64_t seed, float scale = 1.f) {
  reid::test::SplitMix64 r{seed};
  std::vector<Eigen::Vector3f> p(n);
  for (auto& x : p) x = scale * Eigen::Vector3f(r.uniformf(), r.uniformf(), r.uniformf());
  return p;
}

Eigen::Isometry3f rigid(float rx, float ry, float rz, const Eigen::Vector3f& t) {
  Eigen::Isometry3f m = Eigen::Isometry3f::Identity();
  m.linear() = (Eigen::AngleAxisf(rz, Eigen::Vector3f::UnitZ()) * Eigen::AngleAxisf(ry, Eigen::Vector3f::UnitY()) *
                Eigen::AngleAxisf(rx, Eigen::Vector3f::UnitX()))
                   .toRotationMatrix();
  m.translation() = t;
  return m;
}

std::vector<Eigen::Vector3f> moved(const std::vector<Eigen::Vector3f>& p, const Eigen::Isometry3f& t) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(p.size());
  for (const auto& x : p) out.push_back(t * x);
  return out;
}

float rotation_error(const Eigen::Isometry3f& a, const Eigen::Isometry3f& b) {
  return Eigen::AngleAxisf(a.linear().transpose() * b.linear()).angle();
}

}  // namespace

// ---- kd-tree ---------------------------------------------------------------------------------------

TEST(KdTree, NearestKnnAndRadiusEqualBruteForceOnRandomClouds) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto pts = random_points(seed == 1 ? 1 : 3000 * seed, seed);
    const KdTree tree(pts, KdTree::Setting{seed == 3 ? 1 : 12});
    const auto queries = random_points(200, seed + 100, 1.2f);
    std::vector<Neighbour> got;
    for (const auto& q : queries) {
      std::vector<std::pair<float, std::uint32_t>> all;
      for (std::uint32_t i = 0; i < pts.size(); ++i) all.emplace_back((pts[i] - q).squaredNorm(), i);
      std::sort(all.begin(), all.end());
      // nearest, unbounded and bounded
      const auto n = tree.nearest(q);
      ASSERT_TRUE(n);
      EXPECT_EQ(n->squared_distance, all[0].first);
      const float bound = 0.05f;
      const auto nb = tree.nearest(q, bound);
      EXPECT_EQ(nb.has_value(), all[0].first <= bound * bound);
      // k nearest
      const std::size_t k = std::min<std::size_t>(7, pts.size());
      tree.knn(q, 7, got);
      ASSERT_EQ(got.size(), k);
      for (std::size_t j = 0; j < k; ++j) EXPECT_EQ(got[j].squared_distance, all[j].first);
      // radius
      const float rad = 0.1f;
      tree.radius(q, rad, got);
      std::size_t expect = 0;
      while (expect < all.size() && all[expect].first <= rad * rad) ++expect;
      ASSERT_EQ(got.size(), expect);
      for (std::size_t j = 0; j < expect; ++j) {
        EXPECT_EQ(got[j].squared_distance, all[j].first);
        EXPECT_EQ((pts[got[j].index] - q).squaredNorm(), got[j].squared_distance);
      }
    }
  }
}

TEST(KdTree, NonFinitePointsAreNeverReturnedAndNonFiniteQueriesFindNothing) {
  auto pts = random_points(500, 9);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < pts.size(); i += 5) pts[i] = Eigen::Vector3f(nan, 0, 0);
  pts[1] = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  const KdTree tree(pts);
  EXPECT_EQ(tree.size(), 500u - 100u - 1u);
  std::vector<Neighbour> got;
  for (const auto& q : random_points(50, 10)) {
    const auto n = tree.nearest(q);
    ASSERT_TRUE(n);
    EXPECT_TRUE(pts[n->index].allFinite());
    tree.radius(q, 2.f, got);
    EXPECT_EQ(got.size(), tree.size());
  }
  EXPECT_FALSE(tree.nearest(Eigen::Vector3f(nan, 0, 0)));
  tree.knn(Eigen::Vector3f(nan, 0, 0), 3, got);
  EXPECT_TRUE(got.empty());
  EXPECT_FALSE(tree.nearest(Eigen::Vector3f::Zero(), -1.f));
}

TEST(KdTree, EmptyTreesFindNothingAndEqualPointsFormOneLeaf) {
  const KdTree empty;
  EXPECT_FALSE(empty.nearest(Eigen::Vector3f::Zero()));
  const KdTree all_nan(std::vector<Eigen::Vector3f>(10, Eigen::Vector3f::Constant(std::nanf(""))));
  EXPECT_TRUE(all_nan.empty());
  EXPECT_FALSE(all_nan.nearest(Eigen::Vector3f::Zero()));
  const KdTree same(std::vector<Eigen::Vector3f>(1000, Eigen::Vector3f(1, 2, 3)));
  std::vector<Neighbour> got;
  EXPECT_EQ(same.radius(Eigen::Vector3f(1, 2, 3), 0.f, got), 1000u);
  same.knn(Eigen::Vector3f::Zero(), 5, got);
  EXPECT_EQ(got.size(), 5u);
}

// ---- ICP -------------------------------------------------------------------------------------------

TEST(Icp, RecoversKnownRigidTransformsOfASyntheticPerson) {
  const Cloud body = reid::test::synthetic_body({}, 40000, 1);
  const reid::registration::IcpTarget target(body.points);
  const Cloud scan = reid::test::synthetic_body({}, 3000, 2, true);  // another sampling, front only
  for (const auto& truth : {rigid(0.05f, 0.1f, -0.04f, {0.02f, -0.03f, 0.01f}), rigid(0, -0.15f, 0, {0, 0, 0.03f}),
                            rigid(0.02f, 0, 0.08f, {-0.03f, 0.02f, 0})}) {
    // scan = truth^-1 applied to the body's surface: ICP must find T_target_source = truth.
    const auto source = moved(scan.points, truth.inverse());
    reid::registration::IcpSetting s;
    s.max_correspondence_distance = 0.1f;
    s.max_iterations = 100;
    const auto r = reid::registration::icp(source, target, Eigen::Isometry3f::Identity(), s);
    EXPECT_TRUE(r.converged) << r.iterations;
    EXPECT_EQ(r.status, Status::kOk);
    // Point-to-point ICP on a front view creeps along the limbs: within 3 mrad and 5 mm (measured
    // 0.4-2.9 mrad, 0.4-4.9 mm) of 3-4 cm shifts and 0.1-0.15 rad turns.
    EXPECT_LT(rotation_error(r.transform, truth), 0.004f);
    EXPECT_LT((r.transform.translation() - truth.translation()).norm(), 0.006f);
    EXPECT_LT(r.fitness, 2e-5f);  // mean squared pair distance: sampling only
    EXPECT_LT(r.fitness, r.initial_fitness);
    EXPECT_GT(r.correspondences, source.size() * 9 / 10);
  }
}

TEST(Icp, SaysItDidNotConvergeWhenItRunsOutOfIterations) {
  const Cloud body = reid::test::synthetic_body({}, 5000, 3);
  const reid::registration::IcpTarget target(body.points);
  const auto source = moved(body.points, rigid(0, 0.3f, 0, {0.04f, 0, 0}));
  reid::registration::IcpSetting s;
  s.max_iterations = 2;
  s.max_correspondence_distance = 0.2f;
  const auto r = reid::registration::icp(source, target, Eigen::Isometry3f::Identity(), s);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.status, Status::kNotConverged);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_TRUE(r.transform.matrix().allFinite());
}

TEST(Icp, ASourceFarFromTheTargetGivesTooFewPointsAndTheInitialTransform) {
  const Cloud body = reid::test::synthetic_body({}, 2000, 4);
  const reid::registration::IcpTarget target(body.points);
  const auto source = moved(body.points, rigid(0, 0, 0, {3.f, 0, 0}));
  const auto r = reid::registration::icp(source, target);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.status, Status::kTooFewPoints);
  EXPECT_EQ(r.correspondences, 0u);
  EXPECT_TRUE(r.transform.isApprox(Eigen::Isometry3f::Identity()));
}

TEST(Icp, EmptyCloudsNanPointsAndANonFiniteStartSaySo) {
  const Cloud body = reid::test::synthetic_body({}, 2000, 5);
  const reid::registration::IcpTarget target(body.points);
  EXPECT_EQ(reid::registration::icp({}, target).status, Status::kEmptyCloud);
  EXPECT_EQ(reid::registration::icp(body.points, reid::registration::IcpTarget()).status, Status::kEmptyCloud);
  auto with_nan = body.points;
  for (std::size_t i = 0; i < with_nan.size(); i += 3) with_nan[i] = Eigen::Vector3f::Constant(std::nanf(""));
  const auto r = reid::registration::icp(with_nan, target);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(r.transform.isApprox(Eigen::Isometry3f::Identity(), 1e-3f));
  Eigen::Isometry3f bad = Eigen::Isometry3f::Identity();
  bad.translation().x() = std::nanf("");
  EXPECT_EQ(reid::registration::icp(body.points, target, bad).status, Status::kNotConverged);
  // Collinear pairs (a line) still give a finite transform or a status, never NaN.
  std::vector<Eigen::Vector3f> line;
  for (int i = 0; i < 50; ++i) line.emplace_back(0.01f * static_cast<float>(i), 0, 0);
  const reid::registration::IcpTarget lt(line);
  const auto lr = reid::registration::icp(line, lt);
  EXPECT_TRUE(lr.transform.matrix().allFinite());
}

// ---- fitness (Eq. 1-2) -----------------------------------------------------------------------------

TEST(Fitness, HandMadeCloudsGiveTheMeanNearestDistanceOfEq1AndItIsAsymmetric) {
  // Model P1: two points; test P2: three points at known distances.
  const std::vector<Eigen::Vector3f> model{{0, 0, 0}, {1, 0, 0}};
  const std::vector<Eigen::Vector3f> test{{0, 0.3f, 0}, {1, 0, 0.4f}, {0.5f, 0, 0}};
  const KdTree tm(model), tt(test);
  const auto f21 = reid::pcm::fitness(test, tm);
  EXPECT_EQ(f21.status, Status::kOk);
  EXPECT_EQ(f21.points, 3u);
  EXPECT_NEAR(f21.value, (0.3f + 0.4f + 0.5f) / 3.f, 1e-6f);  // distances, not squared
  const auto f12 = reid::pcm::fitness(model, tt);
  EXPECT_NEAR(f12.value, (0.3f + 0.4f) / 2.f, 1e-6f);
  // Contained: 0. Moved by T_model_test.
  EXPECT_EQ(reid::pcm::fitness({model[1]}, tm).value, 0.f);
  Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
  t.translation() = Eigen::Vector3f(0, 0, -0.4f);
  EXPECT_NEAR(reid::pcm::fitness({test[1]}, tm, t).value, 0.f, 1e-6f);
  // NaN test points do not count in N; an empty test cloud or model says so.
  EXPECT_NEAR(reid::pcm::fitness({test[0], Eigen::Vector3f::Constant(std::nanf(""))}, tm).value, 0.3f, 1e-6f);
  EXPECT_EQ(reid::pcm::fitness({}, tm).status, Status::kEmptyCloud);
  EXPECT_EQ(reid::pcm::fitness(test, KdTree()).status, Status::kEmptyCloud);
}

TEST(Fitness, AbandonmentStopsOnlyAboveTheBoundAndReportsALowerBound) {
  const Cloud a = reid::test::synthetic_body({}, 4000, 6);
  const KdTree model(a.points);
  const auto test = moved(reid::test::synthetic_body({}, 2000, 7).points, rigid(0, 0, 0, {0.05f, 0, 0}));
  const auto full = reid::pcm::fitness(test, model);
  ASSERT_FALSE(full.abandoned);
  const auto above = reid::pcm::fitness(test, model, Eigen::Isometry3f::Identity(), full.value * 1.001f);
  EXPECT_FALSE(above.abandoned);
  EXPECT_FLOAT_EQ(above.value, full.value);
  const auto below = reid::pcm::fitness(test, model, Eigen::Isometry3f::Identity(), full.value * 0.5f);
  EXPECT_TRUE(below.abandoned);
  EXPECT_GT(below.value, full.value * 0.5f);
  EXPECT_LE(below.value, full.value * 1.0001f);
}

// ---- voxel grid ------------------------------------------------------------------------------------

TEST(VoxelGrid, OnePointPerOccupiedVoxelAtTheCentroidWithChannelsCarried) {
  Cloud c;
  // Voxel (0,0,0) of leaf 1: three points, labels 2, 2, 5, colours averaged; voxel (2,0,0): one.
  c.points = {{0.1f, 0.1f, 0.1f}, {0.3f, 0.5f, 0.9f}, {0.8f, 0.3f, 0.2f}, {2.5f, 0.5f, 0.5f}};
  c.colours = {{0, 0, 0}, {30, 60, 90}, {90, 60, 30}, {1, 2, 3}};
  c.labels = {2, 5, 2, 7};
  c.normals = {{1, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  Cloud out;
  ASSERT_EQ(reid::pcm::voxel_grid(c, 1.f, out), Status::kOk);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out.points[0].isApprox(Eigen::Vector3f(0.4f, 0.3f, 0.4f)));
  EXPECT_TRUE(out.points[1].isApprox(c.points[3]));
  EXPECT_EQ(out.colours[0], reid::PointColour(40, 40, 40));
  EXPECT_EQ(out.labels[0], 2);
  EXPECT_EQ(out.labels[1], 7);
  EXPECT_NEAR(out.normals[0].norm(), 1.f, 1e-6f);
  EXPECT_TRUE(out.consistent());
}

TEST(VoxelGrid, OutputHasNoTwoPointsInOneVoxelAndEvensTheDensity) {
  const Cloud body = reid::test::synthetic_body({}, 30000, 8);
  Cloud out;
  const float leaf = 0.02f;
  ASSERT_EQ(reid::pcm::voxel_grid(body, leaf, out), Status::kOk);
  EXPECT_LT(out.size(), body.size());
  std::map<std::array<long, 3>, int> seen;
  for (const auto& p : body.points)
    ++seen[{std::lround(std::floor(p.x() / leaf)), std::lround(std::floor(p.y() / leaf)),
            std::lround(std::floor(p.z() / leaf))}];
  EXPECT_EQ(out.size(), seen.size());  // one output point per occupied voxel
  Cloud again;
  ASSERT_EQ(reid::pcm::voxel_grid(out, leaf, again), Status::kOk);
  EXPECT_GE(again.size(), out.size() * 95 / 100);  // centroids stay (almost always) in their voxel
}

TEST(VoxelGrid, BadInputGivesAStatusAndAnEmptyOutput) {
  Cloud c;
  Cloud out;
  EXPECT_EQ(reid::pcm::voxel_grid(c, 0.01f, out), Status::kEmptyCloud);
  c.points = {{0, 0, 0}, {1, 1, 1}};
  c.labels = {1};
  EXPECT_EQ(reid::pcm::voxel_grid(c, 0.01f, out), Status::kCloudInconsistent);
  EXPECT_TRUE(out.empty());
  c.labels.clear();
  EXPECT_EQ(reid::pcm::voxel_grid(c, 0.f, out), Status::kTooFewPoints);
  EXPECT_EQ(reid::pcm::voxel_grid(c, std::nanf(""), out), Status::kTooFewPoints);
  c.points = {{0, 0, 0}, {1e30f, 0, 0}};
  EXPECT_EQ(reid::pcm::voxel_grid(c, 1e-9f, out), Status::kTooFewPoints);  // index would overflow
  c.points = {Eigen::Vector3f::Constant(std::nanf("")), {0.5f, 0.5f, 0.5f}};
  ASSERT_EQ(reid::pcm::voxel_grid(c, 0.1f, out), Status::kOk);
  EXPECT_EQ(out.size(), 1u);
}

// ---- MLS -------------------------------------------------------------------------------------------

TEST(Mls, NoisyPlaneIsFlattenedAndASphereKeepsItsRadius) {
  reid::test::SplitMix64 r{11};
  Cloud plane;
  for (int i = 0; i < 4000; ++i) plane.points.emplace_back(r.uniformf(), r.uniformf(), 0.003f * r.normal());
  Cloud out;
  ASSERT_EQ(reid::pcm::mls(plane, out, {0.05f, true}), Status::kOk);
  ASSERT_EQ(out.size(), plane.size());
  double before = 0, after = 0, nz = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    before += std::abs(plane.points[i].z());
    after += std::abs(out.points[i].z());
    nz += std::abs(out.normals[i].z());
  }
  EXPECT_LT(after, 0.4 * before);
  EXPECT_GT(nz / static_cast<double>(out.size()), 0.98);  // the fitted quadratics' normals, mostly vertical
  Cloud sphere;
  for (int i = 0; i < 5000; ++i) {
    Eigen::Vector3f d(r.normal(), r.normal(), r.normal());
    sphere.points.push_back(0.3f * d.normalized());
  }
  ASSERT_EQ(reid::pcm::mls(sphere, out, {0.05f, false}), Status::kOk);
  for (const auto& p : out.points) EXPECT_NEAR(p.norm(), 0.3f, 0.002f);
  EXPECT_TRUE(out.normals.empty());
}

TEST(Mls, IsolatedPointsStayAndBadInputGivesAStatus) {
  Cloud c;
  c.points = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f::Constant(std::nanf(""))};
  c.labels = {3, 4, 5};
  Cloud out;
  ASSERT_EQ(reid::pcm::mls(c, out, {0.1f, true}), Status::kOk);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out.points[1], c.points[1]);
  EXPECT_EQ(out.labels[1], 4);
  EXPECT_FALSE(out.normals[0].allFinite());  // unknown with fewer than 3 neighbours
  EXPECT_EQ(reid::pcm::mls(Cloud{}, out), Status::kEmptyCloud);
  EXPECT_EQ(reid::pcm::mls(c, out, {-1.f, true}), Status::kTooFewPoints);
  c.labels.pop_back();
  EXPECT_EQ(reid::pcm::mls(c, out), Status::kCloudInconsistent);
}

// ---- model builder ---------------------------------------------------------------------------------

namespace {

/// Builds a model from a full first frame and four front views whose left arm and right leg are off
/// by a few degrees and centimetres (a noisy skeleton's warping), with the given setting.
Cloud model_with_part_errors(const reid::pcm::ModelBuilder::Setting& s, int* registered_parts) {
  const reid::test::BodyShape shape;
  reid::pcm::ModelBuilder builder(s);
  EXPECT_EQ(builder.add(reid::test::synthetic_body(shape, 20000, 20)), Status::kOk);
  *registered_parts = 0;
  for (int f = 0; f < 4; ++f) {
    std::array<Eigen::Isometry3f, reid::test::kParts> motion;
    motion.fill(Eigen::Isometry3f::Identity());
    const float sg = f % 2 ? 1.f : -1.f;
    motion[reid::test::kLeftArm] = rigid(0.04f * sg, 0, 0.05f, {0.015f, 0, 0.01f * sg});
    motion[reid::test::kRightLeg] = rigid(0.05f, 0, -0.03f * sg, {0, 0.01f, 0.015f});
    const Cloud frame = reid::test::synthetic_body(shape, 20000, 21 + static_cast<std::uint64_t>(f), true, &motion);
    EXPECT_EQ(builder.add(frame), Status::kOk);
    EXPECT_EQ(builder.registrations().size(), static_cast<std::size_t>(reid::test::kParts));
    for (const auto& reg : builder.registrations()) *registered_parts += reg.registered ? 1 : 0;
  }
  EXPECT_EQ(builder.frames(), 5u);
  Cloud model;
  EXPECT_EQ(builder.finish(model), Status::kOk);
  return model;
}

/// Eq. 1 of the model's points of part `label` against the true surface (densely sampled).
float part_error(const Cloud& model, std::uint8_t label, const KdTree& truth) {
  std::vector<Eigen::Vector3f> pts;
  for (std::size_t i = 0; i < model.size(); ++i)
    if (model.labels[i] == label) pts.push_back(model.points[i]);
  return reid::pcm::fitness(pts, truth).value;
}

}  // namespace

TEST(ModelBuilder, PartsMovedByWarpingErrorsAreRegisteredBackOntoTheModel) {
  const KdTree truth(reid::test::synthetic_body({}, 300000, 30).points);
  int registered = 0;
  const Cloud model = model_with_part_errors({}, &registered);
  EXPECT_GE(registered, 4 * 5);  // (almost) every part of every frame
  // Without part registration (no pair within 10 um) the same frames blur the arm and the leg.
  reid::pcm::ModelBuilder::Setting off;
  off.icp.max_correspondence_distance = 1e-5f;
  int none = 0;
  const Cloud blurred = model_with_part_errors(off, &none);
  EXPECT_EQ(none, 0);
  for (std::uint8_t part : {std::uint8_t{reid::test::kLeftArm}, std::uint8_t{reid::test::kRightLeg}}) {
    EXPECT_LT(part_error(model, part, truth), 0.003f);    // measured 1.7 and 1.3 mm
    EXPECT_GT(part_error(blurred, part, truth), 0.005f);  // measured 10.5 and 6.3 mm
  }
  EXPECT_LT(part_error(model, reid::test::kTorso, truth), 0.003f);
}

TEST(ModelBuilder, AModelFromOneFrameWorksAndNothingAddedIsNoModel) {
  reid::pcm::ModelBuilder builder;
  Cloud model;
  EXPECT_EQ(builder.finish(model), Status::kNoModel);
  ASSERT_EQ(builder.add(reid::test::synthetic_body({}, 5000, 40, true)), Status::kOk);
  ASSERT_EQ(builder.finish(model), Status::kOk);
  EXPECT_GT(model.size(), 1000u);
  EXPECT_TRUE(model.consistent());
  EXPECT_TRUE(model.has_labels());
  builder.reset();
  EXPECT_EQ(builder.finish(model), Status::kNoModel);
  EXPECT_EQ(builder.frames(), 0u);
}

TEST(ModelBuilder, SkeletonFreePathRegistersWholeFramesThatTurnSlowly) {
  reid::pcm::ModelBuilder::Setting s;
  s.per_part = false;
  reid::pcm::ModelBuilder builder(s);
  const Cloud full = reid::test::synthetic_body({}, 40000, 50);
  // A person turning 8 degrees a frame about the vertical axis, seen from the front (camera at +z):
  // frame k is the body turned by k steps, then the front half kept; the model is in frame 0's axes.
  Eigen::Isometry3f truth = Eigen::Isometry3f::Identity();
  for (int k = 0; k < 6; ++k) {
    const Eigen::Isometry3f turn = rigid(0, 0.14f * static_cast<float>(k), 0, Eigen::Vector3f::Zero());
    Cloud frame;
    for (std::size_t i = 0; i < full.size(); ++i) {
      const Eigen::Vector3f p = turn * full.points[i], n = turn.linear() * full.normals[i];
      if (n.z() >= 0.f) frame.points.push_back(p);
    }
    ASSERT_EQ(builder.add(frame), Status::kOk) << k;
    truth = turn.inverse();  // T_model_frame
    if (k > 0) {
      EXPECT_LT(rotation_error(builder.last_transform(), truth), 0.02f) << k;
    }
  }
  Cloud model;
  ASSERT_EQ(builder.finish(model), Status::kOk);
  const KdTree tt(full.points);
  EXPECT_LT(reid::pcm::fitness(model.points, tt).value, 0.006f);
}

TEST(ModelBuilder, BadFramesAreRefusedWithAStatusAndLeaveTheModelUnchanged) {
  reid::pcm::ModelBuilder builder;
  Cloud bad;
  EXPECT_EQ(builder.add(bad), Status::kEmptyCloud);
  bad.points = std::vector<Eigen::Vector3f>(100, Eigen::Vector3f::Constant(std::nanf("")));
  EXPECT_EQ(builder.add(bad), Status::kEmptyCloud);
  bad.points = {{0, 0, 0}, {0.5f, 0, 0}};
  EXPECT_EQ(builder.add(bad), Status::kTooFewPoints);
  bad.labels = {1};
  EXPECT_EQ(builder.add(bad), Status::kCloudInconsistent);
  EXPECT_EQ(builder.frames(), 0u);
  // Skeleton-free: a frame 3 m away does not register and is not added.
  reid::pcm::ModelBuilder::Setting s;
  s.per_part = false;
  reid::pcm::ModelBuilder free_builder(s);
  const Cloud body = reid::test::synthetic_body({}, 5000, 60);
  ASSERT_EQ(free_builder.add(body), Status::kOk);
  const std::size_t before = free_builder.model().size();
  Cloud far = body;
  for (auto& p : far.points) p.x() += 3.f;
  far.labels.clear();
  EXPECT_EQ(free_builder.add(far), Status::kNotConverged);
  EXPECT_EQ(free_builder.model().size(), before);
  EXPECT_EQ(free_builder.frames(), 1u);
  ASSERT_EQ(free_builder.registrations().size(), 1u);
  EXPECT_EQ(free_builder.registrations()[0].icp.status, Status::kTooFewPoints);
}

// ---- gallery ---------------------------------------------------------------------------------------

namespace {

/// A gallery of `n` synthetic identities (full 360-degree models) and their shapes.
reid::pcm::PcmGallery make_gallery(int n, reid::pcm::PcmGallery::Setting s = {}) {
  reid::pcm::PcmGallery g(s);
  for (int i = 0; i < n; ++i) {
    const Cloud m = reid::test::synthetic_body(reid::test::random_shape(static_cast<std::uint64_t>(i)), 20000,
                                               1000 + static_cast<std::uint64_t>(i));
    Cloud v;
    EXPECT_EQ(reid::pcm::voxel_grid(m, 0.01f, v), Status::kOk);
    EXPECT_EQ(g.enrol(100 + i, v), Status::kOk);
  }
  return g;
}

/// A front view of identity `i`, slightly off the standard pose (warping noise) and noisy.
Cloud probe_of(int i, std::uint64_t seed) {
  Cloud p = reid::test::synthetic_body(reid::test::random_shape(static_cast<std::uint64_t>(i)), 12000, seed, true,
                                       nullptr, 0.003f);
  const Eigen::Isometry3f off = rigid(0.02f, -0.04f, 0.01f, {0.01f, -0.015f, 0.01f});
  for (auto& x : p.points) x = off * x;
  return p;
}

}  // namespace

TEST(PcmGallery, PicksTheRightIdentityForEveryProbeAndScoresAreEq1) {
  const auto g = make_gallery(8);
  reid::IdentityScores out;
  std::vector<reid::pcm::ModelMatch> details;
  for (int i = 0; i < 8; ++i) {
    g.match(probe_of(i, 500 + static_cast<std::uint64_t>(i)), Eigen::Isometry3f::Identity(), out, &details);
    EXPECT_EQ(out.status, Status::kOk);
    ASSERT_EQ(out.size(), 8u);
    ASSERT_TRUE(out.best());
    EXPECT_EQ(*out.best(), 100 + i);
    ASSERT_EQ(details.size(), 8u);
    EXPECT_LT(details[static_cast<std::size_t>(i)].fitness.value, 0.008f);  // 3 mm noise, 4 cm voxels
    for (std::size_t j = 0; j < 8; ++j) EXPECT_EQ(out.scores[j], details[j].fitness.value);
  }
}

TEST(PcmGallery, EarlyAbandonmentKeepsTheSameWinnerAndOnlyRaisesLosersScores) {
  auto s = reid::pcm::PcmGallery::Setting{};
  const auto full = make_gallery(8, s);
  s.early_abandonment = true;
  const auto fast = make_gallery(8, s);
  reid::IdentityScores a, b;
  std::vector<reid::pcm::ModelMatch> da, db;
  int abandoned = 0;
  for (int i = 0; i < 8; ++i)
    for (std::uint64_t seed : {700u, 701u}) {
      const Cloud p = probe_of(i, seed + 10 * static_cast<std::uint64_t>(i));
      full.match(p, Eigen::Isometry3f::Identity(), a, &da);
      fast.match(p, Eigen::Isometry3f::Identity(), b, &db);
      ASSERT_TRUE(a.best() && b.best());
      EXPECT_EQ(*a.best(), *b.best());
      const float best = *a.score_of(*a.best());
      for (std::size_t j = 0; j < 8; ++j) {
        if (db[j].fitness.abandoned) {
          ++abandoned;
          EXPECT_GT(b.scores[j], best);
          EXPECT_LE(b.scores[j], a.scores[j] * 1.0001f);
        } else {
          EXPECT_EQ(b.scores[j], a.scores[j]);
        }
      }
    }
  EXPECT_GT(abandoned, 0);
}

TEST(PcmGallery, AProbeFarFromEveryModelSaysNotConverged) {
  const auto g = make_gallery(3);
  Cloud p = probe_of(0, 800);
  for (auto& x : p.points) x.z() += 2.f;
  reid::IdentityScores out;
  std::vector<reid::pcm::ModelMatch> details;
  g.match(p, Eigen::Isometry3f::Identity(), out, &details);
  EXPECT_EQ(out.status, Status::kNotConverged);
  for (const auto& d : details) {
    EXPECT_FALSE(d.icp.converged);
    EXPECT_GT(d.fitness.value, 1.f);
  }
}

TEST(PcmGallery, BadProbesAndAnEmptyGalleryGiveAStatusAndInfiniteScores) {
  reid::pcm::PcmGallery empty;
  reid::IdentityScores out;
  empty.match(probe_of(0, 900), out);
  EXPECT_EQ(out.status, Status::kEmptyGallery);
  const auto g = make_gallery(2);
  const auto all_inf = [&] {
    return out.size() == 2 && std::isinf(out.scores[0]) && std::isinf(out.scores[1]) && !out.best();
  };
  g.match(Cloud{}, out);
  EXPECT_EQ(out.status, Status::kEmptyCloud);
  EXPECT_TRUE(all_inf());
  Cloud tiny;
  tiny.points = {{0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}};
  g.match(tiny, out);
  EXPECT_EQ(out.status, Status::kTooFewPoints);
  EXPECT_TRUE(all_inf());
  Cloud bad = probe_of(0, 901);
  bad.colours.resize(3);
  g.match(bad, out);
  EXPECT_EQ(out.status, Status::kCloudInconsistent);
  EXPECT_TRUE(all_inf());
  // NaN points in a probe are ignored: the winner is unchanged.
  Cloud nan_probe = probe_of(1, 902);
  for (std::size_t i = 0; i < nan_probe.size(); i += 4) nan_probe.points[i] = Eigen::Vector3f::Constant(std::nanf(""));
  g.match(nan_probe, out);
  EXPECT_EQ(out.status, Status::kOk);
  ASSERT_TRUE(out.best());
  EXPECT_EQ(*out.best(), 101);
}

TEST(PcmGallery, EnrolRefusesBadModelsAndReplacesAnExistingIdentity) {
  reid::pcm::PcmGallery g;
  Cloud m;
  EXPECT_EQ(g.enrol(1, m), Status::kEmptyCloud);
  m.points = {{0, 0, 0}};
  EXPECT_EQ(g.enrol(1, m), Status::kTooFewPoints);
  m.points = reid::test::synthetic_body({}, 2000, 3).points;
  m.labels = {1, 2};
  EXPECT_EQ(g.enrol(1, m), Status::kCloudInconsistent);
  EXPECT_EQ(g.size(), 0u);
  m.labels.clear();
  EXPECT_EQ(g.enrol(1, m), Status::kOk);
  EXPECT_EQ(g.enrol(1, m), Status::kOk);
  EXPECT_EQ(g.size(), 1u);
  EXPECT_TRUE(g.remove(1));
  EXPECT_FALSE(g.remove(1));
}
