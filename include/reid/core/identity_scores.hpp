// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "reid/core/error.hpp"

namespace reid {

/// Identity label of an enrolled person. Every value is a valid id: "no identity" is an empty
/// std::optional, never a sentinel.
using IdentityId = std::int64_t;

/// Per-identity scores of one probe: `scores[i]` is the distance to identity `ids[i]`
/// (smaller is better; +infinity when the identity has no comparable signature). This is what
/// galleries return and aggregators and the evaluation consume. A plain value type; `clear()`
/// keeps the capacity, so a reused object does not allocate in the steady state.
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
struct IdentityScores {
  Status status = Status::kOk;
  std::vector<IdentityId> ids;
  std::vector<float> scores;

  /// The identity with the smallest finite score; empty when there is none (no identity, or
  /// all scores infinite). Ties go to the first in `ids` order.
  [[nodiscard]] std::optional<IdentityId> best() const noexcept {
    std::optional<IdentityId> id;
    float s = std::numeric_limits<float>::infinity();
    const std::size_t n = ids.size() < scores.size() ? ids.size() : scores.size();
    for (std::size_t i = 0; i < n; ++i)
      if (scores[i] < s) {
        s = scores[i];
        id = ids[i];
      }
    return id;
  }
  /// The score of identity `id`; empty when `id` is not among `ids`.
  [[nodiscard]] std::optional<float> score_of(IdentityId id) const noexcept {
    const std::size_t n = ids.size() < scores.size() ? ids.size() : scores.size();
    for (std::size_t i = 0; i < n; ++i)
      if (ids[i] == id) return scores[i];
    return std::nullopt;
  }
  [[nodiscard]] std::size_t size() const noexcept { return ids.size(); }
  /// Empties ids and scores (capacity kept) and resets the status to kOk.
  void clear() noexcept {
    status = Status::kOk;
    ids.clear();
    scores.clear();
  }
};

}  // namespace reid
