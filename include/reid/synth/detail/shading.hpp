// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Shading the synthetic people and their room: the albedo of every body part (clothes, skin,
// hair, shoes), Lambert light with ambient, a vignette and the sequence's tone curve, and a
// soft contact shadow around the feet. Works on the visibility that raster.hpp computes.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "reid/core/joint_set.hpp"
#include "reid/synth/detail/body.hpp"
#include "reid/synth/detail/look.hpp"
#include "reid/synth/detail/random.hpp"
#include "reid/synth/detail/raster.hpp"
#include "reid/synth/detail/round_cone.hpp"
#include "reid/synth/detail/scene.hpp"

namespace reid::synth::detail {

/// Lens vignetting: 1 at the principal point, 0.78 at the image corners.
/// `vig_scale` is 1 / (cx^2 + cy^2) of the camera.
[[nodiscard]] inline float vignette(const PinholeCamera& c, float vig_scale, int u, int v) noexcept {
  const float du = static_cast<float>(u) - c.cx, dv = static_cast<float>(v) - c.cy;
  return 1.f - 0.22f * (du * du + dv * dv) * vig_scale;
}

/// 1 / (cx^2 + cy^2), the scale vignette() expects.
[[nodiscard]] inline float vignette_scale(const PinholeCamera& c) noexcept { return 1.f / (c.cx * c.cx + c.cy * c.cy); }

/// The displayed 8-bit value of one channel of a surface of albedo a under `shade`.
[[nodiscard]] inline std::uint8_t display(const ToneCurve& tone, float albedo, float shade, float colour) noexcept {
  return static_cast<std::uint8_t>(tone(albedo * shade * colour) + 0.5f);
}

/// Albedo of the body of look L and shape B at local point q (normal nl) of primitive P.
[[nodiscard]] inline Vec3 material(const Look& L, const BodyShape& B, const Primitive& P, const Vec3& q,
                                   const Vec3& nl) noexcept {
  const Vec3 pm = q.cwiseProduct(P.scale);  // metric point in the part frame
  const float around = fast_atan2(q.y(), q.x()) * (0.5f / kPi) + 0.5f;
  const float axial = P.axial_offset + pm.z();
  const std::uint32_t seed = L.noise ^ (static_cast<std::uint32_t>(P.part) * 0x9E3779B9u);
  auto folds = [&](const Vec3& c) {
    return Vec3(c * (0.86f + 0.28f * value_noise(pm.x() * 9.f, pm.y() * 9.f, pm.z() * 9.f, seed ^ 0xF01Du)));
  };
  auto shirt = [&]() { return folds(garment_albedo(L.shirt, axial, around, P.circumference, pm, seed)); };
  auto trousers = [&]() { return folds(garment_albedo(L.trousers, axial, around, P.circumference, pm, seed)); };
  auto skin = [&]() {
    return Vec3(L.skin * (0.93f + 0.14f * value_noise(pm.x() * 25.f, pm.y() * 25.f, pm.z() * 25.f, seed)));
  };
  switch (P.part) {
    case Part::kPelvis: {
      const float waist = L.waist * B.spine_low;
      if (L.belt && std::fabs(axial - waist) < 0.022f) {
        if (q.y() > 0.f && std::fabs(pm.x()) < 0.025f) return srgb(0xB8B8B0);  // buckle
        return L.belt_colour;
      }
      return axial < waist ? trousers() : shirt();
    }
    case Part::kChest: {
      Vec3 c;
      if (q.y() > 0.f && L.print.shape != PrintShape::kNone && print_albedo(L.print, pm.x(), axial, c)) return c;
      return shirt();
    }
    case Part::kNeck:
      return skin();
    case Part::kHead:
      return head_albedo(L, nl, pm);
    case Part::kHair:
      return L.hair * (0.7f + 0.6f * value_noise(pm.x() * 90.f, pm.y() * 90.f, pm.z() * 20.f, seed));
    case Part::kUpperArmL:
    case Part::kUpperArmR:
      return (L.long_sleeves || pm.z() < L.sleeve * B.upper_arm) ? shirt() : skin();
    case Part::kForearmL:
    case Part::kForearmR:
      return L.long_sleeves ? shirt() : skin();
    case Part::kHandL:
    case Part::kHandR:
      return skin();
    case Part::kThighL:
    case Part::kThighR:
      return (L.shorts && pm.z() > 0.6f * B.thigh) ? skin() : trousers();
    case Part::kShinL:
    case Part::kShinR:
      if (!L.shorts) return trousers();
      return pm.z() > B.shin - 0.1f ? L.sock : skin();
    case Part::kShoeL:
    case Part::kShoeR: {
      if (nl.y() > 0.55f) return L.sole;
      if (std::fabs(nl.x()) > 0.75f && std::fabs(pm.z() - 0.09f) < 0.03f) return L.sole;  // side stripe
      return L.shoe * (0.85f + 0.3f * value_noise(pm.x() * 40.f, pm.y() * 40.f, pm.z() * 40.f, seed));
    }
  }
  return L.skin;
}

/// Renders the empty room into `rgb` (3 bytes per pixel) and, when `depth` is not null, its
/// depth (metres); both are resized to the screen.
inline void render_room(const Screen& screen, const Room& room, const Lighting& light, const ToneCurve& tone,
                        std::vector<std::uint8_t>& rgb, std::vector<float>* depth) {
  const int W = screen.width(), H = screen.height();
  const std::size_t N = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
  rgb.assign(3 * N, 0);
  if (depth) depth->assign(N, 0.f);
  const float vig_scale = vignette_scale(screen.camera());
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t i = screen.pix(u, v);
      const RoomHit h = trace_room(room, screen.x(u), screen.y(v));
      if (depth) (*depth)[i] = h.z;
      const float shade = (light.ambient + light.diffuse * std::max(0.f, h.normal.dot(light.dir))) *
                          vignette(screen.camera(), vig_scale, u, v);
      for (int c = 0; c < 3; ++c)
        rgb[3 * i + static_cast<std::size_t>(c)] = display(tone, h.albedo[c], shade, light.colour[c]);
    }
  }
}

/// Darkens the floor of `rgb` around the feet of `pose` (floor pixels nobody covers only, before
/// the body is shaded); `room_depth` is the empty room's depth, which tells the floor from a wall.
inline void floor_shadow(const Screen& screen, float floor_y, const std::vector<float>& room_depth, const ZBuffer& zb,
                         const Pose& pose, std::vector<std::uint8_t>& rgb) {
  using J = KinectV1;
  const Vec3 c = pose.joints[J::kHipCenter];
  const Vec3 fl = pose.joints[J::kFootLeft], fr = pose.joints[J::kFootRight];
  const float R = 0.7f, fy = floor_y;
  const Box b = screen.screen_box(Vec3(c.x() - R, fy, c.z() - R), Vec3(c.x() + R, fy, c.z() + R));
  for (int v = b.v0; v <= b.v1; ++v) {
    const float yp = screen.y(v);
    if (yp <= 1e-6f) continue;
    const float z = fy / yp;
    for (int u = b.u0; u <= b.u1; ++u) {
      const std::size_t i = screen.pix(u, v);
      if (zb.who_at(u, v) != kNobody) continue;
      const float x = screen.x(u) * z;
      if (std::fabs(room_depth[i] - z) > 1e-3f * z) continue;  // not the floor (a wall)
      auto blob = [&](const Vec3& p, float s) {                // smooth bump of radius 2.5 s
        const float dx = x - p.x(), dz = z - p.z();
        const float q = 1.f - (dx * dx + dz * dz) / (6.25f * s * s);
        return q > 0.f ? q * q : 0.f;
      };
      const float dark = std::min(0.6f, 0.35f * blob(c, 0.25f) + 0.3f * blob(fl, 0.09f) + 0.3f * blob(fr, 0.09f));
      if (dark < 0.01f) continue;
      std::uint8_t* p8 = rgb.data() + 3 * i;
      for (int k = 0; k < 3; ++k) p8[k] = static_cast<std::uint8_t>(static_cast<float>(p8[k]) * (1.f - dark) + 0.5f);
    }
  }
}

/// What shade_visible() draws into: full-size, row-major buffers of one frame.
struct Canvas {
  std::vector<std::uint8_t>& rgb;   ///< 3 bytes per pixel
  std::vector<float>& depth;        ///< metres
  std::vector<std::uint8_t>& mask;  ///< 255 on the person
};

/// Shades every pixel of `zb` that a surface owns (the occluder or a part of `pose`, whose
/// albedo comes from look L and shape B): colour, depth, and the mask on body pixels.
inline void shade_visible(const Screen& screen, const ZBuffer& zb, const Pose& pose, const Occluder& occ, const Look& L,
                          const BodyShape& B, const Lighting& light, const ToneCurve& tone, Canvas out) {
  const Box& touched = zb.box;
  const float vig_scale = vignette_scale(screen.camera());
  for (int v = touched.v0; v <= touched.v1; ++v) {
    const float yp = screen.y(v);
    for (int u = touched.u0; u <= touched.u1; ++u) {
      const std::size_t zi = zb.at(u, v);
      const std::uint8_t w = zb.who[zi];
      if (w == kNobody) continue;
      const std::size_t i = screen.pix(u, v);
      const float xp = screen.x(u);
      const Vec3 d(xp, yp, 1.f);
      Vec3 albedo, normal;
      if (w == kOccluder) {
        int axis = 0;
        const float t = box_hit(occ.lo, occ.hi, xp, yp, axis);
        normal = Vec3::Zero();
        normal[axis] = d[axis] > 0.f ? -1.f : 1.f;
        albedo = occluder_albedo(occ, d * t, axis);
      } else {
        const Primitive& P = pose.parts[w];
        const Vec3 qd = P.A * d;
        const ConeHit h = intersect(P.cone, P.q_o, qd);
        const Vec3 q = P.q_o + h.t * qd;
        const Vec3 nl = normal_at(P.cone, q, h.region);
        normal = (P.R * nl.cwiseQuotient(P.scale)).normalized();
        albedo = material(L, B, P, q, nl);
        out.mask[i] = 255;
      }
      out.depth[i] = zb.z[zi];
      const float facing = std::max(0.f, -normal.dot(d) / d.norm());
      const float shade =
          (light.ambient * (0.7f + 0.3f * facing) + light.diffuse * std::max(0.f, normal.dot(light.dir))) *
          vignette(screen.camera(), vig_scale, u, v);
      std::uint8_t* px8 = out.rgb.data() + 3 * i;
      for (int c = 0; c < 3; ++c) px8[c] = display(tone, albedo[c], shade, light.colour[c]);
    }
  }
}

}  // namespace reid::synth::detail
