// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Skeleton-only re-identification methods for reid_eval (PCM Sec. VII and a richer descriptor):
//   skeleton-d13  the paper's 13 elements per frame, nearest neighbour (Euclidean) over every
//                 gallery frame; R1-Multi by voting over the probe sequence's frames (reid::Vote),
//                 as the paper's "R1 Multi".
//   skeleton      SkeletonDistances (every joint pair) in the gallery's discriminant space
//                 (within-person covariance whitened, between-person directions kept), nearest
//                 gallery frame; R1-Multi by voting over the probe's frames (reid::Vote), as R1-Multi
//                 is defined (PCM Sec. VIII, SPS Sec. II-F); the sequence aggregate (per identity
//                 the mean, or median, of the frames' distances) is in the notes.
// Ground plane (skeleton-d13 only): the sequence's own when the data gives one, else fitted to the
// sequence's feet (reid::pcm::FootGroundPlane).
// Open set (reid_eval --open-set): given an OpenSetTally, the trial's curves go there and the
// closed-set figures count only the probes of enrolled identities.
// Header-only; includes reid headers, open_set_eval.hpp and the standard library only.

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "open_set_eval.hpp"
#include "reid/aggregators/aggregators.hpp"
#include "reid/core/identity_scores.hpp"
#include "reid/core/skeleton.hpp"
#include "reid/eval/cmc.hpp"
#include "reid/pcm/ground_plane.hpp"
#include "reid/pcm/skeleton_descriptor.hpp"
#include "reid/pcm/skeleton_gallery.hpp"

namespace reid_eval {

/// One sequence of one person.
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
template <class JS>
struct SkeletonSequence {
  reid::IdentityId identity = 0;
  std::string name;  ///< e.g. "sub3/run2", "s02_e02 walk"
  std::vector<reid::Skeleton<JS>> frames;
  std::optional<Eigen::Vector4f> ground_plane;  ///< a x + b y + c z + d = 0, when the data gives it
};

/// The skeleton methods: name and one-line description.
inline const std::vector<std::pair<std::string, std::string>>& skeleton_method_list() {
  static const std::vector<std::pair<std::string, std::string>> m = {
      {"skeleton", "all joint-pair distances, gallery-learned discriminant metric (LDA), nearest frame, voting"},
      {"skeleton-d13", "PCM Sec. VII 13-element skeleton descriptor, nearest neighbour (Euclidean), voting"},
  };
  return m;
}

namespace detail {
using Clock = std::chrono::steady_clock;
inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

inline std::string percent(double v) {
  if (!(v == v)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", 100.0 * v);
  return buf;
}

/// Per-frame descriptors of one sequence (frames whose descriptor fails are counted, not kept).
template <class Desc, class JS>
struct Extracted {
  std::vector<typename Desc::Vector> frames;
  std::map<reid::Status, std::size_t> rejected;
  reid::pcm::PlaneQuality plane = reid::pcm::PlaneQuality::kNone;
};

template <class Desc, class JS>
Extracted<Desc, JS> extract(const Desc& desc, const SkeletonSequence<JS>& seq) {
  Extracted<Desc, JS> out;
  reid::pcm::GroundPlane plane;
  if constexpr (Desc::kNeedsGroundPlane) {
    reid::pcm::GroundPlaneFit fit;
    if (seq.ground_plane) {
      reid::pcm::GivenGroundPlane given;
      given.setting.coefficients = *seq.ground_plane;
      auto acc = given.template start<JS>();
      for (const auto& s : seq.frames) acc.add(s);
      fit = acc.result();
    } else {
      auto acc = reid::pcm::FootGroundPlane{}.template start<JS>();
      for (const auto& s : seq.frames) acc.add(s);
      fit = acc.result();
    }
    plane = fit.plane;
    out.plane = fit.quality;
  }
  out.frames.reserve(seq.frames.size());
  typename Desc::Vector v;
  for (const auto& s : seq.frames) {
    const reid::Status st = desc(s, plane, v);
    if (st == reid::Status::kOk)
      out.frames.push_back(v);
    else
      ++out.rejected[st];
  }
  return out;
}

inline const char* quality_name(reid::pcm::PlaneQuality q) {
  switch (q) {
    case reid::pcm::PlaneQuality::kGiven:
      return "given";
    case reid::pcm::PlaneQuality::kFitted:
      return "fitted";
    case reid::pcm::PlaneQuality::kFromBodyAxis:
      return "body-axis";
    case reid::pcm::PlaneQuality::kNone:
      return "none";
  }
  return "?";
}

/// The whole evaluation for one descriptor and one gallery metric.
template <class Desc, class JS>
reid::eval::MethodResult evaluate(const Desc& desc, reid::pcm::SkeletonMetric metric, bool sequence_by_vote,
                                  const std::string& method, const std::string& dataset,
                                  const std::vector<SkeletonSequence<JS>>& gallery_seqs,
                                  const std::vector<SkeletonSequence<JS>>& probe_seqs, OpenSetTally* open) {
  constexpr int D = Desc::dims;
  using Vec = typename Desc::Vector;
  reid::eval::MethodResult r;
  r.method = method;
  r.dataset = dataset;
  std::map<reid::Status, std::size_t> rejected;
  std::map<reid::pcm::PlaneQuality, std::size_t> planes;
  std::size_t extracted = 0;
  double extraction_ms = 0;

  typename reid::pcm::SkeletonGallery<D>::Setting gs;
  gs.metric = metric;
  reid::pcm::SkeletonGallery<D> gallery(gs);
  std::vector<Vec> gallery_means;  // the "averaged per sequence" reference (notes)
  std::vector<reid::IdentityId> gallery_mean_ids;
  std::size_t empty_gallery = 0;
  for (const auto& seq : gallery_seqs) {
    const auto t0 = Clock::now();
    auto ex = extract(desc, seq);
    extraction_ms += ms_since(t0);
    extracted += seq.frames.size();
    for (const auto& [st, n] : ex.rejected) rejected[st] += n;
    if constexpr (Desc::kNeedsGroundPlane) ++planes[ex.plane];
    if (gallery.enrol(seq.identity, ex.frames) != reid::Status::kOk) {
      ++empty_gallery;
      continue;
    }
    Vec m;
    (void)reid::pcm::sequence_mean<D>(ex.frames, m);
    gallery_means.push_back(m);
    gallery_mean_ids.push_back(seq.identity);
  }

  std::vector<reid::eval::Query> frames, sequences, votes, means, medians;
  Eigen::VectorXf projected;
  double matching_ms = 0;
  std::size_t matched = 0;
  reid::IdentityScores scores, seq_scores;
  const reid::Vote vote;
  std::string decisions;
  const auto miss = [&](reid::IdentityScores& s) {
    s.ids = gallery.identity_ids();
    s.scores.assign(s.ids.size(), std::numeric_limits<float>::infinity());
    s.status = reid::Status::kOk;
  };
  for (const auto& seq : probe_seqs) {
    const auto t0 = Clock::now();
    auto ex = extract(desc, seq);
    extraction_ms += ms_since(t0);
    extracted += seq.frames.size();
    for (const auto& [st, n] : ex.rejected) rejected[st] += n;
    if constexpr (Desc::kNeedsGroundPlane) ++planes[ex.plane];
    auto acc = vote.start();
    std::vector<std::vector<float>> per_id(gallery.identity_ids().size());
    for (const auto& v : ex.frames) {
      const auto t1 = Clock::now();
      gallery.match_frame(v, scores, projected);
      matching_ms += ms_since(t1);
      ++matched;
      acc.add(scores);
      for (std::size_t i = 0; i < per_id.size() && i < scores.scores.size(); ++i) per_id[i].push_back(scores.scores[i]);
      frames.push_back({seq.identity, scores});
    }
    {  // the median of the frames' distances (kMedianDistance), for the notes
      reid::IdentityScores md;
      miss(md);
      for (std::size_t i = 0; i < per_id.size(); ++i)
        if (!per_id[i].empty()) md.scores[i] = reid::pcm::detail::median_in_place(per_id[i].begin(), per_id[i].end());
      medians.push_back({seq.identity, md});
    }
    reid::IdentityScores vs = acc.result();
    if (vs.status != reid::Status::kOk || vs.ids.empty()) miss(vs);
    votes.push_back({seq.identity, vs});
    // Sequence aggregate: per identity, the mean of the frames' distances.
    gallery.match_sequence(ex.frames, seq_scores);
    if (seq_scores.status != reid::Status::kOk) miss(seq_scores);
    sequences.push_back({seq.identity, seq_scores});
    // The reference: the mean of the probe's frames, nearest gallery mean (Euclidean).
    reid::IdentityScores ms;
    ms.ids = gallery.identity_ids();
    ms.scores.assign(ms.ids.size(), std::numeric_limits<float>::infinity());
    Vec pm;
    if (reid::pcm::sequence_mean<D>(ex.frames, pm) == reid::Status::kOk)
      for (std::size_t g = 0; g < gallery_means.size(); ++g)
        for (std::size_t i = 0; i < ms.ids.size(); ++i)
          if (ms.ids[i] == gallery_mean_ids[g]) ms.scores[i] = std::min(ms.scores[i], (gallery_means[g] - pm).norm());
    means.push_back({seq.identity, ms});
    const auto& decided = sequence_by_vote ? vs : seq_scores;
    const auto best = decided.best();
    decisions += (decisions.empty() ? "" : " ") + std::to_string(seq.identity) + "->" +
                 (best ? std::to_string(*best) : std::string("none"));
  }
  if (open) {
    std::set<reid::IdentityId> ids, held;
    for (const auto& seq : gallery_seqs) ids.insert(seq.identity);
    for (const auto& seq : probe_seqs)
      if (!ids.count(seq.identity)) held.insert(seq.identity);
    const std::vector<reid::IdentityId> enrolled(ids.begin(), ids.end());
    open->add_trial(frames, sequences, enrolled, held.size());  // sequences: mean of the frames' distances
    for (auto* q : {&frames, &sequences, &votes, &means, &medians}) *q = enrolled_only(*q, enrolled);
  }
  r.cmc = reid::eval::cmc(frames, reid::eval::Averaging::kPerSubject);
  r.cmc_per_query = reid::eval::cmc(frames, reid::eval::Averaging::kPerQuery);
  const double r1_vote = reid::eval::r1_multi(votes), r1_seq = reid::eval::r1_multi(sequences);
  r.r1_multi = sequence_by_vote ? r1_vote : r1_seq;
  r.probes = frames.size();
  r.sequences = probe_seqs.size();
  r.extraction_ms_per_frame = extracted ? extraction_ms / static_cast<double>(extracted) : 0.0;
  r.matching_ms_per_frame = matched ? matching_ms / static_cast<double>(matched) : 0.0;
  r.notes.emplace_back(
      "r1_multi_by", sequence_by_vote ? "vote over frames (reid::Vote)" : "mean of the frames' distances per identity");
  r.notes.emplace_back("r1_multi_vote_percent", percent(r1_vote));
  r.notes.emplace_back("r1_multi_mean_distance_percent", percent(r1_seq));
  r.notes.emplace_back("r1_multi_median_distance_percent", percent(reid::eval::r1_multi(medians)));
  r.notes.emplace_back("r1_multi_sequence_mean_euclidean_percent", percent(reid::eval::r1_multi(means)));
  r.notes.emplace_back("descriptor_dims", std::to_string(D));
  r.notes.emplace_back("gallery_sequences", std::to_string(gallery.sequences()));
  r.notes.emplace_back("gallery_sequences_without_frames", std::to_string(empty_gallery));
  r.notes.emplace_back("frames_read", std::to_string(extracted));
  for (const auto& [st, n] : rejected)
    r.notes.emplace_back(std::string("rejected: ") + reid::to_string(st), std::to_string(n));
  for (const auto& [q, n] : planes)
    r.notes.emplace_back(std::string("ground_plane: ") + quality_name(q), std::to_string(n));
  r.notes.emplace_back("sequence_decisions", decisions);
  return r;
}
}  // namespace detail

/// Runs skeleton method `method` ("skeleton" or "skeleton-d13", see skeleton_method_list()) with
/// `gallery` sequences enrolled and `probes` matched. Per-frame CMC over every probe frame with a
/// descriptor (frames without one are counted in the notes); R1-Multi per probe sequence, a
/// sequence without any usable frame counting as a miss. Throws std::invalid_argument for an
/// unknown method name. `open`: an open-set run (probes of identities the gallery lacks), whose
/// curves go to `*open`; the closed-set figures then count the probes of enrolled identities only.
template <class JS>
reid::eval::MethodResult run_skeleton_method(const std::string& method, const std::string& dataset_name,
                                             const std::vector<SkeletonSequence<JS>>& gallery,
                                             const std::vector<SkeletonSequence<JS>>& probes,
                                             OpenSetTally* open = nullptr) {
  if (method == "skeleton")
    return detail::evaluate(reid::pcm::SkeletonDistances<JS>{}, reid::pcm::SkeletonMetric::kDiscriminant, true, method,
                            dataset_name, gallery, probes, open);
  if (method == "skeleton-d13")
    return detail::evaluate(reid::pcm::SkeletonD13<JS>{}, reid::pcm::SkeletonMetric::kEuclidean, true, method,
                            dataset_name, gallery, probes, open);
  throw std::invalid_argument("reid_eval: unknown skeleton method '" + method + "'");
}

}  // namespace reid_eval
