// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The fast path of the pair features (detail/pair_features.hpp has the exact, PCL-equal ones): a
// neighbourhood as structure of arrays (PairSoA) and pair_bins_span, which bins one source point
// against a run of targets branch-free (SSE packets where Eigen vectorises), handing every pair the
// float shortcut could decide differently from PCL back to the exact path (PairOutcome::kExact).
//
// Thread safety: free functions of their arguments and a plain value type; safe to call concurrently.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "reid/descriptors3d/detail/pair_features.hpp"

// The output arrays of pair_bins_span never alias its inputs: say so, so the loop vectorises.
#if defined(__GNUC__) || defined(__clang__) || defined(_MSC_VER)
#define REID_PFH_RESTRICT __restrict
#else
#define REID_PFH_RESTRICT
#endif
// g++ vectorises pair_bins_span only without errno for sqrt and without trapping float compares;
// neither changes a single IEEE result (no reassociation, no contraction beyond the caller's flags).

namespace reid::detail {

/// Points and normals of a neighbourhood as structure of arrays (w = 0 implied), for pair_bins_span.
/// A plain value type.
struct PairSoA {
  std::vector<float> px, py, pz, nx, ny, nz;
  void clear() noexcept { px.clear(), py.clear(), pz.clear(), nx.clear(), ny.clear(), nz.clear(); }
  void push(const Eigen::Vector4f& p, const Eigen::Vector4f& n) {
    px.push_back(p.x()), py.push_back(p.y()), pz.push_back(p.z());
    nx.push_back(n.x()), ny.push_back(n.y()), nz.push_back(n.z());
  }
  [[nodiscard]] std::size_t size() const noexcept { return px.size(); }
  /// Sizes every array to n (values kept where they were).
  void resize(std::size_t n) { px.resize(n), py.resize(n), pz.resize(n), nx.resize(n), ny.resize(n), nz.resize(n); }
  /// Entry k := entry i of `from` (k < size()).
  void set(std::size_t k, const PairSoA& from, std::size_t i) noexcept {
    px[k] = from.px[i], py[k] = from.py[i], pz[k] = from.pz[i];
    nx[k] = from.nx[i], ny[k] = from.ny[i], nz[k] = from.nz[i];
  }
};

/// Outcome of one pair in pair_bins_span: no feature (pcl::computePairFeatures returns false; PCL's
/// estimators ignore that and bin the zeros it leaves, see zero_bins), bins set, or near a tie or a
/// bin edge, where the caller asks the exact path (pair_bins / rgb_pair_bins).
enum class PairOutcome : std::uint8_t { kSkip = 0, kBinned = 1, kExact = 2 };

/// The pair features of source candidate i against every j in [j0, j1) of `a`, binned into `nbins`
/// (bins b1, b2, b3 per j, outcome per j): the pair (i, j) as pair_bins (Swap) or as rgb_pair_bins's
/// angle part (no Swap, f2 and f3 rounded to float before floor). Branch-free, so the compiler
/// vectorises it; every decision the float shortcut could take differently from PCL's expression
/// (|cos| within 1e-6 of each other, a bin position within 1e-4 of an integer) is kExact.
#if defined(EIGEN_VECTORIZE_SSE2) && !defined(EIGEN_DONT_VECTORIZE)
/// pair_bins_span's loop four pairs at a time with Eigen's SSE packets (IEEE sqrt and division, the
/// same expression order, so every lane gives the scalar loop's result); returns where it stopped.
template <bool Swap>
inline std::size_t pair_bins_packets(const PairSoA& a, std::size_t i, std::size_t j0, std::size_t j1, int nbins,
                                     std::int32_t* b1, std::int32_t* b2, std::int32_t* b3, std::uint8_t* out) noexcept {
  namespace ei = Eigen::internal;
  using P = Eigen::internal::Packet4f;
  using PI = Eigen::internal::Packet4i;
  const P pix = ei::pset1<P>(a.px[i]), piy = ei::pset1<P>(a.py[i]), piz = ei::pset1<P>(a.pz[i]);
  const P nix = ei::pset1<P>(a.nx[i]), niy = ei::pset1<P>(a.ny[i]), niz = ei::pset1<P>(a.nz[i]);
  const P zero = ei::pset1<P>(0.f), one = ei::pset1<P>(1.f), half = ei::pset1<P>(0.5f);
  const P fn = ei::pset1<P>(static_cast<float>(nbins)), to_bin = ei::pset1<P>(static_cast<float>(nbins) * kInvTwoPi);
  const P lo_e = ei::pset1<P>(1e-4f), hi_e = ei::pset1<P>(1.f - 1e-4f), tie_e = ei::pset1<P>(1e-6f);
  const PI top = ei::pset1<PI>(nbins - 1), izero = ei::pset1<PI>(0);
  auto mad = [](const P& x0, const P& y0, const P& x2, const P& y2, const P& x1, const P& y1) {
    // Eigen's Vector4f dot as PCL runs it: (x0y0 + x2y2) + (x1y1 + 0), the w lane's +0 turning a -0
    // into +0 (atan2 of signed zeros, with a zero normal, depends on it).
    return ei::padd(ei::padd(ei::pmul(x0, y0), ei::pmul(x2, y2)), ei::padd(ei::pmul(x1, y1), ei::pset1<P>(0.f)));
  };
  auto cross = [](const P& ax, const P& ay, const P& az, const P& bx, const P& by, const P& bz, P& cx, P& cy, P& cz) {
    cx = ei::psub(ei::pmul(ay, bz), ei::pmul(az, by));
    cy = ei::psub(ei::pmul(az, bx), ei::pmul(ax, bz));
    cz = ei::psub(ei::pmul(ax, by), ei::pmul(ay, bx));
  };
  std::size_t j = j0;
  alignas(16) float code[4];
  for (; j + 4 <= j1; j += 4) {
    const P dx0 = ei::psub(ei::ploadu<P>(a.px.data() + j), pix);
    const P dy0 = ei::psub(ei::ploadu<P>(a.py.data() + j), piy);
    const P dz0 = ei::psub(ei::ploadu<P>(a.pz.data() + j), piz);
    const P njx = ei::ploadu<P>(a.nx.data() + j), njy = ei::ploadu<P>(a.ny.data() + j),
            njz = ei::ploadu<P>(a.nz.data() + j);
    const P s = mad(dx0, dx0, dz0, dz0, dy0, dy0);
    const P f4 = ei::psqrt(s);
    const P a1 = ei::pdiv(mad(nix, dx0, niz, dz0, niy, dy0), f4);
    P ux = nix, uy = niy, uz = niz, tx = njx, ty = njy, tz = njz, dx = dx0, dy = dy0, dz = dz0, f3 = a1;
    P tie = zero;
    if constexpr (Swap) {
      const P a2 = ei::pdiv(mad(njx, dx0, njz, dz0, njy, dy0), f4);
      const P c1 = ei::pabs(a1), c2 = ei::pabs(a2);
      const P sw = ei::pcmp_lt(c1, c2);
      tie = ei::pcmp_le(ei::pabs(ei::psub(c1, c2)), tie_e);
      ux = ei::pselect(sw, njx, nix);
      uy = ei::pselect(sw, njy, niy);
      uz = ei::pselect(sw, njz, niz);
      tx = ei::pselect(sw, nix, njx);
      ty = ei::pselect(sw, niy, njy);
      tz = ei::pselect(sw, niz, njz);
      dx = ei::pselect(sw, ei::pnegate(dx0), dx0);
      dy = ei::pselect(sw, ei::pnegate(dy0), dy0);
      dz = ei::pselect(sw, ei::pnegate(dz0), dz0);
      f3 = ei::pselect(sw, ei::pnegate(a2), a1);
    }
    P vx, vy, vz;
    cross(dx, dy, dz, ux, uy, uz, vx, vy, vz);
    const P vn = ei::psqrt(mad(vx, vx, vz, vz, vy, vy));
    vx = ei::pdiv(vx, vn);
    vy = ei::pdiv(vy, vn);
    vz = ei::pdiv(vz, vn);
    P wx, wy, wz;
    cross(ux, uy, uz, vx, vy, vz, wx, wy, wz);
    const P f2 = mad(vx, tx, vz, tz, vy, ty);
    const P y = mad(wx, tx, wz, tz, wy, ty);
    const P x = mad(ux, tx, uz, tz, uy, ty);
    const P ax = ei::pabs(x), ay = ei::pabs(y);
    const P yx = ei::pcmp_lt(ax, ay);
    const P hi = ei::pselect(yx, ay, ax), lo = ei::pselect(yx, ax, ay);
    const P z = ei::pdiv(lo, hi), q = ei::pmul(z, z);
    P r = ei::pset1<P>(-0.0040540580f);
    r = ei::padd(ei::pmul(r, q), ei::pset1<P>(0.0218612288f));
    r = ei::psub(ei::pmul(r, q), ei::pset1<P>(0.0559098861f));
    r = ei::padd(ei::pmul(r, q), ei::pset1<P>(0.0964200441f));
    r = ei::psub(ei::pmul(r, q), ei::pset1<P>(0.1390853351f));
    r = ei::padd(ei::pmul(r, q), ei::pset1<P>(0.1994653599f));
    r = ei::psub(ei::pmul(r, q), ei::pset1<P>(0.3332985605f));
    r = ei::padd(ei::pmul(ei::pmul(r, q), z), z);
    r = ei::pselect(yx, ei::psub(ei::pset1<P>(1.57079637f), r), r);
    r = ei::pselect(ei::pcmp_lt(x, zero), ei::psub(ei::pset1<P>(3.14159274f), r), r);
    r = ei::pselect(ei::pcmp_lt(y, zero), ei::pnegate(r), r);
    const P pos1 = ei::pmul(ei::padd(r, ei::pset1<P>(3.14159265f)), to_bin);
    const P pos2 = ei::pmul(ei::pmul(ei::padd(f2, one), half), fn);
    const P pos3 = ei::pmul(ei::pmul(ei::padd(f3, one), half), fn);
    const PI k1 = ei::pcast<P, PI>(pos1), k2 = ei::pcast<P, PI>(pos2), k3 = ei::pcast<P, PI>(pos3);
    const P e1 = ei::psub(pos1, ei::pcast<PI, P>(k1)), e2 = ei::psub(pos2, ei::pcast<PI, P>(k2)),
            e3 = ei::psub(pos3, ei::pcast<PI, P>(k3));
    P edge = ei::por(ei::pcmp_lt(e1, lo_e), ei::pcmp_lt(hi_e, e1));
    edge = ei::por(edge, ei::por(ei::pcmp_lt(e2, lo_e), ei::pcmp_lt(hi_e, e2)));
    edge = ei::por(edge, ei::por(ei::pcmp_lt(e3, lo_e), ei::pcmp_lt(hi_e, e3)));
    edge = ei::por(edge, ei::por(ei::pcmp_eq(hi, zero), tie));
    // valid: s != 0 and vn != 0 (NaN compares unequal, as in the scalar loop)
    const P invalid = ei::por(ei::pcmp_eq(s, zero), ei::pcmp_eq(vn, zero));
    const P outcome = ei::pselect(edge, ei::pset1<P>(2.f), ei::pselect(invalid, zero, one));
    ei::pstoreu(b1 + j, ei::pmin(top, ei::pmax(izero, k1)));
    ei::pstoreu(b2 + j, ei::pmin(top, ei::pmax(izero, k2)));
    ei::pstoreu(b3 + j, ei::pmin(top, ei::pmax(izero, k3)));
    ei::pstore(code, outcome);
    for (int l = 0; l < 4; ++l) out[j + static_cast<std::size_t>(l)] = static_cast<std::uint8_t>(code[l]);
  }
  return j;
}
#endif

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC push_options
#pragma GCC optimize("no-math-errno", "no-trapping-math")
#endif
// sqrt and fabs of the kernel, expanded here under its options (std::sqrt's errno check would not be).
inline float kernel_sqrt(float x) noexcept {
#if defined(__GNUC__) || defined(__clang__)
  return __builtin_sqrtf(__builtin_fabsf(x));  // x >= 0 known: no errno path
#else
  return std::sqrt(x);
#endif
}
inline float kernel_fabs(float x) noexcept {
#if defined(__GNUC__) || defined(__clang__)
  return __builtin_fabsf(x);
#else
  return std::fabs(x);
#endif
}

template <bool Swap>
inline void pair_bins_span(const PairSoA& a, std::size_t i, std::size_t j0, std::size_t j1, int nbins,
                           std::int32_t* REID_PFH_RESTRICT b1, std::int32_t* REID_PFH_RESTRICT b2,
                           std::int32_t* REID_PFH_RESTRICT b3, std::uint8_t* REID_PFH_RESTRICT out) noexcept {
  const float pix = a.px[i], piy = a.py[i], piz = a.pz[i];
  const float nix = a.nx[i], niy = a.ny[i], niz = a.nz[i];
  const float* REID_PFH_RESTRICT px = a.px.data();
  const float* REID_PFH_RESTRICT py = a.py.data();
  const float* REID_PFH_RESTRICT pz = a.pz.data();
  const float* REID_PFH_RESTRICT nx = a.nx.data();
  const float* REID_PFH_RESTRICT ny = a.ny.data();
  const float* REID_PFH_RESTRICT nz = a.nz.data();
  const float fn = static_cast<float>(nbins);
  const float to_bin = fn * kInvTwoPi;
  std::size_t j = j0;
#if defined(EIGEN_VECTORIZE_SSE2) && !defined(EIGEN_DONT_VECTORIZE)
  j = pair_bins_packets<Swap>(a, i, j0, j1, nbins, b1, b2, b3, out);
#endif
  for (; j < j1; ++j) {
    const float dx0 = px[j] - pix, dy0 = py[j] - piy, dz0 = pz[j] - piz;
    const float s = (dx0 * dx0 + dz0 * dz0) + (dy0 * dy0 + 0.f);
    const float f4 = kernel_sqrt(s);
    const float njx = nx[j], njy = ny[j], njz = nz[j];
    const float a1 = ((nix * dx0 + niz * dz0) + (niy * dy0 + 0.f)) / f4;
    float ux = nix, uy = niy, uz = niz, tx = njx, ty = njy, tz = njz, dx = dx0, dy = dy0, dz = dz0, f3 = a1;
    bool tie = false;
    if constexpr (Swap) {
      const float a2 = ((njx * dx0 + njz * dz0) + (njy * dy0 + 0.f)) / f4;
      const float c1 = kernel_fabs(a1), c2 = kernel_fabs(a2);
      const bool sw = c1 < c2;
      tie = kernel_fabs(c1 - c2) <= 1e-6f;
      ux = sw ? njx : nix;
      uy = sw ? njy : niy;
      uz = sw ? njz : niz;
      tx = sw ? nix : njx;
      ty = sw ? niy : njy;
      tz = sw ? niz : njz;
      const float sg = sw ? -1.f : 1.f;
      dx = dx0 * sg;
      dy = dy0 * sg;
      dz = dz0 * sg;
      f3 = sw ? -a2 : a1;
    }
    float vx = dy * uz - dz * uy, vy = dz * ux - dx * uz, vz = dx * uy - dy * ux;
    const float vn = kernel_sqrt((vx * vx + vz * vz) + (vy * vy + 0.f));
    vx /= vn;
    vy /= vn;
    vz /= vn;
    const float wx = uy * vz - uz * vy, wy = uz * vx - ux * vz, wz = ux * vy - uy * vx;
    const float f2 = (vx * tx + vz * tz) + (vy * ty + 0.f);
    const float y = (wx * tx + wz * tz) + (wy * ty + 0.f);
    const float x = (ux * tx + uz * tz) + (uy * ty + 0.f);
    // fast_atan2 without branches.
    const float ax = kernel_fabs(x), ay = kernel_fabs(y);
    const float hi = ax > ay ? ax : ay, lo = ax > ay ? ay : ax;
    const float z = lo / hi, q = z * z;
    float r =
        ((((((-0.0040540580f * q + 0.0218612288f) * q - 0.0559098861f) * q + 0.0964200441f) * q - 0.1390853351f) * q +
          0.1994653599f) *
             q -
         0.3332985605f) *
            q * z +
        z;
    r = ay > ax ? 1.57079637f - r : r;
    r = x < 0.f ? 3.14159274f - r : r;
    r = y < 0.f ? -r : r;
    const float pos1 = (r + 3.14159265f) * to_bin;
    const float pos2 = (f2 + 1.f) * 0.5f * fn;
    const float pos3 = (f3 + 1.f) * 0.5f * fn;
    // Positions are in [0, nbins] up to rounding: clamped there first (NaN, from a pair without a feature
    // that `valid` / `edge` mark, becomes 0: converting NaN or an out-of-range float to int is undefined
    // behaviour), then truncation is floor. A clamped position lands on an edge, as it would have.
    const auto clamp_pos = [fn](float p) { return p > 0.f ? (p < fn ? p : fn) : 0.f; };
    const float c1 = clamp_pos(pos1), c2 = clamp_pos(pos2), c3 = clamp_pos(pos3);
    const auto k1 = static_cast<std::int32_t>(c1), k2 = static_cast<std::int32_t>(c2),
               k3 = static_cast<std::int32_t>(c3);
    const float e1 = c1 - static_cast<float>(k1), e2 = c2 - static_cast<float>(k2), e3 = c3 - static_cast<float>(k3);
    // Non-short-circuit | keeps the loop free of branches (vectorised).
    const int edge = static_cast<int>(e1 < 1e-4f) | static_cast<int>(e1 > 1.f - 1e-4f) | static_cast<int>(e2 < 1e-4f) |
                     static_cast<int>(e2 > 1.f - 1e-4f) | static_cast<int>(e3 < 1e-4f) |
                     static_cast<int>(e3 > 1.f - 1e-4f) | static_cast<int>(hi == 0.f) | static_cast<int>(tie);
    const int valid = static_cast<int>(s != 0.f) & static_cast<int>(vn != 0.f);
    b1[j] = std::min(nbins - 1, std::max(0, k1));
    b2[j] = std::min(nbins - 1, std::max(0, k2));
    b3[j] = std::min(nbins - 1, std::max(0, k3));
    out[j] = static_cast<std::uint8_t>(edge != 0 ? 2 : valid);
  }
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC pop_options
#endif

}  // namespace reid::detail
