// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// The streaming re-identifier's steady state allocates nothing: once a track's window has wrapped,
// observe() (describe, match, open-set answer, running vote) makes no heap allocation, with an SPS
// pipeline and with the skeleton descriptor. Counted as in test_alloc.cpp (that unit defines the
// replaced operator new).
#include <gtest/gtest.h>

#define REID_TEST_ALLOCATION_COUNTER_DECLARE_ONLY
#include "reid/runtime/pipelines.hpp"
#include "reid/stream/reidentifier.hpp"
#include "reid/synth/people.hpp"
#include "support/allocation_counter.hpp"

namespace {

template <class Policy>
void expect_allocation_free_observe() {
  reid::synth::Setting gs;
  gs.identities = 3;
  gs.frames = 6;
  const reid::synth::Generator gen(gs);
  std::vector<reid::synth::Frame> frames;
  for (int i = 0; i < 6; ++i) frames.push_back(gen.frame(i % 3, reid::synth::SequenceKind::kGallery, i));
  std::vector<reid::Frame<reid::KinectV1>> views;
  for (const auto& f : frames) {
    reid::Frame<reid::KinectV1> v;
    v.colour = f.rgb.view();
    v.skeleton = &f.skeleton;
    v.camera = f.camera;
    views.push_back(v);
  }
  Policy policy;
  auto gallery = policy.make_gallery();
  reid::stream::Setting s;
  s.history_frames = 4;
  reid::stream::Reidentifier<Policy> re(gallery, policy, s);
  for (int id = 0; id < 3; ++id) {
    (void)re.observe(10 + id, views[static_cast<std::size_t>(id)]);
    (void)re.observe(10 + id, views[static_cast<std::size_t>(id + 3)]);
    ASSERT_EQ(re.enrol_track(10 + id, id), reid::Status::kOk);
  }
  double t = 0.0;
  for (int warm = 0; warm < 3 * s.history_frames; ++warm)
    for (const auto& v : views) (void)re.observe(1, v, t += 0.03);
  for (const auto& v : views) {
    reid::stream::Observation o;
    const std::size_t n = reid::test::allocations_of([&] { o = re.observe(1, v, t += 0.03); });
    ASSERT_EQ(o.status, reid::Status::kOk) << reid::to_string(o.status);
    EXPECT_EQ(n, 0u) << "heap allocations in one steady-state observe";
  }
}

TEST(Allocations, SteadyStateObserveWithSpsSiftAllocatesNothing) {
  expect_allocation_free_observe<reid::runtime::SpsPolicy<reid::KinectV1, reid::Sift, reid::TrackedJoints>>();
}

TEST(Allocations, SteadyStateObserveWithTheSkeletonDescriptorAllocatesNothing) {
  expect_allocation_free_observe<reid::runtime::SkeletonPolicy<reid::KinectV1>>();
}

}  // namespace
