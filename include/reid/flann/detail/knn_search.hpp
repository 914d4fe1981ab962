// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The search side of FlannGallery: FLANN's distance functor for each reid distance, the result
// set FLANN reports candidates to (detail::KnnHits, an override of ::flann::ResultSet: the
// virtual calls listed in flann_gallery.hpp), and the per-thread scratch of a match.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <flann/flann.hpp>
#include <limits>
#include <type_traits>
#include <vector>

#include "reid/distances/distance.hpp"

namespace reid::flann::detail {

template <class Dist>
struct flann_distance {
  static_assert(std::is_same_v<Dist, Euclidean> || std::is_same_v<Dist, Hamming>,
                "reid: FlannGallery supports reid::Euclidean (float rows) and reid::Hamming (std::uint8_t rows); use "
                "reid::Gallery (brute force) for other distances");
};
template <>
struct flann_distance<Euclidean> {
  using type = ::flann::L2<float>;  // squared L2, the sum that Euclidean::finish expects
};
template <>
struct flann_distance<Hamming> {
  using type = ::flann::HammingPopcnt<unsigned char>;  // bit count, the sum that Hamming::finish expects
};

/// One candidate FLANN reported: its distance and its row in the index.
template <class D>
struct KnnHit {
  D dist;
  std::size_t index;
};

/// The k nearest candidates FLANN reports, kept as a max-heap in caller-owned storage, so that
/// a search allocates nothing of ours. Implements FLANN's abstract ::flann::ResultSet (FLANN
/// calls these three virtual functions per examined candidate). The hits come out unordered:
/// FlannGallery takes a minimum per identity and needs no order. Like FLANN's own result
/// sets, a candidate no nearer than the current k-th is dropped.
/// Thread safety: one object per search; not shared.
template <class D>
class KnnHits final : public ::flann::ResultSet<D> {
 public:
  /// Keeps at most `k` hits (k >= 1) in `storage`, which holds at least k elements.
  KnnHits(KnnHit<D>* storage, std::size_t k) noexcept : hits_(storage), k_(k) {}

  bool full() const override { return n_ == k_; }
  D worstDist() const override { return n_ == k_ ? hits_[0].dist : std::numeric_limits<D>::max(); }
  void addPoint(D dist, std::size_t index) override {
    if (n_ < k_) {
      hits_[n_++] = KnnHit<D>{dist, index};
      std::push_heap(hits_, hits_ + n_, farther_last);
    } else if (dist < hits_[0].dist) {
      std::pop_heap(hits_, hits_ + n_, farther_last);
      hits_[n_ - 1] = KnnHit<D>{dist, index};
      std::push_heap(hits_, hits_ + n_, farther_last);
    }
  }

  [[nodiscard]] std::size_t size() const noexcept { return n_; }
  [[nodiscard]] const KnnHit<D>& operator[](std::size_t i) const noexcept { return hits_[i]; }

 private:
  static bool farther_last(const KnnHit<D>& a, const KnnHit<D>& b) noexcept { return a.dist < b.dist; }

  KnnHit<D>* hits_;
  std::size_t k_;
  std::size_t n_ = 0;
};

/// Per-thread scratch of FlannGallery::match: the probe's packed vector and the hit buffer.
/// Grown when a gallery needs more, never shrunk, so a thread's steady state allocates
/// nothing; it lives until the thread exits (vector length x sizeof(T) + knn x 16 bytes).
template <class T, class D>
struct MatchScratch {
  std::vector<T> query;
  std::vector<KnnHit<D>> hits;
};

/// This thread's scratch for galleries of element type T and FLANN distance type D.
template <class T, class D>
[[nodiscard]] MatchScratch<T, D>& match_scratch() {
  thread_local MatchScratch<T, D> scratch;
  return scratch;
}

}  // namespace reid::flann::detail
