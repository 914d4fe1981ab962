// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// PCM Sec. VIII's optional front-facing frame filter: "we kept only those [frames] where a face was
// detected in the proximity of the head joint position", which discards people seen from the back
// (whose skeletons Kinect-style trackers get wrong). OpenCV's Viola-Jones cascade
// (cv::CascadeClassifier, Debian's `opencv-data`: kFrontalFaceCascade) runs on a square window
// around the head joint's projection in the colour image. The window is sized from the head's depth
// and the intrinsics: a head is about Setting::head_size_m (0.25 m) tall, so it spans
// head_px = fx * head_size_m / z pixels at depth z; the window is Setting::window_heads head sizes
// wide (tracker error and the head joint sitting above the face), and only faces between
// min_face_heads and max_face_heads head sizes count (a face in the background poster is not this
// person's). A face found there: front-facing.
//
//   const reid::opencv::FaceFilter<reid::KinectV1> filter;      // loads the cascade (reid::Error if absent)
//   const reid::pcm::PoseVerdict v = filter(frame);             // pose checks first, then the face
//   reid::pcm::PcmPipeline<reid::KinectV1, Builder, Gallery, ..., reid::opencv::FaceFilter<reid::KinectV1>> p;
//
// Outcomes (FaceVerdict::status; never a crash, never a print):
//   kOk               a face of the expected size in the window: front-facing
//   kNotFrontFacing   none: seen from the back or the side (or the face is hidden)
//   kNoSkeleton       the frame has no skeleton (FaceFilter only)
//   kTooFewJoints     the joint set has no head, the head joint is missing (not finite, or the
//                     tracker's all-zero "no joint"), or its depth is not finite or not in front of
//                     the camera (a NaN depth)
//   kEmptyImage       no colour image
//   kImageSizeMismatch  the image's size is not the camera's (the projection would be wrong)
//   kPersonOutOfImage less than Setting::min_inside of the window lies inside the image (the part
//                     inside is searched otherwise)
//   kPersonTooFar     the head is too small for the cascade even after upscaling the window by
//                     Setting::max_upscale (the default cascade needs faces of 24 px)
// Grey images (kGray8) are accepted: the cascade works on grey anyway; colour is converted first.
// The cascade file is read once, at construction: a missing, unreadable or non-cascade file throws
// reid::Error naming the path (an I/O boundary).
//
// Thread safety: cv::CascadeClassifier::detectMultiScale is not const-safe (the classifier keeps
// per-image state), so each FaceDetector owns one classifier behind a mutex: const members are safe
// to call concurrently and serialise on it; copies share the classifier (and the mutex). For
// parallel filtering construct one FaceDetector (or FaceFilter) per thread.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <string>
#include <utility>
#include <vector>

#include "reid/core/camera.hpp"
#include "reid/core/error.hpp"
#include "reid/core/frame.hpp"
#include "reid/core/image_view.hpp"
#include "reid/core/joint_set.hpp"
#include "reid/core/skeleton.hpp"
#include "reid/opencv/convert.hpp"
#include "reid/pcm/frame_filter.hpp"

namespace reid::opencv {

/// Where Debian and Ubuntu's `opencv-data` installs OpenCV's frontal face cascade (the default of
/// FaceFilterSetting::cascade; no CMake setting involved).
inline constexpr const char* kFrontalFaceCascade =
    "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml";

/// Settings of FaceDetector and FaceFilter (see the top of this header). A flat value type.
struct FaceFilterSetting {
  std::string cascade = kFrontalFaceCascade;  ///< the cascade file (OpenCV XML)
  float head_size_m = 0.25f;                  ///< a head's height (m): sets the expected size in pixels
  float window_heads = 2.f;                   ///< search window side, in head sizes
  float min_face_heads = 0.3f;                ///< smallest face counted, in head sizes
  float max_face_heads = 1.2f;                ///< largest face counted, in head sizes
  float min_inside = 0.5f;                    ///< least fraction of the window inside the image
  float min_head_px = 48.f;                   ///< smaller heads get the window upscaled to this ...
  float max_upscale = 2.f;                    ///< ... by at most this factor
  double scale_factor = 1.1;                  ///< detectMultiScale's pyramid step
  int min_neighbours = 5;                     ///< detectMultiScale's grouping threshold (3, OpenCV's default,
                                              ///< took a profile seen in pcl-five-people for a face; 5 keeps every
                                              ///< frontal frame of uva-cv2-person-turn)
};

/// What the face check found. A plain value type: copy it freely between threads.
struct FaceVerdict {
  Status status = Status::kOk;  ///< see the top of this header
  cv::Rect window;              ///< the searched window in image pixels (clipped to the image); empty if none
  cv::Rect face;                ///< the largest face counted, in image pixels; empty when none
  int faces = 0;                ///< faces of the expected size found in the window
  float head_px = 0.f;          ///< the head's expected size in pixels (0 when unknown)
  /// True when a face was found: the person faces the camera.
  [[nodiscard]] bool front_facing() const noexcept { return status == Status::kOk; }
};

/// The face check on one colour image around a given head position (no skeleton needed: a caller
/// that places the head otherwise, e.g. from a person mask, uses this directly).
/// Thread safety: see the top of this header (const members serialise on the owned classifier).
class FaceDetector {
 public:
  using Setting = FaceFilterSetting;

  /// Loads the cascade of `setting.cascade`. Throws reid::Error naming the path when the file is
  /// missing, unreadable or not an OpenCV cascade.
  explicit FaceDetector(Setting setting = {}) : setting_(std::move(setting)), shared_(std::make_shared<Shared>()) {
    const std::string& path = setting_.cascade;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
      throw Error(path, 0, "no face cascade file here (install opencv-data, or set FaceFilterSetting::cascade)");
    if (!std::ifstream(path, std::ios::binary).good()) throw Error(path, 0, "the face cascade file cannot be read");
    bool loaded = false;
    try {
      loaded = shared_->cascade.load(path);
    } catch (const cv::Exception& e) {
      throw Error(path, 0, std::string("not an OpenCV cascade classifier: ") + e.what());
    }
    if (!loaded || shared_->cascade.empty()) throw Error(path, 0, "not an OpenCV cascade classifier");
    shared_->original = shared_->cascade.getOriginalWindowSize();
    if (shared_->original.width <= 0 || shared_->original.height <= 0) shared_->original = cv::Size(24, 24);
  }

  [[nodiscard]] const Setting& setting() const noexcept { return setting_; }

  /// Looks for a face around `head` (the head's centre in the depth camera's frame, metres) in
  /// `image`, the colour image of `camera`. See the top of this header for the outcomes.
  [[nodiscard]] FaceVerdict check(const ImageView& image, const PinholeCamera& camera,
                                  const Eigen::Vector3f& head) const {
    FaceVerdict v;
    const auto fail = [&v](Status s) {
      v.status = s;
      return v;
    };
    if (image.empty()) return fail(Status::kEmptyImage);
    if (image.width != camera.width || image.height != camera.height) return fail(Status::kImageSizeMismatch);
    const auto uv = camera.project(head);  // empty when not finite or not in front of the camera
    const float z = camera.depth_in_rgb(head);
    if (!uv || !std::isfinite(z) || !(z > 0.f) || head.isZero(0.f)) return fail(Status::kTooFewJoints);
    v.head_px = camera.fx * setting_.head_size_m / z;
    if (!std::isfinite(v.head_px) || !(v.head_px > 0.f)) return fail(Status::kTooFewJoints);
    // The window, clipped to the image (done in double: a head almost at the lens is huge).
    const double side = static_cast<double>(setting_.window_heads) * static_cast<double>(v.head_px);
    const double x0 = static_cast<double>(uv->x()) - 0.5 * side, y0 = static_cast<double>(uv->y()) - 0.5 * side;
    const double cx0 = std::max(0.0, x0), cy0 = std::max(0.0, y0);
    const double cx1 = std::min(static_cast<double>(image.width), x0 + side);
    const double cy1 = std::min(static_cast<double>(image.height), y0 + side);
    if (!(cx1 > cx0) || !(cy1 > cy0) ||
        (cx1 - cx0) * (cy1 - cy0) < static_cast<double>(setting_.min_inside) * side * side)
      return fail(Status::kPersonOutOfImage);
    v.window = cv::Rect(cv::Point(static_cast<int>(cx0), static_cast<int>(cy0)),
                        cv::Point(static_cast<int>(std::ceil(cx1)), static_cast<int>(std::ceil(cy1))));
    v.window &= cv::Rect(0, 0, image.width, image.height);
    if (v.window.empty()) return fail(Status::kPersonOutOfImage);
    // Upscale small heads so that the smallest face counted reaches the cascade's window.
    const float min_face_px = std::max(setting_.min_face_heads * v.head_px, 1.f);  // a pixel at least
    const float need = static_cast<float>(std::max(shared_->original.width, shared_->original.height));
    float scale = std::max(1.f, setting_.min_head_px / v.head_px);
    scale = std::min(scale, std::max(1.f, setting_.max_upscale));
    if (min_face_px * scale < need) scale = std::max(scale, need / min_face_px);
    if (scale > std::max(1.f, setting_.max_upscale) * (1.f + 1e-6f)) return fail(Status::kPersonTooFar);

    const cv::Mat whole = mat_of(image);
    cv::Mat grey_buf;
    const cv::Mat grey = cv_gray(whole(v.window), image.format, grey_buf);
    cv::Mat roi;
    if (scale > 1.f)
      cv::resize(grey, roi, cv::Size(), static_cast<double>(scale), static_cast<double>(scale), cv::INTER_LINEAR);
    else
      roi = grey;
    const auto lo = static_cast<int>(std::floor(min_face_px * scale));
    const auto hi = static_cast<int>(std::ceil(setting_.max_face_heads * v.head_px * scale));
    std::vector<cv::Rect> found;
    {
      const std::lock_guard<std::mutex> lock(shared_->mutex);
      shared_->cascade.detectMultiScale(roi, found, setting_.scale_factor, std::max(0, setting_.min_neighbours), 0,
                                        cv::Size(lo, lo), cv::Size(std::max(hi, lo), std::max(hi, lo)));
    }
    for (const cv::Rect& r : found) {
      if (static_cast<float>(r.width) < min_face_px * scale) continue;
      ++v.faces;
      const cv::Rect in_image(v.window.x + static_cast<int>(static_cast<float>(r.x) / scale),
                              v.window.y + static_cast<int>(static_cast<float>(r.y) / scale),
                              static_cast<int>(static_cast<float>(r.width) / scale),
                              static_cast<int>(static_cast<float>(r.height) / scale));
      if (in_image.area() > v.face.area()) v.face = in_image;
    }
    v.status = v.faces > 0 ? Status::kOk : Status::kNotFrontFacing;
    return v;
  }

 private:
  struct Shared {
    std::mutex mutex;
    cv::CascadeClassifier cascade;
    cv::Size original;
  };
  Setting setting_;
  std::shared_ptr<Shared> shared_;
};

/// The front-facing frame filter of PCM Sec. VIII as a PcmPipeline Filter policy
/// (`PoseVerdict operator()(const Frame<JS>&) const`, as pcm::PoseFilter): the `pose` policy first
/// (cheap; the paper also drops frames with untracked joints: pose.setting.require_tracked), then the
/// face check around the head joint (JS's joint at the common Head index). A refusal by the face
/// check is PoseVerdict{status, PoseCheck::kFrontFacing, faces found}; face() gives the details.
/// Thread safety: as FaceDetector (const calls serialise on the classifier; one filter per thread
/// for parallel filtering).
template <class JS, class Pose = pcm::PoseFilter<JS>>
struct FaceFilter {
  using joint_set = JS;
  using Setting = FaceFilterSetting;
  /// The head joint of JS, or -1 when JS has none (every frame is then kTooFewJoints).
  static constexpr int kHead = joint_from_common<JS>(3);

  Pose pose;              ///< the checks run first
  FaceDetector detector;  ///< the face check (owns the cascade)

  /// Loads the cascade (reid::Error naming the path when it cannot), with pose policy `p`.
  explicit FaceFilter(Setting setting = {}, Pose p = Pose{}) : pose(std::move(p)), detector(std::move(setting)) {}

  /// The verdict on frame f: the pose policy's refusal, or the face check's (see the top of this header).
  [[nodiscard]] pcm::PoseVerdict operator()(const Frame<JS>& f) const {
    const pcm::PoseVerdict pv = pose(f);
    if (!pv.ok()) return pv;
    const FaceVerdict fv = face(f);
    if (fv.front_facing()) return pv;
    return pcm::PoseVerdict{fv.status, pcm::PoseCheck::kFrontFacing, static_cast<float>(fv.faces)};
  }

  /// The face check alone on frame f (no pose checks): kNoSkeleton without a skeleton, kTooFewJoints
  /// without a usable head joint, else FaceDetector::check at the head joint.
  [[nodiscard]] FaceVerdict face(const Frame<JS>& f) const {
    FaceVerdict v;
    if (!f.has_skeleton()) {
      v.status = Status::kNoSkeleton;
      return v;
    }
    if constexpr (kHead < 0) {
      v.status = Status::kTooFewJoints;
      return v;
    } else {
      const Eigen::Vector3f& head = f.skeleton->position[static_cast<std::size_t>(kHead)];
      if (!head.allFinite() || head.isZero(0.f)) {
        v.status = Status::kTooFewJoints;
        return v;
      }
      return detector.check(f.colour, f.camera, head);
    }
  }
};

}  // namespace reid::opencv
