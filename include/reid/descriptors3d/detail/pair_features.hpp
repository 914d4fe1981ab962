// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The Darboux-frame pair feature of Rusu et al. (PFH, FPFH; SPS Sec. II-B), computed as PCL 1.13's
// pcl::computePairFeatures / pcl::computeRGBPairFeatures do, and binned as PCL's estimators bin it.
//
// For points p1, p2 with normals n1, n2 and d = p2 - p1:
//   f4 = |d|; the source is the point whose normal makes the smaller angle with the line d (PCL:
//   acos|n1.d|/f4 > acos|n2.d|/f4 swaps the two, so the feature of an unordered pair does not depend on
//   the order); u = n_source, v = d x u / |d x u|, w = u x v;
//   f1 = atan2(w.n_target, u.n_target) in [-pi, pi], f2 = v.n_target, f3 = u.d / f4 in [-1, 1].
// A pair at the same position, or with d parallel to u, has no feature: pcl::computePairFeatures
// returns false with zeros, and PCL 1.13's estimators ignore the false (their wrappers return true),
// binning f1 = f2 = f3 = 0 (PFHRGB: with the colour ratios of the previous pair that had a feature). The RGB variant
// (PFHRGB) never swaps and adds three colour ratios f5..f7 = c1/c2 per channel (1 when c2 is 0), mapped into [-1, 1] by
// r > 1 -> -1/r.
//
// Arithmetic: Eigen::Vector4f with w = 0, the same expression order as PCL (a dot product is
// (x0 y0 + x2 y2) + (x1 y1 + 0) with SSE, signed zeros included), so the features agree
// with PCL's to the last bit in our builds (same Eigen, SSE2); the bin of a feature is PCL's double
// expression (floor of nbins * ((f + pi) / 2pi) etc.). The fast path `pair_bins` replaces PCL's two
// acos by the equivalent comparison of |cos| (acos is decreasing) and atan2 by a polynomial, falling
// back to the exact functions wherever the shortcut could decide differently (near ties and near bin
// edges), so it returns the same bins as the exact path.
//
// Thread safety: free functions of their arguments; safe to call concurrently.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace reid::detail {

/// The four pair features (f1 alpha-like angle, f2, f3 cosines, f4 distance) of PCL's PFH.
/// A plain value type.
struct PairFeature {
  float f1 = 0.f, f2 = 0.f, f3 = 0.f, f4 = 0.f;
};

/// A point with w = 0 as PCL's getVector4fMap()/getNormalVector4fMap() give it to the pair feature.
[[nodiscard]] inline Eigen::Vector4f to4(const Eigen::Vector3f& v) noexcept { return {v.x(), v.y(), v.z(), 0.f}; }

/// PCL's 1 / (2 pi) in float (d_pi_ of PFHEstimation, PFHRGBEstimation, FPFHEstimation).
inline const float kInvTwoPi = 1.0f / (2.0f * static_cast<float>(M_PI));

/// The pair feature of (p1, n1) and (p2, n2) as pcl::computePairFeatures; false (and zeros) when PCL
/// has none (coincident points, or the line p1p2 parallel to the source normal).
inline bool pair_features(const Eigen::Vector4f& p1, const Eigen::Vector4f& n1, const Eigen::Vector4f& p2,
                          const Eigen::Vector4f& n2, PairFeature& f) noexcept {
  Eigen::Vector4f d = p2 - p1;
  d[3] = 0.f;
  f.f4 = d.norm();
  if (f.f4 == 0.f) {
    f = PairFeature{};
    return false;
  }
  Eigen::Vector4f u = n1, t = n2;
  u[3] = t[3] = 0.f;
  const float a1 = u.dot(d) / f.f4;
  const float a2 = t.dot(d) / f.f4;
  if (std::acos(std::fabs(a1)) > std::acos(std::fabs(a2))) {
    u = n2;
    t = n1;
    u[3] = t[3] = 0.f;
    d *= -1.f;
    f.f3 = -a2;
  } else {
    f.f3 = a1;
  }
  Eigen::Vector4f v = d.cross3(u);
  v[3] = 0.f;
  const float vn = v.norm();
  if (vn == 0.f) {
    f = PairFeature{};
    return false;
  }
  v /= vn;
  Eigen::Vector4f w = u.cross3(v);
  v[3] = 0.f;
  f.f2 = v.dot(t);
  w[3] = 0.f;
  f.f1 = std::atan2(w.dot(t), u.dot(t));
  return true;
}

/// PFHRGB's pair feature as pcl::computeRGBPairFeatures: f[0..3] as pair_features but without the
/// source/target swap (p1 is always the source), f[4..6] the colour ratios of c1 over c2.
inline bool rgb_pair_features(const Eigen::Vector4f& p1, const Eigen::Vector4f& n1, const Eigen::Vector3i& c1,
                              const Eigen::Vector4f& p2, const Eigen::Vector4f& n2, const Eigen::Vector3i& c2,
                              float (&f)[7]) noexcept {
  Eigen::Vector4f d = p2 - p1;
  d[3] = 0.f;
  f[3] = d.norm();
  if (f[3] == 0.f) {
    std::fill(f, f + 4, 0.f);
    return false;
  }
  Eigen::Vector4f u = n1, t = n2;
  u[3] = t[3] = 0.f;
  f[2] = u.dot(d) / f[3];
  Eigen::Vector4f v = d.cross3(u);
  v[3] = 0.f;
  const float vn = v.norm();
  if (vn == 0.f) {
    std::fill(f, f + 4, 0.f);
    return false;
  }
  v /= vn;
  Eigen::Vector4f w = u.cross3(v);
  v[3] = 0.f;
  f[1] = v.dot(t);
  w[3] = 0.f;
  f[0] = std::atan2(w.dot(t), u.dot(t));
  for (int c = 0; c < 3; ++c) {
    float r = c2[c] != 0 ? static_cast<float>(c1[c]) / static_cast<float>(c2[c]) : 1.0f;
    if (r > 1.0f) r = -1.0f / r;
    f[4 + c] = r;
  }
  return true;
}

/// The bin PCL's estimators give a pair without a feature: their computePairFeatures wrappers return
/// true whatever pcl::computePairFeatures says, so such a pair (coincident points, the line along the
/// source normal, a zero normal at the source) is binned with f1 = f2 = f3 = 0: the middle bin of each.
[[nodiscard]] inline int zero_bin(int nbins) noexcept { return nbins / 2; }

/// Clamps a bin index into [0, nbins) as PCL's estimators do.
[[nodiscard]] inline int clamp_bin(int b, int nbins) noexcept { return std::min(nbins - 1, std::max(0, b)); }

/// PCL's bin of the angle feature f1 (PFH, PFHRGB, FPFH): floor(nbins * ((f1 + pi) * d_pi)), in double.
[[nodiscard]] inline int angle_bin(float f1, int nbins) noexcept {
  return clamp_bin(static_cast<int>(std::floor(nbins * ((static_cast<double>(f1) + M_PI) * kInvTwoPi))), nbins);
}

/// PCL's bin of a cosine feature (f2, f3) in PFH and FPFH: floor(nbins * ((f + 1) * 0.5)), in double.
[[nodiscard]] inline int cos_bin(float f, int nbins) noexcept {
  return clamp_bin(static_cast<int>(std::floor(nbins * ((static_cast<double>(f) + 1.0) * 0.5))), nbins);
}

/// PFHRGB's bin of f2, f3 and the colour ratios: the same expression rounded to float before floor.
[[nodiscard]] inline int cos_bin_rgb(float f, int nbins) noexcept {
  const auto value = static_cast<float>(nbins * ((static_cast<double>(f) + 1.0) * 0.5));
  return clamp_bin(static_cast<int>(std::floor(value)), nbins);
}

/// atan2 to about 2e-6 rad (a minimax polynomial of atan on [0, 1] and the octant identities); the
/// fast path's first guess, confirmed by std::atan2 near a bin edge.
[[nodiscard]] inline float fast_atan2(float y, float x) noexcept {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float hi = std::max(ax, ay), lo = std::min(ax, ay);
  if (hi == 0.f) return std::atan2(y, x);  // signed zeros: let libm decide
  const float z = lo / hi, s = z * z;
  float r =
      ((((((-0.0040540580f * s + 0.0218612288f) * s - 0.0559098861f) * s + 0.0964200441f) * s - 0.1390853351f) * s +
        0.1994653599f) *
           s -
       0.3332985605f) *
          s * z +
      z;
  if (ay > ax) r = 1.57079637f - r;
  if (x < 0.f) r = 3.14159274f - r;
  return std::copysign(r, y);
}

/// The three bins (f1, f2, f3) of PCL's PFH/FPFH for the pair ((p1, n1), (p2, n2)), with the same
/// outcome as pair_features followed by angle_bin/cos_bin; false when PCL skips the pair. `tie` is set
/// when the source was chosen by a tie of the two angles (then the order of the pair matters: the
/// caller must not reuse the result for (p2, p1)).
inline bool pair_bins(const Eigen::Vector4f& p1, const Eigen::Vector4f& n1, const Eigen::Vector4f& p2,
                      const Eigen::Vector4f& n2, int nbins, int (&bins)[3], bool& tie) noexcept {
  Eigen::Vector4f d = p2 - p1;
  const float f4 = d.norm();
  tie = false;
  if (f4 == 0.f) return false;
  const float a1 = n1.dot(d) / f4;
  const float a2 = n2.dot(d) / f4;
  const float b1 = std::fabs(a1), b2 = std::fabs(a2);
  bool swap;
  // acos is decreasing: acos b1 > acos b2 <=> b1 < b2, except where float acos rounds both to one
  // value (b1 and b2 within a few ulps of the output); there ask acos itself, as PCL does.
  if (std::fabs(b1 - b2) > 1e-6f) {
    swap = b1 < b2;
  } else {
    const float c1 = std::acos(b1), c2 = std::acos(b2);
    swap = c1 > c2;
    tie = c1 == c2;
  }
  const Eigen::Vector4f* u = &n1;
  const Eigen::Vector4f* t = &n2;
  float f3 = a1;
  if (swap) {
    u = &n2;
    t = &n1;
    d *= -1.f;
    f3 = -a2;
  }
  Eigen::Vector4f v = d.cross3(*u);
  const float vn = v.norm();
  if (vn == 0.f) return false;
  v /= vn;
  const Eigen::Vector4f w = u->cross3(v);
  const float f2 = v.dot(*t);
  const float y = w.dot(*t), x = u->dot(*t);
  // f1's bin from the polynomial unless it lies within 1e-4 of a bin edge (the polynomial is good to
  // ~2e-6 rad, i.e. well under 1e-5 bins), where std::atan2 decides.
  const double pos = nbins * ((static_cast<double>(fast_atan2(y, x)) + M_PI) * kInvTwoPi);
  const double fl = std::floor(pos);
  if (pos - fl > 1e-4 && fl + 1.0 - pos > 1e-4)
    bins[0] = clamp_bin(static_cast<int>(fl), nbins);
  else
    bins[0] = angle_bin(std::atan2(y, x), nbins);
  bins[1] = cos_bin(f2, nbins);
  bins[2] = cos_bin(f3, nbins);
  return true;
}

/// PFHRGB's six bins for the ordered pair (p1 source, p2 target): bins[0..2] the angle features, bins[3..5]
/// the colour ratios, with the same outcome as rgb_pair_features followed by PCL's binning; false when
/// PCL skips the pair.
inline bool rgb_pair_bins(const Eigen::Vector4f& p1, const Eigen::Vector4f& n1, const Eigen::Vector3i& c1,
                          const Eigen::Vector4f& p2, const Eigen::Vector4f& n2, const Eigen::Vector3i& c2, int nbins,
                          int (&bins)[6]) noexcept {
  const Eigen::Vector4f d = p2 - p1;
  const float f4 = d.norm();
  if (f4 == 0.f) return false;
  const float f3 = n1.dot(d) / f4;
  Eigen::Vector4f v = d.cross3(n1);
  const float vn = v.norm();
  if (vn == 0.f) return false;
  v /= vn;
  const Eigen::Vector4f w = n1.cross3(v);
  const float f2 = v.dot(n2);
  const float y = w.dot(n2), x = n1.dot(n2);
  const double pos = nbins * ((static_cast<double>(fast_atan2(y, x)) + M_PI) * kInvTwoPi);
  const double fl = std::floor(pos);
  if (pos - fl > 1e-4 && fl + 1.0 - pos > 1e-4)
    bins[0] = clamp_bin(static_cast<int>(fl), nbins);
  else
    bins[0] = angle_bin(std::atan2(y, x), nbins);
  bins[1] = cos_bin_rgb(f2, nbins);
  bins[2] = cos_bin_rgb(f3, nbins);
  for (int c = 0; c < 3; ++c) {
    float r = c2[c] != 0 ? static_cast<float>(c1[c]) / static_cast<float>(c2[c]) : 1.0f;
    if (r > 1.0f) r = -1.0f / r;
    bins[3 + c] = cos_bin_rgb(r, nbins);
  }
  return true;
}

/// The float that adding x (> 0) to 0.f n times gives, i.e. the value of a PCL histogram bin that n
/// pairs hit with increment x. Within a binade of the sum every step adds the same rounded amount
/// (unless x is a rounding tie there), so the sum advances a binade in a few steps, not n.
[[nodiscard]] inline float repeated_sum(float x, std::uint32_t n) noexcept {
  if (n == 0) return 0.f;
  if (!(x > 0.f) || !std::isfinite(x)) return x * static_cast<float>(n);
  float s = x;
  std::uint64_t left = n - 1u;
  while (left > 0) {
    // s's binade [2^k, 2^(k+1)) from its exponent bits (s is a normal positive float here).
    std::uint32_t bits = 0;
    std::memcpy(&bits, &s, sizeof bits);
    const int k = static_cast<int>((bits >> 23) & 0xFFu) - 127;
    if (k < -60 || k > 60) {  // far outside any histogram's range: plain steps
      s += x;
      --left;
      continue;
    }
    const double top = k >= -1 ? static_cast<double>(std::uint64_t{1} << (k + 1))
                               : 1.0 / static_cast<double>(std::uint64_t{1} << (-k - 1));
    const double u = top / 16777216.0;  // float spacing in s's binade: 2^(k - 23)
    const float t = s + x;
    const double delta = static_cast<double>(t) - static_cast<double>(s);
    if (delta == 0.0) return s;  // x is below half a spacing: the sum stalls
    const double xr = static_cast<double>(x) / u;
    const bool tie = xr - std::floor(xr) == 0.5;  // rounding alternates with the parity of s
    const double room = top - u - static_cast<double>(x) - static_cast<double>(s);
    std::uint64_t bulk = 0;
    if (!tie && room >= 0.0) bulk = static_cast<std::uint64_t>(room / delta) + 1u;
    if (bulk == 0) {
      s = t;
      --left;
      continue;
    }
    bulk = std::min(bulk, left);
    s = static_cast<float>(static_cast<double>(s) + static_cast<double>(bulk) * delta);
    left -= bulk;
  }
  return s;
}

/// PFHRGB's bin of the colour ratio of channel values a (source) over b (target), from a table built
/// once (the ratio depends only on the two 8-bit values): as rgb_pair_features + cos_bin_rgb with 5 bins.
[[nodiscard]] inline std::uint8_t colour_ratio_bin5(int a, int b) noexcept {
  static const std::vector<std::uint8_t> table = [] {
    std::vector<std::uint8_t> t(std::size_t{256} * 256);
    for (int x = 0; x < 256; ++x)
      for (int y = 0; y < 256; ++y) {
        float r = y != 0 ? static_cast<float>(x) / static_cast<float>(y) : 1.0f;
        if (r > 1.0f) r = -1.0f / r;
        t[static_cast<std::size_t>(x) * 256 + static_cast<std::size_t>(y)] =
            static_cast<std::uint8_t>(cos_bin_rgb(r, 5));
      }
    return t;
  }();
  return table[static_cast<std::size_t>(a) * 256 + static_cast<std::size_t>(b)];
}

}  // namespace reid::detail
