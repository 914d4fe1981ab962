// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>

#include "reid/core/assert.hpp"
#include "reid/core/camera.hpp"
#include "reid/core/joint_set.hpp"
#include "reid/core/signature.hpp"
#include "reid/core/skeleton.hpp"
#include "reid/distances/distance.hpp"
#include "reid/joints/joint_policy.hpp"
#include "reid/keypoints/skeleton_joints.hpp"

namespace {

template <class JS>
class JointSetTest : public ::testing::Test {};
using JointSets = ::testing::Types<reid::KinectV1, reid::Nite, reid::KinectV2, reid::UCalgary18>;
struct JointSetName {
  template <class JS>
  static std::string GetName(int) {
    return std::string(JS::kName);
  }
};
TYPED_TEST_SUITE(JointSetTest, JointSets, JointSetName);

TYPED_TEST(JointSetTest, SymmetryIsAnInvolution) {
  using JS = TypeParam;
  for (int j = 0; j < JS::kCount; ++j) {
    const int m = JS::kSymmetric[static_cast<std::size_t>(j)];
    ASSERT_GE(m, 0);
    ASSERT_LT(m, JS::kCount);
    EXPECT_EQ(JS::kSymmetric[static_cast<std::size_t>(m)], j) << JS::kNames[static_cast<std::size_t>(j)];
  }
}

TYPED_TEST(JointSetTest, MirrorJointsSwapLeftAndRightInTheirNames) {
  using JS = TypeParam;
  for (int j = 0; j < JS::kCount; ++j) {
    std::string a(JS::kNames[static_cast<std::size_t>(j)]);
    std::string b(JS::kNames[static_cast<std::size_t>(JS::kSymmetric[static_cast<std::size_t>(j)])]);
    const bool left = a.find("Left") != std::string::npos, right = a.find("Right") != std::string::npos;
    if (!left && !right) {
      EXPECT_EQ(a, b);
      continue;
    }
    const auto pos = a.find(left ? "Left" : "Right");
    a.replace(pos, left ? 4 : 5, left ? "Right" : "Left");
    EXPECT_EQ(a, b);
  }
}

TYPED_TEST(JointSetTest, LinksFormATreeOverAllJoints) {
  using JS = TypeParam;
  EXPECT_EQ(static_cast<int>(JS::kLinks.size()), JS::kCount - 1);
  // union-find: every link joins two components, so n-1 links connect all joints.
  std::vector<int> parent(static_cast<std::size_t>(JS::kCount));
  for (int i = 0; i < JS::kCount; ++i) parent[static_cast<std::size_t>(i)] = i;
  auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)];
    return x;
  };
  for (auto [a, b] : JS::kLinks) {
    const int ra = find(a), rb = find(b);
    EXPECT_NE(ra, rb) << "cycle through link " << a << "-" << b;
    parent[static_cast<std::size_t>(ra)] = rb;
  }
  for (int j = 0; j < JS::kCount; ++j) EXPECT_EQ(find(j), find(0));
}

TYPED_TEST(JointSetTest, CommonOrderIsInjectiveAndNamesMatchKinectV2) {
  using JS = TypeParam;
  std::set<int> seen;
  for (int j = 0; j < JS::kCount; ++j) {
    const int c = JS::kToCommon[static_cast<std::size_t>(j)];
    ASSERT_GE(c, 0);
    ASSERT_LT(c, reid::KinectV2::kCount);
    EXPECT_TRUE(seen.insert(c).second) << "two joints map to common joint " << c;
  }
  // Hands-and-feet joints map to hands-and-feet joints of the common order.
  for (int j : JS::kHandsFeet) {
    const int c = JS::kToCommon[static_cast<std::size_t>(j)];
    bool found = false;
    for (int h : reid::KinectV2::kHandsFeet) found = found || h == c;
    EXPECT_TRUE(found) << JS::kNames[static_cast<std::size_t>(j)];
  }
}

TEST(JointSet, NamesLookUp) {
  EXPECT_EQ(reid::joint_index<reid::KinectV1>("HandLeft"), reid::KinectV1::kHandLeft);
  EXPECT_EQ(reid::joint_index<reid::Nite>("Torso"), reid::Nite::kTorso);
  EXPECT_EQ(reid::joint_index<reid::KinectV1>("Tail"), -1);
}

TEST(Camera, Eq1RadiusIsFocalTimesMetricRadiusOverDepth) {
  EXPECT_FLOAT_EQ(*reid::image_radius(525.f, 0.1f, 2.5f), 21.f);
  EXPECT_FALSE(reid::image_radius(525.f, 0.1f, 0.f));
  EXPECT_FALSE(reid::image_radius(525.f, 0.1f, -1.f));
  EXPECT_FALSE(reid::image_radius(525.f, 0.1f, std::nanf("")));
  EXPECT_FALSE(reid::image_radius(525.f, 0.1f, std::numeric_limits<float>::infinity()));
}

TEST(Camera, ProjectsThroughExtrinsicsAndRejectsBehindAndNaN) {
  reid::PinholeCamera cam;
  cam.T_rgb_depth.translation() = Eigen::Vector3f(0.025f, 0.f, 0.f);
  const auto uv = cam.project({0.f, 0.f, 2.f});
  ASSERT_TRUE(uv);
  EXPECT_NEAR(uv->x(), 525.f * 0.025f / 2.f + 319.5f, 1e-4f);
  EXPECT_NEAR(uv->y(), 239.5f, 1e-4f);
  EXPECT_FALSE(cam.project({0.f, 0.f, -1.f}));
  EXPECT_FALSE(cam.project({std::nanf(""), 0.f, 1.f}));
  const Eigen::Vector3f p = cam.back_project(100.f, 200.f, 3.f);
  const auto back = reid::PinholeCamera{}.project(p);
  EXPECT_NEAR(back->x(), 100.f, 1e-3f);
  EXPECT_NEAR(back->y(), 200.f, 1e-3f);
  const auto big = reid::PinholeCamera{}.scaled(2.f);
  EXPECT_EQ(big.width, 1280);
  EXPECT_FLOAT_EQ(big.cx, 639.5f);
}

reid::Skeleton<reid::KinectV1> standing_person(float z) {
  reid::Skeleton<reid::KinectV1> s;
  for (int j = 0; j < 20; ++j) {
    const float side =
        j >= 4 && j < 8 ? -0.2f : (j >= 8 && j < 12 ? 0.2f : (j >= 12 && j < 16 ? -0.1f : (j >= 16 ? 0.1f : 0.f)));
    s.position[static_cast<std::size_t>(j)] = Eigen::Vector3f(side, -0.8f + 0.08f * static_cast<float>(j % 8), z);
    s.state[static_cast<std::size_t>(j)] = reid::JointState::kTracked;
  }
  return s;
}

TEST(SkeletonJoints, ProjectsEveryJointWithEq1Radius) {
  reid::SkeletonJoints<reid::KinectV1> src;
  const auto kps = src(standing_person(2.f), reid::PinholeCamera{});
  ASSERT_EQ(kps.points.size(), 20u);
  for (const auto& k : kps.points) {
    EXPECT_TRUE(k.usable());
    EXPECT_TRUE(k.tracked);
    EXPECT_FLOAT_EQ(k.radius, 525.f * 0.1f / 2.f);
  }
  EXPECT_FALSE(kps.flags.partly_outside);
  EXPECT_FALSE(kps.flags.too_far);
  EXPECT_FLOAT_EQ(kps.flags.distance, 2.f);
}

TEST(SkeletonJoints, FlagsFarPersonsAndJointsOutsideTheImage) {
  reid::SkeletonJoints<reid::KinectV1> src;
  EXPECT_TRUE(src(standing_person(4.f), reid::PinholeCamera{}).flags.too_far);
  src.setting.max_distance_m = 5.f;
  EXPECT_FALSE(src(standing_person(4.f), reid::PinholeCamera{}).flags.too_far);
  auto s = standing_person(2.f);
  s.position[reid::KinectV1::kHandRight].x() = 5.f;  // far right, outside the image
  const auto kps = src(s, reid::PinholeCamera{});
  EXPECT_TRUE(kps.flags.partly_outside);
  EXPECT_EQ(kps.points[reid::KinectV1::kHandRight].issue, reid::KeypointIssue::kOutsideImage);
  EXPECT_TRUE(kps.points[reid::KinectV1::kHandLeft].usable());
}

TEST(SkeletonJoints, NaNInfiniteAndBehindCameraJointsAreUnusableNotFatal) {
  reid::SkeletonJoints<reid::KinectV1> src;
  auto s = standing_person(2.f);
  s.position[0] = Eigen::Vector3f(std::nanf(""), 0.f, 2.f);
  s.position[1] = Eigen::Vector3f(0.f, std::numeric_limits<float>::infinity(), 2.f);
  s.position[2] = Eigen::Vector3f(0.f, 0.f, -2.f);
  const auto kps = src(s, reid::PinholeCamera{});
  EXPECT_EQ(kps.points[0].issue, reid::KeypointIssue::kMissing);
  EXPECT_EQ(kps.points[1].issue, reid::KeypointIssue::kMissing);
  EXPECT_EQ(kps.points[2].issue, reid::KeypointIssue::kBehindCamera);
  EXPECT_EQ(kps.usable_mask().count(), 17);
  // A skeleton with nothing at all.
  const auto none = src(reid::Skeleton<reid::KinectV1>{}, reid::PinholeCamera{});
  EXPECT_TRUE(none.usable_mask().empty());
  EXPECT_FLOAT_EQ(none.flags.distance, 0.f);
}

TEST(SkeletonJoints, TwoDimensionalAnnotationsUseTheFallbackRadius) {
  reid::SkeletonJoints<reid::KinectV1> src;
  reid::Skeleton<reid::KinectV1> s;
  s.pixel[3] = Eigen::Vector2f(30.f, 40.f);
  s.state[3] = reid::JointState::kTracked;
  EXPECT_EQ(src(s, reid::PinholeCamera{}).points[3].issue, reid::KeypointIssue::kBadRadius);
  src.setting.fallback_radius_px = 8.f;
  const auto k = src(s, reid::PinholeCamera{}).points[3];
  EXPECT_TRUE(k.usable());
  EXPECT_FLOAT_EQ(k.radius, 8.f);
  EXPECT_FLOAT_EQ(k.x, 30.f);
}

reid::Keypoints keypoints_with(std::initializer_list<int> tracked, std::initializer_list<int> untracked) {
  reid::Keypoints k;
  k.points.resize(20);
  for (int j = 0; j < 20; ++j) {
    k.points[static_cast<std::size_t>(j)].joint = j;
    k.points[static_cast<std::size_t>(j)].issue = reid::KeypointIssue::kMissing;
  }
  for (int j : tracked) {
    k.points[static_cast<std::size_t>(j)].issue = reid::KeypointIssue::kNone;
    k.points[static_cast<std::size_t>(j)].tracked = true;
  }
  for (int j : untracked) k.points[static_cast<std::size_t>(j)].issue = reid::KeypointIssue::kNone;
  return k;
}

TEST(JointPolicy, TrackedJointsKeepsOnlyTrackedUsableJoints) {
  using J = reid::KinectV1;
  const auto plan = reid::TrackedJoints{}.plan<J>(keypoints_with({J::kHead, J::kHandLeft}, {J::kHandRight}));
  EXPECT_EQ(plan.rows.count(), 2);
  EXPECT_EQ(plan.source[J::kHead], J::kHead);
  EXPECT_EQ(plan.source[J::kHandRight], -1);
}

TEST(JointPolicy, AllJointsSubstitutesTheTrackedSymmetricJoint) {
  using J = reid::KinectV1;
  // right hand not tracked, left hand tracked -> right-hand row comes from the left hand.
  const auto plan = reid::AllJoints{}.plan<J>(keypoints_with({J::kHead, J::kHandLeft}, {J::kHandRight, J::kKneeLeft}));
  EXPECT_EQ(plan.source[J::kHandRight], J::kHandLeft);
  EXPECT_EQ(plan.source[J::kHandLeft], J::kHandLeft);
  // untracked with untracked mirror: keeps its own (inferred) position.
  EXPECT_EQ(plan.source[J::kKneeLeft], J::kKneeLeft);
  // missing joint whose mirror is tracked: substituted too.
  EXPECT_EQ(plan.source[J::kElbowRight], -1);
  EXPECT_FALSE(plan.describe.test(J::kHandRight));
  EXPECT_EQ(plan.rows.count(), 4);
}

TEST(JointPolicy, NoHandsFeetDropsTheSubsetAndSubstitutionsFromIt) {
  using J = reid::KinectV1;
  const auto kp = keypoints_with({J::kHead, J::kHandLeft, J::kFootRight, J::kKneeLeft}, {});
  const auto tj = reid::NoHandsFeet<reid::TrackedJoints>{}.plan<J>(kp);
  EXPECT_EQ(tj.rows.count(), 2);
  EXPECT_TRUE(tj.rows.test(J::kHead));
  EXPECT_TRUE(tj.rows.test(J::kKneeLeft));
  const auto aj = reid::NoHandsFeet<reid::AllJoints>{}.plan<J>(kp);
  EXPECT_TRUE(aj.rows.test(J::kKneeRight));  // from the left knee
  EXPECT_FALSE(aj.rows.test(J::kHandRight));
  EXPECT_EQ(aj.rows.count(), 3);
}

TEST(Signature, PacksRowsInJointOrder) {
  reid::Signature<float, reid::KinectV1> s(2);
  const float a[2] = {1.f, 2.f}, b[2] = {3.f, 4.f};
  s.push_row(3, a);
  s.push_row(7, b);
  EXPECT_EQ(s.joints(), 2);
  EXPECT_EQ(s.data().size(), 4u);
  EXPECT_FLOAT_EQ(s.row(7)[1], 4.f);
  EXPECT_FLOAT_EQ(s.row(3)[0], 1.f);
  EXPECT_THROW(s.push_row(5, a), reid::AssertionError);  // out of order is a programmer error
  EXPECT_EQ(s.restricted(reid::JointMask(1u << 7)).joints(), 1);
}

TEST(Distance, EuclideanOverCommonJointsNormalisedPerJoint) {
  reid::Signature<float, reid::KinectV1> a(2), b(2);
  const float r0[2] = {0.f, 0.f}, r1[2] = {3.f, 4.f}, r2[2] = {1.f, 1.f};
  a.push_row(0, r0);
  a.push_row(1, r0);
  a.push_row(2, r2);
  b.push_row(0, r1);
  b.push_row(1, r0);
  // common joints 0 and 1: squared sums 25 + 0 over 2 joints.
  EXPECT_FLOAT_EQ(reid::signature_distance(reid::Euclidean{}, a, b), std::sqrt(25.f / 2.f));
  // Fewer common joints than asked: +inf.
  EXPECT_TRUE(std::isinf(reid::signature_distance(reid::Euclidean{}, a, b, 3)));
  reid::Signature<float, reid::KinectV1> c(3);
  const float r3[3] = {0.f, 0.f, 0.f};
  c.push_row(0, r3);
  EXPECT_TRUE(std::isinf(reid::signature_distance(reid::Euclidean{}, a, c)));  // lengths differ
  EXPECT_FALSE(reid::try_signature_distance(reid::Euclidean{}, a, c));
  EXPECT_FALSE(reid::try_signature_distance(reid::Euclidean{}, a, reid::Signature<float, reid::KinectV1>(2)));
}

TEST(Distance, HammingCountsBitsAcrossWordBoundaries) {
  std::uint8_t x[11] = {}, y[11] = {};
  y[0] = 0xff;  // 8 bits in the first word
  y[9] = 0x0f;  // 4 bits in the tail
  EXPECT_FLOAT_EQ(reid::Hamming{}.row(x, y, 11), 12.f);
  reid::Signature<std::uint8_t, reid::Nite> a(11), b(11);
  a.push_row(2, x);
  b.push_row(2, y);
  EXPECT_FLOAT_EQ(reid::signature_distance(reid::Hamming{}, a, b), 12.f);
}

TEST(Distance, DefaultDistanceFollowsTheElementType) {
  struct F {
    using value_type = float;
  };
  struct B {
    using value_type = std::uint8_t;
  };
  static_assert(std::is_same_v<reid::default_distance_t<F>, reid::Euclidean>);
  static_assert(std::is_same_v<reid::default_distance_t<B>, reid::Hamming>);
  SUCCEED();
}

struct Logged {};
TEST(Assert, HandlerCanBeReplacedAndRestored) {
  static int calls = 0;
  auto previous = reid::set_assertion_handler([](const char*, const char*, const char*, int) {
    ++calls;
    throw Logged{};
  });
  EXPECT_THROW(REID_CHECK(1 == 2, "deliberate"), Logged);
  EXPECT_EQ(calls, 1);
  reid::set_assertion_handler(previous);
  EXPECT_THROW(REID_CHECK(false, "deliberate"), reid::AssertionError);
}

// Regression: a handler that returned let execution continue past the failed check (push_row
// on joint 40 then shifted a 32-bit mask by 40 and wrote past the rows). Now reid aborts.
void push_row_40_with_a_returning_handler() {
  reid::set_assertion_handler([](const char*, const char*, const char*, int) {});
  reid::Signature<float, reid::KinectV1> sig(4);
  const float row[4] = {1.f, 2.f, 3.f, 4.f};
  sig.push_row(40, row);
  std::fprintf(stderr, "continued past the check\n");
  std::exit(0);
}
TEST(AssertDeathTest, AHandlerThatReturnsDoesNotLetExecutionContinue) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(push_row_40_with_a_returning_handler(), "");
}

}  // namespace
