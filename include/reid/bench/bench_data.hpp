// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The labelled frames a benchmark configuration runs on (reid/bench/pipeline_bench.hpp): the demo's
// people (reid/synth) or the frames of any dataset of reid/datasets/dataset.hpp. No Google Benchmark
// here.

#include <algorithm>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "reid/core/frame.hpp"
#include "reid/core/joint_set.hpp"
#include "reid/datasets/dataset.hpp"
#include "reid/synth/people.hpp"

namespace reid::bench {

/// One frame of labelled data: whose it is, whether it belongs to the gallery or to a probe
/// sequence, and which sequence (frames of one probe sequence are aggregated together).
/// Thread safety: a plain value type.
template <class JS>
struct LabelledFrame {
  IdentityId identity = 0;
  bool gallery = true;
  std::size_t sequence = 0;
  FrameData<JS> data;
};

/// Labelled frames kept in memory for the whole run (every configuration reads the same frames).
/// Thread safety: a plain value type; const members are safe to call concurrently.
template <class JS>
struct Data {
  using joint_set = JS;
  std::string name;  ///< for messages and the benchmark context, e.g. "synth-easy"
  std::vector<LabelledFrame<JS>> frames;

  /// Whether any frame carries depth.
  [[nodiscard]] bool has_depth() const noexcept {
    return std::any_of(frames.begin(), frames.end(), [](const auto& f) { return !f.data.depth.metres.empty(); });
  }
  /// Whether any frame carries a colour (3-channel or more) image.
  [[nodiscard]] bool has_colour() const noexcept {
    return std::any_of(frames.begin(), frames.end(),
                       [](const auto& f) { return !f.data.colour.empty() && channels(f.data.colour.format) >= 3; });
  }
};

/// The demo data (reid/synth): per identity one gallery and one probe sequence.
/// Thread safety: a plain value type.
struct DemoSetting {
  bool hard = false;    ///< synth:hard (illumination change, occlusion, back views) instead of synth:easy
  int identities = 10;  ///< people
  int frames = 10;      ///< frames per sequence (memory: about 2.4 MB a 640x480 frame)
  int width = 640, height = 480;
  std::uint64_t seed = 42;
  bool depth = true;   ///< keep the depth image (3D descriptors need it)
  bool colour = true;  ///< keep colour; false turns the images grey (for the bad-input path)
};

/// Renders the demo data of `s` (as reid_eval's synth:easy / synth:hard).
[[nodiscard]] inline Data<KinectV1> demo_data(const DemoSetting& s = {}) {
  synth::Setting st;
  st.identities = s.identities;
  st.frames = s.frames;
  st.width = s.width;
  st.height = s.height;
  st.seed = s.seed;
  st.illumination_change = st.occlusion = st.back_views = s.hard;
  const synth::Generator gen(st);
  Data<KinectV1> d;
  d.name = s.hard ? "synth-hard" : "synth-easy";
  d.frames.reserve(static_cast<std::size_t>(s.identities) * static_cast<std::size_t>(s.frames) * 2);
  for (int id = 0; id < s.identities; ++id)
    for (const bool gallery : {true, false})
      for (int i = 0; i < s.frames; ++i) {
        synth::Frame f = gen.frame(id, gallery ? synth::SequenceKind::kGallery : synth::SequenceKind::kProbe, i);
        LabelledFrame<KinectV1> lf;
        lf.identity = id;
        lf.gallery = gallery;
        lf.sequence = static_cast<std::size_t>(id) * 2 + (gallery ? 0 : 1);
        if (s.colour) {
          lf.data.colour = std::move(f.rgb);
        } else {
          Image grey;
          grey.width = f.rgb.width;
          grey.height = f.rgb.height;
          grey.format = PixelFormat::kGray8;
          grey.pixels.resize(static_cast<std::size_t>(grey.width) * static_cast<std::size_t>(grey.height));
          const ImageView v = f.rgb.view();
          for (int y = 0; y < grey.height; ++y)
            for (int x = 0; x < grey.width; ++x) *grey.pixel(x, y) = gray_of(v.pixel(x, y), v.format);
          lf.data.colour = std::move(grey);
        }
        if (s.depth) lf.data.depth = std::move(f.depth);
        lf.data.mask = std::move(f.mask);
        lf.data.skeleton = f.skeleton;
        lf.data.camera = f.camera;
        lf.data.source =
            d.name + " id " + std::to_string(id) + (gallery ? " gallery" : " probe") + " frame " + std::to_string(i);
        d.frames.push_back(std::move(lf));
      }
  return d;
}

/// The frames of any dataset (the concept of reid/datasets/dataset.hpp, as reid_eval reads them): the
/// sequences of its protocol's gallery views form the gallery, those of its probe views the probe
/// sequences; at most `max_frames` frames a sequence (0 = all, evenly spaced otherwise). Throws what
/// the dataset's reader throws (reid::Error naming the file).
template <class Dataset>
[[nodiscard]] Data<typename Dataset::joint_set> dataset_data(const Dataset& ds, std::size_t max_frames = 0) {
  using JS = typename Dataset::joint_set;
  Data<JS> d;
  d.name = std::string(ds.kind());
  const datasets::Protocol p = ds.protocol();
  const auto in = [](const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); };
  const auto& seqs = ds.sequences();
  for (std::size_t s = 0; s < seqs.size(); ++s) {
    const bool gallery = in(p.gallery_views, seqs[s].view);
    if (!gallery && !in(p.probe_views, seqs[s].view)) continue;
    const std::vector<std::size_t> pick =
        datasets::detail::draw(seqs[s].frames, max_frames, static_cast<std::mt19937*>(nullptr));
    for (const std::size_t i : pick) {
      LabelledFrame<JS> lf;
      lf.identity = seqs[s].identity;
      lf.gallery = gallery;
      lf.sequence = s;
      lf.data = ds.frame(s, i);
      d.frames.push_back(std::move(lf));
    }
  }
  return d;
}

}  // namespace reid::bench
