// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// The demo's figures, end to end: SPS with our SIFT, TJ matching and voting on the generated
// people with the default seed (the numbers reid_eval --demo prints for sps-sift).
#include <gtest/gtest.h>

#include "reid/descriptors/sift.hpp"
#include "reid/eval/cmc.hpp"
#include "reid/pipeline/sps_pipeline.hpp"
#include "reid/synth/people.hpp"

namespace {

struct Outcome {
  reid::eval::Cmc single;
  double r1_multi = 0;
};

template <class JointPolicy>
Outcome run(const reid::synth::Setting& s) {
  reid::SpsPipeline<reid::SkeletonJoints<reid::KinectV1>, reid::Sift, reid::Euclidean, JointPolicy, reid::Vote> p;
  const reid::synth::Generator gen(s);
  auto gallery = p.make_gallery();
  for (int id = 0; id < s.identities; ++id)
    for (int i = 0; i < s.frames; ++i) {
      const auto f = gen.frame(id, reid::synth::SequenceKind::kGallery, i);
      const auto ex = p.extract(f.rgb.view(), f.skeleton, f.camera);
      if (ex.ok()) {
        EXPECT_EQ(gallery.enrol(id, ex.signature), reid::Status::kOk);
      }
    }
  std::vector<reid::eval::Query> frames, sequences;
  for (int id = 0; id < s.identities; ++id) {
    auto votes = p.aggregator.start();
    for (int i = 0; i < s.frames; ++i) {
      const auto f = gen.frame(id, reid::synth::SequenceKind::kProbe, i);
      const auto ex = p.extract(f.rgb.view(), f.skeleton, f.camera);
      if (!ex.ok()) continue;
      auto scores = gallery.match(ex.signature);
      votes.add(scores);
      frames.push_back({id, std::move(scores)});
    }
    sequences.push_back({id, votes.result()});
  }
  return {reid::eval::cmc(frames), reid::eval::r1_multi(sequences)};
}

TEST(Demo, SpsSiftOnTheEasySettingReidentifiesEverySequenceAndMostFrames) {
  const reid::synth::Setting easy;  // the demo's defaults: 10 people, 20 frames, seed 42
  const Outcome o = run<reid::TrackedJoints>(easy);
  EXPECT_GT(o.single.queries, 180u);  // few frames are rejected (person leaving the image)
  EXPECT_GT(o.single.rank1, 0.6);     // chance is 0.1
  EXPECT_GT(o.single.nauc, 0.9);
  EXPECT_DOUBLE_EQ(o.r1_multi, 1.0);
}

TEST(Demo, TheHardSettingIsHarderForSpsSift) {
  reid::synth::Setting hard;
  hard.illumination_change = hard.occlusion = hard.back_views = true;
  const Outcome easy = run<reid::TrackedJoints>(reid::synth::Setting{});
  const Outcome o = run<reid::TrackedJoints>(hard);
  EXPECT_LT(o.single.rank1, easy.single.rank1);
  EXPECT_GT(o.single.rank1, 0.3);  // still far above chance
}

}  // namespace
