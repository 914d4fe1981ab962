// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
//
// reid_eval's keypoint methods (keypoint_methods.hpp): the SIFT-keypoint baseline's pipeline, compiled
// here. Timing as the other methods report it: extraction ms per described frame (detection and
// description), matching ms per matched probe frame (the ratio test against the whole gallery).

#include "keypoint_methods.hpp"

#include <map>
#include <memory>
#include <utility>

#include "evaluate.hpp"
#include "reid/opencv/sift_detector.hpp"
#include "reid/pipeline/keypoint_pipeline.hpp"

namespace reid_eval {

namespace {

using SiftKeypoints = reid::KeypointPipeline<reid::opencv::SiftDetector>;

/// One keypoint method: its pipeline and the keypoint sets of the frames it described.
struct KeypointMethod {
  using Sig = SiftKeypoints::signature_type;
  std::string name;
  SiftKeypoints pipeline;
  SiftKeypoints::Extraction scratch;
  std::map<FrameKey, std::optional<Sig>> sigs;
  double extraction_ms = 0;
  std::size_t extracted = 0, failed = 0, keypoints = 0;
  std::map<reid::Status, std::size_t> rejected;  // why frames gave no keypoint set

  void extract(const reid::Frame<JS>& f, FrameKey key) {
    const auto t0 = Clock::now();
    const reid::Status s = pipeline.extract(f, scratch);
    extraction_ms += ms_since(t0);
    ++extracted;
    if (s == reid::Status::kOk) {
      keypoints += scratch.signature.size();
      sigs[key] = scratch.signature;
    } else {
      sigs[key] = std::nullopt;
      ++failed;
      ++rejected[s];
    }
  }

  reid::eval::MethodResult evaluate(const std::vector<reid::datasets::Sequence>& seqs,
                                    const reid::datasets::Protocol& p, const std::vector<reid::datasets::Trial>& trials,
                                    const Options& o) const {
    if (o.flann)
      throw reid::Error(name, 0, "--matcher flann: this method matches by brute force only (use --matcher bruteforce)");
    auto r = evaluate_trials(
        sigs, seqs, p, trials, [&](const reid::datasets::Trial&) { return pipeline.make_gallery(); }, o.open_set);
    r.method = name;
    r.extraction_ms_per_frame = extracted ? extraction_ms / static_cast<double>(extracted) : 0.0;
    r.figures.emplace_back("frames_extracted", static_cast<double>(extracted));
    r.figures.emplace_back("frames_without_signature", static_cast<double>(failed));
    const std::size_t with = extracted - failed;
    r.figures.emplace_back("keypoints_per_frame",
                           with ? static_cast<double>(keypoints) / static_cast<double>(with) : 0.0);
    r.figures.emplace_back("ratio", static_cast<double>(pipeline.matching.ratio));
    for (const auto& [status, count] : rejected)
      r.figures.emplace_back(std::string("rejected: ") + reid::to_string(status), static_cast<double>(count));
    r.notes.emplace_back("keypoint_scores", "1 / (1 + good matches) per identity; +inf for all when no good match");
    return r;
  }
};

struct Entry {
  const char* name;
  const char* what;
  reid::RatioPooling pooling;
};
const Entry kEntries[] = {
    {"sift-keypoints",
     "OpenCV SIFT keypoints in the person mask, Lowe ratio test (0.8) within each identity, most good matches wins",
     reid::RatioPooling::kPerIdentity},
    {"sift-keypoints-set", "as sift-keypoints, ratio test within each gallery frame, its best frame counts",
     reid::RatioPooling::kPerSet},
};

}  // namespace

std::vector<MethodInfo> keypoint_method_list() {
  std::vector<MethodInfo> out;
  for (const auto& e : kEntries) out.push_back({e.name, e.what, true, false, false});
  return out;
}

std::optional<SpsRunner> make_keypoint_method(const std::string& name) {
  for (const auto& e : kEntries) {
    if (name != e.name) continue;
    auto m = std::make_shared<KeypointMethod>();
    m->name = name;
    m->pipeline.matching.pooling = e.pooling;
    SpsRunner r;
    r.name = name;
    r.extract = [m](const reid::Frame<JS>& f, FrameKey key) { m->extract(f, key); };
    r.set_radius = [](float) {};  // no joints: the metric radius R of Eq. 1 does not apply
    r.evaluate = [m](const std::vector<reid::datasets::Sequence>& seqs, const reid::datasets::Protocol& p,
                     const std::vector<reid::datasets::Trial>& trials,
                     const Options& o) { return m->evaluate(seqs, p, trials, o); };
    return r;
  }
  return std::nullopt;
}

}  // namespace reid_eval
