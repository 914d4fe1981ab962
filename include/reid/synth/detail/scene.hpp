// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The world around the synthetic people: a textured room (floor, walls, ceiling) seen by a
// level camera, the lighting and tone curve of a sequence, the probe occluder, and the paths
// people walk.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "reid/synth/detail/body.hpp"
#include "reid/synth/detail/look.hpp"
#include "reid/synth/detail/random.hpp"

namespace reid::synth::detail {

/// Light of a sequence: Lambert with one directional light plus ambient, then the camera's
/// gain, colour balance and tone curve.
struct Lighting {
  Vec3 dir{-0.3f, -0.85f, -0.45f};  ///< unit vector towards the light, camera frame
  Vec3 colour{1.f, 1.f, 1.f};       ///< per-channel multiplier (colour cast, white balance)
  float ambient = 0.38f, diffuse = 0.72f;
  float gain = 1.f;   ///< exposure
  float gamma = 1.f;  ///< tone curve x^(1 / (2.2 gamma)): above 1 lifts the mid-tones, below 1 darkens them
};

/// The lighting of gallery sequences (and of probes without illumination change).
[[nodiscard]] inline Lighting base_lighting(std::uint64_t seed) {
  Rng r(hash_keys(seed, 0x119E7u));
  Lighting l;
  l.dir = Vec3(r.uniform(-0.45f, -0.15f), -0.85f, r.uniform(-0.55f, -0.35f)).normalized();
  l.colour = Vec3(r.uniform(0.97f, 1.03f), 1.f, r.uniform(0.97f, 1.03f));
  return l;
}

/// A strongly different lighting: either a dim, warm room lit from the side or a bright, cold
/// one lit from behind, as with the auto exposure of a Kinect moved to another room (IAS-Lab).
[[nodiscard]] inline Lighting changed_lighting(std::uint64_t seed) {
  Rng r(hash_keys(seed, 0xC4A96Eu));
  Lighting l;
  if (r.chance(0.5f)) {
    l.dir = Vec3(r.sign() * 0.9f, -0.42f, r.uniform(-0.1f, 0.15f)).normalized();
    l.colour = Vec3(1.18f, 0.95f, 0.66f);
    l.ambient = 0.2f;
    l.diffuse = 0.9f;
    l.gain = r.uniform(0.42f, 0.55f);
    l.gamma = r.uniform(0.75f, 0.9f);
  } else {
    l.dir = Vec3(r.sign() * 0.65f, -0.6f, 0.45f).normalized();
    l.colour = Vec3(0.78f, 1.f, 1.28f);
    l.ambient = 0.52f;
    l.diffuse = 0.55f;
    l.gain = r.uniform(1.45f, 1.7f);
    l.gamma = r.uniform(1.15f, 1.35f);
  }
  return l;
}

/// Linear radiance -> 8-bit value (before the colour cast, which is per channel), tabulated.
struct ToneCurve {
  static constexpr int kSize = 4096;
  static constexpr float kMax = 2.f;
  std::array<float, kSize + 1> lut{};
  void build(const Lighting& l) {
    for (int i = 0; i <= kSize; ++i) {
      const float x = std::min(1.f, l.gain * kMax * static_cast<float>(i) / static_cast<float>(kSize));
      lut[static_cast<std::size_t>(i)] = 255.f * std::pow(x, 1.f / (2.2f * l.gamma));
    }
  }
  [[nodiscard]] float operator()(float x) const noexcept {
    const float f = std::clamp(x, 0.f, kMax) * (static_cast<float>(kSize) / kMax);
    const int i = static_cast<int>(f);
    if (i >= kSize) return lut[kSize];
    const float w = f - static_cast<float>(i);
    return lut[static_cast<std::size_t>(i)] +
           w * (lut[static_cast<std::size_t>(i) + 1] - lut[static_cast<std::size_t>(i)]);
  }
};

/// A room: camera at the origin looking along +z, floor at y = floor_y (the camera height),
/// a back wall, two side walls and a ceiling.
struct Room {
  float floor_y = 0.95f, ceiling_y = -1.75f, back_z = 5.8f, half_width = 3.2f;
  bool planks = false;
  float tile = 0.5f;
  Vec3 floor0 = Vec3::Zero(), floor1 = Vec3::Zero(), grout = Vec3::Zero(), wall = Vec3::Zero(), side = Vec3::Zero();
  Vec3 ceiling = Vec3::Zero(), skirting = Vec3::Zero(), door = Vec3::Zero(), poster_frame = Vec3::Zero();
  float door_x = -1.8f, door_w = 0.9f, poster_x = 0.6f, poster_w = 1.1f, poster_y0 = 1.0f, poster_h = 0.75f;
  float window_z = 3.0f;
  std::uint32_t seed = 0;
};

/// A room around a level camera at `camera_height`, large enough for people walking up to
/// `far_m` away anywhere in a field of view of half-angle tangent `half_tan`.
[[nodiscard]] inline Room make_room(std::uint64_t seed, float camera_height, float far_m, float half_tan) {
  Rng r(hash_keys(seed, 0x400Du));
  Room m;
  m.floor_y = camera_height;
  m.ceiling_y = std::min(camera_height - r.uniform(2.6f, 2.9f), -1.f);
  m.back_z = std::max(r.uniform(5.4f, 6.4f), far_m + 1.5f);
  m.half_width = std::max(r.uniform(2.9f, 3.6f), far_m * half_tan + 1.f);
  m.planks = r.chance(0.5f);
  m.tile = r.uniform(0.4f, 0.6f);
  static constexpr std::array<std::uint32_t, 4> floors = {0x8C7A66, 0x9A8F84, 0x6F5A45, 0xA39884};
  static constexpr std::array<std::uint32_t, 4> walls = {0xD9D4C7, 0xC9D3D6, 0xE3DCC8, 0xCFCFCF};
  m.floor0 = srgb(floors[static_cast<std::size_t>(r.below(4))]);
  m.floor1 = m.floor0 * r.uniform(0.75f, 0.9f);
  m.grout = m.floor0 * 0.55f;
  m.wall = srgb(walls[static_cast<std::size_t>(r.below(4))]);
  m.side = m.wall.cwiseProduct(Vec3(r.uniform(0.85f, 1.f), r.uniform(0.85f, 1.f), r.uniform(0.85f, 1.f)));
  m.ceiling = srgb(0xEEEEEA);
  m.skirting = srgb(0x5A5048);
  m.door = srgb(0x8A5A34);
  m.poster_frame = srgb(0x202020);
  m.door_x = r.uniform(-2.4f, -1.4f);
  m.poster_x = r.uniform(0.2f, 1.2f);
  m.poster_y0 = r.uniform(1.0f, 1.3f);
  m.window_z = r.uniform(2.0f, 4.0f);
  m.seed = static_cast<std::uint32_t>(r.next());
  return m;
}

/// Surface of the room hit by a pixel ray.
struct RoomHit {
  float z = 0.f;  ///< depth (metres)
  Vec3 albedo = Vec3::Zero(), normal = Vec3::Zero();
  bool floor = false;
};

/// Traces the ray (xp, yp, 1) through the room. The camera is inside a convex box, so the hit
/// is the nearest positive plane crossing.
[[nodiscard]] inline RoomHit trace_room(const Room& m, float xp, float yp) noexcept {
  RoomHit h;
  float t = m.back_z;
  int surface = 0;  // 0 back, 1 floor, 2 ceiling, 3 left, 4 right
  if (yp > 1e-6f && m.floor_y / yp < t) {
    t = m.floor_y / yp;
    surface = 1;
  }
  if (yp < -1e-6f && m.ceiling_y / yp < t) {
    t = m.ceiling_y / yp;
    surface = 2;
  }
  if (xp < -1e-6f && -m.half_width / xp < t) {
    t = -m.half_width / xp;
    surface = 3;
  }
  if (xp > 1e-6f && m.half_width / xp < t) {
    t = m.half_width / xp;
    surface = 4;
  }
  const float x = xp * t, y = yp * t, z = t;
  const float height = m.floor_y - y;  // above the floor
  h.z = z;
  switch (surface) {
    case 1: {  // floor
      h.floor = true;
      h.normal = Vec3(0.f, -1.f, 0.f);
      if (m.planks) {
        const float w = 0.16f, len = 1.3f;
        const float row = x / w;
        const int ir = floor_int(row);
        const float along = z / len + 0.37f * static_cast<float>(ir);
        const int ia = floor_int(along);
        const float tint = lattice01(ir, ia, m.seed);
        const float grain = value_noise(x * 40.f, z * 3.f, m.seed ^ 0x77u);
        h.albedo = (m.floor0 * (0.8f + 0.35f * tint)) * (0.85f + 0.3f * grain);
        if (fract(row) < 0.04f || fract(along) < 0.008f) h.albedo = m.grout;
      } else {
        const float u = x / m.tile, v = z / m.tile;
        const int iu = floor_int(u), iv = floor_int(v);
        const Vec3 base = ((iu + iv) & 1) ? m.floor0 : m.floor1;
        const float speck = value_noise(x * 25.f, z * 25.f, m.seed);
        h.albedo = base * (0.88f + 0.14f * lattice01(iu, iv, m.seed) + 0.16f * (speck - 0.5f));
        if (fract(u) < 0.015f || fract(v) < 0.015f) h.albedo = m.grout;
      }
      break;
    }
    case 2:
      h.normal = Vec3(0.f, 1.f, 0.f);
      h.albedo = m.ceiling;
      if (std::fabs(fract(x / 1.2f) - 0.5f) < 0.2f && std::fabs(fract(z / 1.8f) - 0.5f) < 0.15f)
        h.albedo = Vec3(1.f, 1.f, 1.f) * 1.6f;  // light panels
      break;
    case 3:
    case 4: {
      h.normal = Vec3(surface == 3 ? 1.f : -1.f, 0.f, 0.f);
      h.albedo = m.side * (0.93f + 0.1f * value_noise(z * 6.f, height * 6.f, m.seed ^ 0x5Du));
      if (surface == 4 && std::fabs(z - m.window_z) < 0.6f && height > 0.9f && height < 2.1f) {
        h.albedo =
            (std::fabs(z - m.window_z) > 0.56f || std::fabs(height - 1.5f) > 0.56f || std::fabs(z - m.window_z) < 0.02f)
                ? srgb(0xDDDDDD)
                : srgb(0xA9C7E0) * 1.4f;
      }
      if (height < 0.1f) h.albedo = m.skirting;
      break;
    }
    default: {  // back wall
      h.normal = Vec3(0.f, 0.f, -1.f);
      h.albedo = m.wall * (0.93f + 0.1f * value_noise(x * 5.f, height * 5.f, m.seed ^ 0xAAu));
      if (x > m.door_x && x < m.door_x + m.door_w && height < 2.05f) {
        const bool frame = x < m.door_x + 0.05f || x > m.door_x + m.door_w - 0.05f || height > 2.0f;
        h.albedo =
            frame ? srgb(0xE0E0E0) : m.door * (0.85f + 0.3f * value_noise(x * 60.f, height * 4.f, m.seed ^ 0xD0u));
        if (!frame && std::fabs(x - (m.door_x + m.door_w - 0.12f)) < 0.04f && std::fabs(height - 1.0f) < 0.02f)
          h.albedo = srgb(0xC0C0C0);  // handle
      } else if (x > m.poster_x && x < m.poster_x + m.poster_w && height > m.poster_y0 &&
                 height < m.poster_y0 + m.poster_h) {
        const float u = (x - m.poster_x) / m.poster_w, v = (height - m.poster_y0) / m.poster_h;
        if (u < 0.03f || u > 0.97f || v < 0.04f || v > 0.96f) {
          h.albedo = m.poster_frame;
        } else {
          const int cu = floor_int(u * 5.f), cv = floor_int(v * 3.f);
          const std::uint32_t pick = hash32(static_cast<std::uint32_t>(cu * 7 + cv * 31) ^ m.seed);
          h.albedo = srgb(kShirtPalette[pick % kShirtPalette.size()]) * 0.8f + Vec3::Constant(0.1f);
        }
      } else if (height < 0.1f) {
        h.albedo = m.skirting;
      }
      break;
    }
  }
  return h;
}

/// The probe occluder: an axis-aligned box standing on the floor (a counter or a pillar).
struct Occluder {
  bool present = false;
  bool pillar = false;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  Vec3 colour = Vec3::Zero();
  std::uint32_t seed = 0;
};

/// Slab test of the ray t (xp, yp, 1) against an axis-aligned box; returns the entry depth
/// (infinity on a miss) and the axis (0, 1, 2) of the entry face.
[[nodiscard]] inline float box_hit(const Vec3& lo, const Vec3& hi, float xp, float yp, int& axis) noexcept {
  float t0 = 0.f, t1 = std::numeric_limits<float>::infinity();
  axis = 2;
  const float d[3] = {xp, yp, 1.f};
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(d[k]) < 1e-9f) {
      if (0.f < lo[k] || 0.f > hi[k]) return std::numeric_limits<float>::infinity();
      continue;
    }
    float a = lo[k] / d[k], b = hi[k] / d[k];
    if (a > b) std::swap(a, b);
    if (a > t0) {
      t0 = a;
      axis = k;
    }
    t1 = std::min(t1, b);
    if (t0 > t1) return std::numeric_limits<float>::infinity();
  }
  return t0 > 0.f ? t0 : std::numeric_limits<float>::infinity();
}

/// A walked path on the floor: heading psi(l) = psi0 + kappa l over arc length l in [0, length].
/// Heading 0 walks towards the camera (-z), pi/2 to the image right.
struct Path {
  float x0 = 0.f, z0 = 3.f, psi0 = 0.f, kappa = 0.f, length = 2.f, phase0 = 0.f;

  void at(float l, float& x, float& z, float& psi) const noexcept {
    psi = psi0 + kappa * l;
    if (std::fabs(kappa) < 1e-4f) {
      x = x0 + l * std::sin(psi0);
      z = z0 - l * std::cos(psi0);
    } else {
      x = x0 + (std::cos(psi0) - std::cos(psi)) / kappa;
      z = z0 + (std::sin(psi0) - std::sin(psi)) / kappa;
    }
  }
};

/// Limits the paths must respect.
struct PathLimits {
  float near_m = 1.6f, far_m = 3.5f, length_m = 2.f;
  float half_tan = 0.61f;  ///< tan of the horizontal half field of view
  bool turn_away = false;  ///< probes may turn away from the camera (back views)
};

/// True when the path stays between near and far (plus slack) and does not wander far out of view.
[[nodiscard]] inline bool path_ok(const Path& p, const PathLimits& lim, float far_slack, float side_slack) noexcept {
  for (int i = 0; i <= 24; ++i) {
    float x, z, psi;
    p.at(p.length * static_cast<float>(i) / 24.f, x, z, psi);
    if (z < lim.near_m || z > lim.far_m + far_slack) return false;
    if (std::fabs(x) > z * lim.half_tan + side_slack) return false;
  }
  return true;
}

/// Gallery: walking towards the camera, frontal or diagonal, from far to near.
[[nodiscard]] inline Path gallery_path(Rng& r, const PathLimits& lim) {
  Path p;
  for (int attempt = 0; attempt < 64; ++attempt) {
    // Towards the camera on a curve that sweeps the heading from one diagonal to the other, so
    // the enrolment sees the person from the front and from both sides (as BIWI's training
    // routine does), not from one view only.
    p.psi0 = r.sign() * r.uniform(0.5f, 0.8f);
    p.length = lim.length_m * r.uniform(0.9f, 1.1f);
    p.kappa = -2.f * p.psi0 / p.length * r.uniform(0.8f, 1.f);
    p.z0 = lim.far_m - r.uniform(0.f, 0.15f);
    p.x0 = r.uniform(-0.3f, 0.3f) * p.z0 * lim.half_tan - 0.5f * p.length * std::sin(p.psi0);
    if (path_ok(p, lim, 0.05f, 0.f)) return p;
    p.length = std::min(p.length, 0.95f * (lim.far_m - lim.near_m));
    if (path_ok(p, lim, 0.05f, 0.f)) return p;
  }
  p.psi0 = 0.f;
  p.kappa = 0.f;
  p.x0 = 0.f;
  p.z0 = lim.far_m;
  p.length = 0.9f * (lim.far_m - lim.near_m);
  return p;
}

/// Probe: entering from one side of the image, walking across in profile and turning towards the
/// camera (or, with lim.turn_away, either way, so some probes end in back views), so the views
/// differ from the gallery's.
[[nodiscard]] inline Path probe_path(Rng& r, const PathLimits& lim) {
  Path p;
  for (int attempt = 0; attempt < 128; ++attempt) {
    const float side = r.sign();  // +1: walks to the right, starting at the left edge
    p.psi0 = side * r.uniform(1.2f, 1.8f);
    p.length = lim.length_m * r.uniform(0.95f, 1.15f);
    const float turn = r.sign();  // drawn either way, so the rest of the stream does not depend on turn_away
    // Turning towards the camera sweeps the heading through the frontal view; away, to the back.
    p.kappa = (lim.turn_away ? turn : -side) * r.uniform(1.0f, 2.6f) / p.length;
    p.z0 = r.uniform(lim.near_m + 0.5f, lim.far_m - 0.2f);
    p.x0 = -side * p.z0 * lim.half_tan * r.uniform(0.7f, 0.95f);
    if (path_ok(p, lim, 0.4f, 0.1f)) return p;
  }
  p.psi0 = 0.5f * kPi;
  p.kappa = 0.f;
  p.z0 = 0.5f * (lim.near_m + lim.far_m) + 0.3f;
  p.x0 = -0.5f * lim.length_m;
  return p;
}

/// The probe occluder for `path`: usually a counter between the camera and the whole path
/// (hides the legs), sometimes a pillar the person passes behind half-way.
[[nodiscard]] inline Occluder make_occluder(Rng& r, const Path& path, const Room& room) {
  Occluder o;
  o.present = true;
  o.seed = static_cast<std::uint32_t>(r.next());
  std::array<Vec3, 17> pts;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    float x, z, psi;
    path.at(path.length * static_cast<float>(i) / 16.f, x, z, psi);
    pts[i] = Vec3(x, 0.f, z);
  }
  if (r.chance(0.65f)) {
    float zmin = 1e9f;
    for (const Vec3& p : pts) zmin = std::min(zmin, p.z());
    const float zf = std::max(0.9f, zmin - r.uniform(0.35f, 0.6f));
    float xlo = 1e9f, xhi = -1e9f;
    for (const Vec3& p : pts) {
      xlo = std::min(xlo, p.x() * zf / p.z());
      xhi = std::max(xhi, p.x() * zf / p.z());
    }
    const float top = r.uniform(0.55f, 0.8f);
    o.lo = Vec3(xlo - 0.35f, room.floor_y - top, zf);
    o.hi = Vec3(xhi + 0.35f, room.floor_y, zf + 0.45f);
    o.colour = srgb(r.chance(0.5f) ? 0x9C7B55 : 0x6E5840);
  } else {
    o.pillar = true;
    const Vec3 p = pts[5u + static_cast<std::size_t>(r.below(7))];
    const float w = r.uniform(0.17f, 0.25f);
    const float zp = std::max(1.0f, p.z() - r.uniform(0.4f, 0.7f));
    // Off the body's centre line, so that it hides one side of the body when passed.
    const float xp = (p.x() + r.sign() * r.uniform(0.08f, 0.18f)) * zp / p.z();
    o.lo = Vec3(xp - 0.5f * w, room.ceiling_y, zp - 0.5f * w);
    o.hi = Vec3(xp + 0.5f * w, room.floor_y, zp + 0.5f * w);
    o.colour = srgb(r.chance(0.5f) ? 0xB9B4AA : 0x8F9AA3);
  }
  return o;
}

/// Albedo of the occluder at the camera-frame point x.
[[nodiscard]] inline Vec3 occluder_albedo(const Occluder& o, const Vec3& x, int axis) noexcept {
  if (o.pillar) {
    const float n = value_noise(x.x() * 30.f + x.z() * 30.f, x.y() * 30.f, o.seed);
    Vec3 c = o.colour * (0.85f + 0.25f * n);
    if (std::fabs(fract((o.hi.y() - x.y()) / 1.3f) - 0.5f) > 0.48f) c *= 0.7f;
    return c;
  }
  // Wooden counter: grain along x, a darker top edge.
  const float grain = value_noise(x.x() * 4.f, x.y() * 60.f + x.z() * 60.f, o.seed);
  Vec3 c = o.colour * (0.75f + 0.4f * grain);
  if (axis == 1)
    c *= 1.15f;
  else if (x.y() - o.lo.y() < 0.04f)
    c *= 0.6f;
  return c;
}

}  // namespace reid::synth::detail
