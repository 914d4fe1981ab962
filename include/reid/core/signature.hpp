// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <algorithm>
#include <cstring>
#include <vector>

#include "reid/core/assert.hpp"
#include "reid/core/joint_mask.hpp"
#include "reid/core/joint_set.hpp"
#include "reid/core/joint_set_check.hpp"

namespace reid {

/// Skeleton-based Person Signature (SPS Eq. 3 / 4): a joint mask plus the descriptor rows of
/// the joints in the mask, packed contiguously in ascending joint order (one allocation).
/// T is the descriptor element type (float for real descriptors, std::uint8_t for packed
/// binary ones); JS the joint set, so signatures of different joint sets are different types.
/// A value type: const members are safe to call concurrently; mutation needs exclusive access.
template <class T, class JS>
class Signature {
 public:
  // One reid: message, naming the missing member, when JS is not a joint set (the check
  // static_asserts itself; `|| true` keeps this assert from adding a second message).
  static_assert(check_joint_set<JS>() || true);
  using value_type = T;
  using joint_set = JS;

  Signature() = default;
  /// An empty signature for rows of `dims` elements.
  explicit Signature(int dims) : dims_(dims) { REID_CHECK(dims > 0, "descriptor length must be positive"); }

  /// Empties the signature for rows of `dims` elements, keeping the capacity (a reused
  /// signature does not allocate in the steady state).
  void reset(int dims) {
    REID_CHECK(dims > 0, "descriptor length must be positive");
    dims_ = dims;
    mask_ = JointMask{};
    rows_.clear();
  }
  /// Reserves room for `joints` rows.
  void reserve(int joints) { rows_.reserve(static_cast<std::size_t>(joints) * static_cast<std::size_t>(dims_)); }

  /// Adds the row of joint j (joints must be added in ascending order, each once).
  void push_row(int j, const T* row) {
    REID_CHECK(j >= 0 && j < detail::joint_count_or_one<JS>(), "joint index out of range");
    REID_CHECK(mask_.bits() >> j == 0, "rows must be added in ascending joint order, once each");
    mask_.set(j);
    rows_.insert(rows_.end(), row, row + dims_);
  }

  [[nodiscard]] JointMask mask() const noexcept { return mask_; }
  [[nodiscard]] int dims() const noexcept { return dims_; }
  [[nodiscard]] int joints() const noexcept { return mask_.count(); }
  [[nodiscard]] bool empty() const noexcept { return mask_.empty(); }
  [[nodiscard]] bool has(int j) const noexcept { return mask_.test(j); }
  /// Row of joint j; precondition has(j).
  [[nodiscard]] const T* row(int j) const noexcept {
    return rows_.data() + static_cast<std::size_t>(mask_.rank(j)) * static_cast<std::size_t>(dims_);
  }
  /// All rows, packed.
  [[nodiscard]] const std::vector<T>& data() const noexcept { return rows_; }

  /// The same signature without the joints outside `keep`.
  [[nodiscard]] Signature restricted(JointMask keep) const {
    Signature out(dims_);
    for (int j = 0; j < detail::joint_count_or_one<JS>(); ++j)
      if (has(j) && keep.test(j)) out.push_row(j, row(j));
    return out;
  }

  friend bool operator==(const Signature& a, const Signature& b) {
    return a.dims_ == b.dims_ && a.mask_ == b.mask_ && a.rows_ == b.rows_;
  }

 private:
  JointMask mask_;
  int dims_ = 0;
  std::vector<T> rows_;
};

}  // namespace reid
