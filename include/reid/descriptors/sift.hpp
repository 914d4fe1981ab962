// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// SIFT descriptor (Lowe 2004) at given keypoints, computed on local patches only.
//
// The rows equal, up to small interpolation differences (cosine > 0.9999 in the tests), what
// OpenCV 4.6's cv::SIFT::compute gives for the same keypoints (reid::opencv::to_cv_keypoint
// in reid/opencv/sift.hpp builds them), but no Gaussian pyramid of the whole image is built:
// for each keypoint (or each group of overlapping keypoints of one pyramid level) only the
// octave image around the descriptor window is made, from the full-resolution grey values
// of that region, by binomial reductions and one residual Gaussian whose blur completes
// OpenCV's for that octave and layer. The histogram code is a port of OpenCV's
// calcSIFTDescriptor math (4x4 cells x 8 orientations, trilinear interpolation, 0.2 clip,
// scaled to 512 and rounded to 0..255).
//
// Parts: detail/grey_patch.hpp (the grey local window shared by the 2D descriptors),
// detail/sift_scale_space.hpp (levels, blur bookkeeping, the octave patch),
// detail/sift_histogram.hpp (the descriptor math); this header is the policy.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "reid/core/assert.hpp"
#include "reid/core/config_name.hpp"
#include "reid/core/image_view.hpp"
#include "reid/descriptors/detail/grey_patch.hpp"
#include "reid/descriptors/detail/sift_histogram.hpp"
#include "reid/descriptors/detail/sift_scale_space.hpp"
#include "reid/descriptors/window_border.hpp"
#include "reid/keypoints/keypoint.hpp"

namespace reid {

/// Where a keypoint lives in SIFT's scale space: OpenCV's KeyPoint size (full-resolution
/// pixels), octave (>= 0, 1/2^octave resolution), layer (0..3; blur 1.6 * 2^(layer/3)
/// octave pixels) and OpenCV's descriptor window radius (octave pixels, before clipping to
/// the image diagonal).
struct SiftLevel {
  float size = 0.f;
  int octave = 0;
  int layer = 0;
  int window = 0;
};

namespace detail::sift {

/// Per-thread scratch of reid::Sift: grown to the largest batch and patch seen, never
/// shrunk, so steady-state calls do not allocate.
struct Scratch {
  std::vector<Job> jobs;
  std::vector<Rect> boxes;
  std::vector<int> group_of;
  GreyPatchScratch patch;
  HistogramScratch histogram;
};
inline Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace detail::sift

/// SIFT descriptor policy (128 floats, values 0..255 with L2 norm about 512, like OpenCV's
/// rows). Batch form: keypoints of one image share local pyramids where they overlap.
///
/// Scale: the descriptor's 4x4 grid has cells of 3 * scl pixels, scl = size / 2, so the grid
/// half-width is 3 * size; a keypoint of radius r (SPS Eq. 1) gets
///   size = grid_radius_factor * r / 3,
/// i.e. the grid covers the disc of radius grid_radius_factor * r (the Gaussian weight of the
/// samples has sigma = that half-width). It is then described at the pyramid level where a
/// SIFT detector would have found a blob of that size: size = 2 * 1.6 * 2^(octave + layer/3),
/// rounded to the nearest third of an octave, octave >= 0, layer 1..3 (0 only below the
/// first layer).
///
/// A keypoint is not described (ok = 0, row zeroed) when it is not usable(), its position,
/// radius or angle is not finite, its radius is not positive, its window is below one
/// pixel (r < ~0.3 px), the image is empty or too small at its octave, its centre is outside
/// the image, (unless describe_partial) its sample window leaves the image, or its patch is
/// featureless (Setting::min_gradient).
///
/// Featureless patches: a flat patch has no gradient orientation, so it cannot be described
/// by one. Its row would be all zero, at distance 0 from every other flat patch and at |b|
/// from everything else: a wall would "match" a wall. So such a keypoint is reported as not
/// describable, like one outside the image, and the joint policy decides what a missing
/// joint means.
///
/// Thread safety: const member functions are safe to call concurrently (scratch buffers are
/// per thread); changing `setting` needs exclusive access.
struct Sift {
  using value_type = float;
  static constexpr int dims = 128;
  static constexpr std::string_view kName = "sift";

  struct Setting {
    /// Half-width of the descriptor grid in units of the keypoint radius r (see above). 1
    /// describes the neighbourhood of radius r of SPS Eq. 1; 6 reproduces the habit of
    /// handing OpenCV size = 2 r (KeyPoint::size read as the diameter).
    float grid_radius_factor = 1.f;
    /// false: keypoints whose sample window leaves the image are not described. true:
    /// they are, from the samples inside, like OpenCV (the centre must be inside).
    bool describe_partial = false;
    /// When describe_partial is false: what to do with a keypoint whose sample window leaves
    /// the image. kRefuse: not described (OpenCV would describe it from the samples inside).
    /// kReflect101 / kReplicate: described from the whole window, the pixels outside the image
    /// read through that border model (the centre must still be inside). Keypoints whose window
    /// fits are described exactly as with kRefuse, so the rows equal OpenCV's there.
    /// Measured on person crops (the report of branch h-crops): at 48 x 128 and at CAVIAR4REID's
    /// 16..75 px wide crops kRefuse describes almost no joint; reflect-101 ranks best.
    WindowBorder border = WindowBorder::kRefuse;
    /// Keypoints at the same pyramid level whose regions overlap share one local pyramid
    /// when its area is less than the sum of theirs.
    bool share_patches = true;
    /// Featureless-patch threshold: a keypoint is not described when the Gaussian-weighted
    /// mean gradient magnitude |grad I| over its descriptor samples, in grey levels (0..255)
    /// per octave pixel of the blurred octave image, is not above this. A uniform patch gives
    /// exactly 0 and is refused also with 0 here; a negative value describes every patch
    /// (flat ones as an all-zero row, like OpenCV). Octave pixels make the test scale
    /// invariant: a window spans about the same number of them at every scale. Measured: all
    /// of 400 random keypoints (r = 5..80 px) on the real uva-cv2-person-turn frame pass the
    /// default, 393 pass 0.25, 344 pass 1; a uniform patch with Gaussian sensor noise of
    /// 1 grey level (sd) at r = 20 px stays below it (the blur of its octave averages the
    /// noise away), with 2 grey levels it passes.
    float min_gradient = 0.05f;
    /// RootSIFT (Arandjelovic & Zisserman, CVPR 2012): each described row is divided by its L1
    /// norm and square-rooted, so its L2 norm is 1 and the Euclidean distance of two rows is the
    /// Hellinger distance of the histograms (sqrt(2 - 2 sum sqrt(a_i b_i)) on L1-unit rows): a
    /// few large gradient bins no longer dominate the distance. Off by default (rows equal
    /// OpenCV's). Measured on CAVIAR4REID M = 5, SIFT at CropJoints, minimum over M x N: rank-1
    /// 10.8 -> 13.6 %, nAUC 74.5 -> 76.7 (the crop methods of reid_eval use it).
    bool root = false;
  };
  Setting setting;

  /// kName and every setting value that changes the rows, as gallery files record it
  /// (reid::policy_config_name): a gallery of another grid radius or border is refused on load.
  [[nodiscard]] std::string config_name() const {
    return std::string(kName) + "{grid_radius_factor=" + config_number(setting.grid_radius_factor) +
           ",describe_partial=" + (setting.describe_partial ? "1" : "0") +
           ",border=" + std::to_string(static_cast<int>(setting.border)) +
           ",share_patches=" + (setting.share_patches ? "1" : "0") +
           ",min_gradient=" + config_number(setting.min_gradient) + ",root=" + (setting.root ? "1" : "0") + "}";
  }

  /// The scale-space level of a keypoint of radius r (pixels); empty when r is not a finite
  /// positive number.
  [[nodiscard]] std::optional<SiftLevel> level(float radius) const noexcept {
    if (!std::isfinite(radius) || !(radius > 0.f) || !std::isfinite(setting.grid_radius_factor) ||
        !(setting.grid_radius_factor > 0.f))
      return std::nullopt;
    SiftLevel lv;
    lv.size = setting.grid_radius_factor * radius / 3.f;
    if (!std::isfinite(lv.size) || !(lv.size > 0.f)) return std::nullopt;
    // thirds of an octave above the size of layer 0 of octave 0 (2 * 1.6)
    const double t =
        std::round(detail::sift::kLayers * std::log2(static_cast<double>(lv.size) / (2.0 * detail::sift::kSigma)));
    if (t <= 0.0) {
      lv.octave = 0;
      lv.layer = 0;
    } else {
      const int ti = static_cast<int>(std::min(t, 3.0 * detail::sift::kMaxOctave));
      lv.octave = (ti - 1) / detail::sift::kLayers;
      lv.layer = ti - detail::sift::kLayers * lv.octave;
    }
    // OpenCV: scl = size / 2^octave / 2, cells of 3 scl, radius = cvRound(cell * sqrt2 * (d + 1) / 2)
    const float scl = lv.size * std::ldexp(1.f, -lv.octave) * 0.5f;
    const float rad =
        detail::sift::kCellFactor * scl * 1.4142135623730951f * static_cast<float>(detail::sift::kCells + 1) * 0.5f;
    if (!(rad < 1e8f)) return std::nullopt;
    lv.window = static_cast<int>(std::lrint(rad));
    return lv;
  }

  /// OpenCV's KeyPoint::angle for our angle (degrees counter-clockwise): OpenCV measures
  /// clockwise in the image and describes at 360 - angle. In [0, 360).
  [[nodiscard]] static float cv_angle(float angle_deg) noexcept {
    float a = std::fmod(angle_deg, 360.f);
    if (a < 0.f) a += 360.f;
    float cv = 360.f - a;
    if (cv >= 360.f) cv -= 360.f;
    return cv;
  }

  /// Whether `kp` would be described in an image of width x height: compute's rule without
  /// the featureless-patch test, which needs the pixels (compute may still refuse it).
  [[nodiscard]] bool describable(const Keypoint& kp, int width, int height) const noexcept {
    detail::sift::Job job;
    return plan(kp, width, height, job);
  }

  /// Descriptor of every keypoint: row i at rows + 128 i, ok[i] = 1 when described (else
  /// the row is zero). Never throws for bad keypoints or images (only REID_CHECK on null
  /// output pointers). Thread-safe: scratch buffers are per thread, grown to the largest
  /// batch and patch seen and kept for the thread's life, so steady-state calls do not
  /// allocate (tests/test_alloc_descriptors.cpp counts it).
  void compute(const ImageView& image, const std::vector<Keypoint>& kps, float* rows, std::uint8_t* ok) const {
    if (kps.empty()) return;
    REID_CHECK(rows != nullptr && ok != nullptr, "rows and ok must hold one entry per keypoint");
    compute(image, kps.data(), kps.size(), rows, ok);
  }

  /// Descriptor of one keypoint; false (row zeroed) when it cannot be described. Allocates
  /// nothing in the steady state either.
  bool operator()(const ImageView& image, const Keypoint& kp, float* row) const {
    REID_CHECK(row != nullptr, "row must hold 128 floats");
    std::uint8_t ok = 0;
    compute(image, &kp, 1, row, &ok);
    return ok != 0;
  }

 private:
  using Border = detail::Border;
  [[nodiscard]] bool border_model() const noexcept {
    return !setting.describe_partial && setting.border != WindowBorder::kRefuse;
  }
  [[nodiscard]] Border border_rule() const noexcept { return detail::border_of(setting.border); }

  void compute(const ImageView& image, const Keypoint* kps, std::size_t count, float* rows, std::uint8_t* ok) const {
    using namespace detail::sift;
    std::fill(rows, rows + count * dims, 0.f);
    std::fill(ok, ok + count, std::uint8_t{0});
    if (image.empty()) return;
    Scratch& s = scratch();
    s.jobs.clear();
    for (std::size_t i = 0; i < count; ++i) {
      Job job;
      if (!plan(kps[i], image.width, image.height, job)) continue;
      job.index = static_cast<int>(i);
      s.jobs.push_back(job);
    }
    if (s.jobs.empty()) return;
    // Group keypoints of one level whose regions overlap: a group's patch is the bounding
    // box of its members' regions, kept only while it is smaller than separate patches.
    const std::size_t nj = s.jobs.size();
    std::vector<Rect>& box = s.boxes;
    box.resize(nj);
    std::vector<int>& group = s.group_of;
    group.assign(nj, -1);
    for (std::size_t i = 0; i < nj; ++i) {
      box[i] = s.jobs[i].need;
      group[i] = static_cast<int>(i);
    }
    if (setting.share_patches && nj <= 256) {  // cubic in the worst case; joints are few
      bool merged = true;
      while (merged) {
        merged = false;
        for (std::size_t a = 0; a < nj && !merged; ++a) {
          if (group[a] != static_cast<int>(a)) continue;
          for (std::size_t b = a + 1; b < nj && !merged; ++b) {
            if (group[b] != static_cast<int>(b)) continue;
            if (s.jobs[a].octave != s.jobs[b].octave || s.jobs[a].layer != s.jobs[b].layer) continue;
            if (s.jobs[a].outside != s.jobs[b].outside) continue;  // only those read the border model
            const int m = blur_margin(s.jobs[a].octave, s.jobs[a].layer);
            const Rect u = box[a].joined(box[b]);
            if (u.grown(m).area() < box[a].grown(m).area() + box[b].grown(m).area()) {
              box[a] = u;
              for (std::size_t c = 0; c < nj; ++c)
                if (group[c] == static_cast<int>(b)) group[c] = static_cast<int>(a);
              merged = true;
            }
          }
        }
      }
    }
    for (std::size_t g = 0; g < nj; ++g) {
      if (group[g] != static_cast<int>(g)) continue;
      const Job& lead = s.jobs[g];
      const detail::GreyPatch patch = octave_patch(image, lead.octave, lead.layer, box[g], s.patch,
                                                   lead.outside ? border_rule() : Border::kReflect101);
      const int oct_w = image.width >> lead.octave, oct_h = image.height >> lead.octave;
      for (std::size_t i = 0; i < nj; ++i) {
        if (group[i] != static_cast<int>(g)) continue;
        const Job& job = s.jobs[i];
        if (describe(patch, oct_w, oct_h, job, setting.min_gradient, s.histogram,
                     rows + static_cast<std::size_t>(job.index) * dims, !job.outside))
          ok[job.index] = 1;
      }
    }
    if (setting.root)
      for (std::size_t i = 0; i < count; ++i)
        if (ok[i]) root_normalise(rows + i * dims);
  }

  /// RootSIFT of one row in place (Setting::root); a row summing to zero stays zero.
  static void root_normalise(float* row) noexcept {
    double l1 = 0.0;
    for (int i = 0; i < dims; ++i) l1 += static_cast<double>(std::fabs(row[i]));
    if (!(l1 > 0.0)) return;
    const double inv = 1.0 / l1;
    for (int i = 0; i < dims; ++i) row[i] = static_cast<float>(std::sqrt(static_cast<double>(std::fabs(row[i])) * inv));
  }

  /// Level, centre, window and needed region of a keypoint; false when not describable.
  bool plan(const Keypoint& kp, int width, int height, detail::sift::Job& job) const noexcept {
    using namespace detail::sift;
    if (!kp.usable() || width <= 0 || height <= 0) return false;
    if (!std::isfinite(kp.x) || !std::isfinite(kp.y) || !std::isfinite(kp.angle)) return false;
    if (!(kp.x >= 0.f && kp.y >= 0.f && kp.x <= static_cast<float>(width - 1) &&
          kp.y <= static_cast<float>(height - 1)))
      return false;
    const auto lv = level(kp.radius);
    if (!lv || lv->octave > kMaxOctave) return false;
    const int o = lv->octave;
    const int oct_w = width >> o, oct_h = height >> o;
    if (oct_w < 3 || oct_h < 3) return false;
    // OpenCV: position and size scaled by 2^-octave, centre rounded to the nearest pixel.
    const float scale = std::ldexp(1.f, -o);
    job.octave = o;
    job.layer = lv->layer;
    job.cx = static_cast<int>(std::lrint(kp.x * scale));
    job.cy = static_cast<int>(std::lrint(kp.y * scale));
    float ori = 360.f - cv_angle(kp.angle);
    if (std::fabs(ori - 360.f) < std::numeric_limits<float>::epsilon()) ori = 0.f;
    job.ori = ori;
    job.scl = lv->size * scale * 0.5f;
    const float hist_width = kCellFactor * job.scl;
    // a window of less than one pixel has no gradient to describe
    if (lv->window < 1) return false;
    // OpenCV clips the window radius to the octave image's diagonal
    const double diag = std::sqrt(static_cast<double>(oct_w) * oct_w + static_cast<double>(oct_h) * oct_h);
    job.radius = static_cast<int>(std::min(static_cast<double>(lv->window), std::floor(diag)));
    // Samples lie in the rotated square of half-width (d/2 + 1/2) cells; its bounding box
    // (plus one pixel for rounding) is all the loops need to visit.
    const float deg2rad = static_cast<float>(3.14159265358979323846 / 180.0);
    const double box =
        0.5 * (kCells + 1) * hist_width * (std::fabs(std::cos(ori * deg2rad)) + std::fabs(std::sin(ori * deg2rad)));
    job.extent = static_cast<int>(std::min(static_cast<double>(job.radius), std::ceil(box) + 1.0));
    const int e = job.extent;
    job.outside = false;
    if (!setting.describe_partial) {
      // the whole window and the neighbours of its samples inside the octave image, or read
      // through the border model
      if (job.cx - e < 1 || job.cy - e < 1 || job.cx + e > oct_w - 2 || job.cy + e > oct_h - 2) {
        if (!border_model()) return false;
        job.outside = true;
      }
      job.need = {job.cx - e - 1, job.cy - e - 1, job.cx + e + 1, job.cy + e + 1};
    } else {
      // samples with 0 < c < oct_w - 1 only (OpenCV's rule) and their neighbours
      job.need = {std::max(job.cx - e, 1) - 1, std::max(job.cy - e, 1) - 1, std::min(job.cx + e, oct_w - 2) + 1,
                  std::min(job.cy + e, oct_h - 2) + 1};
      if (job.need.width() < 3 || job.need.height() < 3) return false;
    }
    return true;
  }
};

}  // namespace reid
