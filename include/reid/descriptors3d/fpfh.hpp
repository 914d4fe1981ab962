// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// FPFH at the joints (SPS Sec. II-B, Table I), with the values of PCL 1.13's pcl::FPFHEstimation
// (FPFHSignature33, 11 bins per angle feature) evaluated at the joints with the person's cloud as
// search surface, given the same cloud, normals and radius R:
//
//   SPFH(q)  for a cloud point q with n_q points within R of it (q included): each other point r
//            there adds 100 / (n_q - 1) to the f1, f2 and f3 bins of the pair (q, r) (three 11-bin
//            sub-histograms, detail/pair_features.hpp);
//   FPFH(k)  for a joint k: sum over the points q within R of k, except one at distance 0, of
//            SPFH(q) / |q - k|^2, each 11-bin sub-histogram then scaled to sum to 100.
// (PCL at keypoints with a search surface computes exactly this: SPFH for every neighbour of a
// keypoint, and no SPFH of the keypoint itself.)
//
// Why it is fast: SPFH only for the joints' neighbours (shared between joints that overlap), each
// neighbour's own neighbourhood found in the ball of 2R around the joint (one kd-tree search per joint,
// then a sweep along x), and the pair feature of two points that both need an SPFH computed once and
// added to both (it does not depend on the order of the pair; detail/pair_features.hpp).
//
// Pairs without a feature are binned as zeros, as PCL 1.13 does (pfh.hpp). Differences from PCL: as Pfh: pairs with a
// non-finite normal are skipped (still counted in n_q); a joint with fewer than `min_neighbours` points within R, or a
// NaN joint, is not described. SPFH bins are PCL's float sums of their increments (detail::repeated_sum); the weighted
// sum runs in the joint's neighbour order (nearest first, as PCL's sorted search), so values agree with PCL to float
// rounding of the weights.
//
// Thread safety: const member functions are safe to call concurrently (each call uses its own
// scratch); the FrameCloud passed in needs exclusive access. Mutating the setting needs exclusive access.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "reid/core/keypoint.hpp"
#include "reid/descriptors3d/detail/pair_bins_span.hpp"
#include "reid/descriptors3d/detail/pair_features.hpp"
#include "reid/descriptors3d/frame_cloud.hpp"
#include "reid/search/kdtree.hpp"

namespace reid {

/// Settings of Fpfh. A plain value type.
struct FpfhSetting {
  float radius = 0.10f;    ///< metres: R of the joint's and of each neighbour's neighbourhood
  int min_neighbours = 5;  ///< fewer cloud points within R of the joint: not described
};

/// FPFH at the joints, as pcl::FPFHEstimation (FPFHSignature33); see the top of this header.
/// A 3D descriptor policy (compute(FrameCloud&, ...)).
/// Thread safety: const member functions are safe to call concurrently; mutation needs exclusive access.
struct Fpfh {
  using value_type = float;
  static constexpr int kBins = 11;  ///< PCL's nr_bins_f1 = f2 = f3
  static constexpr int dims = 3 * kBins;
  using Setting = FpfhSetting;
  Setting setting;

  /// Describes each keypoint's `point` on frame's cloud (prepare() done); row i at rows + i * dims,
  /// described[i] = 1 when described (0: NaN joint, too few neighbours, or no cloud).
  void compute(FrameCloud& frame, const std::vector<Keypoint>& kps, float* rows, std::uint8_t* described) const {
    std::fill(described, described + kps.size(), std::uint8_t{0});
    if (frame.status() != Status::kOk || !(setting.radius > 0.f)) return;
    Scratch s;
    s.row_of.assign(frame.cloud().size(), -1);
    for (std::size_t k = 0; k < kps.size(); ++k) {
      const Eigen::Vector3f& at = kps[k].point;
      if (!at.allFinite()) continue;
      frame.tree().radius(at, setting.radius, s.joint_nb);
      if (s.joint_nb.size() < static_cast<std::size_t>(std::max(1, setting.min_neighbours))) continue;
      spfh_for(frame, at, s);
      weight(s, rows + k * dims);
      described[k] = 1;
    }
  }

 private:
  struct Scratch {
    std::vector<search::Neighbour> joint_nb, ball;
    std::vector<std::int32_t> row_of;   // cloud index -> SPFH row, -1: none yet
    std::vector<std::uint8_t> pending;  // per ball entry: needs its SPFH in this batch, not yet done
    std::vector<std::uint32_t> counts;  // kBins * 3 per row
    std::vector<float> incr;            // per row: 100 / (n_q - 1)
    std::vector<std::uint32_t> order;   // ball entries sorted by x
    std::vector<float> xs;              // their x
    std::vector<Eigen::Vector4f> p, n;  // ball entries' positions and normals (w = 0)
    std::vector<std::uint32_t> idx;     // sorted ball entry -> cloud index
    std::vector<std::uint8_t> has_n;    // sorted ball entry's normal: 0 not yet asked, 1 finite, 2 none
    std::vector<std::pair<std::uint32_t, std::uint32_t>> idx_pos;  // (cloud index, sorted position)
    std::vector<std::uint32_t> todo;                               // sorted positions of this batch's pending points
    detail::PairSoA soa;                                           // sorted ball entries (normals once known, else 0)
    detail::PairSoA pair;                                          // q (first) and the points it pairs with
    std::vector<std::uint32_t> cand;                               // their sorted positions (from 1)
    std::vector<std::uint8_t> done;                                // sorted ball entry got its SPFH in this batch
    std::vector<std::int32_t> b1, b2, b3;
    std::vector<std::uint8_t> out;
  };

  // SPFH of every neighbour of the joint that has none yet (s.joint_nb), from the joint's 2R ball.
  void spfh_for(FrameCloud& frame, const Eigen::Vector3f& at, Scratch& s) const {
    const float R = setting.radius, R2 = R * R;
    // Every point within R of a point within R of the joint lies within 2R of it (a hair more for
    // rounding), so the ball holds each needed neighbourhood whole.
    frame.tree().radius(at, 2.f * R * (1.f + 1e-5f) + 1e-6f, s.ball);
    const std::size_t nb = s.ball.size();
    const Cloud& cl = frame.cloud();
    s.order.resize(nb);
    for (std::size_t i = 0; i < nb; ++i) s.order[i] = static_cast<std::uint32_t>(i);
    std::sort(s.order.begin(), s.order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return cl.points[s.ball[a].index].x() < cl.points[s.ball[b].index].x();
    });
    s.xs.resize(nb);
    s.p.resize(nb);
    s.n.resize(nb);
    s.idx.resize(nb);
    s.has_n.assign(nb, 0);
    s.pending.assign(nb, 0);
    s.idx_pos.resize(nb);
    s.soa.clear();
    for (std::size_t o = 0; o < nb; ++o) {
      const std::uint32_t i = s.ball[s.order[o]].index;
      s.idx[o] = i;
      s.xs[o] = cl.points[i].x();
      s.p[o] = detail::to4(cl.points[i]);
      s.soa.push(s.p[o], Eigen::Vector4f::Zero());  // normals filled in by normal_of
      s.idx_pos[o] = {i, static_cast<std::uint32_t>(o)};
    }
    s.done.assign(nb, 0);
    s.b1.resize(nb + 1);
    s.b2.resize(nb + 1);
    s.b3.resize(nb + 1);
    s.out.resize(nb + 1);
    s.cand.resize(nb + 1);
    std::sort(s.idx_pos.begin(), s.idx_pos.end());
    // The joint's neighbours without an SPFH: pending in this batch, each with a new row.
    s.todo.clear();
    for (const auto& q : s.joint_nb) {
      if (s.row_of[q.index] >= 0) continue;  // an earlier joint's batch computed it
      const auto it = std::lower_bound(s.idx_pos.begin(), s.idx_pos.end(), std::make_pair(q.index, 0u));
      if (it == s.idx_pos.end() || it->first != q.index) continue;  // not in the ball: cannot happen
      s.pending[it->second] = 1;
      s.todo.push_back(it->second);
      s.row_of[q.index] = static_cast<std::int32_t>(s.incr.size());
      s.incr.push_back(0.f);
      s.counts.resize(s.counts.size() + 3 * static_cast<std::size_t>(kBins), 0u);
    }
    // A ball point's normal, estimated at its first use here; false when it has none.
    auto normal_of = [&](std::size_t o) -> bool {
      if (s.has_n[o] == 0) {
        const Eigen::Vector3f& nr = frame.ensure_normal(s.idx[o]);
        s.has_n[o] = nr.allFinite() ? 1 : 2;
        s.n[o] = detail::to4(nr);
        s.soa.nx[o] = nr.x();
        s.soa.ny[o] = nr.y();
        s.soa.nz[o] = nr.z();
      }
      return s.has_n[o] == 1;
    };
    for (const std::uint32_t o : s.todo) {
      const std::uint32_t qi = s.idx[o];
      s.pending[o] = 0;
      s.done[o] = 1;
      const auto row = static_cast<std::size_t>(s.row_of[qi]);
      const bool q_ok = normal_of(o);
      const float qx = s.xs[o];
      const auto lo = static_cast<std::size_t>(std::lower_bound(s.xs.begin(), s.xs.end(), qx - R) - s.xs.begin());
      const auto hi = static_cast<std::size_t>(std::upper_bound(s.xs.begin(), s.xs.end(), qx + R) - s.xs.begin());
      // The window's points within R of q (n_q counts them all, q included); the pairs q needs,
      // gathered: every other one with a normal, except those done this batch (they added their
      // pair to q already). Distances as the kd-tree computes them ((dx^2 + dy^2) + dz^2).
      std::size_t n_q = 0, m = 1;
      s.pair.resize(hi - lo + 1);
      s.pair.set(0, s.soa, o);
      const float* px = s.soa.px.data();
      const float* py = s.soa.py.data();
      const float* pz = s.soa.pz.data();
      const float qxx = px[o], qyy = py[o], qzz = pz[o];
      for (std::size_t r = lo; r < hi; ++r) {
        const float dx = px[r] - qxx, dy = py[r] - qyy, dz = pz[r] - qzz;
        if ((dx * dx + dy * dy) + dz * dz > R2) continue;
        ++n_q;
        if (!q_ok || r == o || s.done[r] != 0 || !normal_of(r)) continue;
        s.pair.set(m, s.soa, r);
        s.cand[m++] = static_cast<std::uint32_t>(r);
      }
      if (!q_ok) {
        s.incr[row] = n_q > 1 ? 100.0f / static_cast<float>(n_q - 1) : 0.f;
        continue;
      }
      detail::pair_bins_span<true>(s.pair, 0, 1, m, kBins, s.b1.data(), s.b2.data(), s.b3.data(), s.out.data());
      for (std::size_t c = 1; c < m; ++c) {
        const std::uint32_t r = s.cand[c];
        const bool r_pending = s.pending[r] != 0;
        int b[3] = {s.b1[c], s.b2[c], s.b3[c]};
        bool tie = false;
        const bool ok =
            s.out[c] == 1 || (s.out[c] == 2 && detail::pair_bins(s.p[o], s.n[o], s.p[r], s.n[r], kBins, b, tie));
        if (!ok) b[0] = b[1] = b[2] = detail::zero_bin(kBins);  // PCL bins a pair without a feature as zeros
        add(s, row, b);
        if (!r_pending) continue;
        // (q, r) and (r, q) have the same feature unless the source was a tie (then ask again).
        const auto rrow = static_cast<std::size_t>(s.row_of[s.idx[r]]);
        if (tie && !detail::pair_bins(s.p[r], s.n[r], s.p[o], s.n[o], kBins, b, tie))
          b[0] = b[1] = b[2] = detail::zero_bin(kBins);
        add(s, rrow, b);
      }
      s.incr[row] = n_q > 1 ? 100.0f / static_cast<float>(n_q - 1) : 0.f;
    }
  }

  static void add(Scratch& s, std::size_t row, const int (&b)[3]) {
    std::uint32_t* c = s.counts.data() + row * 3 * kBins;
    ++c[b[0]];
    ++c[kBins + b[1]];
    ++c[2 * kBins + b[2]];
  }

  // FPFH of the joint: the weighted sum of its neighbours' SPFH, each sub-histogram scaled to 100
  // (PCL's weightPointSPFHSignature: float values, double sums).
  void weight(const Scratch& s, float* out) const {
    std::array<float, dims> h{};
    double sum[3] = {0.0, 0.0, 0.0};
    for (const auto& q : s.joint_nb) {
      if (q.squared_distance == 0.f) continue;
      const float w = 1.0f / q.squared_distance;
      const auto row = static_cast<std::size_t>(s.row_of[q.index]);
      const std::uint32_t* c = s.counts.data() + row * 3 * kBins;
      const float incr = s.incr[row];
      for (int f = 0; f < 3; ++f)
        for (int b = 0; b < kBins; ++b) {
          const std::size_t d =
              static_cast<std::size_t>(f) * static_cast<std::size_t>(kBins) + static_cast<std::size_t>(b);
          const float v = detail::repeated_sum(incr, c[d]) * w;
          sum[f] += v;
          h[d] += v;
        }
    }
    for (int f = 0; f < 3; ++f) {
      const double scale = sum[f] != 0.0 ? 100.0 / sum[f] : 0.0;
      for (int b = 0; b < kBins; ++b) {
        const std::size_t d =
            static_cast<std::size_t>(f) * static_cast<std::size_t>(kBins) + static_cast<std::size_t>(b);
        out[d] = static_cast<float>(h[d] * scale);
      }
    }
  }
};

}  // namespace reid
