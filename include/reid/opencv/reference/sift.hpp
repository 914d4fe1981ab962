// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Reference oracle for reid::Sift: OpenCV's whole-image cv::SIFT::compute on the keypoints of
// reid::opencv::to_cv_keypoint. Used by the tests (cosine > 0.9999 per row) and the
// benchmarks (the baseline).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <string_view>
#include <vector>

#include "reid/core/assert.hpp"
#include "reid/core/image_view.hpp"
#include "reid/descriptors/sift.hpp"
#include "reid/keypoints/keypoint.hpp"
#include "reid/opencv/convert.hpp"
#include "reid/opencv/sift.hpp"

namespace reid::opencv::reference {

/// Reference descriptor policy: OpenCV's SIFT (cv::SIFT::create() defaults) on the whole
/// image, handed the keypoints of to_cv_keypoint. The rows it fills are those that
/// reid::Sift with the same setting describes (same ok rule), with two exceptions:
/// - keypoints whose OpenCV window radius is below kMinOpenCvWindow (r < ~3.4 px with the
///   default setting) get ok = 0, because OpenCV before 4.11 writes past its buffer for them
///   (opencv/opencv#26139, fixed by #26148);
/// - featureless patches (reid::Sift::Setting::min_gradient), which reid::Sift refuses, are
///   described here as OpenCV describes them (a flat patch: an all-zero row, ok = 1).
/// OpenCV's work, and its threads, are its own: cv::setNumThreads applies.
/// Thread safety: const member functions are safe to call concurrently (a cv::SIFT object per
/// call); changing `setting` needs exclusive access.
struct OpenCvSift {
  using value_type = float;
  static constexpr int dims = 128;
  static constexpr std::string_view kName = "opencv_sift";

  struct Setting {
    Sift::Setting sift;  ///< scale assignment and border rule shared with reid::Sift
  };
  Setting setting;

  /// Smallest window radius (octave pixels) handed to OpenCV: calcSIFTDescriptor sizes its
  /// 128-float output scratch by the (2 radius + 1)^2 samples, so it needs 2 radius + 1 >= 12.
  static constexpr int kMinOpenCvWindow = 6;

  /// Row i at rows + 128 i; ok[i] = 1 when described, else the row is zero. An OpenCV
  /// exception (not expected) leaves every ok at 0.
  void compute(const ImageView& image, const std::vector<Keypoint>& kps, float* rows, std::uint8_t* ok) const {
    if (kps.empty()) return;
    REID_CHECK(rows != nullptr && ok != nullptr, "rows and ok must hold one entry per keypoint");
    std::fill(rows, rows + kps.size() * dims, 0.f);
    std::fill(ok, ok + kps.size(), std::uint8_t{0});
    if (image.empty()) return;
    const Sift policy{setting.sift};
    std::vector<cv::KeyPoint> cv_kps;
    std::vector<std::size_t> index;
    for (std::size_t i = 0; i < kps.size(); ++i) {
      if (!policy.describable(kps[i], image.width, image.height)) continue;
      const auto lv = policy.level(kps[i].radius);
      if (!lv || lv->window < kMinOpenCvWindow) continue;
      const auto k = to_cv_keypoint(kps[i], policy);
      if (!k) continue;
      cv_kps.push_back(*k);
      index.push_back(i);
    }
    if (cv_kps.empty()) return;
    try {
      // The grey image by cv::cvtColor (OpenCV would convert BGR itself, with the same code).
      cv::Mat converted;
      const cv::Mat gray = cv_gray(mat_of(image), image.format, converted);
      cv::Mat desc;
      cv::SIFT::create()->compute(gray, cv_kps, desc);
      if (desc.rows != static_cast<int>(index.size()) || desc.cols != dims || desc.type() != CV_32F) return;
      for (std::size_t r = 0; r < index.size(); ++r) {
        std::memcpy(rows + index[r] * dims, desc.ptr<float>(static_cast<int>(r)), dims * sizeof(float));
        ok[index[r]] = 1;
      }
    } catch (const cv::Exception&) {
      std::fill(rows, rows + kps.size() * dims, 0.f);
      std::fill(ok, ok + kps.size(), std::uint8_t{0});
    }
  }
};

}  // namespace reid::opencv::reference

namespace reid::opencv {
/// The oracle under its old name (reid::opencv::OpenCvSift, formerly reid::cv_adapter::OpenCvSift).
using reference::OpenCvSift;
}  // namespace reid::opencv
