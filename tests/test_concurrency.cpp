// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// Policies have const, thread-safe call operators: one pipeline and one gallery serve several
// threads at once (run under ThreadSanitizer by the tsan preset).
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "reid/descriptors/sift.hpp"
#include "reid/pipeline/sps_pipeline.hpp"
#include "reid/synth/people.hpp"

namespace {

using Pipeline = reid::SpsPipeline<reid::SkeletonJoints<reid::KinectV1>, reid::Sift>;

TEST(Concurrency, OnePipelineExtractsAndMatchesFromSeveralThreadsLikeOne) {
  reid::synth::Setting s;
  s.identities = 4;
  s.frames = 6;
  const reid::synth::Generator gen(s);
  std::vector<reid::synth::Frame> frames;
  for (int id = 0; id < s.identities; ++id)
    for (int i = 0; i < s.frames; ++i) frames.push_back(gen.frame(id, reid::synth::SequenceKind::kProbe, i));
  const Pipeline pipeline;
  auto gallery = pipeline.make_gallery();
  for (int id = 0; id < s.identities; ++id) {
    const auto f = gen.frame(id, reid::synth::SequenceKind::kGallery, 0);
    const auto ex = pipeline.extract(f.rgb.view(), f.skeleton, f.camera);
    ASSERT_TRUE(ex.ok());
    ASSERT_EQ(gallery.enrol(id, ex.signature), reid::Status::kOk);
  }
  // Reference: one thread.
  std::vector<Pipeline::signature_type> expected(frames.size());
  std::vector<float> expected_best(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    expected[i] = pipeline.extract(frames[i].rgb.view(), frames[i].skeleton, frames[i].camera).signature;
    const auto sc = gallery.match(expected[i]);
    expected_best[i] = sc.scores.empty() ? 0.f : *std::min_element(sc.scores.begin(), sc.scores.end());
  }
  // Four threads over the same frames, each doing every frame.
  std::vector<std::vector<Pipeline::signature_type>> got(4, std::vector<Pipeline::signature_type>(frames.size()));
  std::vector<std::vector<float>> got_best(4, std::vector<float>(frames.size()));
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (std::size_t k = 0; k < frames.size(); ++k) {
        const std::size_t i = (k + t * 5) % frames.size();
        got[t][i] = pipeline.extract(frames[i].rgb.view(), frames[i].skeleton, frames[i].camera).signature;
        const auto sc = gallery.match(got[t][i]);
        got_best[t][i] = sc.scores.empty() ? 0.f : *std::min_element(sc.scores.begin(), sc.scores.end());
      }
    });
  for (auto& th : threads) th.join();
  for (std::size_t t = 0; t < 4; ++t)
    for (std::size_t i = 0; i < frames.size(); ++i) {
      EXPECT_TRUE(got[t][i] == expected[i]) << "thread " << t << " frame " << i;
      EXPECT_EQ(got_best[t][i], expected_best[i]);
    }
}

}  // namespace
