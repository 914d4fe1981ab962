// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Evaluation of a method whose frames have been described, over the trials of a protocol:
// galleries enrolled from the trial's gallery picks, probes matched frame by frame, and each probe
// scored over its frames (voting, SPS Sec. II-F; for multi-shot crops the mean over the probe's shots
// of the distance to each identity's nearest gallery shot, reid::MeanScore: CPS's minimum over M x N
// lets one lucky pair decide). CMCs are computed per trial and averaged over the trials.

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "open_set_eval.hpp"
#include "reid/aggregators/aggregators.hpp"
#include "reid/datasets/dataset.hpp"
#include "reid/eval/cmc.hpp"

namespace reid_eval {

using Clock = std::chrono::steady_clock;
inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

using FrameKey = std::pair<std::size_t, std::size_t>;  // (sequence, frame)

inline std::string decision_text(std::optional<reid::IdentityId> id) {
  return id ? std::to_string(*id) : std::string("none");
}

/// How a protocol's probes are scored.
inline bool minimum_scoring(const reid::datasets::Protocol& p) { return p.group_probes_by_identity; }

/// Mean and standard deviation of values.
inline std::pair<double, double> mean_std(const std::vector<double>& v) {
  if (v.empty()) return {std::nan(""), std::nan("")};
  const double m = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return {m, v.size() > 1 ? std::sqrt(s / static_cast<double>(v.size() - 1)) : 0.0};
}

/// Evaluates signatures `sigs` (per described frame; nullopt = no signature) over `trials`.
/// `make_gallery(trial)` gives an empty gallery with enrol(id, sig) and match(sig) -> IdentityScores
/// for that trial (a learned metric is fitted on the trial's training people there).
/// `open_set`: the trials hold identities out of their galleries (hold_out, open_set_eval.hpp); the
/// closed-set figures then count only the probes of enrolled identities, and the open-set figures
/// (OpenSetTally) all probes.
template <class Sig, class MakeGallery>
reid::eval::MethodResult evaluate_trials(const std::map<FrameKey, std::optional<Sig>>& sigs,
                                         const std::vector<reid::datasets::Sequence>& seqs,
                                         const reid::datasets::Protocol& protocol,
                                         const std::vector<reid::datasets::Trial>& trials, MakeGallery make_gallery,
                                         bool open_set = false) {
  reid::eval::MethodResult r;
  OpenSetTally open;
  const bool minimum = minimum_scoring(protocol);
  std::vector<reid::eval::Cmc> frame_cmc, frame_cmc_q, probe_cmc;
  std::vector<double> rank1s, r1m;
  double matching_ms = 0;
  std::size_t matched = 0, probes = 0, frame_probes = 0;  // frame_probes: those the closed-set CMC counts
  std::string decisions;
  const auto sig_of = [&](std::size_t s, std::size_t f) -> const Sig* {
    const auto it = sigs.find({s, f});
    return it != sigs.end() && it->second ? &*it->second : nullptr;
  };
  for (std::size_t t = 0; t < trials.size(); ++t) {
    const auto& trial = trials[t];
    auto gallery = make_gallery(trial);
    for (const auto& pk : trial.gallery)
      for (std::size_t f : pk.frames)
        if (const Sig* s = sig_of(pk.sequence, f)) (void)gallery.enrol(seqs[pk.sequence].identity, *s);
    std::vector<reid::eval::Query> frames, groups, means;  // means: per sequence, MeanScore (open set)
    for (const auto& probe : trial.probes) {
      const reid::IdentityId truth = seqs[probe.front().sequence].identity;
      reid::Vote vote;
      reid::MeanScore mins;  // multi-shot: mean over the shots of the nearest gallery shot
      auto vacc = vote.start();
      auto macc = mins.start();
      auto oacc = mins.start();  // open set, single-shot scoring: the distance per sequence
      for (const auto& pk : probe)
        for (std::size_t f : pk.frames) {
          const Sig* s = sig_of(pk.sequence, f);
          if (!s) continue;
          const auto t0 = Clock::now();
          auto scores = gallery.match(*s);
          matching_ms += ms_since(t0);
          ++matched;
          if (minimum)
            macc.add(scores);
          else
            vacc.add(scores);
          if (open_set && !minimum) oacc.add(scores);
          frames.push_back({truth, std::move(scores)});
        }
      const auto miss = [&](reid::IdentityScores& sc) {  // no usable frame: the probe is a miss, not dropped
        if (!sc.ids.empty()) return;
        sc.ids = gallery.identity_ids();
        sc.scores.assign(sc.ids.size(), std::numeric_limits<float>::infinity());
      };
      auto seq_scores = minimum ? macc.result() : vacc.result();
      miss(seq_scores);
      if (open_set) {
        auto m = minimum ? seq_scores : oacc.result();
        miss(m);
        means.push_back({truth, std::move(m)});
      }
      if (t == 0)
        decisions += (decisions.empty() ? "" : " ") + std::to_string(truth) + "->" + decision_text(seq_scores.best());
      groups.push_back({truth, std::move(seq_scores)});
    }
    if (open_set) {
      const auto ids = gallery_identities(trial, seqs);
      const std::vector<reid::IdentityId> enrolled(ids.begin(), ids.end());
      std::set<reid::IdentityId> probe_ids;
      for (const auto& probe : trial.probes) probe_ids.insert(seqs[probe.front().sequence].identity);
      std::size_t held = 0;
      for (const auto id : probe_ids) held += ids.count(id) == 0;
      open.add_trial(frames, means, enrolled, held);
      // The closed-set figures: probes of enrolled identities only.
      frames = enrolled_only(frames, enrolled);
      groups = enrolled_only(groups, enrolled);
    }
    probes += groups.size();
    frame_probes += frames.size();
    if (minimum) {
      // Multi-shot: the probe (M frames of one person) is the query.
      probe_cmc.push_back(reid::eval::cmc(groups, reid::eval::Averaging::kPerSubject));
      frame_cmc_q.push_back(reid::eval::cmc(groups, reid::eval::Averaging::kPerQuery));
      rank1s.push_back(probe_cmc.back().rank1);
    } else {
      frame_cmc.push_back(reid::eval::cmc(frames, reid::eval::Averaging::kPerSubject));
      frame_cmc_q.push_back(reid::eval::cmc(frames, reid::eval::Averaging::kPerQuery));
      rank1s.push_back(frame_cmc.back().rank1);
      r1m.push_back(reid::eval::r1_multi(groups));
    }
  }
  r.cmc = reid::eval::mean_cmc(minimum ? probe_cmc : frame_cmc);
  r.cmc_per_query = reid::eval::mean_cmc(frame_cmc_q);
  r.r1_multi = r1m.empty() ? std::nan("") : mean_std(r1m).first;
  r.probes = minimum ? probes : frame_probes;
  r.sequences = probes;
  r.matching_ms_per_frame = matched ? matching_ms / static_cast<double>(matched) : 0.0;
  const auto [m, sd] = mean_std(rank1s);
  r.figures.emplace_back("rank1_mean_over_trials", m);
  r.figures.emplace_back("rank1_std_over_trials", sd);
  r.figures.emplace_back("trials", static_cast<double>(trials.size()));
  r.notes.emplace_back("scoring", minimum ? "multi-shot: mean over the probe's M shots of the distance to each "
                                            "identity's nearest gallery shot; rank-1/nAUC per probe"
                                          : "per frame; R1-Multi: vote over each probe sequence");
  r.notes.emplace_back("sequence_decisions", decisions);
  if (open_set) open.report(r);
  return r;
}

/// What a protocol's trials really drew (a protocol may ask for more shots than an identity has).
inline void note_shots(reid::eval::MethodResult& r, const reid::datasets::Protocol& p,
                       const std::vector<reid::datasets::Trial>& trials,
                       const std::vector<reid::datasets::Sequence>& seqs) {
  if (trials.empty()) return;
  std::map<reid::IdentityId, std::size_t> per_id;
  for (const auto& pk : trials.front().gallery) per_id[seqs[pk.sequence].identity] += pk.frames.size();
  std::size_t lo = std::numeric_limits<std::size_t>::max(), hi = 0;
  for (const auto& [id, n] : per_id) {
    lo = std::min(lo, n);
    hi = std::max(hi, n);
  }
  r.figures.emplace_back("gallery_shots_requested", p.gallery_shots > 0 ? p.gallery_shots : std::nan(""));
  r.figures.emplace_back("gallery_frames_per_identity_min", per_id.empty() ? 0.0 : static_cast<double>(lo));
  r.figures.emplace_back("gallery_frames_per_identity_max", static_cast<double>(hi));
  r.figures.emplace_back("gallery_identities", static_cast<double>(per_id.size()));
  r.figures.emplace_back("probe_shots_requested", p.probe_shots > 0 ? p.probe_shots : std::nan(""));
}

}  // namespace reid_eval
