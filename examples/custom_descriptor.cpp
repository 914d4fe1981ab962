// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
//
// Writing your own descriptor policy: a plain struct, no base class, no registration.
// custom_descriptor.hpp's ColourHistogram describes each joint by a coarse colour histogram of its
// Eq. 1 neighbourhood; here it is plugged into the SPS pipeline with TJ matching and multi-frame
// voting (and examples/bench_configs.cpp puts it in the benchmark matrix by adding it to a list).

#include "custom_descriptor.hpp"

#include <cstdio>

#include "reid/pipeline/sps_pipeline.hpp"
#include "reid/synth/people.hpp"

int main() {
  using Pipeline = reid::SpsPipeline<reid::SkeletonJoints<reid::KinectV1>, ColourHistogram>;
  Pipeline pipeline;
  reid::synth::Setting s;
  s.identities = 6;
  s.frames = 8;
  const reid::synth::Generator gen(s);
  auto gallery = pipeline.make_gallery();
  for (int id = 0; id < s.identities; ++id)
    for (int i = 0; i < s.frames; ++i) {
      const auto f = gen.frame(id, reid::synth::SequenceKind::kGallery, i);
      const auto ex = pipeline.extract(f.rgb.view(), f.skeleton, f.camera);
      if (ex.ok()) (void)gallery.enrol(id, ex.signature);
    }
  int correct = 0;
  for (int id = 0; id < s.identities; ++id) {
    auto votes = pipeline.aggregator.start();
    for (int i = 0; i < s.frames; ++i) {
      const auto f = gen.frame(id, reid::synth::SequenceKind::kProbe, i);
      const auto ex = pipeline.extract(f.rgb.view(), f.skeleton, f.camera);
      if (ex.ok()) votes.add(gallery.match(ex.signature));
    }
    const auto best = votes.result().best();
    correct += best == id;
    if (best)
      std::printf("probe sequence of identity %d -> identity %lld\n", id, static_cast<long long>(*best));
    else
      std::printf("probe sequence of identity %d -> nobody (no usable frame)\n", id);
  }
  std::printf("colour-histogram SPS: %d of %d sequences re-identified\n", correct, s.identities);
  return 0;
}
