// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// ORB descriptor (oriented rBRIEF; Rublee et al., ICCV 2011) at given keypoints, core only (no
// OpenCV), computed on local patches. Rows are bit-identical to OpenCV 4.6's cv::ORB::compute on
// the keypoints reid::opencv::to_cv_keypoint(kp, reid::opencv::Orb) builds (checked on every row of
// real frames in tests/test_freak_orb.cpp). What OpenCV does with provided keypoints, and how each
// step is reproduced on a window:
//   1. Pyramid: level l is level l-1 resized with INTER_LINEAR_EXACT to round(W / s^l) x
//      round(H / s^l) (s = scale_factor, s^l in float). Only the part of each level that the
//      keypoint's level-L window reads is made, from a full-resolution grey crop, with the
//      fixed-point rule of detail/linear_exact_resize.hpp (whole-level coefficients, so every
//      window pixel equals the whole-level pixel).
//   2. Smoothing: GaussianBlur(7x7, sigma 2, BORDER_REFLECT_101) of each level. A level is a
//      sub-matrix of OpenCV's pyramid image, so OpenCV does not take its bit-exact fixed-point
//      path but the separable float filter: taps g_k = cv::getGaussianKernel(7, 2, CV_32F), a row
//      pass s = fma(p_k, g_k, s) for k = 0..6, a column pass s = g_0 R_0, then
//      s = fma(R_k + R_-k, g_k, s) for k = 1..3, rounded to nearest-even and saturated. The fused
//      multiply-adds are those of OpenCV's AVX2 build (measured: 0 of 4.2 M pixels differ; without
//      FMA 18 differ, so on a CPU without AVX2 OpenCV's own rows would differ from these in rare
//      pixels). Each fma is computed as the double product-sum rounded once to float, which is the
//      same value whenever that sum is exact in double (the products of 8- and 24-bit values are);
//      our samples lie at least 3 pixels inside the level, where OpenCV's vector loop runs.
//   3. Sampling: the 256 pairs of detail/orb_pattern.hpp turned by the angle (degrees, OpenCV's
//      clockwise convention; a = (float)cos, b = (float)sin of the float angle in radians),
//      x = px a - py b, y = px b + py a in float, each rounded to the nearest pixel (cvRound); bit j
//      of byte i is I(p_{16i+2j}) < I(p_{16i+2j+1}) (WTA_K = 2).
// Refusal follows the adapter: a keypoint is described when the 51x51 window around its level-L
// centre round(pt / s^L) lies in level L (22 pixels of reach, OpenCV's ceil(15 sqrt 2), plus 3 for
// the blur). Only what the turned pattern reads is computed: its rounded points reach at most 18
// pixels (13 sqrt 2), at angle 0 only 13, so the smoothed window is (2 reach + 1)^2 and the raw
// window 3 pixels wider. Keypoints of one level whose windows overlap share one pyramid window
// (its pixels do not depend on its extent, so only the cost changes).
//
// Scale (SPS Eq. 1 radius r in pixels): level L(r) = clamp(round(log(r / patch_radius_px) / log s),
// 0, max_level), the same mapping as the adapter reid::opencv::Orb. Orientation: from the keypoint
// (default; Keypoint.angle is counter-clockwise, OpenCV gets -angle) or estimated by the intensity
// centroid (ORB paper Sec. 3.2, Eq. 2-3: m_pq = sum x^p y^q I(x, y) over the circular patch of
// radius 15 of the unsmoothed level, angle = atan2(m01, m10)), which makes the rows rotation
// invariant without a given angle.
//
// Allocations: all buffers are per thread, grown and never shrunk, so the steady state allocates
// nothing.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

#include "reid/core/image_view.hpp"
#include "reid/core/keypoint.hpp"
#include "reid/descriptors/detail/grey_patch.hpp"
#include "reid/descriptors/detail/guarded_compute.hpp"
#include "reid/descriptors/detail/linear_exact_resize.hpp"
#include "reid/descriptors/detail/orb_window.hpp"
#include "reid/descriptors/window_border.hpp"

namespace reid {

/// Where reid::Orb takes a keypoint's orientation from.
enum class OrbOrientation : std::uint8_t {
  kKeypoint,  ///< Keypoint.angle (the keypoint source's, e.g. the limb direction); as OpenCV with provided keypoints
  kIntensityCentroid,  ///< estimated from the patch (ORB's intensity centroid, radius 15 at the keypoint's level)
};

/// ORB descriptor policy, core only: 256-bit rows (32 bytes, Hamming distance), bit-identical to
/// OpenCV 4.6's cv::ORB::compute (see the file comment), computed on local windows.
///
/// A keypoint is described (ok = 1) when it is usable, its position, radius and angle are finite,
/// radius > 0, and its 51x51 window at level L lies inside level L of the image (about 25 s^L
/// pixels to each border; OpenCV's own rule is 31 full-resolution pixels). With `border` other
/// than kRefuse, a keypoint whose centre is in the image but whose window is not is described in
/// the image extended by that border model by pad = ceil(25 s^L) + 2 pixels on each side (one pad
/// per keypoint, so a row does not depend on the other keypoints of the batch). Otherwise the row
/// is zero and ok = 0. Grey or colour images of any PixelFormat; the call never throws, prints,
/// aborts or reads outside the image.
///
/// Thread safety: const member functions are safe to call concurrently (buffers are per thread);
/// changing `setting` needs exclusive access.
class Orb {
 public:
  using value_type = std::uint8_t;
  static constexpr int dims = 32;
  static constexpr std::string_view kName = "orb";

  struct Setting {
    float scale_factor = 1.2f;      ///< s: ratio between pyramid levels (OpenCV's default); used in (1, 1.9]
    float patch_radius_px = 15.5f;  ///< radius the 31x31 patch covers at level 0: maps r to L
    int max_level = 12;             ///< larger radii are described at this level (at most 30)
    WindowBorder border = WindowBorder::kRefuse;             ///< windows leaving the image (see the class comment)
    OrbOrientation orientation = OrbOrientation::kKeypoint;  ///< where the angle comes from
  };
  Setting setting;

  Orb() = default;
  explicit Orb(Setting s) : setting(s) {}

  /// True when the Setting can be used: scale factor in (1, 1.9] (near 2 OpenCV's resize takes
  /// its INTER_AREA branch, not reproduced), finite positive patch radius, 0 <= max_level <= 30.
  [[nodiscard]] bool valid_setting() const noexcept {
    return setting.scale_factor > 1.f && setting.scale_factor <= 1.9f && setting.patch_radius_px > 0.f &&
           std::isfinite(setting.patch_radius_px) && setting.max_level >= 0 && setting.max_level <= 30;
  }

  /// Pyramid level L(r) for an Eq. 1 radius r in pixels (see the file comment); 0 for bad r.
  [[nodiscard]] int level_for(float radius) const noexcept {
    if (!std::isfinite(radius) || !(radius > 0.f) || !valid_setting()) return 0;
    const double l = std::log(static_cast<double>(radius) / static_cast<double>(setting.patch_radius_px)) /
                     std::log(static_cast<double>(setting.scale_factor));
    if (!(l > 0.0)) return 0;
    return static_cast<int>(std::min(std::round(l), static_cast<double>(setting.max_level)));
  }

  /// s^L as OpenCV computes it: (float)pow((double)scaleFactor, L).
  [[nodiscard]] float layer_scale(int level) const noexcept {
    return static_cast<float>(std::pow(static_cast<double>(setting.scale_factor), static_cast<double>(level)));
  }

  /// True when `k` can be described in some image: usable, finite position, radius and angle,
  /// radius > 0.
  [[nodiscard]] static bool valid_keypoint(const Keypoint& k) noexcept {
    return k.usable() && std::isfinite(k.x) && std::isfinite(k.y) && std::isfinite(k.radius) && k.radius > 0.f &&
           std::isfinite(k.angle);
  }

  /// OpenCV's angle (clockwise degrees in [0, 360)) for a reid angle (counter-clockwise).
  [[nodiscard]] static float opencv_angle(float reid_angle) noexcept {
    float a = std::fmod(-reid_angle, 360.f);
    if (a < 0.f) a += 360.f;
    if (a == 0.f || a >= 360.f) a = 0.f;
    return a;
  }

  /// Rows of all keypoints: row i at rows + 32 i, ok[i] = 1 when described (else a zero row).
  /// Null pointers or no keypoints: nothing is written.
  void compute(const ImageView& image, const std::vector<Keypoint>& kps, std::uint8_t* rows,
               std::uint8_t* ok) const noexcept {
    compute(image, kps.data(), kps.size(), rows, ok);
  }

  /// Row of one keypoint; false (row zeroed) when it cannot be described.
  bool operator()(const ImageView& image, const Keypoint& kp, std::uint8_t* row) const noexcept {
    std::uint8_t ok = 0;
    compute(image, &kp, 1, row, &ok);
    return ok != 0;
  }

  /// Pointer form of compute (count keypoints at kps).
  void compute(const ImageView& image, const Keypoint* kps, std::size_t count, std::uint8_t* rows,
               std::uint8_t* ok) const noexcept {
    detail::guarded_compute(image, kps, count, rows, ok, static_cast<std::size_t>(dims), valid_setting(),
                            [&] { compute_impl(image, kps, count, rows, ok); });
  }

 private:
  /// Level sizes 0..L of an image of w x h, as OpenCV derives them: round(w / s^l) in float.
  void level_sizes(int w, int h, int L, detail::orb::Scratch& s) const {
    s.size_w.resize(static_cast<std::size_t>(L) + 1);
    s.size_h.resize(static_cast<std::size_t>(L) + 1);
    for (int l = 0; l <= L; ++l) {
      const float f = layer_scale(l);
      s.size_w[static_cast<std::size_t>(l)] = static_cast<int>(std::lrintf(static_cast<float>(w) / f));
      s.size_h[static_cast<std::size_t>(l)] = static_cast<int>(std::lrintf(static_cast<float>(h) / f));
    }
  }

  /// Level and level-L centre of `k` in the image of w x h extended by `pad`; false when its
  /// window does not lie inside that level.
  bool plan(const Keypoint& k, int w, int h, int pad, detail::orb::Job& job) const noexcept {
    using detail::orb::kHalf;
    const int L = level_for(k.radius);
    const float f = layer_scale(L);
    const float inv = 1.f / f;
    const float fx = (k.x + static_cast<float>(pad)) * inv, fy = (k.y + static_cast<float>(pad)) * inv;
    if (!(std::fabs(fx) < 1e8f) || !(std::fabs(fy) < 1e8f)) return false;
    const double ww = static_cast<double>(w) + 2.0 * pad, hh = static_cast<double>(h) + 2.0 * pad;
    if (ww > 1e9 || hh > 1e9) return false;
    const int lw = static_cast<int>(std::lrintf(static_cast<float>(ww) / f));
    const int lh = static_cast<int>(std::lrintf(static_cast<float>(hh) / f));
    const int cx = static_cast<int>(std::lrintf(fx)), cy = static_cast<int>(std::lrintf(fy));
    if (cx - kHalf < 0 || cy - kHalf < 0 || cx + kHalf >= lw || cy + kHalf >= lh) return false;
    if (static_cast<double>(2 * kHalf + 4) * static_cast<double>(f) > detail::orb::kMaxCropSide) return false;
    job.level = L;
    job.cx = cx;
    job.cy = cy;
    job.pad = pad;
    return true;
  }

  void compute_impl(const ImageView& image, const Keypoint* kps, std::size_t n, std::uint8_t* rows,
                    std::uint8_t* ok) const {
    using namespace detail::orb;
    Scratch& s = scratch();
    // 1. The describable keypoints.
    s.jobs.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const Keypoint& k = kps[i];
      if (!valid_keypoint(k)) continue;
      Job job;
      job.kp = i;
      if (plan(k, image.width, image.height, 0, job)) {
        s.jobs.push_back(job);
        continue;
      }
      if (setting.border == WindowBorder::kRefuse) continue;
      if (!(k.x >= 0.f && k.y >= 0.f && k.x <= static_cast<float>(image.width - 1) &&
            k.y <= static_cast<float>(image.height - 1)))
        continue;  // the centre must be in the image
      const float reach = static_cast<float>(kHalf) * layer_scale(level_for(k.radius));
      if (!(reach < static_cast<float>(kMaxCropSide))) continue;
      if (plan(k, image.width, image.height, static_cast<int>(std::ceil(reach)) + 2, job)) s.jobs.push_back(job);
    }
    const std::size_t nj = s.jobs.size();
    if (nj == 0) return;
    // The turned pattern of each keypoint whose angle is given: its offsets and reach bound the
    // window to build. (The intensity centroid needs radius 15 of the raw level first.)
    s.offsets.resize(nj * 2 * kPairs);
    for (std::size_t j = 0; j < nj; ++j) {
      Job& b = s.jobs[j];
      if (setting.orientation == OrbOrientation::kKeypoint)
        b.reach = pattern_offsets(opencv_angle(kps[b.kp].angle), s.offsets.data() + j * 2 * kPairs);
      else
        b.reach = std::max(kMaxOffset, kCentroidRadius);
    }

    // 2. Keypoints of one level (in the image itself) whose windows overlap share one window:
    //    two groups merge while their bounding box is no larger than the two boxes apart.
    s.box.resize(nj);
    s.group.resize(nj);
    for (std::size_t j = 0; j < nj; ++j) {
      const Job& b = s.jobs[j];
      const int m = b.reach + kBlurMargin;
      s.box[j] = {b.level, b.cx - m, b.cy - m, b.cx + m, b.cy + m};
      s.group[j] = static_cast<int>(j);
    }
    for (bool merged = nj <= 256; merged;) {  // cubic in the worst case; joints are few
      merged = false;
      for (std::size_t a = 0; a < nj && !merged; ++a) {
        if (s.group[a] != static_cast<int>(a) || s.jobs[a].pad != 0) continue;
        for (std::size_t b = a + 1; b < nj && !merged; ++b) {
          if (s.group[b] != static_cast<int>(b) || s.jobs[b].pad != 0 || s.box[a].level != s.box[b].level) continue;
          Box u = s.box[a];
          u.x0 = std::min(u.x0, s.box[b].x0);
          u.y0 = std::min(u.y0, s.box[b].y0);
          u.x1 = std::max(u.x1, s.box[b].x1);
          u.y1 = std::max(u.y1, s.box[b].y1);
          if (u.area() > s.box[a].area() + s.box[b].area()) continue;
          s.box[a] = u;
          for (std::size_t c = 0; c < nj; ++c)
            if (s.group[c] == static_cast<int>(b)) s.group[c] = static_cast<int>(a);
          merged = true;
        }
      }
    }

    // 3. Each group's window level by level, then each member's smoothing and sampling.
    s.tmp.resize(static_cast<std::size_t>(2 * kHalf + 1) * kSmoothSide);
    s.smooth.resize(static_cast<std::size_t>(kSmoothSide) * kSmoothSide);
    const detail::Border rule = detail::border_of(setting.border);
    for (std::size_t g = 0; g < nj; ++g) {
      if (s.group[g] != static_cast<int>(g)) continue;
      const Box& gb = s.box[g];
      const int L = gb.level, pad = s.jobs[g].pad;
      level_sizes(image.width + 2 * pad, image.height + 2 * pad, L, s);
      const auto uL = static_cast<std::size_t>(L);
      for (std::vector<int>* v : {&s.lo_x, &s.hi_x, &s.lo_y, &s.hi_y}) v->assign(uL + 1, 0);
      s.lo_x[uL] = gb.x0;
      s.hi_x[uL] = gb.x1;
      s.lo_y[uL] = gb.y0;
      s.hi_y[uL] = gb.y1;
      for (std::size_t u = uL; u > 0; --u) {
        detail::source_span(s.lo_x[u], s.hi_x[u], s.size_w[u - 1], s.size_w[u], s.lo_x[u - 1], s.hi_x[u - 1]);
        detail::source_span(s.lo_y[u], s.hi_y[u], s.size_h[u - 1], s.size_h[u], s.lo_y[u - 1], s.hi_y[u - 1]);
      }
      // Level 0: the grey crop of the (virtual, padded) image. With pad = 0 it lies inside the
      // image (the level-L box is inside level L and INTER_LINEAR_EXACT's taps are clamped to
      // each level); the border rule reads the padding otherwise.
      detail::LevelWindow& w0 = s.win[0];
      w0.x0 = s.lo_x[0];
      w0.y0 = s.lo_y[0];
      w0.w = s.hi_x[0] - s.lo_x[0] + 1;
      w0.h = s.hi_y[0] - s.lo_y[0] + 1;
      if (w0.w <= 0 || w0.h <= 0 || w0.w > kMaxCropSide || w0.h > kMaxCropSide) continue;
      if (pad == 0 && (w0.x0 < 0 || w0.y0 < 0 || w0.x0 + w0.w > image.width || w0.y0 + w0.h > image.height))
        continue;  // cannot happen (see above); the group stays "not described"
      const std::size_t crop = static_cast<std::size_t>(w0.w) * static_cast<std::size_t>(w0.h);
      if (w0.px.size() < crop + 16) w0.px.resize(crop + 16);  // slack for resize_window's 16-byte loads
      for (int y = 0; y < w0.h; ++y)
        detail::load_grey_row_u8(image, w0.y0 + y - pad, w0.x0 - pad, w0.w,
                                 w0.px.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w0.w), rule);
      int cur = 0;
      for (int l = 1; l <= L; ++l) {
        const auto u = static_cast<std::size_t>(l);
        detail::resize_window(s.win[cur], s.size_w[u - 1], s.size_h[u - 1], s.size_w[u], s.size_h[u], s.lo_x[u],
                              s.lo_y[u], s.hi_x[u] - s.lo_x[u] + 1, s.hi_y[u] - s.lo_y[u] + 1, s.win[1 - cur]);
        cur = 1 - cur;
      }
      const detail::LevelWindow& top = s.win[cur];
      for (std::size_t j = 0; j < nj; ++j) {
        if (s.group[j] != static_cast<int>(g)) continue;
        const Job& b = s.jobs[j];
        std::int16_t* offsets = s.offsets.data() + j * 2 * kPairs;
        if (setting.orientation == OrbOrientation::kIntensityCentroid) {
          const std::uint8_t* c = top.px.data() + static_cast<std::ptrdiff_t>(b.cy - top.y0) * top.w + (b.cx - top.x0);
          (void)pattern_offsets(detail::orb::centroid_angle(c, top.w), offsets);
        }
        smooth_window(top, b.cx, b.cy, b.reach, s.tmp.data(), s.smooth.data());
        sample_row(s.smooth.data(), offsets, rows + b.kp * static_cast<std::size_t>(dims));
        ok[b.kp] = 1;
      }
    }
  }
};

}  // namespace reid
