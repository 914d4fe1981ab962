// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// The steady state allocates nothing: after warm-up, extracting a frame into a reused
// Extraction, matching into reused IdentityScores and feeding an accumulator make no heap
// allocation (a robot does these at frame rate for every person). Counted through a replaced
// global operator new (tests/support/allocation_counter.hpp), on this thread only.
#include <gtest/gtest.h>

#include "reid/aggregators/aggregators.hpp"
#include "reid/descriptors/sift.hpp"
#include "reid/joints/joint_policy.hpp"
#include "reid/keypoints/skeleton_joints.hpp"
#include "reid/matching/gallery.hpp"
#include "reid/pcm/pcm_gallery.hpp"
#include "reid/pipeline/sps_pipeline.hpp"
#include "reid/synth/people.hpp"
#include "support/allocation_counter.hpp"
#include "support/synthetic_body.hpp"

namespace {

using reid::test::allocations_of;

/// A small real-valued descriptor: grey values on a 3 x 3 grid around the joint.
struct Grid9 {
  using value_type = float;
  static constexpr int dims = 9;
  bool operator()(const reid::ImageView& img, const reid::Keypoint& kp, float* row) const {
    const int r = std::max(1, static_cast<int>(kp.radius));
    int i = 0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = static_cast<int>(kp.x) + dx * r, y = static_cast<int>(kp.y) + dy * r;
        if (x < 0 || y < 0 || x >= img.width || y >= img.height) return false;
        row[i++] = static_cast<float>(img.gray(x, y));
      }
    return true;
  }
};

const reid::synth::Generator& generator() {
  static const reid::synth::Generator g{reid::synth::Setting{}};
  return g;
}

template <class Pipeline>
void expect_allocation_free_extraction(const Pipeline& p) {
  const auto& g = generator();
  std::vector<reid::synth::Frame> frames;
  for (int i = 0; i < 4; ++i) frames.push_back(g.frame(i % 3, reid::synth::SequenceKind::kGallery, 5 + i));
  typename Pipeline::Extraction ex;
  for (int warm = 0; warm < 2; ++warm)
    for (const auto& f : frames) (void)p.extract(f.rgb.view(), f.skeleton, f.camera, ex);
  for (const auto& f : frames) {
    reid::Status st = reid::Status::kOk;
    const std::size_t n = allocations_of([&] { st = p.extract(f.rgb.view(), f.skeleton, f.camera, ex); });
    ASSERT_EQ(st, reid::Status::kOk) << reid::to_string(st);
    EXPECT_GT(ex.signature.joints(), 5);
    EXPECT_EQ(n, 0u) << "heap allocations in one steady-state extract";
  }
}

TEST(Allocations, TheCounterSeesAnAllocation) {  // the oracle itself works
  std::vector<int>* v = nullptr;
  EXPECT_EQ(allocations_of([&] { v = new std::vector<int>(3); }), 2u);
  delete v;
}

TEST(Allocations, KeypointSourceAndJointPoliciesAllocateNothing) {
  const auto f = generator().frame(0, reid::synth::SequenceKind::kGallery, 5);
  reid::SkeletonJoints<reid::KinectV1> source;
  reid::Keypoints kps;
  EXPECT_EQ(allocations_of([&] { kps = source(f.skeleton, f.camera); }), 0u);
  reid::JointPlan plan;
  EXPECT_EQ(allocations_of([&] { plan = reid::TrackedJoints{}.plan<reid::KinectV1>(kps); }), 0u);
  EXPECT_EQ(allocations_of([&] { plan = reid::AllJoints{}.plan<reid::KinectV1>(kps); }), 0u);
  EXPECT_EQ(allocations_of([&] { plan = reid::NoHandsFeet<reid::AllJoints>{}.plan<reid::KinectV1>(kps); }), 0u);
  EXPECT_FALSE(plan.rows.empty());
}

TEST(Allocations, SteadyStateExtractionWithAnElementwiseDescriptorAllocatesNothing) {
  expect_allocation_free_extraction(reid::SpsPipeline<reid::SkeletonJoints<reid::KinectV1>, Grid9>{});
}

TEST(Allocations, SteadyStateExtractionWithSiftAllocatesNothing) {
  expect_allocation_free_extraction(
      reid::SpsPipeline<reid::SkeletonJoints<reid::KinectV1>, reid::Sift, reid::Euclidean, reid::AllJoints>{});
}

TEST(Allocations, MatchingIntoReusedScoresAndAggregatingAllocateNothing) {
  using Sig = reid::Signature<float, reid::KinectV1>;
  reid::Gallery<float, reid::KinectV1> gallery;
  for (int id = 0; id < 12; ++id)
    for (int k = 0; k < 3; ++k) {
      Sig s(8);
      for (int j = 0; j < 20; ++j) {
        float row[8];
        for (int i = 0; i < 8; ++i) row[i] = static_cast<float>(id * 10 + k + i + j);
        s.push_row(j, row);
      }
      ASSERT_EQ(gallery.enrol(id, std::move(s)), reid::Status::kOk);
    }
  Sig probe = gallery.signatures()[7];
  reid::IdentityScores scores, result;
  auto vote = reid::Vote{}.start();
  auto min = reid::MinMxN{}.start();
  auto single = reid::SingleFrame{}.start();
  for (int warm = 0; warm < 2; ++warm) {  // first frames: identities are new, tables grow
    (void)gallery.match(probe, scores);
    vote.add(scores);
    min.add(scores);
    single.add(scores);
    vote.result(result);
    min.result(result);
    single.result(result);
  }
  EXPECT_EQ(allocations_of([&] { (void)gallery.match(probe, scores); }), 0u);
  EXPECT_EQ(allocations_of([&] {
              vote.add(scores);
              vote.result(result);
            }),
            0u);
  EXPECT_EQ(result.best(), 2);  // probe = signature 7 = identity 2's third
  EXPECT_EQ(allocations_of([&] {
              min.add(scores);
              min.result(result);
            }),
            0u);
  EXPECT_EQ(allocations_of([&] {
              single.add(scores);
              single.result(result);
            }),
            0u);
}

TEST(Allocations, PcmGalleryMatchWithAWorkspaceAllocatesNothing) {
  // Issue 8: PcmGallery::match copied the probe and allocated its voxel grids and ICP's pair list per call.
  reid::pcm::PcmGallery gallery;
  for (int id = 0; id < 3; ++id) {
    const reid::Cloud m = reid::test::synthetic_body(reid::test::random_shape(static_cast<std::uint64_t>(id)), 8000,
                                                     100 + static_cast<std::uint64_t>(id));
    ASSERT_EQ(gallery.enrol(id, m), reid::Status::kOk);
  }
  const reid::Cloud probe = reid::test::synthetic_body(reid::test::random_shape(1), 6000, 7, true, nullptr, 0.003f);
  reid::pcm::PcmGallery::Workspace ws;
  reid::IdentityScores scores;
  gallery.match(probe, scores, ws);  // warm-up: the buffers grow
  ASSERT_EQ(scores.status, reid::Status::kOk);
  const std::vector<float> first = scores.scores;
  EXPECT_EQ(allocations_of([&] { gallery.match(probe, scores, ws); }), 0u);
  EXPECT_EQ(scores.best(), std::optional<reid::IdentityId>(1));
  EXPECT_EQ(scores.scores, first);  // the reused buffers change nothing
}

}  // namespace
