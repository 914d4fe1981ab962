// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// OpenCV adapter: ORB descriptors (Rublee et al., ICCV 2011) at skeleton joints.
//
// `Orb` computes each joint's row from a local patch around the joint. Its cost grows with the
// number of joints and their radii, not with the image area. Its rows are bit-identical to
// OpenCV's whole-image `cv::ORB::compute` on the same keypoints (`OpenCvOrb`, the reference,
// in reid/opencv/reference/orb.hpp; this header still includes it for existing code).
// How that works:
//   OpenCV 4.x ORB with provided keypoints builds a pyramid of levels 0..max(octave). Level l
//   is level l-1 resized with INTER_LINEAR_EXACT to round(W / s^l) x round(H / s^l), where
//   s = scaleFactor. Level 0 is the image, not resized. Each level is then blurred (7x7
//   Gaussian, sigma 2). A keypoint at octave L is sampled at pixel round(pt / s^L) of level L,
//   with the BRIEF pattern turned by the keypoint's angle (size is ignored).
//   `Orb` builds only the 51x51 window of level L around that pixel. It rebuilds the window
//   level by level from a full-resolution grey crop, using INTER_LINEAR_EXACT's documented
//   fixed-point rule (OpenCV's bit-exactness test states the rule; OpenCV's coefficients are
//   computed from the whole-level sizes). So every window pixel equals the whole-image pyramid
//   pixel (the port: reid/opencv/detail/linear_exact_resize.hpp). Then OpenCV's own ORB is run once on a vertical stack
//   of all the windows, with each keypoint at octave 0 in the middle of its window. That runs OpenCV's blur and
//   sampling code. A window is 2 * (22 + 3) + 1 pixels wide: 22 covers the turned 31x31 pattern, 3 covers the 7x7 blur.
//   So no pixel from outside a window, or from a neighbouring window, reaches a sample.
//
// Scale (SPS Eq. 1 gives the radius r in pixels): the 31x31 patch at level L covers a radius of
// about `patch_radius_px * s^L` full-resolution pixels. Level L is the closest level in log
// scale:
//   L(r) = clamp(round(log(r / patch_radius_px) / log(s)), 0, max_level).
// Radii below patch_radius_px are described at level 0, where the patch is larger than asked.
//
// Allocations: every buffer of ours is per thread and reused (grown, never shrunk), so after
// warm-up the calls allocate only inside cv::ORB::compute (its pyramid, keypoint layers and
// sampling pattern; counted in tests/test_alloc_descriptors.cpp).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string_view>
#include <vector>

#include "reid/core/image_view.hpp"
#include "reid/descriptors/detail/grey_patch.hpp"
#include "reid/descriptors/orb.hpp"
#include "reid/descriptors/window_border.hpp"
#include "reid/keypoints/keypoint.hpp"
#include "reid/opencv/convert.hpp"
#include "reid/opencv/detail/linear_exact_resize.hpp"

namespace reid::opencv {
namespace detail {

/// Radius in pixels that the turned BRIEF pattern reaches: ceil(15 * sqrt(2)), which is
/// OpenCV's `descPatchSize` for patchSize 31.
inline constexpr int kOrbReach = 22;
/// Margin of the 7x7 Gaussian blur that ORB applies to each level.
inline constexpr int kOrbBlurMargin = 3;
/// Half-width of the level-L window that `Orb` builds around a keypoint.
inline constexpr int kOrbHalf = kOrbReach + kOrbBlurMargin;
inline constexpr int kOrbWindow = 2 * kOrbHalf + 1;

/// The ORB object run on the window stack: octave 0 only, so scaleFactor and nlevels do
/// not matter. edgeThreshold = kOrbReach keeps the window centres (at kOrbHalf) inside
/// OpenCV's border filter. One object per thread, because cv::ORB::compute is not const.
inline cv::ORB& window_orb() {
  thread_local cv::Ptr<cv::ORB> orb = cv::ORB::create(1, 1.2f, 1, kOrbReach, 0, 2, cv::ORB::HARRIS_SCORE, 31, 20);
  return *orb;
}

/// Per-thread buffers of Orb::compute: grown to the largest batch seen, never shrunk.
struct OrbScratch {
  struct Job {
    std::size_t kp;
    int level, cx, cy;
  };
  struct Box {  // a group's level-L box, inclusive
    int level, x0, y0, x1, y1;
    [[nodiscard]] long area() const noexcept { return static_cast<long>(x1 - x0 + 1) * static_cast<long>(y1 - y0 + 1); }
  };
  std::vector<cv::Size> level_size;
  std::vector<Job> jobs;
  std::vector<Box> box;    ///< per job; the group's box at its leader
  std::vector<int> group;  ///< leader (job index) of each job's group
  std::vector<int> lo_x, hi_x, lo_y, hi_y;
  LevelWindow win[2];
  cv::Mat stack_rows;  ///< the window stack; only its first rows are used
  cv::Mat desc;
  std::vector<cv::KeyPoint> cv_kps;
};
inline OrbScratch& orb_scratch() {
  thread_local OrbScratch s;
  return s;
}

/// Per-thread buffers of the border model (Orb::Setting::border): the padded grey image and the
/// keypoints moved into it. Grown, never shrunk.
struct OrbPadScratch {
  std::vector<std::uint8_t> grey;
  std::vector<Keypoint> kps;
  std::vector<std::size_t> index;
  std::vector<std::uint8_t> rows, ok;
};
inline OrbPadScratch& orb_pad_scratch() {
  thread_local OrbPadScratch s;
  return s;
}

}  // namespace detail

/// ORB descriptor policy: 256-bit binary rows (32 bytes, Hamming distance), one per joint,
/// computed on a local patch around each joint (see the file comment). Rows equal OpenCV's
/// whole-image `cv::ORB::compute` on `*to_cv_keypoint(kp, *this)` (checked in tests/test_orb.cpp).
///
/// A keypoint is described (ok = 1) when it is usable, its position, radius and angle are
/// finite, radius > 0, and its 51x51 window at level L lies inside level L of the image. So a
/// joint needs about 25 * s^L pixels to each image border. OpenCV's own rule differs: 31 pixels
/// at full resolution, for every level. Otherwise the row is zero and ok = 0. The call never
/// throws, prints or aborts.
/// Keypoint.angle is counter-clockwise in degrees (0 = upright person). OpenCV's angle runs
/// clockwise in image coordinates, so the policy hands OpenCV -angle.
/// Thread safety: const member functions are safe to call concurrently (each thread uses its
/// own cv::ORB object and buffers); changing `setting` needs exclusive access.
class Orb {
 public:
  using value_type = std::uint8_t;
  static constexpr int dims = 32;
  static constexpr std::string_view kName = "orb";

  struct Setting {
    float scale_factor = 1.2f;      ///< s: ratio between pyramid levels (OpenCV's default); used in (1, 1.9]
    float patch_radius_px = 15.5f;  ///< radius the 31x31 patch covers at level 0: maps r to L
    int max_level = 12;             ///< larger radii are described at this level (at most 30)
    /// A keypoint whose window does not fit in its level: kRefuse leaves it undescribed;
    /// kReflect101 / kReplicate describe it on the grey image padded by that border model
    /// (by 25 s^L + 2 pixels, the window's reach at its level). Keypoints whose window fits are
    /// described on the image itself, bit-identical to OpenCV's. Chosen by measurement on
    /// person crops (the report of branch h-crops).
    WindowBorder border = WindowBorder::kRefuse;
  };
  Setting setting;

  Orb() = default;
  explicit Orb(Setting s) : setting(s) {}

  /// The core policy with this Setting: the adapter's level, scale, setting and keypoint rules
  /// are reid::Orb's, so both describe the same keypoints at the same levels.
  [[nodiscard]] reid::Orb core() const noexcept {
    reid::Orb::Setting c;
    c.scale_factor = setting.scale_factor;
    c.patch_radius_px = setting.patch_radius_px;
    c.max_level = setting.max_level;
    c.border = setting.border;
    return reid::Orb{c};
  }

  /// Pyramid level L(r) for an Eq. 1 radius r in pixels (see the file comment); 0 for bad r.
  [[nodiscard]] int level_for(float radius) const noexcept { return core().level_for(radius); }

  /// s^L as OpenCV computes it: (float)pow((double)scaleFactor, L).
  [[nodiscard]] float layer_scale(int level) const noexcept { return core().layer_scale(level); }

  /// True when the Setting can be used: reid::Orb::valid_setting (scale factor in (1, 1.9], finite
  /// positive radius, 0 <= max_level <= 30). A factor near 2 would send OpenCV's resize down its
  /// INTER_AREA branch, which this policy does not reproduce; levels above 30 (s^30 >= 237 at
  /// s = 1.2: windows of over 12,000 pixels) fit no image.
  [[nodiscard]] bool valid_setting() const noexcept { return core().valid_setting(); }

  /// True when `k` can be described in some image: usable, finite position, radius and
  /// angle, radius > 0 (reid::Orb::valid_keypoint). (Whether its window fits is a question of the image.)
  [[nodiscard]] static bool valid_keypoint(const Keypoint& k) noexcept { return reid::Orb::valid_keypoint(k); }

  /// Rows of all keypoints: row i at rows + 32 i, ok[i] = 1 when described (else a zero row).
  void compute(const ImageView& image, const std::vector<Keypoint>& kps, std::uint8_t* rows,
               std::uint8_t* ok) const noexcept {
    const std::size_t n = kps.size();
    if (n == 0 || rows == nullptr || ok == nullptr) return;
    std::fill_n(rows, n * static_cast<std::size_t>(dims), std::uint8_t{0});
    std::fill_n(ok, n, std::uint8_t{0});
    if (image.empty() || !valid_setting()) return;
    try {
      compute_impl(image, kps, rows, ok);
      if (setting.border != WindowBorder::kRefuse) compute_padded(image, kps, rows, ok);
    } catch (...) {  // OpenCV error or allocation failure: report "not described", never throw
      std::fill_n(rows, n * static_cast<std::size_t>(dims), std::uint8_t{0});
      std::fill_n(ok, n, std::uint8_t{0});
    }
  }

  /// OpenCV's angle (clockwise degrees in [0, 360)) for a reid angle (counter-clockwise).
  [[nodiscard]] static float opencv_angle(float reid_angle) noexcept { return reid::Orb::opencv_angle(reid_angle); }

 private:
  /// The keypoints compute_impl refused, described on the image padded through the border model.
  void compute_padded(const ImageView& image, const std::vector<Keypoint>& kps, std::uint8_t* rows,
                      std::uint8_t* ok) const {
    detail::OrbPadScratch& p = detail::orb_pad_scratch();
    p.kps.clear();
    p.index.clear();
    int pad = 0;
    for (std::size_t i = 0; i < kps.size(); ++i) {
      const Keypoint& k = kps[i];
      if (ok[i] || !valid_keypoint(k)) continue;
      if (!(k.x >= 0.f && k.y >= 0.f && k.x <= static_cast<float>(image.width - 1) &&
            k.y <= static_cast<float>(image.height - 1)))
        continue;  // the centre must be in the image
      pad = std::max(
          pad,
          static_cast<int>(std::ceil(static_cast<float>(detail::kOrbHalf) * layer_scale(level_for(k.radius)))) + 2);
      p.kps.push_back(k);
      p.index.push_back(i);
    }
    if (p.kps.empty()) return;
    const int w = image.width + 2 * pad, h = image.height + 2 * pad;
    if (static_cast<long long>(w) * h > (1LL << 28)) return;  // absurd radius: leave them undescribed
    p.grey.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    const reid::detail::Border rule = reid::detail::border_of(setting.border);
    for (int y = 0; y < h; ++y)
      reid::detail::load_grey_row(image, y - pad, -pad, w,
                                  p.grey.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w), rule);
    for (Keypoint& k : p.kps) {
      k.x += static_cast<float>(pad);
      k.y += static_cast<float>(pad);
    }
    const ImageView padded(p.grey.data(), w, h, PixelFormat::kGray8);
    p.rows.assign(p.kps.size() * static_cast<std::size_t>(dims), 0);
    p.ok.assign(p.kps.size(), 0);
    compute_impl(padded, p.kps, p.rows.data(), p.ok.data());
    for (std::size_t r = 0; r < p.kps.size(); ++r) {
      if (!p.ok[r]) continue;
      std::memcpy(rows + p.index[r] * static_cast<std::size_t>(dims),
                  p.rows.data() + r * static_cast<std::size_t>(dims), static_cast<std::size_t>(dims));
      ok[p.index[r]] = 1;
    }
  }

  void compute_impl(const ImageView& image, const std::vector<Keypoint>& kps, std::uint8_t* rows,
                    std::uint8_t* ok) const {
    using detail::kOrbHalf;
    using detail::kOrbWindow;
    using Job = detail::OrbScratch::Job;
    using Box = detail::OrbScratch::Box;
    detail::OrbScratch& s = detail::orb_scratch();
    const std::size_t n = kps.size();
    // Whole-level sizes, as OpenCV derives them: round(W / s^l) in float.
    s.level_size.clear();
    auto size_of = [&](int l) {
      while (static_cast<int>(s.level_size.size()) <= l) {
        const float f = layer_scale(static_cast<int>(s.level_size.size()));
        s.level_size.emplace_back(static_cast<int>(std::lrintf(static_cast<float>(image.width) / f)),
                                  static_cast<int>(std::lrintf(static_cast<float>(image.height) / f)));
      }
      return s.level_size[static_cast<std::size_t>(l)];
    };

    // 1. The describable keypoints, their level and level-L centre.
    std::vector<Job>& jobs = s.jobs;
    jobs.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const Keypoint& k = kps[i];
      if (!valid_keypoint(k)) continue;
      const int L = level_for(k.radius);
      const cv::Size top = size_of(L);
      // Level-L centre exactly as ORB picks it: round(pt * (1 / s^L)) in float.
      const float inv = 1.f / layer_scale(L);
      const float fx = k.x * inv, fy = k.y * inv;
      if (!(std::fabs(fx) < 1e8f) || !(std::fabs(fy) < 1e8f)) continue;
      const int cx = static_cast<int>(std::lrintf(fx)), cy = static_cast<int>(std::lrintf(fy));
      if (cx - kOrbHalf < 0 || cy - kOrbHalf < 0 || cx + kOrbHalf >= top.width || cy + kOrbHalf >= top.height) continue;
      jobs.push_back({i, L, cx, cy});
    }
    if (jobs.empty()) return;
    const std::size_t nj = jobs.size();

    // 2. Joints of one level whose windows overlap share one pyramid window: merge two groups
    //    when their bounding box is no larger than the two boxes apart (neighbouring joints
    //    such as hand and wrist). Window pixels do not depend on the window's extent, so the
    //    grouping changes the cost only, never a row.
    std::vector<Box>& box = s.box;
    std::vector<int>& group = s.group;
    box.resize(nj);
    group.resize(nj);
    for (std::size_t j = 0; j < nj; ++j) {
      const Job& b = jobs[j];
      box[j] = {b.level, b.cx - kOrbHalf, b.cy - kOrbHalf, b.cx + kOrbHalf, b.cy + kOrbHalf};
      group[j] = static_cast<int>(j);
    }
    for (bool merged = nj <= 256; merged;) {  // cubic in the worst case; joints are few
      merged = false;
      for (std::size_t a = 0; a < nj && !merged; ++a) {
        if (group[a] != static_cast<int>(a)) continue;
        for (std::size_t b = a + 1; b < nj && !merged; ++b) {
          if (group[b] != static_cast<int>(b) || box[a].level != box[b].level) continue;
          Box u = box[a];
          u.x0 = std::min(u.x0, box[b].x0);
          u.y0 = std::min(u.y0, box[b].y0);
          u.x1 = std::max(u.x1, box[b].x1);
          u.y1 = std::max(u.y1, box[b].y1);
          if (u.area() > box[a].area() + box[b].area()) continue;
          box[a] = u;
          for (std::size_t c = 0; c < nj; ++c)
            if (group[c] == static_cast<int>(b)) group[c] = static_cast<int>(a);
          merged = true;
        }
      }
    }

    // 3. Each group's window, level by level from a grey full-resolution crop; then each
    //    member's 51x51 window into the stack that OpenCV's ORB will describe. The stack is a
    //    header over the first rows of a per-thread buffer, so it is allocated only when a
    //    batch is larger than any before.
    const int stack_height = static_cast<int>(nj) * kOrbWindow;
    if (s.stack_rows.rows < stack_height || s.stack_rows.cols != kOrbWindow || s.stack_rows.type() != CV_8UC1)
      s.stack_rows.create(stack_height, kOrbWindow, CV_8UC1);
    const cv::Mat stack = s.stack_rows.rowRange(0, stack_height);
    s.cv_kps.resize(nj);
    for (std::size_t g = 0; g < nj; ++g) {
      if (group[g] != static_cast<int>(g)) continue;
      const Box& gb = box[g];
      const int L = gb.level;
      const auto uL = static_cast<std::size_t>(L);
      for (std::vector<int>* v : {&s.lo_x, &s.hi_x, &s.lo_y, &s.hi_y}) v->assign(uL + 1, 0);
      s.lo_x[uL] = gb.x0;
      s.hi_x[uL] = gb.x1;
      s.lo_y[uL] = gb.y0;
      s.hi_y[uL] = gb.y1;
      for (int l = L; l > 0; --l) {
        const auto u = static_cast<std::size_t>(l);
        const cv::Size d = size_of(l), src = size_of(l - 1);
        detail::source_span(s.lo_x[u], s.hi_x[u], src.width, d.width, s.lo_x[u - 1], s.hi_x[u - 1]);
        detail::source_span(s.lo_y[u], s.hi_y[u], src.height, d.height, s.lo_y[u - 1], s.hi_y[u - 1]);
      }
      // Level 0: the grey crop (inside the image: the level-L box is inside level L, and the
      // taps of INTER_LINEAR_EXACT are clamped to each level). cv::cvtColor (OpenCV's SIMD
      // conversion, the same values as reid::gray_row) writes straight into the window's
      // buffer through a header, so it allocates nothing.
      detail::LevelWindow& w0 = s.win[0];
      w0.x0 = s.lo_x[0];
      w0.y0 = s.lo_y[0];
      w0.w = s.hi_x[0] - s.lo_x[0] + 1;
      w0.h = s.hi_y[0] - s.lo_y[0] + 1;
      const std::size_t crop = static_cast<std::size_t>(w0.w) * static_cast<std::size_t>(w0.h);
      if (w0.px.size() < crop) w0.px.resize(crop);
      const cv::Rect rect(w0.x0, w0.y0, w0.w, w0.h);
      if (rect.x < 0 || rect.y < 0 || rect.x + rect.width > image.width || rect.y + rect.height > image.height)
        continue;  // cannot happen (see above); the group's keypoints stay "not described"
      const cv::Mat src = mat_of(image)(rect);
      cv::Mat dst(w0.h, w0.w, CV_8UC1, w0.px.data());
      const int code = cv_colour_codes(image.format).to_gray;
      if (code < 0)
        src.copyTo(dst);
      else
        cv::cvtColor(src, dst, code);
      // Levels 1..L, each from the previous one, as OpenCV's pyramid does.
      int cur = 0;
      for (int l = 1; l <= L; ++l) {
        const auto u = static_cast<std::size_t>(l);
        const cv::Size d = size_of(l), src = size_of(l - 1);
        detail::resize_window(s.win[cur], src.width, src.height, d.width, d.height, s.lo_x[u], s.lo_y[u],
                              s.hi_x[u] - s.lo_x[u] + 1, s.hi_y[u] - s.lo_y[u] + 1, s.win[1 - cur]);
        cur = 1 - cur;
      }
      const detail::LevelWindow& top = s.win[cur];
      for (std::size_t j = 0; j < nj; ++j) {
        if (group[j] != static_cast<int>(g)) continue;
        const Job& b = jobs[j];
        const int slot = static_cast<int>(j);
        for (int y = 0; y < kOrbWindow; ++y) {
          const std::size_t at =
              static_cast<std::size_t>(b.cy - kOrbHalf + y - top.y0) * static_cast<std::size_t>(top.w) +
              static_cast<std::size_t>(b.cx - kOrbHalf - top.x0);
          std::memcpy(s.stack_rows.ptr(slot * kOrbWindow + y), top.px.data() + at,
                      static_cast<std::size_t>(kOrbWindow));
        }
        const Keypoint& k = kps[b.kp];
        s.cv_kps[j] = cv::KeyPoint(static_cast<float>(kOrbHalf), static_cast<float>(slot * kOrbWindow + kOrbHalf),
                                   31.f * layer_scale(L), opencv_angle(k.angle), 0.f, 0, static_cast<int>(b.kp));
      }
    }

    // 4. OpenCV's ORB on the stack: its blur and its sampling, at octave 0.
    detail::window_orb().compute(stack, s.cv_kps, s.desc);
    for (std::size_t r = 0; r < s.cv_kps.size(); ++r) {
      const int i = s.cv_kps[r].class_id;
      if (i < 0 || static_cast<std::size_t>(i) >= n || s.desc.cols != dims) continue;
      std::memcpy(rows + static_cast<std::size_t>(i) * dims, s.desc.ptr(static_cast<int>(r)), dims);
      ok[i] = 1;
    }
  }
};

/// The cv::KeyPoint that OpenCV's whole-image ORB needs to compute the same row as `orb` for
/// `k`: pt = (x, y), octave = L(radius), size = 31 s^L (as ORB's detector sets it),
/// angle = -k.angle (clockwise), class_id = -1. Empty when `k` cannot be described in any
/// image (Orb::valid_keypoint) or the setting is invalid: the same convention as the SIFT
/// overload in reid/opencv/sift.hpp.
[[nodiscard]] inline std::optional<cv::KeyPoint> to_cv_keypoint(const Keypoint& k, const Orb& orb) {
  if (!Orb::valid_keypoint(k) || !orb.valid_setting()) return std::nullopt;
  const int L = orb.level_for(k.radius);
  return cv::KeyPoint(k.x, k.y, 31.f * orb.layer_scale(L), Orb::opencv_angle(k.angle), 0.f, L, -1);
}

}  // namespace reid::opencv

// The reference oracle used to live here; existing code includes this header for it.
#include "reid/opencv/reference/orb.hpp"
