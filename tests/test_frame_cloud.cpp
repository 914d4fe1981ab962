// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// The RGB-D seam of the 3D descriptors: FrameCloud (the per-frame cloud, kd-tree and lazily
// estimated normals) and SpsPipeline's 3D path (a descriptor with compute(FrameCloud&, ...)).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "reid/core/joint_sets/kinect_v1.hpp"
#include "reid/descriptors/sift.hpp"
#include "reid/descriptors3d/colour_histogram.hpp"
#include "reid/descriptors3d/frame_cloud.hpp"
#include "reid/pipeline/sps_pipeline.hpp"
#include "reid/synth/people.hpp"

namespace {

using reid::Cloud;
using reid::FrameCloud;
using reid::KinectV1;
using reid::Status;
using V3 = Eigen::Vector3f;

const reid::synth::Generator& demo() {
  static const reid::synth::Generator g([] {
    reid::synth::Setting s;
    s.identities = 2;
    s.frames = 4;
    return s;
  }());
  return g;
}

reid::Frame<KinectV1> view_of(const reid::synth::Frame& d) {
  reid::Frame<KinectV1> f;
  f.colour = d.rgb.view();
  f.depth = reid::DepthView(d.depth);
  f.mask = d.mask.view();
  f.skeleton = &d.skeleton;
  f.camera = d.camera;
  return f;
}

/// A plane z = 2 - 0.5 x of points on a 1 cm grid (normal (0.5, 0, 1)/|.| away from the sensor).
Cloud tilted_plane() {
  Cloud c;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) {
      const float x = 0.01f * static_cast<float>(i), y = 0.01f * static_cast<float>(j);
      c.points.emplace_back(x, y, 2.f - 0.5f * x);
    }
  return c;
}

// A toy 3D descriptor: the number of cloud points within R of the joint, and the mean normal's z
// there (enough to see what the pipeline hands over and that normals are asked for lazily).
struct CountNear {
  using value_type = float;
  static constexpr int dims = 2;
  float radius = 0.10f;
  void compute(FrameCloud& frame, const std::vector<reid::Keypoint>& kps, float* rows, std::uint8_t* described) const {
    std::vector<reid::search::Neighbour> nb;
    for (std::size_t i = 0; i < kps.size(); ++i) {
      described[i] = 0;
      if (!kps[i].point.allFinite()) continue;
      if (frame.tree().radius(kps[i].point, radius, nb) < 5) continue;
      frame.ensure_normals(nb);
      float nz = 0.f;
      int n = 0;
      for (const auto& x : nb) {
        const V3& nr = frame.cloud().normals[x.index];
        if (nr.allFinite()) {
          nz += nr.z();
          ++n;
        }
      }
      rows[i * 2] = static_cast<float>(nb.size());
      rows[i * 2 + 1] = n > 0 ? nz / static_cast<float>(n) : 0.f;
      described[i] = 1;
    }
  }
};
static_assert(reid::is_descriptor_v<CountNear>, "a compute(FrameCloud&, ...) policy is a descriptor");

using Pipeline3D = reid::SpsPipeline<reid::SkeletonJoints<KinectV1>, CountNear, reid::Euclidean, reid::AllJoints>;

TEST(FrameCloud, NormalsOfAPlanePointTowardsTheSensorAndAreEstimatedOnlyWhereAsked) {
  FrameCloud fc;
  fc.adopt(tilted_plane());
  ASSERT_EQ(fc.prepare(), Status::kOk);
  EXPECT_EQ(fc.normals_computed(), 0u);
  const V3 expect = V3(0.5f, 0.f, 1.f).normalized();
  const V3& n = fc.ensure_normal(840);  // the grid's centre
  EXPECT_NEAR(std::abs(n.dot(expect)), 1.f, 1e-4f);
  EXPECT_LT(n.dot(fc.cloud().points[840]), 0.f) << "oriented towards the sensor at the origin";
  EXPECT_EQ(fc.normals_computed(), 1u);
  (void)fc.ensure_normal(840);
  EXPECT_EQ(fc.normals_computed(), 1u) << "a normal is estimated once per frame";
  EXPECT_FALSE(fc.cloud().normals[0].allFinite()) << "normals nobody asked for stay unestimated (NaN)";
}

TEST(FrameCloud, AnIsolatedPointHasNoNormalAndOutOfRangeIndicesAreNaN) {
  Cloud c = tilted_plane();
  c.points.emplace_back(5.f, 5.f, 5.f);
  FrameCloud fc;
  fc.adopt(c);
  ASSERT_EQ(fc.prepare(), Status::kOk);
  EXPECT_FALSE(fc.ensure_normal(static_cast<std::uint32_t>(c.size() - 1)).allFinite());
  EXPECT_FALSE(fc.ensure_normal(1u << 30).allFinite());
}

TEST(FrameCloud, GivenNormalsAreUsedAsTheyAre) {
  Cloud c = tilted_plane();
  c.normals.assign(c.size(), V3(0.f, 1.f, 0.f));
  FrameCloud fc;
  fc.adopt(c);
  ASSERT_EQ(fc.prepare(), Status::kOk);
  EXPECT_EQ(fc.ensure_normal(10), V3(0.f, 1.f, 0.f));
  EXPECT_EQ(fc.normals_computed(), 0u);
}

TEST(FrameCloud, BadCloudsGiveTheirStatus) {
  FrameCloud fc;
  fc.adopt(Cloud{});
  EXPECT_EQ(fc.prepare(), Status::kEmptyCloud);
  Cloud c = tilted_plane();
  c.colours.resize(3);
  fc.adopt(c);
  EXPECT_EQ(fc.prepare(), Status::kCloudInconsistent);
  Cloud nan;
  nan.points.assign(10, V3::Constant(std::numeric_limits<float>::quiet_NaN()));
  fc.adopt(nan);
  EXPECT_EQ(fc.prepare(), Status::kEmptyCloud) << "a cloud of NaN points has no point to search";
  reid::Frame<KinectV1> no_depth;
  fc.bind(no_depth);
  EXPECT_EQ(fc.prepare(), Status::kNoDepth);
}

TEST(FrameCloud, BindsADemoFrameToItsMaskedPersonWithColours) {
  const auto d = demo().frame(0, reid::synth::SequenceKind::kGallery, 1);
  FrameCloud fc;
  fc.bind(view_of(d));
  ASSERT_EQ(fc.prepare(), Status::kOk);
  std::size_t masked = 0;
  for (int y = 0; y < d.mask.height; ++y)
    for (int x = 0; x < d.mask.width; ++x) masked += *d.mask.view().pixel(x, y) != 0 ? 1u : 0u;
  EXPECT_GT(fc.cloud().size(), masked / 2);
  EXPECT_LE(fc.cloud().size(), masked);
  EXPECT_TRUE(fc.has_colours());
  EXPECT_EQ(fc.tree().size(), fc.cloud().size());
}

TEST(SpsPipeline3D, DescribesTheCloudAtEachJointsPointAndEstimatesOnlyTheNeighbourhoodsNormals) {
  const auto d = demo().frame(1, reid::synth::SequenceKind::kGallery, 2);
  Pipeline3D p;
  Pipeline3D::Extraction ex;
  ASSERT_EQ(p.extract(view_of(d), ex), Status::kOk);
  EXPECT_GE(ex.signature.joints(), 10);
  for (int j = 0; j < ex.signature.joints(); ++j) {
    const float* row = ex.signature.row(j);
    EXPECT_GE(row[0], 5.f);
    EXPECT_LT(row[1], 0.f) << "normals on a body seen from the sensor point back at it (z < 0)";
  }
  EXPECT_GT(ex.cloud.normals_computed(), 0u);
  EXPECT_LT(ex.cloud.normals_computed(), ex.cloud.cloud().size()) << "normals for the joints' neighbourhoods only";
  // Keypoints carry the joint in 3D (the depth frame of the cloud).
  const auto& kp = ex.keypoints.points[KinectV1::kSpine];
  EXPECT_TRUE(kp.point.isApprox(d.skeleton.position[KinectV1::kSpine]));
}

TEST(SpsPipeline3D, AFrameWithoutDepthGivesNoDepthAndAColourFrameIsNotNeeded) {
  const auto d = demo().frame(1, reid::synth::SequenceKind::kGallery, 2);
  Pipeline3D p;
  reid::Frame<KinectV1> f = view_of(d);
  f.depth = reid::DepthView{};
  EXPECT_EQ(p.extract(f).status, Status::kNoDepth);
  f = view_of(d);
  f.colour = reid::ImageView{};
  EXPECT_EQ(p.extract(f).status, Status::kOk) << "shape-only 3D descriptors need no colour image";
  f = view_of(d);
  f.mask = reid::ImageView{};
  EXPECT_EQ(p.extract(f).status, Status::kEmptyCloud) << "no mask: no person cloud (PersonCloudSetting)";
}

TEST(SpsPipeline3D, JointsWithOnlyAPixelPositionAreNotDescribedIn3D) {
  const auto d = demo().frame(1, reid::synth::SequenceKind::kGallery, 2);
  reid::Skeleton<KinectV1> pixels_only = d.skeleton;
  for (auto& p : pixels_only.position) p = V3::Constant(std::numeric_limits<float>::quiet_NaN());
  reid::Frame<KinectV1> f = view_of(d);
  f.skeleton = &pixels_only;
  Pipeline3D p;
  p.keypoints.setting.fallback_radius_px = 10.f;  // the 2D keypoints are usable ...
  p.setting.check_skeleton_scale = false;
  const auto ex = p.extract(f);
  EXPECT_TRUE(ex.keypoints.points[KinectV1::kSpine].usable());
  EXPECT_FALSE(ex.keypoints.points[KinectV1::kSpine].point.allFinite());
  EXPECT_EQ(ex.status, Status::kNoUsableJoints) << "... but have no 3D point to describe the cloud at";
}

// ---- the colour-histogram baselines (SPS Sec. III-A) ------------------------------------------

TEST(Bhattacharyya, IsZeroForEqualHistogramsOneForDisjointOnesAndSymmetric) {
  const float a[4] = {0.5f, 0.5f, 0.f, 0.f}, b[4] = {0.f, 0.f, 0.5f, 0.5f}, c[4] = {0.25f, 0.25f, 0.25f, 0.25f};
  const reid::Bhattacharyya d;
  EXPECT_NEAR(d.row(a, a, 4), 0.f, 1e-3f);
  EXPECT_NEAR(d.row(a, b, 4), 1.f, 1e-6f);
  EXPECT_FLOAT_EQ(d.row(a, c, 4), d.row(c, a, 4));
  EXPECT_NEAR(d.row(a, c, 4), std::sqrt(1.f - 2.f * std::sqrt(0.125f)), 1e-6f);
  const float neg[4] = {-1.f, 2.f, 0.f, 0.f};
  EXPECT_TRUE(std::isfinite(d.row(neg, a, 4))) << "unnormalised rows are clamped, never NaN";
}

TEST(WholePerson, GivesOneRowAtSlotZeroFromTheFirstTrackedJointOrElseAnyUsableOne) {
  reid::Keypoints kps;
  kps.points.resize(KinectV1::kCount);
  EXPECT_EQ(reid::WholePerson{}.plan<KinectV1>(kps).rows.count(), 0);
  kps.points[5].issue = reid::KeypointIssue::kNone;
  auto p = reid::WholePerson{}.plan<KinectV1>(kps);
  EXPECT_EQ(p.rows.count(), 1);
  EXPECT_EQ(p.source[0], 5);
  kps.points[7].issue = reid::KeypointIssue::kNone;
  kps.points[7].tracked = true;
  p = reid::WholePerson{}.plan<KinectV1>(kps);
  EXPECT_EQ(p.source[0], 7) << "a tracked joint is preferred";
}

/// A cloud of two coloured halves: red points at x <= 0 (21 of the 41 columns), blue ones at x > 0.
Cloud two_colour_cloud() {
  Cloud c = tilted_plane();
  for (const auto& p : c.points) c.colours.emplace_back(p.x() <= 0.f ? 250 : 0, 0, p.x() <= 0.f ? 0 : 250);
  return c;
}

TEST(ColourHistograms, GlobalIsTheNormalisedHistogramOfEveryPointAndPartsSplitAtTheNearestJoint) {
  FrameCloud fc;
  fc.adopt(two_colour_cloud());
  ASSERT_EQ(fc.prepare(), Status::kOk);
  std::vector<reid::Keypoint> kps(2);
  kps[0].point = V3(-0.1f, 0.f, 2.05f);
  kps[1].point = V3(0.1f, 0.f, 1.95f);
  reid::GlobalRgbHistogram<4> global;
  std::vector<float> rows(2 * 64);
  std::uint8_t ok[2] = {0, 0};
  global.compute(fc, kps, rows.data(), ok);
  ASSERT_TRUE(ok[0] && ok[1]);
  const int red = reid::detail::rgb_bin<4>(reid::PointColour(250, 0, 0));
  const int blue = reid::detail::rgb_bin<4>(reid::PointColour(0, 0, 250));
  EXPECT_NEAR(rows[static_cast<std::size_t>(red)], 21.f / 41.f, 1e-6f);
  EXPECT_NEAR(rows[static_cast<std::size_t>(blue)], 20.f / 41.f, 1e-6f);
  EXPECT_EQ(rows[64 + static_cast<std::size_t>(red)], rows[static_cast<std::size_t>(red)]) << "same row everywhere";

  reid::PartRgbHistograms<4> parts;
  parts.compute(fc, kps, rows.data(), ok);
  ASSERT_TRUE(ok[0] && ok[1]);
  // Points at x = 0 are as far from both joints: the first keypoint takes them (they are red).
  EXPECT_FLOAT_EQ(rows[static_cast<std::size_t>(red)], 1.f) << "the left joint's part is the red half";
  EXPECT_FLOAT_EQ(rows[64 + static_cast<std::size_t>(blue)], 1.f) << "the right joint's part is the blue half";
}

TEST(ColourHistograms, NoColoursTooFewPointsOrNoJointPointDescribeNothing) {
  FrameCloud fc;
  fc.adopt(tilted_plane());  // no colours
  ASSERT_EQ(fc.prepare(), Status::kOk);
  std::vector<reid::Keypoint> kps(1);
  kps[0].point = V3(0.f, 0.f, 2.f);
  std::vector<float> rows(64, -1.f);
  std::uint8_t ok = 1;
  reid::GlobalRgbHistogram<4>{}.compute(fc, kps, rows.data(), &ok);
  EXPECT_EQ(ok, 0);
  ok = 1;
  reid::PartRgbHistograms<4>{}.compute(fc, kps, rows.data(), &ok);
  EXPECT_EQ(ok, 0);
  fc.adopt(two_colour_cloud());
  ASSERT_EQ(fc.prepare(), Status::kOk);
  kps[0].point = V3::Constant(std::numeric_limits<float>::quiet_NaN());
  ok = 1;
  reid::PartRgbHistograms<4>{}.compute(fc, kps, rows.data(), &ok);
  EXPECT_EQ(ok, 0) << "a joint without a 3D point has no part";
  reid::PartRgbHistograms<4> strict;
  strict.setting.min_points = 5000;
  kps[0].point = V3(0.f, 0.f, 2.f);
  ok = 1;
  strict.compute(fc, kps, rows.data(), &ok);
  EXPECT_EQ(ok, 0) << "a part with fewer points than min_points";
}

TEST(ColourHistograms, OnTheDemoTheSamePersonIsNearerThanAnotherUnderBhattacharyya) {
  using Global = reid::SpsPipeline<reid::SkeletonJoints<KinectV1>, reid::GlobalRgbHistogram<8>, reid::Bhattacharyya,
                                   reid::WholePerson>;
  using Local = reid::SpsPipeline<reid::SkeletonJoints<KinectV1>, reid::PartRgbHistograms<4>, reid::Bhattacharyya,
                                  reid::AllJoints>;
  const auto a0 = demo().frame(0, reid::synth::SequenceKind::kGallery, 1);
  const auto a1 = demo().frame(0, reid::synth::SequenceKind::kGallery, 3);
  const auto b0 = demo().frame(1, reid::synth::SequenceKind::kGallery, 1);
  auto check = [&](const auto& p) {
    const auto sa0 = p.extract(view_of(a0)), sa1 = p.extract(view_of(a1)), sb0 = p.extract(view_of(b0));
    ASSERT_EQ(sa0.status, Status::kOk);
    ASSERT_EQ(sa1.status, Status::kOk);
    ASSERT_EQ(sb0.status, Status::kOk);
    EXPECT_LT(reid::signature_distance(p.distance, sa0.signature, sa1.signature),
              reid::signature_distance(p.distance, sa0.signature, sb0.signature));
  };
  check(Global{});
  check(Local{});
  EXPECT_EQ(Global{}.extract(view_of(a0)).signature.joints(), 1);
}

}  // namespace
