// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
//
// Writing your own descriptor policy: a plain struct, no base class, no registration.
// This one describes each joint by a coarse colour histogram of its Eq. 1 neighbourhood,
// and is plugged into the SPS pipeline with TJ matching and multi-frame voting.

#include <algorithm>
#include <cstdio>

#include "reid/pipeline/sps_pipeline.hpp"
#include "reid/synth/people.hpp"

/// 4x4x4 RGB histogram of the disc of radius r around the joint, L1-normalised.
struct ColourHistogram {
  using value_type = float;        // real rows -> Euclidean distance by default
  static constexpr int dims = 64;  // elements per row
  struct Setting {
    int bins = 4;
  };  // (fixed at 4 here; a Setting is where knobs go)
  Setting setting;

  bool operator()(const reid::ImageView& img, const reid::Keypoint& kp, float* row) const {
    if (img.channels() < 3) return false;  // needs colour
    const int r = std::max(2, static_cast<int>(kp.radius)), cx = static_cast<int>(kp.x), cy = static_cast<int>(kp.y);
    std::fill(row, row + dims, 0.f);
    float n = 0.f;
    for (int y = std::max(0, cy - r); y <= std::min(img.height - 1, cy + r); ++y)
      for (int x = std::max(0, cx - r); x <= std::min(img.width - 1, cx + r); ++x) {
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > r * r) continue;
        const std::uint8_t* p = img.pixel(x, y);
        row[(p[0] >> 6) * 16 + (p[1] >> 6) * 4 + (p[2] >> 6)] += 1.f;
        n += 1.f;
      }
    if (n == 0.f) return false;
    for (int i = 0; i < dims; ++i) row[i] /= n;
    return true;
  }
};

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
