// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// The streaming re-identifier over a SharedGallery: a perception thread streams a tracked person's
// frames while another thread enrols and removes identities (run under ThreadSanitizer by the tsan
// preset: test_concurrency).
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "reid/matching/gallery.hpp"
#include "reid/matching/shared_gallery.hpp"
#include "reid/runtime/pipelines.hpp"
#include "reid/stream/policies.hpp"
#include "reid/stream/reidentifier.hpp"
#include "reid/synth/people.hpp"

namespace {

using JS = reid::KinectV1;
using Policy = reid::runtime::SpsPolicy<JS, reid::Sift, reid::TrackedJoints>;
using Shared = reid::SharedGallery<reid::Gallery<float, JS>>;

reid::Frame<JS> view(const reid::synth::Frame& f) {
  reid::Frame<JS> v;
  v.colour = f.rgb.view();
  v.depth = reid::DepthView(f.depth);
  v.mask = f.mask.view();
  v.skeleton = &f.skeleton;
  v.camera = f.camera;
  return v;
}

TEST(SharedGalleryStream, ATrackIsNamedRightWhileAnotherThreadEnrolsAndRemovesStrangers) {
  reid::synth::Setting s;
  s.identities = 4;
  s.frames = 6;
  const reid::synth::Generator gen(s);
  const Policy policy;
  Shared gallery;
  reid::stream::Setting rs;
  rs.min_votes = 2;
  reid::stream::Reidentifier<Policy, Shared> enroller(gallery, policy, rs);
  // People 0..2 enrolled from tracks of their gallery sequences; person 3 is the writer's stranger.
  for (int id = 0; id < 3; ++id) {
    for (int i = 0; i < s.frames; ++i)
      (void)enroller.observe(100 + id, view(gen.frame(id, reid::synth::SequenceKind::kGallery, i)));
    ASSERT_EQ(enroller.enrol_track(100 + id, id), reid::Status::kOk);
  }
  ASSERT_EQ(gallery.snapshot()->identities(), 3u);
  std::vector<reid::Signature<float, JS>> stranger;
  for (int i = 0; i < s.frames; ++i) {
    const auto ex = policy.pipeline.extract(view(gen.frame(3, reid::synth::SequenceKind::kGallery, i)));
    if (ex.status == reid::Status::kOk) stranger.push_back(ex.signature);
  }
  ASSERT_FALSE(stranger.empty());

  std::atomic<bool> done{false};
  std::atomic<int> changes{0};
  std::thread writer([&] {
    // Enrols the stranger under a fresh id and removes it again, until the reader is done.
    for (reid::IdentityId id = 1000; !done.load(); ++id) {
      const auto& sig = stranger[static_cast<std::size_t>(id) % stranger.size()];
      if (gallery.enrol(id, sig) == reid::Status::kOk) ++changes;
      if (gallery.remove(id) == reid::Status::kOk) ++changes;
    }
  });
  const reid::IdentityId person = 1;
  reid::stream::Reidentifier<Policy, Shared> re(gallery, policy, rs);
  reid::stream::Observation last;
  for (int i = 0; i < s.frames; ++i) {
    const auto o = re.observe(7, view(gen.frame(static_cast<int>(person), reid::synth::SequenceKind::kProbe, i)));
    if (o.status == reid::Status::kOk) last = o;
  }
  done = true;
  writer.join();
  EXPECT_GT(changes.load(), 0);
  ASSERT_TRUE(last.answer.known()) << reid::stream::to_string(last.answer.outcome);
  EXPECT_EQ(*last.answer.id, person);
  EXPECT_EQ(gallery.snapshot()->identities(), 3u);  // every stranger enrolled was removed again
}

}  // namespace
