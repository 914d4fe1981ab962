// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Reference oracle for reid::opencv::Orb: OpenCV's whole-image cv::ORB::compute on the same
// keypoints. Used by the tests (rows must be equal) and the benchmarks (the baseline).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <string_view>
#include <vector>

#include "reid/core/image_view.hpp"
#include "reid/keypoints/keypoint.hpp"
#include "reid/opencv/convert.hpp"
#include "reid/opencv/orb.hpp"

namespace reid::opencv::reference {

/// Reference policy: OpenCV's cv::ORB::compute on the whole grey image (cv::cvtColor), every
/// keypoint mapped with to_cv_keypoint(). Its cost grows with the image area. ok[i] = 0 when
/// the keypoint is invalid (NaN, bad radius or angle, unusable) or OpenCV drops it (closer
/// than `edge_threshold` pixels to the border). Never throws.
/// Thread safety: const member functions are safe to call concurrently (a cv::ORB object per
/// call); changing `setting` needs exclusive access.
struct OpenCvOrb {
  using value_type = std::uint8_t;
  static constexpr int dims = 32;
  static constexpr std::string_view kName = "opencv_orb";

  struct Setting {
    Orb::Setting orb;         ///< the radius-to-level mapping shared with Orb
    int edge_threshold = 31;  ///< OpenCV's border filter (its default)
  };
  Setting setting;

  /// Row i at rows + 32 i; ok[i] = 1 when described, else the row is zero.
  void compute(const ImageView& image, const std::vector<Keypoint>& kps, std::uint8_t* rows,
               std::uint8_t* ok) const noexcept {
    const std::size_t n = kps.size();
    if (n == 0 || rows == nullptr || ok == nullptr) return;
    std::fill_n(rows, n * static_cast<std::size_t>(dims), std::uint8_t{0});
    std::fill_n(ok, n, std::uint8_t{0});
    const Orb orb(setting.orb);
    if (image.empty() || !orb.valid_setting()) return;
    try {
      std::vector<cv::KeyPoint> cv_kps;
      int top = 0;
      for (std::size_t i = 0; i < n; ++i) {
        auto c = to_cv_keypoint(kps[i], orb);
        if (!c) continue;
        c->class_id = static_cast<int>(i);
        top = std::max(top, c->octave);
        cv_kps.push_back(*c);
      }
      if (cv_kps.empty()) return;
      cv::Mat converted;
      const cv::Mat gray = cv_gray(mat_of(image), image.format, converted);
      auto cv_orb = cv::ORB::create(500, setting.orb.scale_factor, top + 1, setting.edge_threshold, 0, 2,
                                    cv::ORB::HARRIS_SCORE, 31, 20);
      cv::Mat desc;
      cv_orb->compute(gray, cv_kps, desc);
      for (std::size_t r = 0; r < cv_kps.size(); ++r) {
        const int i = cv_kps[r].class_id;
        if (i < 0 || static_cast<std::size_t>(i) >= n || desc.cols != dims) continue;
        std::memcpy(rows + static_cast<std::size_t>(i) * dims, desc.ptr(static_cast<int>(r)), dims);
        ok[i] = 1;
      }
    } catch (...) {
      std::fill_n(rows, n * static_cast<std::size_t>(dims), std::uint8_t{0});
      std::fill_n(ok, n, std::uint8_t{0});
    }
  }
};

}  // namespace reid::opencv::reference

namespace reid::opencv {
/// The oracle under its old name (reid::opencv::OpenCvOrb, formerly reid::cv_adapter::OpenCvOrb).
using reference::OpenCvOrb;
}  // namespace reid::opencv
