// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// A variable number of detected keypoints with one descriptor row each: what a keypoint detector
// (SIFT's, ORB's, any detector + descriptor) gives for one person in one frame. The joint-slot
// Signature (core/signature.hpp) holds at most one row per skeleton joint; detected keypoints have
// no joint, and their number changes from frame to frame. Matched by reid::RatioTestGallery
// (matching/ratio_test_gallery.hpp).

#include <cstddef>
#include <vector>

#include "reid/core/assert.hpp"

namespace reid {

/// Where a detector found a keypoint, in the colour image's pixels.
/// A plain value type: safe to copy and share between threads.
struct FeaturePoint {
  float x = 0.f, y = 0.f;  ///< pixel position
  float radius = 0.f;      ///< half the detector's feature size (pixels)
  float angle = 0.f;       ///< orientation in degrees, in the detector's convention (-1: none)
  float response = 0.f;    ///< the detector's strength (larger is stronger)
  int octave = 0;          ///< the detector's pyramid octave (as the detector packs it)
};

/// n keypoints with one descriptor row of `dims` elements each, rows packed contiguously in the
/// order of the keypoints (one allocation for the rows, one for the points). T is the descriptor
/// element type (float for real descriptors, std::uint8_t for packed binary ones).
/// A value type: const members are safe to call concurrently; mutation needs exclusive access.
template <class T>
class KeypointSet {
 public:
  using value_type = T;

  KeypointSet() = default;
  /// An empty set for rows of `dims` elements.
  explicit KeypointSet(int dims) : dims_(dims) { REID_CHECK(dims > 0, "descriptor length must be positive"); }

  /// Empties the set for rows of `dims` elements, keeping the capacity (a reused set does not
  /// allocate in the steady state).
  void reset(int dims) {
    REID_CHECK(dims > 0, "descriptor length must be positive");
    dims_ = dims;
    rows_.clear();
    points_.clear();
  }
  /// Reserves room for `n` keypoints.
  void reserve(std::size_t n) {
    rows_.reserve(n * static_cast<std::size_t>(dims_));
    points_.reserve(n);
  }
  /// Adds keypoint `p` with descriptor row `row` (dims() elements); precondition dims() > 0.
  void push(const FeaturePoint& p, const T* row) {
    REID_CHECK(dims_ > 0, "reset(dims) before adding rows");
    points_.push_back(p);
    rows_.insert(rows_.end(), row, row + dims_);
  }

  [[nodiscard]] int dims() const noexcept { return dims_; }
  /// Number of keypoints (rows).
  [[nodiscard]] std::size_t size() const noexcept { return points_.size(); }
  [[nodiscard]] bool empty() const noexcept { return points_.empty(); }
  /// Row i; precondition i < size().
  [[nodiscard]] const T* row(std::size_t i) const noexcept {
    return rows_.data() + i * static_cast<std::size_t>(dims_);
  }
  /// Keypoint i; precondition i < size().
  [[nodiscard]] const FeaturePoint& point(std::size_t i) const noexcept { return points_[i]; }
  /// All rows, packed (size() * dims() elements).
  [[nodiscard]] const std::vector<T>& data() const noexcept { return rows_; }
  [[nodiscard]] const std::vector<FeaturePoint>& points() const noexcept { return points_; }

 private:
  int dims_ = 0;
  std::vector<T> rows_;
  std::vector<FeaturePoint> points_;
};

}  // namespace reid
