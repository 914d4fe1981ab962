// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The matcher of the SIFT-keypoint baseline of SPS Table I (Sec. III-A): descriptors of detected
// keypoints matched between probe and gallery with Lowe's ratio test (Lowe 2004, Sec. 7.1), the
// identity with most good matches winning. Works with any KeypointSet (any detector + descriptor)
// and any distance policy whose value_type is the rows' element type.
//
// Scores. IdentityScores are distances (smaller is better, non-negative: what the aggregators, the
// evaluation and ProductFusion expect), so an identity's count c of good matches is returned as
// 1 / (1 + c): it ranks exactly as -c would, but stays in (0, 1], so it can be averaged (MeanScore)
// and fused (ProductFusion refuses negative scores). A probe that passes the ratio test with no
// identity at all gives +infinity for every identity: the frame carries no evidence, so the Vote
// aggregator skips it (instead of voting for the first identity of a tie) and the CMC ranks the
// truth last among the tied identities (pessimistic ties).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/core/identity_scores.hpp"
#include "reid/core/keypoint_set.hpp"
#include "reid/distances/distance.hpp"

namespace reid {

/// Which descriptors the ratio test compares a probe descriptor's nearest and second-nearest
/// neighbours among.
enum class RatioPooling : unsigned char {
  /// All descriptors of the identity, over every set enrolled for it (the identity is one bag of
  /// descriptors). With many gallery frames of one person, the two nearest are often the same
  /// body point seen twice, and the ratio test rejects the match.
  kPerIdentity,
  /// Each enrolled set (gallery frame) alone; the identity's count is the largest over its sets
  /// (the nearest-neighbour rule of reid::Gallery, with "most good matches" as the similarity).
  kPerSet,
};

namespace detail {
/// The distance of one row pair as the distance policy reports it: `finish(row, 1)` (Euclidean's
/// row value is the squared L2 distance; finish takes its root), or `combine` of one value.
template <class Dist>
[[nodiscard]] float one_row_distance(const Dist& dist, float row_value) noexcept {
  if constexpr (has_combine<Dist>::value) {
    return dist.combine(&row_value, 1);
  } else {
    return dist.finish(row_value, 1);
  }
}
}  // namespace detail

/// A gallery of keypoint sets matched by brute force with Lowe's ratio test: a probe descriptor is
/// a good match for an identity when its nearest neighbour among the identity's descriptors (see
/// RatioPooling) is closer than `ratio` times the second nearest (distances as `Dist` reports one
/// row pair: L2 for Euclidean, bits for Hamming). An identity (or set) with a single descriptor has
/// no second neighbour: the test cannot be made and gives no good match. Equal nearest and second
/// distances (duplicate descriptors) fail the test (strictly below the ratio).
/// Scores: 1 / (1 + good matches) per identity, in enrolment order; every score +infinity when the
/// probe has no good match anywhere (see the file comment).
/// Thread safety: `match` and the other const members may run concurrently from any number of
/// threads; `enrol` and `remove` need exclusive access (no concurrent match).
template <class T, class Dist = typename detail::default_distance<T>::type>
class RatioTestGallery {
  static_assert(std::is_same_v<typename Dist::value_type, T>,
                "reid: the distance's value_type differs from the keypoint rows' element type; Hamming needs a "
                "binary (std::uint8_t) descriptor, Euclidean a float descriptor");

 public:
  using signature_type = KeypointSet<T>;
  using distance_type = Dist;

  struct Setting {
    float ratio = 0.8f;                                 ///< Lowe's threshold on nearest / second nearest
    RatioPooling pooling = RatioPooling::kPerIdentity;  ///< what the two nearest are taken among
  };

  RatioTestGallery() = default;
  explicit RatioTestGallery(Setting s, Dist d = Dist{}) : setting_(s), dist_(d) {}

  /// Adds the keypoint set of one frame of identity `id`. Refuses (kNoKeypoints) an empty set,
  /// (kLengthMismatch) a row length other than the gallery's and (kNonFiniteDescriptor) a row with
  /// NaN or infinite values; the gallery is unchanged then.
  [[nodiscard]] Status enrol(IdentityId id, const signature_type& set) {
    if (set.empty()) return Status::kNoKeypoints;
    if (dims_ != 0 && set.dims() != dims_) return Status::kLengthMismatch;
    if constexpr (std::is_floating_point_v<T>) {
      for (const T v : set.data())
        if (!std::isfinite(v)) return Status::kNonFiniteDescriptor;
    }
    dims_ = set.dims();
    const auto [it, inserted] = slots_.try_emplace(id, ids_.size());
    if (inserted) {
      ids_.push_back(id);
      people_.emplace_back();
    }
    Person& p = people_[it->second];
    p.rows.insert(p.rows.end(), set.data().begin(), set.data().end());
    p.set_ends.push_back(p.rows.size() / static_cast<std::size_t>(dims_));
    descriptors_ += set.size();
    return Status::kOk;
  }

  /// Removes an identity and all its sets; kUnknownIdentity when absent.
  Status remove(IdentityId id) {
    const auto it = slots_.find(id);
    if (it == slots_.end()) return Status::kUnknownIdentity;
    const std::size_t slot = it->second;
    descriptors_ -= people_[slot].rows.size() / static_cast<std::size_t>(dims_);
    ids_.erase(ids_.begin() + static_cast<std::ptrdiff_t>(slot));
    people_.erase(people_.begin() + static_cast<std::ptrdiff_t>(slot));
    slots_.clear();
    for (std::size_t i = 0; i < ids_.size(); ++i) slots_.emplace(ids_[i], i);
    if (ids_.empty()) dims_ = 0;
    return Status::kOk;
  }

  /// Per-identity scores of `probe` (1 / (1 + good matches)).
  [[nodiscard]] IdentityScores match(const signature_type& probe) const {
    IdentityScores out;
    match(probe, out);
    return out;
  }

  /// The same into `out`, reusing its capacity: no allocation once `out` has held as many
  /// identities. Status: kEmptyGallery, kNoKeypoints (empty probe), kLengthMismatch (row length
  /// other than the gallery's); every score is +infinity then. Returns out.status.
  Status match(const signature_type& probe, IdentityScores& out) const {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    out.status = Status::kOk;
    out.ids.assign(ids_.begin(), ids_.end());
    out.scores.assign(ids_.size(), kInf);
    if (ids_.empty()) return out.status = Status::kEmptyGallery;
    if (probe.empty()) return out.status = Status::kNoKeypoints;
    if (probe.dims() != dims_) return out.status = Status::kLengthMismatch;
    std::size_t total = 0;
    for (std::size_t k = 0; k < people_.size(); ++k) {
      const std::size_t c = good_matches(probe, people_[k]);
      total += c;
      out.scores[k] = 1.f / (1.f + static_cast<float>(c));
    }
    if (total == 0) std::fill(out.scores.begin(), out.scores.end(), kInf);  // no evidence anywhere
    return out.status;
  }

  /// Good matches of `probe` with identity `id` (0 when absent, empty or of another row length).
  [[nodiscard]] std::size_t good_matches(const signature_type& probe, IdentityId id) const {
    const auto it = slots_.find(id);
    if (it == slots_.end() || probe.empty() || probe.dims() != dims_) return 0;
    return good_matches(probe, people_[it->second]);
  }

  [[nodiscard]] std::size_t identities() const noexcept { return ids_.size(); }
  /// Descriptors enrolled, over all identities.
  [[nodiscard]] std::size_t size() const noexcept { return descriptors_; }
  [[nodiscard]] const std::vector<IdentityId>& identity_ids() const noexcept { return ids_; }
  [[nodiscard]] int dims() const noexcept { return dims_; }
  [[nodiscard]] const Setting& setting() const noexcept { return setting_; }
  [[nodiscard]] const Dist& distance() const noexcept { return dist_; }
  /// The descriptors enrolled for the identity at `slot` (its index in identity_ids()), every set
  /// packed in enrolment order, dims() elements per row (what io/gallery_file.hpp saves).
  [[nodiscard]] const std::vector<T>& rows_of(std::size_t slot) const noexcept { return people_[slot].rows; }
  /// The end (in rows, exclusive) of each set of the identity at `slot` within rows_of(slot).
  [[nodiscard]] const std::vector<std::size_t>& set_ends_of(std::size_t slot) const noexcept {
    return people_[slot].set_ends;
  }

 private:
  /// One identity's descriptors, all sets packed; set i is rows [set_ends[i-1], set_ends[i]).
  struct Person {
    std::vector<T> rows;
    std::vector<std::size_t> set_ends;
  };

  /// Probe descriptors passing the ratio test among rows [begin, end) of `rows`.
  std::size_t count_in(const signature_type& probe, const T* rows, std::size_t begin, std::size_t end) const {
    if (end - begin < 2) return 0;  // no second neighbour: the test cannot be made
    const auto n = static_cast<std::size_t>(dims_);
    std::size_t good = 0;
    for (std::size_t i = 0; i < probe.size(); ++i) {
      const T* p = probe.row(i);
      float d1 = std::numeric_limits<float>::infinity(), d2 = d1;  // row values: monotone in the distance
      for (std::size_t g = begin; g < end; ++g) {
        const float d = dist_.row(p, rows + g * n, dims_);
        if (d < d1) {
          d2 = d1;
          d1 = d;
        } else if (d < d2) {
          d2 = d;
        }
      }
      if (!(d2 < std::numeric_limits<float>::infinity())) continue;
      if (detail::one_row_distance(dist_, d1) < setting_.ratio * detail::one_row_distance(dist_, d2)) ++good;
    }
    return good;
  }

  std::size_t good_matches(const signature_type& probe, const Person& person) const {
    if (setting_.pooling == RatioPooling::kPerIdentity)
      return count_in(probe, person.rows.data(), 0, person.set_ends.empty() ? 0 : person.set_ends.back());
    std::size_t best = 0, begin = 0;
    for (const std::size_t end : person.set_ends) {
      best = std::max(best, count_in(probe, person.rows.data(), begin, end));
      begin = end;
    }
    return best;
  }

  Setting setting_;
  Dist dist_;
  int dims_ = 0;
  std::size_t descriptors_ = 0;
  std::vector<IdentityId> ids_;
  std::unordered_map<IdentityId, std::size_t> slots_;  // identity -> index in ids_ and people_
  std::vector<Person> people_;
};

}  // namespace reid
