// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// OpenCV's SIFT detector on the person region, the keypoint source of the SIFT-keypoint baseline
// of SPS Table I (Sec. III-A): a detector policy of reid::KeypointPipeline.
//
// Descriptors are OpenCV's, computed with the keypoints (cv::SIFT::detectAndCompute), not reid::Sift
// at the detected keypoints: the detector's keypoint carries its octave, layer and sub-level scale,
// which OpenCV's descriptor reads back from the same Gaussian pyramid it detected on. reid::Sift is
// built for joint keypoints, whose scale comes from a metric radius (SPS Eq. 1) mapped to a pyramid
// level; going through it would round the detector's scale to a level, build a second pyramid and
// describe a slightly different window. The baseline is OpenCV's SIFT end to end, as in the paper.

#include <algorithm>
#include <cstddef>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <string_view>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/core/frame.hpp"
#include "reid/core/image_view.hpp"
#include "reid/core/keypoint_set.hpp"
#include "reid/opencv/convert.hpp"

namespace reid::opencv {

/// Detector policy: cv::SIFT keypoints and descriptors (128 floats) inside the person mask.
/// The detector runs on the mask's bounding box grown by `margin` pixels (the person region, so a
/// 640x480 frame costs what the person covers); keypoints are kept where the mask is non-zero and
/// reported in the full image's pixels. A frame without a mask is all person (a person crop).
/// Outcomes (the set is left empty unless kOk): kEmptyImage (no colour image), kImageSizeMismatch
/// (mask of another size than the colour image), kNoKeypoints (a mask with no person pixel, or no
/// keypoint found in the region; also an OpenCV exception, not expected).
/// Thread safety: const call operator, safe to call concurrently with distinct output sets (a
/// cv::SIFT object per call; OpenCV's threads are its own, cv::setNumThreads applies); changing
/// `setting` needs exclusive access.
struct SiftDetector {
  using value_type = float;
  static constexpr int dims = 128;
  static constexpr std::string_view kName = "opencv_sift_detector";

  /// cv::SIFT::create's parameters (its defaults), and the region.
  struct Setting {
    int max_keypoints = 0;             ///< strongest keypoints kept (cv::SIFT nfeatures; 0: all)
    int octave_layers = 3;             ///< layers per octave
    double contrast_threshold = 0.04;  ///< weak-contrast rejection
    double edge_threshold = 10.0;      ///< edge-like rejection
    double sigma = 1.6;                ///< blur of the first octave
    int margin = 16;                   ///< pixels around the mask's bounding box given to the detector
  };
  Setting setting;

  template <class JS>
  [[nodiscard]] Status operator()(const Frame<JS>& f, KeypointSet<float>& out) const {
    return detect(f.colour, f.mask, out);
  }

  /// The same on a colour (or grey) image and an optional mask (kGray8 or colour: non-zero = the
  /// person; empty: the whole image).
  [[nodiscard]] Status detect(const ImageView& colour, const ImageView& mask, KeypointSet<float>& out) const {
    out.reset(dims);
    if (colour.empty()) return Status::kEmptyImage;
    cv::Rect roi(0, 0, colour.width, colour.height);
    cv::Mat person;  // 255 = person, within roi
    if (!mask.empty()) {
      if (mask.width != colour.width || mask.height != colour.height) return Status::kImageSizeMismatch;
      cv::Mat m = mat_of(mask), grey;
      if (m.channels() > 1) m = cv_gray(m, mask.format, grey);
      std::vector<cv::Point> on;
      cv::findNonZero(m, on);
      if (on.empty()) return Status::kNoKeypoints;
      const cv::Rect box = cv::boundingRect(on);
      const int x0 = std::max(0, box.x - setting.margin), y0 = std::max(0, box.y - setting.margin);
      const int x1 = std::min(colour.width, box.x + box.width + setting.margin);
      const int y1 = std::min(colour.height, box.y + box.height + setting.margin);
      roi = cv::Rect(x0, y0, x1 - x0, y1 - y0);
      cv::compare(m(roi), 0, person, cv::CMP_NE);
    }
    try {
      cv::Mat converted;
      const cv::Mat grey = cv_gray(mat_of(colour), colour.format, converted);
      std::vector<cv::KeyPoint> kps;
      cv::Mat desc;
      cv::SIFT::create(setting.max_keypoints, setting.octave_layers, setting.contrast_threshold, setting.edge_threshold,
                       setting.sigma)
          ->detectAndCompute(grey(roi), person, kps, desc);
      if (kps.empty() || desc.rows != static_cast<int>(kps.size()) || desc.cols != dims || desc.type() != CV_32F)
        return Status::kNoKeypoints;
      out.reserve(kps.size());
      for (std::size_t i = 0; i < kps.size(); ++i) {
        const cv::KeyPoint& k = kps[i];
        FeaturePoint p;
        p.x = k.pt.x + static_cast<float>(roi.x);
        p.y = k.pt.y + static_cast<float>(roi.y);
        p.radius = 0.5f * k.size;
        p.angle = k.angle;
        p.response = k.response;
        p.octave = k.octave;
        out.push(p, desc.ptr<float>(static_cast<int>(i)));
      }
    } catch (const cv::Exception&) {
      out.reset(dims);
      return Status::kNoKeypoints;
    }
    return Status::kOk;
  }
};

}  // namespace reid::opencv
