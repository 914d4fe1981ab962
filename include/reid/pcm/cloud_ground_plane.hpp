// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The ground plane estimated from the floor points of depth frames (PCM Sec. VII, for data that gives
// no plane): the ground-plane policy shape of pcm/ground_plane.hpp (start() -> accumulator, add(),
// result() -> GroundPlaneFit), fed whole frames instead of skeletons.
//
// Floor points: every Setting::stride-th depth pixel with a reading within Setting::max_depth that the
// person mask does not cover (all readings when the frame has no mask: a person stands on the floor, not
// below it), back-projected into the depth camera frame as person_cloud() does. A sequence's points are
// kept up to Setting::max_points (evenly thinned as they come). Up hint: the sum over frames of head
// minus the feet's midpoint when the frame has a skeleton, else the camera's up (-y: image y points
// down), which a level or moderately tilted camera satisfies within Setting::max_tilt.
//
// Fit (result()): RANSAC over the lowest Setting::low_fraction of the points along the up hint (the
// floor is the lowest large surface in view; walls and furniture are higher or not horizontal): three
// points give a plane, kept when its normal is within max_tilt of the up hint; the plane with the most
// points within Setting::inlier_m wins (deterministic: a fixed-seed generator). It is then refitted by
// least squares (principal components) to its inliers among all points, twice. Quality kFitted with
// the inlier count; kNone when there are fewer than Setting::min_inliers floor points on any plane (no
// floor in view, a person-only depth image). Needs a static camera over the sequence.
//
// Thread safety: start() is const and safe to call concurrently; an accumulator is a plain value owned
// by one sequence and needs exclusive access while it is fed (add() allocates as its point list grows).

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "reid/core/frame.hpp"
#include "reid/core/joint_set.hpp"
#include "reid/core/skeleton.hpp"
#include "reid/pcm/ground_plane.hpp"

namespace reid::pcm {

/// Settings of CloudGroundPlane. Physical scales, not tuned to a data set. A plain value type.
struct CloudGroundPlaneSetting {
  int stride = 4;                  ///< every stride-th depth pixel in x and y
  float max_depth = 6.f;           ///< metres; farther readings are left out (depth noise grows with z^2)
  std::size_t max_points = 40000;  ///< points kept per sequence (evenly thinned beyond)
  int ransac_iterations = 300;     ///< plane hypotheses
  float inlier_m = 0.02f;          ///< a point within this of the plane is on it
  float max_tilt = 0.6f;           ///< radians between a hypothesis' normal and the up hint (about 34 degrees)
  float low_fraction = 0.3f;       ///< RANSAC samples from this lowest share of the points along the up hint
  std::size_t min_inliers = 200;   ///< fewer floor points on the best plane: kNone
  std::uint64_t seed = 0x5eedu;    ///< of the hypothesis generator (deterministic)
};

/// The ground plane from the floor points of a sequence's depth frames (see the top of this header).
/// Thread safety: start() is const and safe to call concurrently; an accumulator needs exclusive access.
struct CloudGroundPlane {
  using Setting = CloudGroundPlaneSetting;
  Setting setting;

  /// Collects one sequence's floor points and up hint.
  template <class JS>
  struct Accumulator {
    Setting setting;
    std::vector<Eigen::Vector3f> points;
    Eigen::Vector3f up = Eigen::Vector3f::Zero();
    std::size_t seen = 0;  ///< candidate points offered (for the even thinning)

    /// Adds the floor candidates of frame f (nothing without depth or camera size).
    void add(const Frame<JS>& f) {
      if (!f.has_depth()) return;
      const PinholeCamera& cam = f.camera;
      if (cam.width <= 0 || cam.height <= 0 || f.depth.width <= 0) return;
      const float s = static_cast<float>(f.depth.width) / static_cast<float>(cam.width);
      const PinholeCamera dcam = f.depth.width == cam.width ? cam : cam.scaled(s);
      const bool mask = f.has_mask() && f.mask.width == cam.width && f.mask.height == cam.height;
      const int step = std::max(1, setting.stride);
      const float ifx = 1.f / dcam.fx, ify = 1.f / dcam.fy;
      for (int v = 0; v < f.depth.height; v += step)
        for (int u = 0; u < f.depth.width; u += step) {
          const float z = f.depth.metres(u, v);
          if (!(z > 0.f) || !(z <= setting.max_depth)) continue;
          if (mask) {  // the mask pixel of this depth pixel (depth and camera share the image up to scale s)
            const int mu = std::min(cam.width - 1, static_cast<int>(static_cast<float>(u) / s));
            const int mv = std::min(cam.height - 1, static_cast<int>(static_cast<float>(v) / s));
            if (*f.mask.pixel(mu, mv) != 0) continue;
          }
          offer(Eigen::Vector3f((static_cast<float>(u) - dcam.cx) * z * ifx,
                                (static_cast<float>(v) - dcam.cy) * z * ify, z));
        }
      Eigen::Vector3f hint(0.f, -1.f, 0.f);  // the camera's up (image y points down)
      if (f.has_skeleton()) {
        constexpr int head = detail::first_joint_of<JS>(3, 20), foot_l = detail::first_joint_of<JS>(15, 14),
                      foot_r = detail::first_joint_of<JS>(19, 18);
        const Skeleton<JS>& sk = *f.skeleton;
        if (detail::usable_joint(sk, head, false) && detail::usable_joint(sk, foot_l, false) &&
            detail::usable_joint(sk, foot_r, false)) {
          const Eigen::Vector3f d =
              sk.position[static_cast<std::size_t>(head)] -
              0.5f * (sk.position[static_cast<std::size_t>(foot_l)] + sk.position[static_cast<std::size_t>(foot_r)]);
          if (d.allFinite() && d.norm() > 0.5f) hint = d.normalized();
        }
      }
      up += hint;
    }

    /// Adds points of a cloud (camera frame, metres; e.g. an organised PCD frame) with an up hint.
    void add_points(const std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3f& up_hint) {
      for (const auto& p : pts)
        if (p.allFinite() && p.z() > 0.f && p.z() <= setting.max_depth) offer(p);
      if (up_hint.allFinite() && up_hint.norm() > 1e-6f) up += up_hint.normalized();
    }

    /// The plane (see the top of this header).
    [[nodiscard]] GroundPlaneFit result() const {
      GroundPlaneFit fit;
      fit.points = points.size();
      if (points.size() < std::max<std::size_t>(3, setting.min_inliers) || !(up.norm() > 1e-6f)) return fit;
      const Eigen::Vector3f u = up.normalized();
      // Candidates: the lowest share along the up hint.
      std::vector<float> h(points.size());
      for (std::size_t i = 0; i < points.size(); ++i) h[i] = u.dot(points[i]);
      std::vector<float> tmp = h;
      const float level = detail::quantile_of(tmp, setting.low_fraction);
      std::vector<std::uint32_t> low;
      for (std::size_t i = 0; i < points.size(); ++i)
        if (h[i] <= level) low.push_back(static_cast<std::uint32_t>(i));
      if (low.size() < 3) return fit;
      const float cos_tilt = std::cos(setting.max_tilt);
      std::uint64_t state = setting.seed;
      const auto next = [&state](std::size_t n) {  // splitmix64, reduced to [0, n)
        std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return static_cast<std::size_t>((z ^ (z >> 31)) % n);
      };
      Eigen::Vector3f best_n = Eigen::Vector3f::Zero();
      float best_d = 0.f;
      std::size_t best_count = 0;
      for (int it = 0; it < setting.ransac_iterations; ++it) {
        const Eigen::Vector3f& a = points[low[next(low.size())]];
        const Eigen::Vector3f& b = points[low[next(low.size())]];
        const Eigen::Vector3f& c = points[low[next(low.size())]];
        Eigen::Vector3f n = (b - a).cross(c - a);
        const float len = n.norm();
        if (!(len > 1e-6f)) continue;
        n /= len;
        if (n.dot(u) < 0.f) n = -n;
        if (n.dot(u) < cos_tilt) continue;
        const float d = -n.dot(a);
        std::size_t count = 0;
        for (const std::uint32_t i : low) count += std::abs(n.dot(points[i]) + d) <= setting.inlier_m ? 1u : 0u;
        if (count > best_count) {
          best_count = count;
          best_n = n;
          best_d = d;
        }
      }
      if (best_count < 3) return fit;
      // Least-squares refits to the inliers among all points.
      std::size_t inliers = 0;
      float spread = 0.f;
      for (int round = 0; round < 2; ++round) {
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        inliers = 0;
        for (const auto& p : points)
          if (std::abs(best_n.dot(p) + best_d) <= setting.inlier_m) {
            mean += p.cast<double>();
            ++inliers;
          }
        if (inliers < 3) return fit;
        mean /= static_cast<double>(inliers);
        Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
        for (const auto& p : points)
          if (std::abs(best_n.dot(p) + best_d) <= setting.inlier_m) {
            const Eigen::Vector3d q = p.cast<double>() - mean;
            cov += q * q.transpose();
          }
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov / static_cast<double>(inliers));
        Eigen::Vector3f n = es.eigenvectors().col(0).cast<float>().normalized();
        if (n.dot(u) < 0.f) n = -n;
        if (!n.allFinite()) return fit;
        best_n = n;
        best_d = -static_cast<float>(n.cast<double>().dot(mean));
        spread = static_cast<float>(std::sqrt(std::max(0.0, es.eigenvalues()[1])));
      }
      if (inliers < setting.min_inliers) return fit;
      fit.plane = GroundPlane{best_n, best_d};
      fit.quality = PlaneQuality::kFitted;
      fit.inliers = inliers;
      fit.spread_m = spread;
      return fit;
    }

   private:
    // Keeps p while there is room, then every k-th offered point (k doubling): an even thinning that
    // never holds more than max_points.
    void offer(const Eigen::Vector3f& p) {
      ++seen;
      const std::size_t cap = std::max<std::size_t>(3, setting.max_points);
      if (points.size() < cap) {
        if (stride_ == 1 || seen % stride_ == 0) points.push_back(p);
        return;
      }
      // Full: keep every other point and take only every 2k-th point from now on.
      std::size_t w = 0;
      for (std::size_t i = 0; i < points.size(); i += 2) points[w++] = points[i];
      points.resize(w);
      stride_ *= 2;
      if (seen % stride_ == 0) points.push_back(p);
    }
    std::size_t stride_ = 1;
  };

  template <class JS>
  [[nodiscard]] Accumulator<JS> start() const {
    Accumulator<JS> a;
    a.setting = setting;
    return a;
  }
};

}  // namespace reid::pcm
