// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// What a synthetic person wears: per-identity garments with procedural patterns evaluated in
// the coordinates of the body surface (along each part's axis and around it), so the texture
// moves with the body and is the same on every frame.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "reid/synth/detail/body.hpp"
#include "reid/synth/detail/random.hpp"

namespace reid::synth::detail {

/// Linear-light albedo of an sRGB colour given as 0xRRGGBB.
[[nodiscard]] inline Vec3 srgb(std::uint32_t hex) {
  auto lin = [](std::uint32_t c) { return std::pow(static_cast<float>(c) / 255.f, 2.2f); };
  return {lin((hex >> 16) & 0xFFu), lin((hex >> 8) & 0xFFu), lin(hex & 0xFFu)};
}

[[nodiscard]] inline float luminance(const Vec3& c) noexcept {
  return 0.2126f * c.x() + 0.7152f * c.y() + 0.0722f * c.z();
}

/// Grey level (0..255) of a linear albedo in full light, as descriptors see it: the 1/2.2 tone
/// curve, then the RGB2GRAY weights of ImageView::gray.
[[nodiscard]] inline float display_grey(const Vec3& c) noexcept {
  auto enc = [](float x) { return 255.f * std::pow(std::clamp(x, 0.f, 1.f), 1.f / 2.2f); };
  return 0.299f * enc(c.x()) + 0.587f * enc(c.y()) + 0.114f * enc(c.z());
}

/// Palettes (sRGB). Shirts draw from kShirt; a few entries are shared with kTrousers on purpose.
inline constexpr std::array<std::uint32_t, 18> kShirtPalette = {
    0xC0282D, 0x7A1F2B, 0xE07B24, 0xE8C547, 0x6B7B3A, 0x2E8B57, 0x1F7A7A, 0x6FA8DC, 0x2A52BE,
    0x1F2A4A, 0x6A3D9A, 0xE48FB0, 0xEDEDED, 0xB5B5B5, 0x3C3C3C, 0x1A1A1A, 0xD8C3A0, 0x7B5034};
inline constexpr std::array<std::uint32_t, 9> kTrousersPalette = {0x3B5A85, 0x26344F, 0x1C1C1C, 0x6E6E6E, 0xB8A07A,
                                                                  0x5C4330, 0x232B45, 0x5A5E3A, 0x7F9CC0};
inline constexpr std::array<std::uint32_t, 5> kSkinPalette = {0xF1C8A8, 0xE0AC85, 0xC68B65, 0x8D5A3B, 0x5C3A26};
inline constexpr std::array<std::uint32_t, 6> kHairPalette = {0x1B1410, 0x3B2416, 0x6B4423,
                                                              0xC9A15A, 0x8E8E8E, 0x8C3B1F};
inline constexpr std::array<std::uint32_t, 6> kShoePalette = {0xF2F2F2, 0x1E1E1E, 0x5B3A22,
                                                              0x777777, 0xB22222, 0x2A4D8F};

/// Fabric patterns.
enum class Pattern : std::uint8_t { kMarl, kStripes, kChecks, kDots, kBlotches, kDenim };
inline constexpr int kPatterns = 6;

/// One garment: colours and a pattern in surface coordinates.
struct Garment {
  Pattern pattern = Pattern::kMarl;
  Vec3 c0{0.5f, 0.5f, 0.5f}, c1{0.2f, 0.2f, 0.2f}, c2{0.8f, 0.8f, 0.8f};
  float period = 0.06f;  ///< stripe period, check size or dot spacing (metres)
  float tilt = 0.f;      ///< stripe orientation: 0 = rings around the part (horizontal), pi/2 = along it
  float duty = 0.4f;     ///< share of the period in c1
  float duty2 = 0.f;     ///< share of a thin accent band in c2 (stripes of two widths)
  int colour = 0;        ///< palette index of c0
};

/// Front print on the shirt (the back has none).
enum class PrintShape : std::uint8_t { kNone, kDisc, kRing, kStar, kDiamond, kText, kBand };
struct Print {
  PrintShape shape = PrintShape::kNone;
  Vec3 c0{1.f, 1.f, 1.f}, c1{0.f, 0.f, 0.f};
  float size = 0.14f;    ///< metres
  float height = 0.35f;  ///< torso coordinate (metres above HipCenter) of its centre
  std::uint32_t glyphs = 0;
};

/// Everything about a person's appearance.
struct Look {
  Garment shirt, trousers;
  Print print;
  bool long_sleeves = true, shorts = false, belt = false;
  float sleeve = 1.f;  ///< short sleeve length as a share of the upper arm
  float waist = 0.5f;  ///< shirt hem, as a share of HipCenter-Spine above HipCenter (low = untucked)
  Vec3 skin = Vec3::Zero(), hair = Vec3::Zero(), shoe = Vec3::Zero(), sole = Vec3::Zero(), sock = Vec3::Zero();
  Vec3 belt_colour = Vec3::Zero(), lips = Vec3::Zero();
  float hairline_front = 0.45f, hairline_back = -0.2f;  ///< head-normal heights where hair starts
  std::uint32_t noise = 0;                              ///< seed of the fabric noise
};

/// A random garment; `colour` < 0 picks c0 from the palette at random.
template <std::size_t N>
[[nodiscard]] inline Garment make_garment(Rng& r, const std::array<std::uint32_t, N>& palette, int colour, Pattern p) {
  Garment g;
  g.pattern = p;
  g.colour = colour >= 0 ? colour : r.below(static_cast<int>(N));
  g.c0 = srgb(palette[static_cast<std::size_t>(g.colour)]);
  auto contrasting = [&](const Vec3& other) {
    Vec3 c = other;
    for (int k = 0; k < 16; ++k) {
      c = srgb(kShirtPalette[static_cast<std::size_t>(r.below(static_cast<int>(kShirtPalette.size())))]);
      // Grey-level contrast, so that the pattern is visible to descriptors of the grey image.
      if (std::fabs(display_grey(c) - display_grey(other)) > 45.f) break;
    }
    return c;
  };
  g.c1 = contrasting(g.c0);
  g.c2 = contrasting(g.c0);
  g.duty = r.uniform(0.2f, 0.55f);
  g.duty2 = r.chance(0.5f) ? r.uniform(0.05f, 0.14f) : 0.f;
  switch (p) {
    case Pattern::kStripes: {
      g.period = r.uniform(0.025f, 0.13f);
      const float u = r.uniform();
      g.tilt = u < 0.5f ? 0.f : (u < 0.75f ? 0.5f * kPi : r.sign() * r.uniform(0.5f, 1.05f));
      break;
    }
    case Pattern::kChecks:
      g.period = r.uniform(0.04f, 0.11f);
      g.duty = r.uniform(0.35f, 0.55f);
      g.c1 = 0.5f * (g.c0 + g.c2);
      break;
    case Pattern::kDots:
      g.period = r.uniform(0.045f, 0.09f);
      g.duty = r.uniform(0.5f, 0.8f);
      break;
    case Pattern::kDenim:
    case Pattern::kMarl:
    case Pattern::kBlotches:
      g.period = 0.05f;
      break;
  }
  return g;
}

/// Standard deviation of the grey level over a garment's pattern (0..255), from the share of
/// the surface each colour covers; a flat colour scores 0.
[[nodiscard]] inline float pattern_contrast(const Garment& g) {
  float w0 = 1.f, w1 = 0.f, w2 = 0.f;
  switch (g.pattern) {
    case Pattern::kStripes:
      w1 = g.duty;
      w2 = g.duty2;
      w0 = 1.f - w1 - w2;
      break;
    case Pattern::kChecks:
      w2 = g.duty * g.duty;
      w1 = 2.f * g.duty * (1.f - g.duty);
      w0 = 1.f - w1 - w2;
      break;
    case Pattern::kDots:
      w1 = 0.25f * kPi * g.duty * g.duty;
      w0 = 1.f - w1;
      break;
    case Pattern::kBlotches:
      w0 = 0.35f;
      w1 = 0.3f;
      w2 = 0.35f;
      break;
    case Pattern::kMarl:
      w0 = 0.7f;
      w1 = 0.3f;
      break;
    case Pattern::kDenim:
      w0 = 1.f;
      break;
  }
  const float g0 = display_grey(g.c0), g1 = display_grey(g.c1), g2 = display_grey(g.c2);
  const float m = w0 * g0 + w1 * g1 + w2 * g2;
  return std::sqrt(w0 * (g0 - m) * (g0 - m) + w1 * (g1 - m) * (g1 - m) + w2 * (g2 - m) * (g2 - m));
}

/// Draws the look of identity number `previous.size()`, different from all previous ones: no two
/// share shirt colour and pattern, but some share the shirt colour with another pattern.
[[nodiscard]] inline Look make_look(Rng& r, const std::vector<Look>& previous) {
  Look L;
  const bool share = !previous.empty() && r.chance(0.35f);
  const int shared_colour =
      share ? previous[static_cast<std::size_t>(r.below(static_cast<int>(previous.size())))].shirt.colour : -1;
  for (int attempt = 0; attempt < 64; ++attempt) {
    const float u = r.uniform();
    const Pattern p = u < 0.14f   ? Pattern::kMarl
                      : u < 0.5f  ? Pattern::kStripes
                      : u < 0.7f  ? Pattern::kChecks
                      : u < 0.85f ? Pattern::kDots
                                  : Pattern::kBlotches;
    L.shirt = make_garment(r, kShirtPalette, attempt < 32 ? shared_colour : -1, p);
    const bool clash = std::any_of(previous.begin(), previous.end(), [&](const Look& o) {
      return o.shirt.colour == L.shirt.colour && o.shirt.pattern == L.shirt.pattern;
    });
    if (!clash && pattern_contrast(L.shirt) > 25.f) break;
  }
  const float tu = r.uniform();
  const Pattern tp = tu < 0.45f ? Pattern::kDenim : (tu < 0.85f ? Pattern::kMarl : Pattern::kChecks);
  L.trousers = make_garment(r, kTrousersPalette, -1, tp);
  if (tp == Pattern::kChecks) {
    L.trousers.c2 = L.trousers.c0 * 0.45f;
    L.trousers.c1 = 0.5f * (L.trousers.c0 + L.trousers.c2);
  } else if (tp == Pattern::kMarl) {
    L.trousers.c1 = L.trousers.c0 * 0.65f;  // trousers are quieter: the same yarn, darker
  }
  L.long_sleeves = r.chance(0.5f);
  L.sleeve = r.uniform(0.35f, 0.65f);
  L.shorts = r.chance(0.15f);
  const bool untucked = r.chance(0.4f);
  L.waist = untucked ? r.uniform(-0.15f, 0.15f) : r.uniform(0.4f, 0.6f);
  L.belt = !untucked && r.chance(0.5f);
  L.skin = srgb(kSkinPalette[static_cast<std::size_t>(r.below(static_cast<int>(kSkinPalette.size())))]);
  L.hair = srgb(kHairPalette[static_cast<std::size_t>(r.below(static_cast<int>(kHairPalette.size())))]);
  L.shoe = srgb(kShoePalette[static_cast<std::size_t>(r.below(static_cast<int>(kShoePalette.size())))]);
  L.sole = luminance(L.shoe) > 0.5f ? srgb(0x2A2A2A) : srgb(0xE8E8E8);
  L.sock = r.chance(0.5f) ? srgb(0xEEEEEE) : srgb(0x202020);
  L.belt_colour = r.chance(0.5f) ? srgb(0x2B1D14) : srgb(0x111111);
  L.lips = L.skin.cwiseProduct(Vec3(0.8f, 0.45f, 0.45f));
  L.hairline_front = r.uniform(0.3f, 0.6f);
  L.hairline_back = r.uniform(-0.45f, -0.05f);
  const bool marl = L.shirt.pattern == Pattern::kMarl;
  if (marl || r.chance(0.55f)) {
    L.print.shape = static_cast<PrintShape>(1 + r.below(6));
    L.print.c0 = srgb(kShirtPalette[static_cast<std::size_t>(r.below(static_cast<int>(kShirtPalette.size())))]);
    if (std::fabs(display_grey(L.print.c0) - display_grey(L.shirt.c0)) < 50.f)
      L.print.c0 = display_grey(L.shirt.c0) > 128.f ? srgb(0x151515) : srgb(0xF0F0F0);
    L.print.c1 = L.shirt.c1;
    L.print.size = r.uniform(0.1f, 0.17f);
    L.print.glyphs = static_cast<std::uint32_t>(r.next());
  }
  L.noise = static_cast<std::uint32_t>(r.next());
  return L;
}

/// Albedo of a garment at a surface point: `axial` metres along the part, `around` in [0, 1)
/// around it, `circ` the part's girth, `p` the point in the part's metric frame.
[[nodiscard]] inline Vec3 garment_albedo(const Garment& g, float axial, float around, float circ, const Vec3& p,
                                         std::uint32_t seed) noexcept {
  Vec3 c = g.c0;
  switch (g.pattern) {
    case Pattern::kStripes: {
      const float n = std::max(0.f, std::round(circ * std::sin(std::fabs(g.tilt)) / g.period));
      const float phase = axial * std::cos(g.tilt) / g.period + around * n * (g.tilt < 0.f ? -1.f : 1.f);
      const float f = fract(phase);
      c = f < g.duty ? g.c1 : (f < g.duty + g.duty2 ? g.c2 : g.c0);
      break;
    }
    case Pattern::kChecks: {
      const float n = std::max(1.f, std::round(circ / g.period));
      const bool a = fract(axial / g.period) < g.duty, b = fract(around * n) < g.duty;
      c = a && b ? g.c2 : (a || b ? g.c1 : g.c0);
      if (g.duty2 > 0.f && (std::fabs(fract(axial / g.period + 0.25f) - 0.5f) < 0.5f * g.duty2 ||
                            std::fabs(fract(around * n + 0.25f) - 0.5f) < 0.5f * g.duty2))
        c = g.c2 * 0.6f + Vec3::Constant(0.35f);
      break;
    }
    case Pattern::kDots: {
      const float n = std::max(1.f, std::round(circ / g.period));
      const float row = axial / g.period;
      float col = around * n;
      if (floor_int(row) & 1) col += 0.5f;
      const float dx = (fract(col) - 0.5f) * (circ / n), dy = (fract(row) - 0.5f) * g.period;
      const float rr = 0.5f * g.duty * g.period;
      if (dx * dx + dy * dy < rr * rr) c = g.c1;
      break;
    }
    case Pattern::kBlotches: {
      const float v = 0.65f * value_noise(p.x() * 11.f, p.y() * 11.f, p.z() * 11.f, seed) +
                      0.35f * value_noise(p.x() * 27.f, p.y() * 27.f, p.z() * 27.f, seed ^ 0xB10Cu);
      c = v < 0.43f ? g.c0 : (v < 0.57f ? g.c1 : g.c2);
      break;
    }
    case Pattern::kMarl: {  // heather: slub streaks of the second yarn around the part, and grain
      const float slub = value_noise(p.x() * 7.f, p.y() * 7.f, p.z() * 45.f, seed);
      const float grain = value_noise(p.x() * 80.f, p.y() * 80.f, p.z() * 80.f, seed ^ 0x6A1Du);
      c = (g.c0 + (g.c1 - g.c0) * (0.9f * smoothstep(0.42f, 0.62f, slub))) * (0.8f + 0.4f * grain);
      break;
    }
    case Pattern::kDenim: {
      const float twill = fract((axial + around * circ) * 160.f) < 0.5f ? 1.f : 0.78f;
      const float fade = value_noise(p.x() * 9.f, p.y() * 9.f, p.z() * 9.f, seed);
      c = g.c0 * twill * (0.75f + 0.55f * fade);
      break;
    }
  }
  return c;
}

/// Whether the chest point (lateral x, torso height z) on the front lies on the print, and its colour.
[[nodiscard]] inline bool print_albedo(const Print& pr, float x, float z, Vec3& out) noexcept {
  const float u = x, v = z - pr.height, h = 0.5f * pr.size;
  if (std::fabs(u) > pr.size || std::fabs(v) > pr.size) return false;
  switch (pr.shape) {
    case PrintShape::kNone:
      return false;
    case PrintShape::kDisc:
      if (u * u + v * v < h * h) {
        out = (u * u + v * v < 0.3f * h * h) ? pr.c1 : pr.c0;
        return true;
      }
      return false;
    case PrintShape::kRing: {
      const float r2 = u * u + v * v;
      if (r2 < h * h && r2 > 0.45f * h * h) {
        out = pr.c0;
        return true;
      }
      if (r2 < 0.12f * h * h) {
        out = pr.c0;
        return true;
      }
      return false;
    }
    case PrintShape::kStar: {
      const float r = std::sqrt(u * u + v * v);
      const float a = fract(fast_atan2(u, v) * (5.f / (2.f * kPi))) - 0.5f;
      if (r < h * (0.42f + 0.58f * (1.f - 2.f * std::fabs(a)))) {
        out = pr.c0;
        return true;
      }
      return false;
    }
    case PrintShape::kDiamond:
      if (std::fabs(u) + std::fabs(v) < h) {
        out = std::fabs(u) + std::fabs(v) < 0.5f * h ? pr.c1 : pr.c0;
        return true;
      }
      return false;
    case PrintShape::kText: {
      const float cell = pr.size * 0.075f;  // 4 glyphs of 3x5 cells with one-cell gaps
      const int cx = floor_int(u / cell + 8.f), cy = floor_int(-v / cell + 2.5f);
      if (cx < 0 || cx >= 16 || cy < 0 || cy >= 5) return false;
      const int glyph = cx / 4, col = cx % 4;
      if (col == 3) return false;
      const std::uint32_t bits = hash32(pr.glyphs + static_cast<std::uint32_t>(glyph) * 0x9E3779B9u);
      if ((bits >> static_cast<unsigned>(cy * 3 + col)) & 1u) {
        out = pr.c0;
        return true;
      }
      return false;
    }
    case PrintShape::kBand:
      if (std::fabs(v) < 0.22f * pr.size) {
        out = std::fabs(v) < 0.16f * pr.size ? pr.c0 : pr.c1;
        return true;
      }
      return false;
  }
  return false;
}

/// Albedo of a point of the head: n is the unit normal of the head ellipsoid (x right, y front, z up).
[[nodiscard]] inline Vec3 head_albedo(const Look& L, const Vec3& n, const Vec3& p) noexcept {
  const float front = smoothstep(-0.35f, 0.55f, n.y());
  const float thr = lerp(L.hairline_back, L.hairline_front, front) + 0.12f * n.x() * n.x();
  if (n.z() > thr)
    return L.hair * (0.7f + 0.6f * value_noise(p.x() * 90.f, p.y() * 25.f, p.z() * 90.f, L.noise ^ 0x4A1Eu));
  Vec3 c = L.skin * (0.94f + 0.12f * value_noise(p.x() * 30.f, p.y() * 30.f, p.z() * 30.f, L.noise));
  if (n.y() > 0.6f) {
    const float ex = std::fabs(n.x()) - 0.34f;
    if (std::fabs(ex) < 0.09f && std::fabs(n.z() - 0.12f) < 0.05f) return Vec3(0.03f, 0.025f, 0.02f);
    if (std::fabs(ex) < 0.13f && std::fabs(n.z() - 0.25f) < 0.028f) return L.hair;
    if (std::fabs(n.x()) < 0.2f && std::fabs(n.z() + 0.42f) < 0.035f) return L.lips;
    if (std::fabs(n.x()) < 0.06f && n.z() > -0.25f && n.z() < 0.05f) c *= 0.85f;  // nose ridge shadow
  }
  return c;
}

}  // namespace reid::synth::detail
