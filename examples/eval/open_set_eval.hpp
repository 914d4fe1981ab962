// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// reid_eval --open-set: the watch-list protocol (reid/eval/open_set.hpp) over a protocol's trials.
// Each trial keeps its probes but loses the gallery picks of K identities drawn at random
// (hold_out); every method then enrols the smaller gallery and scores all probes. Per trial, the
// DIR-against-FAR curve of the per-frame answers (and of the per-sequence answers, the mean of the
// frames' distances per identity, MeanScore) gives DIR at FAR 1 % and 10 % and the max_distance
// that gives them; figures are means (and standard deviations) over the trials.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "reid/datasets/dataset.hpp"
#include "reid/eval/cmc.hpp"
#include "reid/eval/open_set.hpp"

namespace reid_eval {

/// Held-out share when --held-out is not given: 30 % of the trial's gallery identities (at least one).
inline constexpr double kDefaultHeldOutShare = 0.3;
/// The FAR targets reid_eval reports.
inline constexpr double kOpenSetTargets[] = {0.01, 0.10};

/// Identities a trial holds out: `requested` when given (> 0), else kDefaultHeldOutShare of `n`,
/// rounded down, at least 1.
[[nodiscard]] inline std::size_t held_out_count(std::size_t n, int requested) {
  if (requested > 0) return static_cast<std::size_t>(requested);
  return std::max<std::size_t>(1, static_cast<std::size_t>(kDefaultHeldOutShare * static_cast<double>(n)));
}

/// The gallery identities of a trial (those with a gallery pick).
[[nodiscard]] inline std::set<reid::IdentityId> gallery_identities(const reid::datasets::Trial& t,
                                                                   const std::vector<reid::datasets::Sequence>& seqs) {
  std::set<reid::IdentityId> out;
  for (const auto& pk : t.gallery) out.insert(seqs[pk.sequence].identity);
  return out;
}

/// Removes from every trial the gallery picks of `requested` identities (0: the default share),
/// drawn per trial from a generator seeded with `seed` and the trial's index, so a run is
/// reproducible and each trial holds out others. Returns the held-out identities per trial, or an
/// error message when a trial has too few identities (identification needs at least 2 enrolled).
[[nodiscard]] inline std::pair<std::vector<std::vector<reid::IdentityId>>, std::string> hold_out(
    std::vector<reid::datasets::Trial>& trials, const std::vector<reid::datasets::Sequence>& seqs, int requested,
    std::uint64_t seed) {
  std::vector<std::vector<reid::IdentityId>> out;
  for (std::size_t t = 0; t < trials.size(); ++t) {
    const auto ids_set = gallery_identities(trials[t], seqs);
    const std::vector<reid::IdentityId> ids(ids_set.begin(), ids_set.end());
    const std::size_t k = held_out_count(ids.size(), requested);
    if (ids.size() < k + 2)
      return {{},
              "a trial has " + std::to_string(ids.size()) + " gallery identities: holding out " + std::to_string(k) +
                  " leaves " + (ids.size() > k ? std::to_string(ids.size() - k) : std::string("none")) +
                  ", and open-set identification needs at least 2 enrolled" +
                  (ids.size() >= 3 ? "; give --held-out " + std::to_string(ids.size() - 2) + " or fewer"
                                   : "; it needs at least 3 identities")};
    // A generator per trial: the draw of trial t does not depend on how many trials there are.
    std::seed_seq ss{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                     static_cast<std::uint32_t>(t), 0x0be5e7u};
    std::mt19937_64 rng(ss);
    auto shuffled = ids;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    shuffled.resize(k);
    std::sort(shuffled.begin(), shuffled.end());
    auto& g = trials[t].gallery;
    g.erase(std::remove_if(g.begin(), g.end(),
                           [&](const reid::datasets::Pick& pk) {
                             return std::binary_search(shuffled.begin(), shuffled.end(), seqs[pk.sequence].identity);
                           }),
            g.end());
    out.push_back(std::move(shuffled));
  }
  return {std::move(out), {}};
}

/// The queries whose true identity is enrolled: what the closed-set figures (CMC, R1-Multi) see
/// in an open-set run.
[[nodiscard]] inline std::vector<reid::eval::Query> enrolled_only(const std::vector<reid::eval::Query>& q,
                                                                  const std::vector<reid::IdentityId>& enrolled) {
  std::vector<reid::eval::Query> out;
  for (const auto& x : q)
    if (std::find(enrolled.begin(), enrolled.end(), x.truth) != enrolled.end()) out.push_back(x);
  return out;
}

/// The open-set figures of one method, gathered trial by trial.
/// Thread safety: a plain value type; mutation needs exclusive access.
struct OpenSetTally {
  /// Per level ("frame", "sequence"), per trial: the distance curve.
  std::vector<reid::eval::OpenSetCurve> frame, sequence;
  std::size_t held_out_identities = 0, enrolled_identities = 0;  // summed over trials

  void add_trial(const std::vector<reid::eval::Query>& frames, const std::vector<reid::eval::Query>& sequences,
                 const std::vector<reid::IdentityId>& enrolled, std::size_t held_out) {
    frame.push_back(reid::eval::open_set_curve(frames, enrolled));
    sequence.push_back(reid::eval::open_set_curve(sequences, enrolled));
    enrolled_identities += enrolled.size();
    held_out_identities += held_out;
  }

  /// Appends the figures to `r`: per level and target, DIR, the achieved FAR and max_distance
  /// (mean and standard deviation over the trials that have held-out probes), and how many trials
  /// could meet the target only by refusing everyone.
  void report(reid::eval::MethodResult& r) const {
    const double trials = static_cast<double>(frame.size());
    r.figures.emplace_back("open_set_trials", trials);
    r.figures.emplace_back("open_set_enrolled_identities",
                           trials > 0 ? static_cast<double>(enrolled_identities) / trials : 0.0);
    r.figures.emplace_back("open_set_held_out_identities",
                           trials > 0 ? static_cast<double>(held_out_identities) / trials : 0.0);
    for (const auto& [level, curves] :
         {std::pair<const char*, const std::vector<reid::eval::OpenSetCurve>*>{"frame", &frame},
          {"sequence", &sequence}}) {
      std::size_t enrolled = 0, held = 0;
      for (const auto& c : *curves) {
        enrolled += c.enrolled_probes;
        held += c.held_out_probes;
      }
      const std::string p = std::string("open_set_") + level + "_";
      r.figures.emplace_back(p + "enrolled_probes", static_cast<double>(enrolled));
      r.figures.emplace_back(p + "held_out_probes", static_cast<double>(held));
      for (const double target : kOpenSetTargets) {
        std::vector<double> dir, far, thr;
        std::size_t reject_all = 0;
        for (const auto& c : *curves)
          if (const auto op = reid::eval::dir_at_far(c, target)) {
            dir.push_back(op->point.dir);
            far.push_back(op->point.far);
            thr.push_back(op->point.rule.max_distance);
            reject_all += op->rejects_all;
          }
        const std::string t = p + (target < 0.05 ? "far1_" : "far10_");
        const auto dm = mean_of(dir), fm = mean_of(far), tm = mean_of(thr);
        r.figures.emplace_back(t + "dir", dm.first);
        r.figures.emplace_back(t + "dir_std", dm.second);
        r.figures.emplace_back(t + "far_achieved", fm.first);
        r.figures.emplace_back(t + "max_distance", tm.first);
        r.figures.emplace_back(t + "max_distance_std", tm.second);
        r.figures.emplace_back(t + "trials", static_cast<double>(dir.size()));
        r.figures.emplace_back(t + "trials_rejecting_all", static_cast<double>(reject_all));
      }
    }
    r.notes.emplace_back("open_set",
                         "watch-list protocol (Phillips et al.; NIST FRVT): DIR = share of enrolled "
                         "identities' probes identified and accepted, FAR = share of held-out identities' "
                         "probes accepted; rule: nearest distance <= max_distance (no margin limit); the "
                         "threshold is the most lenient with FAR <= target; frame = per-frame answers, "
                         "sequence = mean of the frames' distances per identity (MeanScore)");
  }

 private:
  /// Mean and sample standard deviation; NaN for none, a NaN value (no enrolled probe) kept out.
  static std::pair<double, double> mean_of(const std::vector<double>& v) {
    std::vector<double> f;
    for (double x : v)
      if (!std::isnan(x)) f.push_back(x);
    if (f.empty()) return {std::nan(""), std::nan("")};
    double m = 0;
    for (double x : f) m += x;
    m /= static_cast<double>(f.size());
    double s = 0;
    for (double x : f) s += (x - m) * (x - m);
    return {m, f.size() > 1 ? std::sqrt(s / static_cast<double>(f.size() - 1)) : 0.0};
  }
};

}  // namespace reid_eval
