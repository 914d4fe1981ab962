// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The one primitive the synthetic bodies are made of: a round cone (the convex hull of two
// spheres), seen through an affine map so that it can also be an elliptic torso, a flattened
// hand or an ellipsoidal head. Rays are intersected analytically, so silhouettes are exact
// at any image size.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>

namespace reid::synth::detail {

/// Which part of a round cone a ray hit.
enum class ConeRegion : std::uint8_t { kNone, kCapA, kCapB, kBody };

/// Ray parameter and region of a hit; t is +infinity when the ray misses.
struct ConeHit {
  float t = std::numeric_limits<float>::infinity();
  ConeRegion region = ConeRegion::kNone;
};

/// Round cone in its local frame: a sphere of radius ra at the origin, one of radius rb at
/// (0, 0, h), and the cone tangent to both. When one sphere contains the other (|ra - rb| >= h,
/// e.g. h = 0 for a sphere) the shape is the union of the two spheres, i.e. the larger one.
struct RoundCone {
  float ra = 0.f, rb = 0.f, h = 0.f;
  float sin_a = 0.f, cos_a = 1.f, cos2_a = 1.f;  ///< half-angle of the tangent cone
  bool has_body = false;

  static RoundCone make(float ra, float rb, float h) noexcept {
    RoundCone c;
    c.ra = ra;
    c.rb = rb;
    c.h = h;
    if (h > std::fabs(ra - rb) + 1e-6f) {
      c.has_body = true;
      c.sin_a = (ra - rb) / h;
      c.cos2_a = 1.f - c.sin_a * c.sin_a;
      c.cos_a = std::sqrt(c.cos2_a);
    }
    return c;
  }
};

/// First hit of the ray o + t d (t > 0) with a sphere of radius r at the local point (0, 0, cz).
/// d need not be unit length; t is in units of d.
[[nodiscard]] inline float sphere_hit(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float dd, float cz,
                                      float r) noexcept {
  const float ox = o.x(), oy = o.y(), oz = o.z() - cz;
  const float b = ox * d.x() + oy * d.y() + oz * d.z();
  const float c = ox * ox + oy * oy + oz * oz - r * r;
  const float disc = b * b - dd * c;
  if (disc < 0.f) return std::numeric_limits<float>::infinity();
  const float t = (-b - std::sqrt(disc)) / dd;
  return t > 0.f ? t : std::numeric_limits<float>::infinity();
}

/// First hit of the ray o + t d (t > 0, d any length) with the round cone. The entry point of a
/// ray into a convex hull of two balls lies on one ball or on the tangent cone between the
/// tangent circles, and every point of either ball lies in the hull, so the entry is the
/// smallest of the two sphere hits and the valid cone-body hits.
[[nodiscard]] inline ConeHit intersect(const RoundCone& c, const Eigen::Vector3f& o,
                                       const Eigen::Vector3f& d) noexcept {
  ConeHit hit;
  const float dd = d.squaredNorm();
  const float ta = sphere_hit(o, d, dd, 0.f, c.ra);
  if (ta < hit.t) hit = {ta, ConeRegion::kCapA};
  if (c.h > 0.f || c.rb != c.ra) {
    const float tb = sphere_hit(o, d, dd, c.h, c.rb);
    if (tb < hit.t) hit = {tb, ConeRegion::kCapB};
  }
  if (!c.has_body) return hit;
  // Body: points p with axial s = p.z and radial rho satisfy rho cos(a) + s sin(a) = ra, for s in
  // [ra sin(a), h + rb sin(a)] (the tangent circles); squared: cos^2 (|p|^2 - s^2) = (ra - s sin)^2.
  const float s0 = o.z(), sd = d.z();
  const float od = o.dot(d), oo = o.squaredNorm();
  const float k = c.ra - s0 * c.sin_a;
  const float A = c.cos2_a * dd - sd * sd;
  const float B = c.cos2_a * (od - s0 * sd) + k * c.sin_a * sd;
  const float C = c.cos2_a * (oo - s0 * s0) - k * k;
  const float lo = c.ra * c.sin_a, hi = c.h + c.rb * c.sin_a;
  auto consider = [&](float t) {
    if (!(t > 0.f) || !(t < hit.t)) return;
    const float s = s0 + t * sd;
    if (s >= lo && s <= hi) hit = {t, ConeRegion::kBody};
  };
  if (std::fabs(A) > 1e-12f) {
    const float disc = B * B - A * C;
    if (disc >= 0.f) {
      const float sq = std::sqrt(disc);
      consider((-B - sq) / A);
      consider((-B + sq) / A);
    }
  } else if (std::fabs(B) > 1e-12f) {
    consider(-C / (2.f * B));
  }
  return hit;
}

/// Outward unit normal of the round cone at a surface point q of region r (local frame).
[[nodiscard]] inline Eigen::Vector3f normal_at(const RoundCone& c, const Eigen::Vector3f& q, ConeRegion r) noexcept {
  switch (r) {
    case ConeRegion::kCapB:
      return Eigen::Vector3f(q.x(), q.y(), q.z() - c.h) / c.rb;
    case ConeRegion::kBody: {
      const float rho = std::sqrt(q.x() * q.x() + q.y() * q.y());
      if (rho < 1e-9f) return Eigen::Vector3f::UnitZ();
      return Eigen::Vector3f(c.cos_a * q.x() / rho, c.cos_a * q.y() / rho, c.sin_a);
    }
    case ConeRegion::kCapA:
    case ConeRegion::kNone:
      break;
  }
  return q / c.ra;
}

/// True when the local point q lies inside the round cone (the hull is the union of the balls
/// of linearly interpolated centre and radius). A slow oracle, for tests only.
[[nodiscard]] inline bool inside_by_sampling(const RoundCone& c, const Eigen::Vector3f& q, int samples = 400) noexcept {
  for (int i = 0; i <= samples; ++i) {
    const float s = static_cast<float>(i) / static_cast<float>(samples);
    const float r = c.ra + s * (c.rb - c.ra);
    const Eigen::Vector3f centre(0.f, 0.f, s * c.h);
    if ((q - centre).squaredNorm() <= r * r) return true;
  }
  return false;
}

}  // namespace reid::synth::detail
