// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// A 3D kd-tree over points (PCM registration, fitness and model building; 3D descriptors): built
// once from a copy of the points, immutable afterwards. Nearest neighbour with a distance bound,
// k nearest and radius search. Queries never allocate (k-nearest and radius write into a vector
// the caller reuses; it grows only when it has to) and are safe to run from several threads at once.
//
// Layout: the points are copied, permuted into leaf order (x y z contiguous per point), so a leaf
// scan reads one contiguous block. Each inner node splits its box at the median of the dimension of
// largest extent; leaves hold at most Setting::leaf_size points. Non-finite points are left out of
// the tree (they are never returned); indices returned are those of the input vector.
//
//   reid::search::KdTree tree(cloud.points);
//   if (auto n = tree.nearest(q, 0.05f)) use(n->index, n->squared_distance);

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace reid::search {

/// One neighbour: its index in the input points and its squared Euclidean distance to the query.
/// A plain value type.
struct Neighbour {
  std::uint32_t index = 0;
  float squared_distance = 0.f;
};

/// Settings of KdTree. A plain value type.
struct KdTreeSetting {
  int leaf_size = 12;  ///< most points in a leaf (>= 1)
};

/// A 3D kd-tree (see the top of this header).
/// Thread safety: immutable after construction; every const member is safe to call concurrently.
/// Assignment and construction need exclusive access.
class KdTree {
 public:
  using Setting = KdTreeSetting;

  /// An empty tree (every query finds nothing).
  KdTree() = default;

  /// Builds the tree over the finite points of `points` (copied; the vector may change afterwards).
  /// At most 2^32 - 1 points.
  explicit KdTree(const std::vector<Eigen::Vector3f>& points, Setting setting = {}) { build(points, setting); }

  /// Rebuilds the tree over `points`, reusing its storage: once it has held as many points, a
  /// rebuild allocates nothing (a per-frame structure, as the 3D descriptors' FrameCloud keeps).
  void rebuild(const std::vector<Eigen::Vector3f>& points, Setting setting = {}) { build(points, setting); }

  /// Number of points in the tree (the finite input points).
  [[nodiscard]] std::size_t size() const noexcept { return index_.size(); }
  [[nodiscard]] bool empty() const noexcept { return index_.empty(); }
  /// The points of the tree in the order they were given (the finite input points): building a
  /// tree from them again gives this tree (how io/gallery_file.hpp saves a PCM model).
  [[nodiscard]] std::vector<Eigen::Vector3f> input_points() const {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> order(index_.size());
    for (std::size_t i = 0; i < index_.size(); ++i) order[i] = {index_[i], static_cast<std::uint32_t>(i)};
    std::sort(order.begin(), order.end());
    std::vector<Eigen::Vector3f> out;
    out.reserve(order.size());
    for (const auto& [input, tree] : order) out.push_back(points_[tree]);
    return out;
  }

  /// The nearest point within `max_distance` (inclusive) of q, or none (empty tree, q not finite,
  /// nothing that close). Ties go to the point met first, deterministically.
  [[nodiscard]] std::optional<Neighbour> nearest(
      const Eigen::Vector3f& q, float max_distance = std::numeric_limits<float>::infinity()) const noexcept {
    if (nodes_.empty() || !q.allFinite() || !(max_distance >= 0.f)) return std::nullopt;
    float best = std::isinf(max_distance) ? std::numeric_limits<float>::infinity() : max_distance * max_distance;
    std::uint32_t best_i = kNone;
    std::array<float, 3> off{0.f, 0.f, 0.f};
    nearest_in(0, q, 0.f, off, best, best_i);
    if (best_i == kNone) return std::nullopt;
    return Neighbour{index_[best_i], best};
  }

  /// The k nearest points of q (fewer when the tree is smaller), nearest first, in `out` (resized;
  /// allocation-free once its capacity reaches k). Equal distances keep the order they were met in.
  void knn(const Eigen::Vector3f& q, std::size_t k, std::vector<Neighbour>& out) const {
    out.clear();
    if (nodes_.empty() || k == 0 || !q.allFinite()) return;
    float worst = std::numeric_limits<float>::infinity();
    knn_in(0, q, k, out, worst);
    for (auto& n : out) n.index = index_[n.index];
  }

  /// Every point within `radius` (inclusive) of q, nearest first, in `out` (cleared first; grows only
  /// when it must). Returns the count.
  std::size_t radius(const Eigen::Vector3f& q, float radius, std::vector<Neighbour>& out) const {
    out.clear();
    if (nodes_.empty() || !q.allFinite() || !(radius >= 0.f)) return 0;
    radius_in(0, q, radius * radius, out);
    std::sort(out.begin(), out.end(), [](const Neighbour& a, const Neighbour& b) {
      return a.squared_distance < b.squared_distance || (a.squared_distance == b.squared_distance && a.index < b.index);
    });
    return out.size();
  }

 private:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  // A node is a leaf when dim < 0: points [begin, end) of points_. Otherwise children at left/right.
  struct Node {
    std::int32_t dim = -1;
    float split = 0.f;
    std::uint32_t begin = 0, end = 0;  // leaf range, or children (left = begin, right = end)
  };

  void build(const std::vector<Eigen::Vector3f>& points, Setting setting) {
    const std::size_t leaf = static_cast<std::size_t>(std::max(1, setting.leaf_size));
    nodes_.clear();
    index_.clear();
    points_.clear();
    index_.reserve(points.size());
    for (std::size_t i = 0; i < points.size() && i < kNone; ++i)
      if (points[i].allFinite()) index_.push_back(static_cast<std::uint32_t>(i));
    if (index_.empty()) return;
    nodes_.reserve(2 * (index_.size() / leaf + 1));
    build_node(points, index_, 0, static_cast<std::uint32_t>(index_.size()), leaf);
    points_.resize(index_.size());
    for (std::size_t i = 0; i < index_.size(); ++i) points_[i] = points[index_[i]];
  }

  std::uint32_t build_node(const std::vector<Eigen::Vector3f>& pts, std::vector<std::uint32_t>& order, std::uint32_t b,
                           std::uint32_t e, std::size_t leaf) {
    const auto id = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back(Node{});
    if (e - b <= leaf) {
      nodes_[id] = Node{-1, 0.f, b, e};
      return id;
    }
    Eigen::Vector3f lo = pts[order[b]], hi = lo;
    for (std::uint32_t i = b + 1; i < e; ++i) {
      lo = lo.cwiseMin(pts[order[i]]);
      hi = hi.cwiseMax(pts[order[i]]);
    }
    int dim = 0;
    (hi - lo).maxCoeff(&dim);
    if (hi[dim] - lo[dim] <= 0.f) {  // all points equal: one leaf, however many
      nodes_[id] = Node{-1, 0.f, b, e};
      return id;
    }
    const std::uint32_t mid = b + (e - b) / 2;
    std::nth_element(order.begin() + b, order.begin() + mid, order.begin() + e,
                     [&](std::uint32_t x, std::uint32_t y) { return pts[x][dim] < pts[y][dim]; });
    const float split = pts[order[mid]][dim];
    const std::uint32_t left = build_node(pts, order, b, mid, leaf);
    const std::uint32_t right = build_node(pts, order, mid, e, leaf);
    nodes_[id] = Node{dim, split, left, right};
    return id;
  }

  // Left child holds coordinates <= split, right child >= split (the median itself goes right).
  // `rd` is the squared distance from q to the node's box (tracked per dimension in `off`, as
  // nanoflann does): a far child is visited only when its box is closer than the best so far.
  void nearest_in(std::uint32_t n, const Eigen::Vector3f& q, float rd, std::array<float, 3>& off, float& best,
                  std::uint32_t& best_i) const noexcept {
    const Node& node = nodes_[n];
    if (node.dim < 0) {
      for (std::uint32_t i = node.begin; i < node.end; ++i) {
        const float d = (points_[i] - q).squaredNorm();
        if (d < best || (d == best && best_i == kNone)) {
          best = d;
          best_i = i;
        }
      }
      return;
    }
    const auto dim = static_cast<std::size_t>(node.dim);
    const float diff = q[node.dim] - node.split;
    const std::uint32_t near = diff < 0.f ? node.begin : node.end;
    const std::uint32_t far = diff < 0.f ? node.end : node.begin;
    nearest_in(near, q, rd, off, best, best_i);
    const float old = off[dim];
    const float far_rd = rd - old * old + diff * diff;
    if (far_rd <= best) {
      off[dim] = diff;
      nearest_in(far, q, far_rd, off, best, best_i);
      off[dim] = old;
    }
  }

  void knn_in(std::uint32_t n, const Eigen::Vector3f& q, std::size_t k, std::vector<Neighbour>& out,
              float& worst) const {
    const Node& node = nodes_[n];
    if (node.dim < 0) {
      for (std::uint32_t i = node.begin; i < node.end; ++i) {
        const float d = (points_[i] - q).squaredNorm();
        if (out.size() == k && d >= worst) continue;
        // Sorted insertion (k is small); positions in tree order are remapped by knn().
        auto it = std::upper_bound(out.begin(), out.end(), d,
                                   [](float v, const Neighbour& nb) { return v < nb.squared_distance; });
        if (out.size() == k) out.pop_back();
        out.insert(it, Neighbour{i, d});
        if (out.size() == k) worst = out.back().squared_distance;
      }
      return;
    }
    const float diff = q[node.dim] - node.split;
    const std::uint32_t near = diff < 0.f ? node.begin : node.end;
    const std::uint32_t far = diff < 0.f ? node.end : node.begin;
    knn_in(near, q, k, out, worst);
    if (out.size() < k || diff * diff <= worst) knn_in(far, q, k, out, worst);
  }

  void radius_in(std::uint32_t n, const Eigen::Vector3f& q, float r2, std::vector<Neighbour>& out) const {
    const Node& node = nodes_[n];
    if (node.dim < 0) {
      for (std::uint32_t i = node.begin; i < node.end; ++i) {
        const float d = (points_[i] - q).squaredNorm();
        if (d <= r2) out.push_back(Neighbour{index_[i], d});
      }
      return;
    }
    const float diff = q[node.dim] - node.split;
    const std::uint32_t near = diff < 0.f ? node.begin : node.end;
    const std::uint32_t far = diff < 0.f ? node.end : node.begin;
    radius_in(near, q, r2, out);
    if (diff * diff <= r2) radius_in(far, q, r2, out);
  }

  std::vector<Node> nodes_;
  std::vector<Eigen::Vector3f> points_;  // tree order
  std::vector<std::uint32_t> index_;     // tree order -> input index
};

}  // namespace reid::search
