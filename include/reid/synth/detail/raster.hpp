// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Rasterising the synthetic people: which surface is nearest at each pixel (a z-buffer over
// the screen boxes of the occluder and the body parts), and the joint states that follow from
// it. Shading (shading.hpp) and sensor noise (noise.hpp) work on what this produces.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "reid/core/camera.hpp"
#include "reid/core/joint_set.hpp"
#include "reid/core/skeleton.hpp"
#include "reid/synth/detail/body.hpp"
#include "reid/synth/detail/round_cone.hpp"
#include "reid/synth/detail/scene.hpp"

namespace reid::synth::detail {

/// Z-buffer owner of a pixel nobody covers.
inline constexpr std::uint8_t kNobody = 0xFF;
/// Z-buffer owner of a pixel the occluder covers (body parts own 0..kMaxParts-1).
inline constexpr std::uint8_t kOccluder = 0xFE;
/// Metres in front of a joint's own surface that count as occlusion of the joint.
inline constexpr float kHiddenMargin = 0.04f;

/// Inclusive pixel rectangle; empty when u0 > u1.
struct Box {
  int u0 = std::numeric_limits<int>::max(), v0 = std::numeric_limits<int>::max(), u1 = -1, v1 = -1;
  /// Grows this box to hold b (an empty b changes nothing).
  void add(const Box& b) noexcept {
    if (b.u0 > b.u1 || b.v0 > b.v1) return;
    u0 = std::min(u0, b.u0);
    v0 = std::min(v0, b.v0);
    u1 = std::max(u1, b.u1);
    v1 = std::max(v1, b.v1);
  }
};

/// Depth and owner (part index, kOccluder or kNobody) of the nearest surface, over a box only.
struct ZBuffer {
  Box box;
  std::vector<float> z;
  std::vector<std::uint8_t> who;
  /// Sizes the buffers to `box`, every pixel at infinity and owned by nobody.
  void allocate() {
    if (box.u0 > box.u1) return;
    const std::size_t n = static_cast<std::size_t>(box.u1 - box.u0 + 1) * static_cast<std::size_t>(box.v1 - box.v0 + 1);
    z.assign(n, std::numeric_limits<float>::infinity());
    who.assign(n, kNobody);
  }
  [[nodiscard]] bool contains(int u, int v) const noexcept {
    return u >= box.u0 && u <= box.u1 && v >= box.v0 && v <= box.v1;
  }
  /// Index of pixel (u, v), which must lie in the box.
  [[nodiscard]] std::size_t at(int u, int v) const noexcept {
    return static_cast<std::size_t>(v - box.v0) * static_cast<std::size_t>(box.u1 - box.u0 + 1) +
           static_cast<std::size_t>(u - box.u0);
  }
  /// Depth at (u, v); infinity outside the box.
  [[nodiscard]] float z_at(int u, int v) const noexcept {
    return contains(u, v) ? z[at(u, v)] : std::numeric_limits<float>::infinity();
  }
  /// Owner at (u, v); kNobody outside the box.
  [[nodiscard]] std::uint8_t who_at(int u, int v) const noexcept { return contains(u, v) ? who[at(u, v)] : kNobody; }
};

/// A 2D stadium (points within r pixels of the segment a-b) that holds the projection of a
/// primitive: each ball of radius r around a point c in front of the camera projects within
/// f r |c| / (c_z (c_z - r)) pixels of the projection of c (the largest singular value of the
/// projection's Jacobian times r).
struct Outline {
  bool valid = false;
  Eigen::Vector2f a = Eigen::Vector2f::Zero(), b = Eigen::Vector2f::Zero();
  float r = 0.f;

  /// The pixel columns of row v inside the stadium, intersected with [u0, u1]; false when none.
  [[nodiscard]] bool row_span(float v, int& u0, int& u1) const noexcept {
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    auto disc = [&](const Eigen::Vector2f& c) {
      const float dv = v - c.y(), w2 = r * r - dv * dv;
      if (w2 < 0.f) return;
      const float w = std::sqrt(w2);
      lo = std::min(lo, c.x() - w);
      hi = std::max(hi, c.x() + w);
    };
    disc(a);
    disc(b);
    // The band between the discs: |n.(p - a)| <= r and 0 <= e.(p - a) <= L, linear in u.
    const Eigen::Vector2f d = b - a;
    const float L = d.norm();
    if (L > 1e-3f) {
      const Eigen::Vector2f e = d / L, n(-e.y(), e.x());
      float blo = -std::numeric_limits<float>::infinity(), bhi = -blo;
      auto clip = [&](float coef, float offset, float mn, float mx) {  // mn <= coef u + offset <= mx
        if (std::fabs(coef) < 1e-6f) {
          if (offset < mn || offset > mx) {
            blo = 1.f;
            bhi = 0.f;
          }
          return;
        }
        float x0 = (mn - offset) / coef, x1 = (mx - offset) / coef;
        if (x0 > x1) std::swap(x0, x1);
        blo = std::max(blo, x0);
        bhi = std::min(bhi, x1);
      };
      clip(n.x(), n.y() * (v - a.y()) - n.x() * a.x(), -r, r);
      clip(e.x(), e.y() * (v - a.y()) - e.x() * a.x(), 0.f, L);
      if (blo <= bhi) {
        lo = std::min(lo, blo);
        hi = std::max(hi, bhi);
      }
    }
    if (!(lo <= hi)) return false;
    u0 = std::max(u0, static_cast<int>(std::floor(lo)));
    u1 = std::min(u1, static_cast<int>(std::ceil(hi)));
    return u0 <= u1;
  }
};

/// The image plane of the generator's camera: pixel indexing, the ray slope of every column
/// and row, and conservative screen bounds of camera-frame shapes.
/// Const member functions are safe to call concurrently; the object is immutable after construction.
class Screen {
 public:
  Screen() = default;
  /// The screen of camera c (its width and height are the image's).
  explicit Screen(const PinholeCamera& c) : camera_(c) {
    xs_.resize(static_cast<std::size_t>(c.width));
    ys_.resize(static_cast<std::size_t>(c.height));
    for (int u = 0; u < c.width; ++u) xs_[static_cast<std::size_t>(u)] = (static_cast<float>(u) - c.cx) / c.fx;
    for (int v = 0; v < c.height; ++v) ys_[static_cast<std::size_t>(v)] = (static_cast<float>(v) - c.cy) / c.fy;
  }

  [[nodiscard]] const PinholeCamera& camera() const noexcept { return camera_; }
  [[nodiscard]] int width() const noexcept { return camera_.width; }
  [[nodiscard]] int height() const noexcept { return camera_.height; }
  /// Ray slope x/z of pixel column u.
  [[nodiscard]] float x(int u) const noexcept { return xs_[static_cast<std::size_t>(u)]; }
  /// Ray slope y/z of pixel row v.
  [[nodiscard]] float y(int v) const noexcept { return ys_[static_cast<std::size_t>(v)]; }

  /// Row-major index of pixel (u, v) in a full image.
  [[nodiscard]] std::size_t pix(int u, int v) const noexcept {
    return static_cast<std::size_t>(v) * static_cast<std::size_t>(camera_.width) + static_cast<std::size_t>(u);
  }

  /// Pixels covered by the projection of a camera-frame box (conservative, clipped to the image).
  [[nodiscard]] Box screen_box(const Vec3& lo, const Vec3& hi) const noexcept {
    Box b;
    float umin = 1e30f, umax = -1e30f, vmin = 1e30f, vmax = -1e30f;
    for (int c = 0; c < 8; ++c) {
      const Vec3 p((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
      if (p.z() < 0.05f) {  // reaches behind the camera: the whole image
        umin = vmin = -1e30f;
        umax = vmax = 1e30f;
        break;
      }
      const float u = camera_.fx * p.x() / p.z() + camera_.cx, v = camera_.fy * p.y() / p.z() + camera_.cy;
      umin = std::min(umin, u);
      umax = std::max(umax, u);
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    }
    const float wmax = static_cast<float>(camera_.width - 1), hmax = static_cast<float>(camera_.height - 1);
    if (umax < 0.f || vmax < 0.f || umin > wmax || vmin > hmax) return b;
    b.u0 = static_cast<int>(std::floor(std::max(umin, 0.f)));
    b.v0 = static_cast<int>(std::floor(std::max(vmin, 0.f)));
    b.u1 = static_cast<int>(std::ceil(std::min(umax, wmax)));
    b.v1 = static_cast<int>(std::ceil(std::min(vmax, hmax)));
    return b;
  }

  /// The stadium that holds the projection of P; invalid when P reaches near the camera.
  [[nodiscard]] Outline outline_of(const Primitive& P) const noexcept {
    Outline o;
    const float zmin = std::min(P.end_a.z(), P.end_b.z()) - P.r_max;
    if (!(zmin > 0.05f)) return o;  // reaches near the camera: no stadium, the box is used
    const float cmax = std::max(P.end_a.norm(), P.end_b.norm());
    const float f = std::max(camera_.fx, camera_.fy);
    o.r = f * P.r_max * cmax / (zmin * zmin) + 0.75f;  // zmin (zmin) <= c_z (c_z - r): conservative
    o.a = Eigen::Vector2f(camera_.fx * P.end_a.x() / P.end_a.z() + camera_.cx,
                          camera_.fy * P.end_a.y() / P.end_a.z() + camera_.cy);
    o.b = Eigen::Vector2f(camera_.fx * P.end_b.x() / P.end_b.z() + camera_.cx,
                          camera_.fy * P.end_b.y() / P.end_b.z() + camera_.cy);
    o.valid = true;
    return o;
  }

 private:
  PinholeCamera camera_;
  std::vector<float> xs_, ys_;  ///< ray slopes of the pixel columns and rows
};

/// Fills `zb` with the nearest surface of the occluder (when present) and of every part of
/// `pose`, over the union of their screen boxes; `zb.box` is that union afterwards.
inline void rasterise(const Screen& screen, const Pose& pose, const Occluder& occ, ZBuffer& zb) {
  std::array<Box, kMaxParts> part_box;
  Box occ_box;
  zb.box = Box{};
  if (occ.present) {
    occ_box = screen.screen_box(occ.lo, occ.hi);
    zb.box.add(occ_box);
  }
  for (int k = 0; k < pose.count; ++k) {
    const Primitive& P = pose.parts[static_cast<std::size_t>(k)];
    part_box[static_cast<std::size_t>(k)] = screen.screen_box(P.lo, P.hi);
    zb.box.add(part_box[static_cast<std::size_t>(k)]);
  }
  zb.allocate();
  if (occ.present) {
    const Box& b = occ_box;
    for (int v = b.v0; v <= b.v1; ++v) {
      const float yp = screen.y(v);
      for (int u = b.u0; u <= b.u1; ++u) {
        int axis = 0;
        const float t = box_hit(occ.lo, occ.hi, screen.x(u), yp, axis);
        const std::size_t i = zb.at(u, v);
        if (t < zb.z[i]) {
          zb.z[i] = t;
          zb.who[i] = kOccluder;
        }
      }
    }
  }
  for (int k = 0; k < pose.count; ++k) {
    const Primitive& P = pose.parts[static_cast<std::size_t>(k)];
    const Box& b = part_box[static_cast<std::size_t>(k)];
    const Vec3 a0 = P.A.col(0), a1 = P.A.col(1), a2 = P.A.col(2);
    const Outline outline = screen.outline_of(P);
    for (int v = b.v0; v <= b.v1; ++v) {
      const Vec3 row = a1 * screen.y(v) + a2;
      int s0 = b.u0, s1 = b.u1;
      if (outline.valid && !outline.row_span(static_cast<float>(v), s0, s1)) continue;
      for (int u = s0; u <= s1; ++u) {
        const Vec3 qd = row + a0 * screen.x(u);
        const ConeHit h = intersect(P.cone, P.q_o, qd);
        const std::size_t i = zb.at(u, v);
        if (h.t < zb.z[i]) {
          zb.z[i] = h.t;
          zb.who[i] = static_cast<std::uint8_t>(k);
        }
      }
    }
  }
}

/// Joint positions, pixels and states from the z-buffer: a joint is hidden (kInferred) when the
/// nearest surface at its pixel is clearly in front of the joint's own surface (the front of
/// the parts it belongs to), kNotTracked when it projects outside the image.
inline void joint_states(const Screen& screen, const Pose& pose, const ZBuffer& zb, Skeleton<KinectV1>& skeleton) {
  const PinholeCamera& camera = screen.camera();
  for (int j = 0; j < KinectV1::kCount; ++j) {
    const std::size_t js = static_cast<std::size_t>(j);
    const Vec3& p = pose.joints[js];
    skeleton.position[js] = p;
    const auto uv = camera.project(p);
    if (uv) skeleton.pixel[js] = *uv;
    if (!uv || !camera.inside(*uv)) {
      skeleton.state[js] = JointState::kNotTracked;
      continue;
    }
    const int u = std::clamp(static_cast<int>(std::floor(uv->x() + 0.5f)), 0, screen.width() - 1);
    const int v = std::clamp(static_cast<int>(std::floor(uv->y() + 0.5f)), 0, screen.height() - 1);
    const Vec3 d = p / p.z();
    float own = std::numeric_limits<float>::infinity();
    for (int k = 0; k < pose.count; ++k) {
      if (!((pose.own[js] >> static_cast<unsigned>(k)) & 1u)) continue;
      const Primitive& P = pose.parts[static_cast<std::size_t>(k)];
      own = std::min(own, intersect(P.cone, P.q_o, P.A * d).t);
    }
    if (!std::isfinite(own)) own = p.z();
    skeleton.state[js] = zb.z_at(u, v) < own - kHiddenMargin ? JointState::kInferred : JointState::kTracked;
  }
}

}  // namespace reid::synth::detail
