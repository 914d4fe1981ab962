// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The pipeline of detected keypoints (the SIFT-keypoint baseline of SPS Table I, Sec. III-A):
//   Frame --Detector--> KeypointSet (n keypoints, one row each) --RatioTestGallery<Distance>-->
//   IdentityScores --Aggregator (the caller's: Vote, MeanScore...)--> decision
// The skeleton plays no part: the detector looks at the person region (mask) of the colour image.
//
// Detector contract (a plain struct, e.g. reid::opencv::SiftDetector):
//   using value_type = float | std::uint8_t;           element type of its rows
//   template <class JS> Status operator()(const Frame<JS>&, KeypointSet<value_type>&) const;
//     fills the set (reset first) and returns kOk, or why there is no keypoint (kNoKeypoints,
//     kEmptyImage, kImageSizeMismatch...), leaving the set empty then.

#include <type_traits>

#include "reid/core/error.hpp"
#include "reid/core/frame.hpp"
#include "reid/core/keypoint_set.hpp"
#include "reid/distances/distance.hpp"
#include "reid/matching/ratio_test_gallery.hpp"

namespace reid {

/// Detected keypoints matched with the ratio test: the detector (and descriptor) policy, the
/// distance of the rows (binary rows default to Hamming, real ones to Euclidean) and the matcher's
/// setting. Thread safety: const members are safe to call concurrently (each call with its own
/// Extraction); changing the policies or the setting needs exclusive access.
template <class Detector, class Distance = default_distance_t<Detector>>
struct KeypointPipeline {
  using value_type = typename Detector::value_type;
  using signature_type = KeypointSet<value_type>;
  using gallery_type = RatioTestGallery<value_type, Distance>;
  static_assert(std::is_same_v<typename Distance::value_type, value_type>,
                "reid: the distance's value_type differs from the detector's rows; Hamming needs a binary "
                "(std::uint8_t) descriptor, Euclidean a float descriptor");

  /// What one frame gives (reused from frame to frame: the set keeps its capacity).
  struct Extraction {
    signature_type signature;
    Status status = Status::kOk;
  };

  Detector detector;
  Distance distance;
  typename gallery_type::Setting matching;  ///< ratio and pooling of the galleries made here

  /// Detects and describes the person's keypoints of `frame` into `ex`; returns ex.status.
  template <class JS>
  Status extract(const Frame<JS>& frame, Extraction& ex) const {
    ex.status = detector(frame, ex.signature);
    return ex.status;
  }
  /// The same, returning a new Extraction.
  template <class JS>
  [[nodiscard]] Extraction extract(const Frame<JS>& frame) const {
    Extraction ex;
    (void)extract(frame, ex);
    return ex;
  }
  /// An empty gallery with this pipeline's distance and matching setting.
  [[nodiscard]] gallery_type make_gallery() const { return gallery_type(matching, distance); }
};

}  // namespace reid
