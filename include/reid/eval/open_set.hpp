// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Open-set identification, evaluated as the watch-list protocol of Phillips, Grother and Micheals
// ("Evaluation methods in face recognition", Handbook of Face Recognition, 2005/2011) and of NIST's
// FRVT identification reports: some identities are held out of the gallery, every probe is
// scored, and an open-set rule (matching/open_set.hpp, the one the streaming re-identifier
// applies) accepts or refuses its nearest identity. As a threshold tau is swept:
//   DIR(tau) = detection-and-identification rate: the share of probes of enrolled identities whose
//              nearest identity is their own and is accepted at tau;
//   FAR(tau) = false-accept rate: the share of probes of held-out identities that are accepted at
//              tau (as anyone: every accepted stranger is a false alarm).
// A probe of an enrolled identity that is accepted as somebody else counts against neither rate's
// numerator (it is a misidentification, counted apart). Probes without any finite score are never
// accepted and stay in the denominators.
//
// Thresholds are exactly what decide() compares with: the distance sweep accepts a probe when its
// nearest distance is <= tau (OpenSetRule::max_distance), the margin sweep when its relative
// margin is >= tau (OpenSetRule::min_margin). Probes with equal values are accepted together, so a
// curve has one point per distinct value: no threshold separates two tied probes, and none is
// invented. Each point carries the whole OpenSetRule that produces it, so a threshold chosen at a
// false-accept rate goes into a robot's configuration as it is.
//
// Thread safety: the functions here keep no state; they may run on several threads at once.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <unordered_set>
#include <vector>

#include "reid/core/identity_scores.hpp"
#include "reid/eval/cmc.hpp"
#include "reid/matching/open_set.hpp"

namespace reid::eval {

/// Which limit of the OpenSetRule a curve sweeps; the other one stays as given.
enum class OpenSetSweep {
  kDistance,  ///< sweep max_distance upwards (accept more), min_margin fixed
  kMargin,    ///< sweep min_margin downwards (accept more), max_distance fixed
};

/// One point of an open-set curve: the rule, and what it does to the probes.
/// Thread safety: a plain value type.
struct OpenSetPoint {
  OpenSetRule rule;               ///< the rule at this point (the swept limit is the threshold)
  double dir = 0;                 ///< detection-and-identification rate; NaN without enrolled probes
  double far = 0;                 ///< false-accept rate; NaN without held-out probes
  std::size_t identified = 0;     ///< enrolled probes accepted as their own identity
  std::size_t misidentified = 0;  ///< enrolled probes accepted as another identity
  std::size_t false_accepts = 0;  ///< held-out probes accepted

  /// The swept threshold of this point (max_distance or min_margin).
  [[nodiscard]] float threshold(OpenSetSweep sweep) const noexcept {
    return sweep == OpenSetSweep::kDistance ? rule.max_distance : rule.min_margin;
  }
};

/// A whole DIR-against-FAR curve. `points` go from the strictest rule to the most lenient:
/// points[0] accepts no probe (DIR = FAR = 0; its threshold is the nearest float before the
/// first value of any probe, or -infinity / +infinity for the distance / margin sweep when no
/// probe can be accepted), then one point per distinct distance (or margin) of the probes that
/// the fixed limit lets through, so DIR, FAR and the counts are non-decreasing along the curve.
/// Thread safety: a plain value type.
struct OpenSetCurve {
  OpenSetSweep sweep = OpenSetSweep::kDistance;
  OpenSetRule fixed;                 ///< the rule given; its swept limit is replaced at each point
  std::size_t enrolled_probes = 0;   ///< probes whose identity is in the gallery (DIR's denominator)
  std::size_t held_out_probes = 0;   ///< probes whose identity is not (FAR's denominator)
  std::vector<OpenSetPoint> points;  ///< never empty
};

/// The curve of `probes` (one Query per probe frame, or per probe sequence after an aggregator whose
/// scores are distances, e.g. MeanScore) against a gallery that enrolled the identities `enrolled`:
/// a probe is of an enrolled identity when its truth is in `enrolled`, of a held-out one otherwise.
/// `fixed` gives the limit that is not swept (its swept limit is ignored); the default sweeps the
/// distance with no margin limit. Each probe is decided once with decide(), so the ties and
/// degenerate scores are handled as a robot's answers are (NaN and +infinity never win).
[[nodiscard]] inline OpenSetCurve open_set_curve(const std::vector<Query>& probes,
                                                 const std::vector<IdentityId>& enrolled,
                                                 OpenSetSweep sweep = OpenSetSweep::kDistance,
                                                 const OpenSetRule& fixed = {}) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  OpenSetCurve c;
  c.sweep = sweep;
  c.fixed = fixed;
  const std::unordered_set<IdentityId> gallery(enrolled.begin(), enrolled.end());
  // What each probe can contribute: its key (the value compared with the threshold, oriented so
  // that a larger threshold accepts more) and the class of an acceptance.
  enum class Kind { kIdentified, kMisidentified, kFalseAccept };
  struct Candidate {
    float key;
    Kind kind;
  };
  std::vector<Candidate> cand;
  cand.reserve(probes.size());
  OpenSetRule open = fixed;  // the swept limit wide open: what the fixed limit alone lets through
  if (sweep == OpenSetSweep::kDistance)
    open.max_distance = kInf;
  else
    open.min_margin = 0.f;
  for (const Query& q : probes) {
    const bool known = gallery.count(q.truth) != 0;
    ++(known ? c.enrolled_probes : c.held_out_probes);
    const OpenSetAnswer a = decide(q.scores, open);
    if (!a.known()) continue;  // refused whatever the swept threshold
    const Kind kind = !known ? Kind::kFalseAccept : (*a.id == q.truth ? Kind::kIdentified : Kind::kMisidentified);
    // The margin sweep accepts margin >= tau: the key -margin makes both sweeps "key <= tau'".
    cand.push_back({sweep == OpenSetSweep::kDistance ? a.distance : -a.margin, kind});
  }
  std::sort(cand.begin(), cand.end(), [](const Candidate& x, const Candidate& y) { return x.key < y.key; });

  const auto rate = [](std::size_t k, std::size_t n) {
    return n ? static_cast<double>(k) / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
  };
  const auto point_at = [&](float key, std::size_t id, std::size_t mis, std::size_t fa) {
    OpenSetPoint p;
    p.rule = fixed;
    if (sweep == OpenSetSweep::kDistance)
      p.rule.max_distance = key;
    else
      p.rule.min_margin = key == 0.f ? 0.f : -key;  // no -0 in a configuration
    p.identified = id;
    p.misidentified = mis;
    p.false_accepts = fa;
    p.dir = rate(id, c.enrolled_probes);
    p.far = rate(fa, c.held_out_probes);
    return p;
  };
  // The point that accepts nobody: just before the first key.
  c.points.push_back(point_at(cand.empty() ? -kInf : std::nextafter(cand.front().key, -kInf), 0, 0, 0));
  std::size_t id = 0, mis = 0, fa = 0;
  for (std::size_t i = 0; i < cand.size(); ++i) {
    switch (cand[i].kind) {
      case Kind::kIdentified:
        ++id;
        break;
      case Kind::kMisidentified:
        ++mis;
        break;
      case Kind::kFalseAccept:
        ++fa;
        break;
    }
    if (i + 1 == cand.size() || cand[i + 1].key != cand[i].key) c.points.push_back(point_at(cand[i].key, id, mis, fa));
  }
  return c;
}

/// The operating point of a curve at a target false-accept rate.
/// Thread safety: a plain value type.
struct OpenSetOperatingPoint {
  double target_far = 0;  ///< the target asked for
  OpenSetPoint point;     ///< the chosen point: its rule is the configuration to use
  /// True when no threshold with FAR <= target accepts any probe (the first held-out probe comes
  /// before, or ties with, every acceptance that would count): the point is points[0], DIR = 0.
  bool rejects_all = false;
};

/// DIR at a false-accept rate: the most lenient point of `curve` whose FAR is at most
/// `target_far` (FAR <= target, never above it; FAR only grows along the curve, so this is also
/// the point of highest DIR under the target). Empty when FAR is undefined (the curve has no
/// held-out probe) or `target_far` is NaN or negative. A target of 1 or more picks the last point.
[[nodiscard]] inline std::optional<OpenSetOperatingPoint> dir_at_far(const OpenSetCurve& curve, double target_far) {
  if (curve.held_out_probes == 0 || !(target_far >= 0.0) || curve.points.empty()) return std::nullopt;
  std::size_t k = 0;
  for (std::size_t i = 0; i < curve.points.size(); ++i)
    if (curve.points[i].far <= target_far) k = i;  // non-decreasing: the last one that fits
  OpenSetOperatingPoint op;
  op.target_far = target_far;
  op.point = curve.points[k];
  op.rejects_all = op.point.identified + op.point.misidentified + op.point.false_accepts == 0;
  return op;
}

}  // namespace reid::eval
