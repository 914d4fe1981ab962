// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// Getting a tracker's skeleton in: the joint sets against the trackers' own orders, from_tracker
// (units, axes, confidences), joint-set mapping, and the scale check on made-up and real people.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "reid/core/assert.hpp"
#include "reid/core/joint_set.hpp"
#include "reid/core/skeleton.hpp"
#include "reid/core/skeleton_check.hpp"
#include "reid/core/tracker.hpp"
#include "reid/io/ucalgary.hpp"
#include "reid/io/utkinect.hpp"
#include "reid/synth/people.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using reid::JointState;
using reid::KinectV1;
using reid::KinectV2;
using reid::Nite;
using reid::Nite2;
using reid::ScaleProblem;
using reid::Skeleton;
using reid::Status;
using reid::UCalgary18;

constexpr std::size_t idx(int j) { return static_cast<std::size_t>(j); }

// ---- joint-set traits, every set ----------------------------------------------------------------

template <class JS>
class JointSetTraits : public ::testing::Test {};
using AllJointSets = ::testing::Types<KinectV1, Nite, Nite2, KinectV2, UCalgary18>;
struct JointSetName {
  template <class JS>
  static std::string GetName(int) {
    return std::string(JS::kName);
  }
};
TYPED_TEST_SUITE(JointSetTraits, AllJointSets, JointSetName);

TYPED_TEST(JointSetTraits, SymmetryIsAnInvolutionThatAgreesWithTheCommonOrder) {
  using JS = TypeParam;
  for (int j = 0; j < JS::kCount; ++j) {
    const int m = JS::kSymmetric[idx(j)];
    ASSERT_GE(m, 0);
    ASSERT_LT(m, JS::kCount);
    EXPECT_EQ(JS::kSymmetric[idx(m)], j) << JS::kNames[idx(j)];
    // The mirror of a joint is the joint whose common index is the common mirror.
    EXPECT_EQ(JS::kToCommon[idx(m)], KinectV2::kSymmetric[idx(JS::kToCommon[idx(j)])]) << JS::kNames[idx(j)];
  }
}

TYPED_TEST(JointSetTraits, NamesAreUniqueAndLinksFormATree) {
  using JS = TypeParam;
  std::set<std::string_view> names(JS::kNames.begin(), JS::kNames.end());
  EXPECT_EQ(names.size(), idx(JS::kCount));
  ASSERT_EQ(static_cast<int>(JS::kLinks.size()), JS::kCount - 1);
  std::vector<int> parent(idx(JS::kCount));
  for (int i = 0; i < JS::kCount; ++i) parent[idx(i)] = i;
  auto find = [&](int x) {
    while (parent[idx(x)] != x) x = parent[idx(x)];
    return x;
  };
  for (auto [a, b] : JS::kLinks) {
    ASSERT_TRUE(a >= 0 && a < JS::kCount && b >= 0 && b < JS::kCount);
    const int ra = find(a), rb = find(b);
    EXPECT_NE(ra, rb) << "cycle through " << JS::kNames[idx(a)] << "-" << JS::kNames[idx(b)];
    parent[idx(ra)] = rb;
  }
  for (int j = 0; j < JS::kCount; ++j) EXPECT_EQ(find(j), find(0)) << JS::kNames[idx(j)];
}

TYPED_TEST(JointSetTraits, HandsAndFeetAreClosedUnderSymmetryAndCommonOrderIsInjective) {
  using JS = TypeParam;
  const std::set<int> hf(JS::kHandsFeet.begin(), JS::kHandsFeet.end());
  for (int j : hf) EXPECT_TRUE(hf.count(JS::kSymmetric[idx(j)])) << JS::kNames[idx(j)];
  std::set<int> common(JS::kToCommon.begin(), JS::kToCommon.end());
  EXPECT_EQ(common.size(), idx(JS::kCount));
  for (int j = 0; j < JS::kCount; ++j) {
    EXPECT_EQ(reid::joint_from_common<JS>(JS::kToCommon[idx(j)]), j);
    EXPECT_EQ((reid::map_joint<JS, JS>(j)), j);
  }
}

// ---- the trackers' own orders -------------------------------------------------------------------

TEST(KinectV2, EveryIndexIsTheSdk20JointTypeOfTheSameName) {
  // Kinect for Windows SDK 2.0, enum _JointType (Kinect.h): JointType_SpineBase = 0 ... ThumbRight = 24.
  const std::array<const char*, 25> sdk = {"SpineBase",     "SpineMid",    "Neck",      "Head",          "ShoulderLeft",
                                           "ElbowLeft",     "WristLeft",   "HandLeft",  "ShoulderRight", "ElbowRight",
                                           "WristRight",    "HandRight",   "HipLeft",   "KneeLeft",      "AnkleLeft",
                                           "FootLeft",      "HipRight",    "KneeRight", "AnkleRight",    "FootRight",
                                           "SpineShoulder", "HandTipLeft", "ThumbLeft", "HandTipRight",  "ThumbRight"};
  ASSERT_EQ(KinectV2::kCount, 25);
  for (int i = 0; i < 25; ++i) {
    EXPECT_EQ(KinectV2::kNames[idx(i)], sdk[idx(i)]) << "JointType " << i;
    EXPECT_EQ(reid::joint_index<KinectV2>(sdk[idx(i)]), i);
  }
  const std::array<int, 25> enums = {
      KinectV2::kSpineBase,     KinectV2::kSpineMid,    KinectV2::kNeck,       KinectV2::kHead,
      KinectV2::kShoulderLeft,  KinectV2::kElbowLeft,   KinectV2::kWristLeft,  KinectV2::kHandLeft,
      KinectV2::kShoulderRight, KinectV2::kElbowRight,  KinectV2::kWristRight, KinectV2::kHandRight,
      KinectV2::kHipLeft,       KinectV2::kKneeLeft,    KinectV2::kAnkleLeft,  KinectV2::kFootLeft,
      KinectV2::kHipRight,      KinectV2::kKneeRight,   KinectV2::kAnkleRight, KinectV2::kFootRight,
      KinectV2::kSpineShoulder, KinectV2::kHandTipLeft, KinectV2::kThumbLeft,  KinectV2::kHandTipRight,
      KinectV2::kThumbRight};
  for (int i = 0; i < 25; ++i) EXPECT_EQ(enums[idx(i)], i) << sdk[idx(i)];
}

TEST(Nite2, EveryIndexIsTheNite2JointTypeOfTheSameName) {
  // NiTE 2, nite::JointType / NiteJointType (NiteCTypes.h): JOINT_HEAD = 0 ... JOINT_RIGHT_FOOT = 14.
  const std::array<const char*, 15> nite2 = {"Head",       "Neck",     "LeftShoulder", "RightShoulder", "LeftElbow",
                                             "RightElbow", "LeftHand", "RightHand",    "Torso",         "LeftHip",
                                             "RightHip",   "LeftKnee", "RightKnee",    "LeftFoot",      "RightFoot"};
  ASSERT_EQ(Nite2::kCount, 15);
  for (int i = 0; i < 15; ++i) EXPECT_EQ(Nite2::kNames[idx(i)], nite2[idx(i)]) << "JointType " << i;
  const std::array<int, 15> enums = {Nite2::kHead,      Nite2::kNeck,       Nite2::kLeftShoulder, Nite2::kRightShoulder,
                                     Nite2::kLeftElbow, Nite2::kRightElbow, Nite2::kLeftHand,     Nite2::kRightHand,
                                     Nite2::kTorso,     Nite2::kLeftHip,    Nite2::kRightHip,     Nite2::kLeftKnee,
                                     Nite2::kRightKnee, Nite2::kLeftFoot,   Nite2::kRightFoot};
  for (int i = 0; i < 15; ++i) EXPECT_EQ(enums[idx(i)], i) << nite2[idx(i)];
}

TEST(Nite2, HasNitesJointsInAnotherOrderAndMapsToThemByName) {
  int moved = 0;
  for (int j = 0; j < Nite2::kCount; ++j) {
    const int n = reid::map_joint<Nite2, Nite>(j);
    ASSERT_GE(n, 0) << Nite2::kNames[idx(j)];
    EXPECT_EQ(Nite::kNames[idx(n)], Nite2::kNames[idx(j)]);
    EXPECT_EQ(reid::joint_index<Nite>(Nite2::kNames[idx(j)]), n);
    moved += n != j;
  }
  // The hazard the separate type prevents: index 2 is a shoulder in NiTE2 and the torso in Nite.
  EXPECT_EQ(Nite2::kNames[2], "LeftShoulder");
  EXPECT_EQ(Nite::kNames[2], "Torso");
  EXPECT_EQ(moved, 10);  // only Head, Neck, LeftElbow, LeftHip and RightFoot keep their index
}

// ---- mapping between joint sets -----------------------------------------------------------------

TEST(JointMap, KinectV1AndKinectV2MapBothWaysOnTheirCommonJoints) {
  constexpr auto to_v2 = reid::joint_map<KinectV1, KinectV2>();
  for (int j = 0; j < KinectV1::kCount; ++j) {
    ASSERT_GE(to_v2[idx(j)], 0);
    EXPECT_EQ((reid::map_joint<KinectV2, KinectV1>(to_v2[idx(j)])), j);
  }
  EXPECT_EQ(to_v2[KinectV1::kShoulderCenter], KinectV2::kSpineShoulder);
  EXPECT_EQ(to_v2[KinectV1::kHipCenter], KinectV2::kSpineBase);
}

TEST(JointMap, JointsWithoutACounterpartOrOutOfRangeMapToMinusOne) {
  EXPECT_EQ((reid::map_joint<KinectV2, KinectV1>(KinectV2::kThumbLeft)), -1);
  EXPECT_EQ((reid::map_joint<KinectV2, KinectV1>(KinectV2::kNeck)), -1);
  EXPECT_EQ((reid::map_joint<KinectV1, UCalgary18>(KinectV1::kHandLeft)), -1);
  EXPECT_EQ((reid::map_joint<KinectV1, Nite2>(-1)), -1);
  EXPECT_EQ((reid::map_joint<KinectV1, Nite2>(KinectV1::kCount)), -1);
  EXPECT_EQ((reid::map_joint<Nite2, KinectV1>(Nite2::kNeck)), KinectV1::kShoulderCenter);
}

TEST(ConvertJoints, Nite2ToNiteKeepsEveryJointAndKinectV1RoundTripsThroughKinectV2) {
  Skeleton<Nite2> a;
  for (int j = 0; j < Nite2::kCount; ++j) {
    a.position[idx(j)] = Eigen::Vector3f(0.1f * static_cast<float>(j), 0.f, 2.f);
    a.state[idx(j)] = j % 3 == 0 ? JointState::kInferred : JointState::kTracked;
  }
  const Skeleton<Nite> b = reid::convert_joints<Nite>(a);
  for (int j = 0; j < Nite2::kCount; ++j) {
    const int n = reid::joint_index<Nite>(Nite2::kNames[idx(j)]);
    EXPECT_EQ(b.position[idx(n)], a.position[idx(j)]) << Nite2::kNames[idx(j)];
    EXPECT_EQ(b.state[idx(n)], a.state[idx(j)]);
  }
  Skeleton<KinectV1> k;
  for (int j = 0; j < KinectV1::kCount; ++j) {
    k.position[idx(j)] = Eigen::Vector3f(0.f, 0.05f * static_cast<float>(j), 2.5f);
    k.state[idx(j)] = JointState::kTracked;
  }
  const Skeleton<KinectV2> v2 = reid::convert_joints<KinectV2>(k);
  EXPECT_FALSE(v2.has_position(KinectV2::kThumbLeft));
  EXPECT_EQ(v2.state[KinectV2::kNeck], JointState::kNotTracked);
  const Skeleton<KinectV1> back = reid::convert_joints<KinectV1>(v2);
  EXPECT_EQ(back.position, k.position);
  EXPECT_EQ(back.state, k.state);
}

// ---- from_tracker -------------------------------------------------------------------------------

TEST(FromTracker, NiteMillimetresYUpBecomeMetresYDownWithStatesFromConfidences) {
  std::array<float, 45> xyz{};
  std::array<float, 15> confidence{};
  for (int j = 0; j < 15; ++j) {
    xyz[idx(3 * j)] = 10.f * static_cast<float>(j);
    xyz[idx(3 * j + 1)] = 500.f - 50.f * static_cast<float>(j);
    xyz[idx(3 * j + 2)] = 2400.f;
    confidence[idx(j)] = j % 3 == 0 ? 1.f : (j % 3 == 1 ? 0.5f : 0.f);
  }
  const auto s = reid::from_tracker<Nite2>({xyz.data(), 15}, reid::TrackerFrame::openni(),
                                           reid::TrackerConfidences{confidence.data(), 15});
  for (int j = 0; j < 15; ++j) {
    const JointState want =
        j % 3 == 0 ? JointState::kTracked : (j % 3 == 1 ? JointState::kInferred : JointState::kNotTracked);
    EXPECT_EQ(s.state[idx(j)], want) << j;
    if (want == JointState::kNotTracked) {
      EXPECT_FALSE(s.has_position(j)) << j;  // a lost joint is missing, not at its stale position
      continue;
    }
    EXPECT_NEAR(s.position[idx(j)].x(), 0.01f * static_cast<float>(j), 1e-6f);
    EXPECT_NEAR(s.position[idx(j)].y(), -(0.5f - 0.05f * static_cast<float>(j)), 1e-6f);
    EXPECT_NEAR(s.position[idx(j)].z(), 2.4f, 1e-6f);
  }
}

// Laid out as the SDK's Joint (JointType, CameraSpacePoint, TrackingState).
enum FakeTrackingState { kFakeNotTracked = 0, kFakeInferred = 1, kFakeTracked = 2 };
struct FakeKinectJoint {
  int type;
  float x, y, z;
  FakeTrackingState state;
};

TEST(FromTracker, KinectV2ArrayOfStructsIsReadThroughItsStrideWithSdkStates) {
  std::array<FakeKinectJoint, 25> joints{};
  for (int j = 0; j < 25; ++j)
    joints[idx(j)] = {j, 0.02f * static_cast<float>(j), 0.5f - 0.04f * static_cast<float>(j), 3.f,
                      j == 7 ? kFakeInferred : (j == 21 ? kFakeNotTracked : kFakeTracked)};
  const auto s = reid::from_tracker<KinectV2>(
      {&joints[0].x, 25, sizeof(FakeKinectJoint)}, reid::TrackerFrame::kinect_sdk(),
      reid::TrackerStates<FakeTrackingState>{&joints[0].state, 25, sizeof(FakeKinectJoint)});
  for (int j = 0; j < 25; ++j) {
    if (j == 21) {
      EXPECT_EQ(s.state[idx(j)], JointState::kNotTracked);
      EXPECT_FALSE(s.has_position(j));
      continue;
    }
    EXPECT_EQ(s.state[idx(j)], j == 7 ? JointState::kInferred : JointState::kTracked);
    EXPECT_EQ(s.position[idx(j)], Eigen::Vector3f(joints[idx(j)].x, -joints[idx(j)].y, 3.f));
  }
  // Integer states and out-of-range values (not tracked).
  std::array<int, 25> states{};
  states.fill(2);
  states[3] = 7;
  const auto t =
      reid::from_tracker<KinectV2>({&joints[0].x, 25, sizeof(FakeKinectJoint)}, reid::TrackerFrame::kinect_sdk(),
                                   reid::TrackerStates<int>{states.data(), 25});
  EXPECT_EQ(t.state[3], JointState::kNotTracked);
  EXPECT_EQ(t.state[4], JointState::kTracked);
}

TEST(FromTracker, EachAxisFlagNegatesItsAxisAndStatelessTrackersGiveTrackedJoints) {
  std::array<float, 3 * 20> xyz{};
  for (int j = 0; j < 20; ++j) {
    xyz[idx(3 * j)] = 1.f;
    xyz[idx(3 * j + 1)] = 2.f;
    xyz[idx(3 * j + 2)] = 3.f;
  }
  reid::TrackerFrame f;
  f.negate_x = f.negate_z = true;
  const auto s = reid::from_tracker<KinectV1>({xyz.data(), 20}, f);
  for (int j = 0; j < 20; ++j) {
    EXPECT_EQ(s.position[idx(j)], Eigen::Vector3f(-1.f, 2.f, -3.f));
    EXPECT_EQ(s.state[idx(j)], JointState::kTracked);
  }
  const auto c = reid::from_tracker<KinectV1>({xyz.data(), 20}, reid::TrackerFrame::camera());
  EXPECT_EQ(c.position[0], Eigen::Vector3f(1.f, 2.f, 3.f));
}

TEST(FromTracker, NonFiniteJointsAreMissingAndDropNotTrackedFalseKeepsLostPositions) {
  std::array<float, 45> xyz{};
  xyz.fill(1000.f);
  xyz[3] = std::nanf("");  // joint 1
  std::array<float, 15> confidence{};
  confidence.fill(1.f);
  confidence[2] = 0.f;  // joint 2 lost, at a stale position
  reid::TrackerFrame f = reid::TrackerFrame::openni();
  const auto s = reid::from_tracker<Nite2>({xyz.data(), 15}, f, reid::TrackerConfidences{confidence.data(), 15});
  EXPECT_EQ(s.state[1], JointState::kNotTracked);
  EXPECT_FALSE(s.has_position(1));
  EXPECT_FALSE(s.has_position(2));
  EXPECT_TRUE(s.tracked(0));
  f.drop_not_tracked = false;
  const auto k = reid::from_tracker<Nite2>({xyz.data(), 15}, f, reid::TrackerConfidences{confidence.data(), 15});
  EXPECT_EQ(k.state[2], JointState::kNotTracked);
  EXPECT_EQ(k.position[2], Eigen::Vector3f(1.f, -1.f, 1.f));
}

int g_failed_checks = 0;
void counting_handler(const char*, const char*, const char*, int) { ++g_failed_checks; }
void read_fifteen_joints_with_ten_confidences_and_a_returning_handler() {
  reid::set_assertion_handler(&counting_handler);
  std::array<float, 45> all{};
  std::array<float, 10> confidence{};
  (void)reid::from_tracker<reid::Nite2>({all.data(), 15}, reid::TrackerFrame::camera(),
                                        reid::TrackerConfidences{confidence.data(), 10});
  std::exit(0);
}

TEST(FromTracker, AWrongJointCountIsAProgrammerErrorThatNeverReadsPastTheArrays) {
  std::array<float, 30> xyz{};  // 10 joints, Nite2 has 15
  xyz.fill(1.f);
  std::array<float, 10> confidence{};
  confidence.fill(1.f);
  EXPECT_THROW((void)reid::from_tracker<Nite2>({xyz.data(), 10}, reid::TrackerFrame::camera()), reid::AssertionError);
  EXPECT_THROW((void)reid::from_tracker<Nite2>({nullptr, 15}, reid::TrackerFrame::camera()), reid::AssertionError);
  // A handler that returns does not let from_tracker go on reading: reid aborts (core/assert.hpp).
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(read_fifteen_joints_with_ten_confidences_and_a_returning_handler(), "");
}

// ---- check_skeleton_scale -----------------------------------------------------------------------

/// A 1.75 m adult standing 2.5 m in front of a camera 1 m above the floor, in metres, y down, for
/// any joint set (through the common order), all joints tracked.
template <class JS>
Skeleton<JS> standing_adult(float scale = 1.f, float z = 2.5f) {
  // Common-order joints: x (person's left at negative x), height above the floor, depth offset.
  struct J {
    float x, h, dz;
  };
  const std::array<J, 25> c = {
      {{0.f, 0.95f, 0.f},     {0.f, 1.20f, 0.f},    {0.f, 1.50f, 0.f},       {0.f, 1.63f, 0.f},
       {-0.19f, 1.42f, 0.f},  {-0.22f, 1.13f, 0.f}, {-0.24f, 0.88f, 0.f},    {-0.25f, 0.80f, 0.f},
       {0.19f, 1.42f, 0.f},   {0.22f, 1.13f, 0.f},  {0.24f, 0.88f, 0.f},     {0.25f, 0.80f, 0.f},
       {-0.10f, 0.92f, 0.f},  {-0.11f, 0.50f, 0.f}, {-0.11f, 0.08f, 0.f},    {-0.12f, 0.03f, -0.1f},
       {0.10f, 0.92f, 0.f},   {0.11f, 0.50f, 0.f},  {0.11f, 0.08f, 0.f},     {0.12f, 0.03f, -0.1f},
       {0.f, 1.42f, 0.f},     {-0.26f, 0.72f, 0.f}, {-0.22f, 0.80f, -0.03f}, {0.26f, 0.72f, 0.f},
       {0.22f, 0.80f, -0.03f}}};
  Skeleton<JS> s;
  for (int j = 0; j < JS::kCount; ++j) {
    const J& p = c[idx(JS::kToCommon[idx(j)])];
    s.position[idx(j)] = Eigen::Vector3f(scale * p.x, 1.f - scale * p.h, z + scale * p.dz);
    s.state[idx(j)] = JointState::kTracked;
  }
  return s;
}

/// s with every position replaced by f(position).
template <class JS, class F>
Skeleton<JS> transformed(Skeleton<JS> s, F f) {
  for (auto& p : s.position)
    if (p.allFinite()) p = f(p);
  return s;
}

/// Rotation by `deg` degrees about `axis` through the adult's centre (SpineMid).
template <class JS>
Skeleton<JS> rotated(const Skeleton<JS>& s, float deg, const Eigen::Vector3f& axis) {
  const Eigen::Vector3f centre(0.f, 1.f - 1.2f, 2.5f);
  const Eigen::Matrix3f R = Eigen::AngleAxisf(deg * 3.14159265f / 180.f, axis.normalized()).toRotationMatrix();
  return transformed(s, [&](const Eigen::Vector3f& p) { return Eigen::Vector3f(R * (p - centre) + centre); });
}

template <class JS>
class ScaleCheck : public ::testing::Test {};
TYPED_TEST_SUITE(ScaleCheck, AllJointSets, JointSetName);

TYPED_TEST(ScaleCheck, AnAdultInMetresWithYDownIsPlausible) {
  const auto r = reid::diagnose_skeleton_scale(standing_adult<TypeParam>());
  EXPECT_EQ(r.problem, ScaleProblem::kNone);
  EXPECT_EQ(r.status(), Status::kOk);
  EXPECT_GT(r.uprightness, 0.95f);
  EXPECT_EQ(reid::check_skeleton_scale(standing_adult<TypeParam>()), Status::kOk);
}

TYPED_TEST(ScaleCheck, MillimetresAreImplausible) {
  const auto mm =
      transformed(standing_adult<TypeParam>(), [](const Eigen::Vector3f& p) { return Eigen::Vector3f(1000.f * p); });
  EXPECT_EQ(reid::check_skeleton_scale(mm), Status::kImplausibleScale);
  EXPECT_EQ(reid::diagnose_skeleton_scale(mm).problem, ScaleProblem::kTooFar);
  // Even a person 0.5 m from the sensor.
  const auto near = transformed(standing_adult<TypeParam>(1.f, 0.5f),
                                [](const Eigen::Vector3f& p) { return Eigen::Vector3f(1000.f * p); });
  EXPECT_EQ(reid::check_skeleton_scale(near), Status::kImplausibleScale);
}

TYPED_TEST(ScaleCheck, YUpIsImplausible) {
  const auto up = transformed(standing_adult<TypeParam>(),
                              [](const Eigen::Vector3f& p) { return Eigen::Vector3f(p.x(), -p.y(), p.z()); });
  EXPECT_EQ(reid::check_skeleton_scale(up), Status::kImplausibleScale);
  EXPECT_EQ(reid::diagnose_skeleton_scale(up).problem, ScaleProblem::kUpsideDown);
}

TEST(ScaleCheck, ZTowardsTheCameraIsImplausible) {
  const auto back = transformed(standing_adult<KinectV2>(),
                                [](const Eigen::Vector3f& p) { return Eigen::Vector3f(p.x(), p.y(), -p.z()); });
  EXPECT_EQ(reid::diagnose_skeleton_scale(back).problem, ScaleProblem::kBehindCamera);
}

TEST(ScaleCheck, LinksNoPersonHasAreImplausible) {
  // Five times too large, but within range (e.g. a unit of 20 cm): links ~1.2 m.
  const auto big = transformed(standing_adult<KinectV1>(5.f, 0.6f), [](const Eigen::Vector3f& p) { return p; });
  EXPECT_EQ(reid::diagnose_skeleton_scale(big).problem, ScaleProblem::kLinksTooLong);
  // Metres divided by 1000 once too often.
  const auto tiny =
      transformed(standing_adult<KinectV1>(), [](const Eigen::Vector3f& p) { return Eigen::Vector3f(0.001f * p); });
  EXPECT_EQ(reid::diagnose_skeleton_scale(tiny).problem, ScaleProblem::kLinksTooShort);
  EXPECT_EQ(reid::check_skeleton_scale(tiny), Status::kImplausibleScale);
}

TEST(ScaleCheck, ChildrenAndToddlersArePlausible) {
  for (float scale : {0.45f, 0.6f, 0.8f}) {  // 0.8 m, 1.05 m, 1.4 m tall
    const auto r = reid::diagnose_skeleton_scale(standing_adult<Nite2>(scale));
    EXPECT_EQ(r.problem, ScaleProblem::kNone) << scale;
    EXPECT_GT(r.median_link, 0.05f) << scale;
  }
}

TEST(ScaleCheck, LyingBendingAndTiltedCamerasArePlausible) {
  const auto adult = standing_adult<KinectV1>();
  const Eigen::Vector3f along_view = Eigen::Vector3f::UnitZ(), across = Eigen::Vector3f::UnitX();
  for (float deg : {90.f, -90.f, 60.f, -60.f, 100.f, -100.f})  // lying across the image, tilted
    EXPECT_EQ(reid::check_skeleton_scale(rotated(adult, deg, along_view)), Status::kOk) << deg;
  for (float deg : {90.f, -90.f, 45.f, -45.f})  // lying along the view, bending, camera pitched
    EXPECT_EQ(reid::check_skeleton_scale(rotated(adult, deg, across)), Status::kOk) << deg;
}

TEST(ScaleCheck, AHandstandIsRefusedLikeYUpAsDocumented) {
  const auto handstand = rotated(standing_adult<KinectV1>(), 180.f, Eigen::Vector3f::UnitZ());
  EXPECT_EQ(reid::diagnose_skeleton_scale(handstand).problem, ScaleProblem::kUpsideDown);
  // Past 30 degrees above the horizontal (rotation by more than 120 degrees) is "clearly inverted".
  EXPECT_EQ(reid::check_skeleton_scale(rotated(standing_adult<KinectV1>(), 125.f, Eigen::Vector3f::UnitZ())),
            Status::kImplausibleScale);
}

TEST(ScaleCheck, PartialSkeletonsAreJudgedOnWhatTheyHave) {
  auto keep = [](Skeleton<KinectV2> s, std::initializer_list<int> joints) {
    Skeleton<KinectV2> out;
    for (int j : joints) {
      out.position[idx(j)] = s.position[idx(j)];
      out.state[idx(j)] = s.state[idx(j)];
    }
    return out;
  };
  const auto up = transformed(standing_adult<KinectV2>(),
                              [](const Eigen::Vector3f& p) { return Eigen::Vector3f(p.x(), -p.y(), p.z()); });
  using K = KinectV2;
  // Upper body and hips (a person behind a desk): the hips are the bottom.
  const auto desk = keep(up, {K::kHead, K::kNeck, K::kSpineShoulder, K::kShoulderLeft, K::kShoulderRight, K::kSpineMid,
                              K::kSpineBase, K::kHipLeft, K::kHipRight, K::kElbowLeft});
  EXPECT_EQ(reid::diagnose_skeleton_scale(desk).problem, ScaleProblem::kUpsideDown);
  EXPECT_EQ(reid::check_skeleton_scale(keep(standing_adult<KinectV2>(), {K::kHead, K::kSpineShoulder, K::kSpineBase})),
            Status::kOk);
  // Legs only: no top joint, the vertical is not judged; the units still are.
  const auto legs = keep(up, {K::kHipLeft, K::kKneeLeft, K::kAnkleLeft, K::kFootLeft});
  EXPECT_EQ(reid::check_skeleton_scale(legs), Status::kOk);
  const auto legs_mm = transformed(legs, [](const Eigen::Vector3f& p) { return Eigen::Vector3f(1000.f * p); });
  EXPECT_EQ(reid::check_skeleton_scale(legs_mm), Status::kImplausibleScale);
  // Nothing to judge: no positions (an empty or 2D-only skeleton).
  Skeleton<K> pixels_only;
  pixels_only.pixel[K::kHead] = Eigen::Vector2f(100.f, 50.f);
  pixels_only.state[K::kHead] = JointState::kTracked;
  EXPECT_EQ(reid::check_skeleton_scale(pixels_only), Status::kOk);
  EXPECT_EQ(reid::diagnose_skeleton_scale(Skeleton<K>{}).joints, 0);
}

TEST(ScaleCheck, JointsAtExactlyTheCameraCentreAreLostJointsNotEvidence) {
  // UCalgary sub17/Run3 row 110: the tracker lost 11 of 18 joints and wrote (0, 0, 0) for them.
  auto s = standing_adult<UCalgary18>();
  for (int j : {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}) s.position[idx(j)] = Eigen::Vector3f::Zero();
  const auto r = reid::diagnose_skeleton_scale(s);
  EXPECT_EQ(r.joints, 7);
  EXPECT_EQ(r.problem, ScaleProblem::kNone);  // not kBehindCamera from a median z of 0
  EXPECT_GT(r.median_z, 2.f);
}

TEST(ScaleCheck, ANiteArrayPassesOnlyThroughTheOpenniFrame) {
  // What NiTE2 gives for the adult: millimetres, y up.
  const auto adult = standing_adult<Nite2>();
  std::array<float, 45> xyz{};
  for (int j = 0; j < 15; ++j) {
    xyz[idx(3 * j)] = 1000.f * adult.position[idx(j)].x();
    xyz[idx(3 * j + 1)] = -1000.f * adult.position[idx(j)].y();
    xyz[idx(3 * j + 2)] = 1000.f * adult.position[idx(j)].z();
  }
  const auto as_is = reid::from_tracker<Nite2>({xyz.data(), 15}, reid::TrackerFrame::camera());
  EXPECT_EQ(reid::check_skeleton_scale(as_is), Status::kImplausibleScale);
  reid::TrackerFrame metres_only = reid::TrackerFrame::openni();
  metres_only.negate_y = false;  // forgot the axes
  EXPECT_EQ(reid::diagnose_skeleton_scale(reid::from_tracker<Nite2>({xyz.data(), 15}, metres_only)).problem,
            ScaleProblem::kUpsideDown);
  const auto right = reid::from_tracker<Nite2>({xyz.data(), 15}, reid::TrackerFrame::openni());
  EXPECT_EQ(reid::check_skeleton_scale(right), Status::kOk);
  for (int j = 0; j < 15; ++j) EXPECT_TRUE(right.position[idx(j)].isApprox(adult.position[idx(j)], 1e-5f));
  EXPECT_NE(std::string(reid::to_string(Status::kImplausibleScale)).find("millimetres"), std::string::npos);
}

TEST(ScaleCheck, SyntheticPeopleArePlausibleInEveryView) {
  reid::synth::Setting s;
  s.width = 160;
  s.height = 120;
  s.back_views = true;
  const reid::synth::Generator g(s);
  for (reid::IdentityId id = 0; id < 10; ++id)
    for (auto kind : {reid::synth::SequenceKind::kGallery, reid::synth::SequenceKind::kProbe})
      for (int i = 0; i < s.frames; i += 4) {
        const auto r = reid::diagnose_skeleton_scale(g.frame(id, kind, i).skeleton);
        EXPECT_EQ(r.problem, ScaleProblem::kNone) << id << " " << i << " " << reid::to_string(r.problem);
      }
}

/// Range of the measurements over many skeletons, for the margins the test prints.
struct Margins {
  std::size_t skeletons = 0, failed = 0;
  float max_range = 0.f, min_link = 1e9f, max_link = 0.f, min_upright = 2.f;
  void add(const reid::ScaleReport& r) {
    ++skeletons;
    failed += r.problem != ScaleProblem::kNone;
    max_range = std::max(max_range, r.median_range);
    min_link = std::min(min_link, r.median_link);
    max_link = std::max(max_link, r.median_link);
    if (std::isfinite(r.uprightness)) min_upright = std::min(min_upright, r.uprightness);
  }
  void print(const char* what) const {
    std::printf(
        "%s: %zu skeletons, %zu implausible; median range <= %.2f m, median link %.3f..%.3f m, "
        "uprightness >= %.2f\n",
        what, skeletons, failed, static_cast<double>(max_range), static_cast<double>(min_link),
        static_cast<double>(max_link), static_cast<double>(min_upright));
  }
};

TEST(ScaleCheck, EveryUtkinectSkeletonIsPlausible) {
  const fs::path dir = reid::test::data_dir() / "utkinect-joints";
  REID_REQUIRE_DATA(dir);
  Margins m;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!reid::io::parse_utkinect_joints_name(e.path().filename().string())) continue;
    for (const auto& f : reid::io::read_utkinect_joints(e.path())) {
      const auto r = reid::diagnose_skeleton_scale(f.skeleton);
      m.add(r);
      EXPECT_EQ(r.problem, ScaleProblem::kNone)
          << e.path().filename() << " frame " << f.frame << ": " << reid::to_string(r.problem);
    }
  }
  m.print("UTKinect");
  EXPECT_EQ(m.skeletons, 15860u);
  EXPECT_EQ(m.failed, 0u);
}

TEST(ScaleCheck, EveryUcalgarySkeletonIsPlausible) {
  const fs::path dir = reid::test::data_dir() / "ucalgary-gait-kinect2";
  REID_REQUIRE_DATA(dir);
  Margins m;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find("_GeometricPositions_") == std::string::npos || fs::file_size(e.path()) == 0) continue;
    for (const auto& f : reid::io::read_ucalgary_positions(e.path())) {
      const auto r = reid::diagnose_skeleton_scale(f.skeleton);
      m.add(r);
      EXPECT_EQ(r.problem, ScaleProblem::kNone) << name << ": " << reid::to_string(r.problem);
    }
  }
  m.print("UCalgary");
  EXPECT_EQ(m.skeletons, 20640u);
  EXPECT_EQ(m.failed, 0u);
}

}  // namespace
