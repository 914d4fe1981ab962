// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Open-set answers: a robot meets strangers, so a match may be "unknown". decide() turns one
// probe's per-identity scores (a gallery's or an aggregator's IdentityScores) into an answer under
// an OpenSetRule: the nearest identity is accepted only when its distance is at most
// `max_distance` and its relative margin to the second-best identity is at least `min_margin`.
// The streaming re-identifier (per frame and per track) and the open-set evaluation
// (reid_eval --open-set) use this one rule, so a threshold chosen by the evaluation at a given
// false-accept rate means the same thing on a robot.
//
// The relative margin is (second - best) / second: 0 when the two nearest identities are equally
// far, 1 when the best is at distance 0 or when there is no finite second best (one identity, or
// every other identity incomparable). Being relative, it does not depend on the descriptor's
// distance scale (SIFT's Euclidean distances and ORB's Hamming counts alike), as Lowe's ratio test.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>

#include "reid/core/identity_scores.hpp"

namespace reid {

/// When an answer is "unknown". The defaults accept every finite nearest identity (closed set).
/// A plain value type: safe to share between threads.
struct OpenSetRule {
  /// Largest accepted distance of the nearest identity; +infinity: no distance limit.
  float max_distance = std::numeric_limits<float>::infinity();
  /// Smallest accepted relative margin (second - best) / second, in [0, 1]; 0: no margin limit.
  float min_margin = 0.f;
};

/// Why an answer is what it is.
enum class OpenSetOutcome : std::uint8_t {
  kKnown,             ///< the nearest identity passed both limits
  kTooFar,            ///< the nearest identity's distance is above max_distance
  kAmbiguous,         ///< the margin to the second best is below min_margin
  kNoComparableScore  ///< no finite score at all (empty gallery, failed match, no common joint)
};

[[nodiscard]] constexpr std::string_view to_string(OpenSetOutcome o) noexcept {
  switch (o) {
    case OpenSetOutcome::kKnown:
      return "known";
    case OpenSetOutcome::kTooFar:
      return "unknown: too far";
    case OpenSetOutcome::kAmbiguous:
      return "unknown: ambiguous";
    case OpenSetOutcome::kNoComparableScore:
      return "unknown: no comparable score";
  }
  return "unknown outcome";
}

/// One open-set answer. `id` is set only when the outcome is kKnown; `nearest` is the nearest
/// identity whatever the outcome (empty for kNoComparableScore), so a caller can log what was
/// refused. A plain value type: safe to share between threads.
struct OpenSetAnswer {
  std::optional<IdentityId> id;                             ///< the accepted identity; empty: unknown
  std::optional<IdentityId> nearest;                        ///< the nearest identity, accepted or not
  float distance = std::numeric_limits<float>::infinity();  ///< the nearest identity's score
  float second = std::numeric_limits<float>::infinity();    ///< the second-best identity's score
  float margin = 0.f;  ///< relative margin (second - distance) / second, see the header comment
  OpenSetOutcome outcome = OpenSetOutcome::kNoComparableScore;

  [[nodiscard]] bool known() const noexcept { return outcome == OpenSetOutcome::kKnown; }
};

/// The relative margin of a best and a second-best score (see the header comment). NaN inputs
/// give 0 (the least confident margin).
[[nodiscard]] inline float relative_margin(float best, float second) noexcept {
  if (std::isnan(best) || std::isnan(second)) return 0.f;
  if (!std::isfinite(second) || best <= 0.f) return 1.f;
  if (second <= 0.f) return 0.f;
  const float m = (second - best) / second;
  return m < 0.f ? 0.f : (m > 1.f ? 1.f : m);
}

/// The open-set answer for `scores` under `rule`. Scores that are NaN or +infinity never win;
/// ties go to the first identity in `scores.ids` order (as IdentityScores::best). A score vector
/// whose status is not kOk answers kNoComparableScore. Allocation-free and noexcept.
[[nodiscard]] inline OpenSetAnswer decide(const IdentityScores& scores, const OpenSetRule& rule = {}) noexcept {
  OpenSetAnswer a;
  if (scores.status != Status::kOk) return a;
  const std::size_t n = scores.ids.size() < scores.scores.size() ? scores.ids.size() : scores.scores.size();
  constexpr float kInf = std::numeric_limits<float>::infinity();
  float best = kInf, second = kInf;
  std::optional<IdentityId> best_id;
  for (std::size_t i = 0; i < n; ++i) {
    const float s = scores.scores[i];
    if (!(s < kInf)) continue;  // NaN and +infinity
    if (s < best) {
      second = best;
      best = s;
      best_id = scores.ids[i];
    } else if (s < second) {
      second = s;
    }
  }
  if (!best_id) return a;
  a.nearest = best_id;
  a.distance = best;
  a.second = second;
  a.margin = relative_margin(best, second);
  if (!(best <= rule.max_distance))
    a.outcome = OpenSetOutcome::kTooFar;
  else if (a.margin < rule.min_margin)
    a.outcome = OpenSetOutcome::kAmbiguous;
  else {
    a.outcome = OpenSetOutcome::kKnown;
    a.id = best_id;
  }
  return a;
}

}  // namespace reid
