// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <stdexcept>
#include <string>

namespace reid {

/// Error raised at I/O boundaries only (dataset readers, file writers, command lines).
/// The message always names the file, the line (0 when not line-based) and what was wrong.
/// Thread safety: immutable once thrown; safe to read from any thread.
class Error : public std::runtime_error {
 public:
  Error(std::string file, std::size_t line, const std::string& what)
      : std::runtime_error(format(file, line, what)), file_(std::move(file)), line_(line) {}

  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  [[nodiscard]] std::size_t line() const noexcept { return line_; }

 private:
  static std::string format(const std::string& file, std::size_t line, const std::string& what) {
    std::string s = "reid: " + file;
    if (line > 0) s += ":" + std::to_string(line);
    return s + ": " + what;
  }
  std::string file_;
  std::size_t line_;
};

/// Why a stage produced no result. Expected outcomes of real data, never exceptions.
enum class Status {
  kOk = 0,
  kEmptyImage,           ///< the image has no pixels
  kWrongImageFormat,     ///< e.g. colour needed, grey given
  kNoUsableJoints,       ///< no joint passed the joint policy and the keypoint checks
  kTooFewJoints,         ///< fewer usable joints than the setting asks for
  kPersonOutOfImage,     ///< the person is partly out of the image (frame flagged, SPS Sec. II-A)
  kPersonTooFar,         ///< the person is farther than the setting's limit (3.5 m in the paper)
  kLengthMismatch,       ///< descriptor or signature lengths differ
  kUnknownIdentity,      ///< the gallery has no such identity
  kEmptyGallery,         ///< nothing to match against
  kEmptyCloud,           ///< a point cloud with no finite point
  kNotConverged,         ///< an iterative solver did not converge
  kNonFiniteDescriptor,  ///< a descriptor row holds NaN or infinite values
  kImageSizeMismatch,    ///< the image's size differs from the camera's (wrong camera or resized image)
  kImplausibleScale,     ///< skeleton positions are not in metres (millimetres?) or have the wrong axes
  kNoSkeleton,           ///< the stage needs a skeleton and the frame has none
  kNoDepth,              ///< the stage needs depth and the frame has none
  kNoGroundPlane,        ///< no usable ground plane (not given, not finite, or too few foot points to fit one)
  kTooFewPeople,         ///< a learned stage got too few labelled training people (or no pair of one person)
  kSingularCovariance,   ///< a learned stage's covariance cannot be inverted (too few samples per dimension)
  kNotTrained,           ///< a learned stage was used before it was fitted
  kCloudInconsistent,    ///< a cloud's colour/normal/label channel is neither empty nor one entry per point
  kTooFewPoints,         ///< a cloud (or a body part of one) has fewer points than the stage needs
  kImplausiblePose,      ///< the skeleton's pose is physically implausible (PCM Sec. VIII frame filter)
  kBadKeypoint,          ///< a keypoint's position, radius or angle is not finite, or its radius not positive
  kNoModel,              ///< the gallery entry has no model (nothing enrolled for it yet)
  kNoKeypoints,          ///< a keypoint detector found no keypoint (empty person mask, featureless region)
  kNotFrontFacing,       ///< no frontal face near the head joint (PCM Sec. VIII's optional face filter)
};

/// A short English description of a status, for messages.
[[nodiscard]] inline const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kEmptyImage:
      return "empty image";
    case Status::kWrongImageFormat:
      return "wrong image format";
    case Status::kNoUsableJoints:
      return "no usable joints";
    case Status::kTooFewJoints:
      return "too few usable joints";
    case Status::kPersonOutOfImage:
      return "person partly out of the image";
    case Status::kPersonTooFar:
      return "person too far from the sensor";
    case Status::kLengthMismatch:
      return "descriptor or signature lengths differ";
    case Status::kUnknownIdentity:
      return "unknown identity";
    case Status::kEmptyGallery:
      return "empty gallery";
    case Status::kEmptyCloud:
      return "empty point cloud";
    case Status::kNotConverged:
      return "did not converge";
    case Status::kNonFiniteDescriptor:
      return "descriptor row has NaN or infinite values";
    case Status::kImageSizeMismatch:
      return "image size differs from the camera's";
    case Status::kImplausibleScale:
      return "implausible skeleton scale (millimetres instead of metres, or y up?)";
    case Status::kNoSkeleton:
      return "the frame has no skeleton";
    case Status::kNoDepth:
      return "the frame has no depth";
    case Status::kNoGroundPlane:
      return "no usable ground plane";
    case Status::kTooFewPeople:
      return "too few labelled training people";
    case Status::kSingularCovariance:
      return "singular covariance (too few training samples for the dimensions)";
    case Status::kNotTrained:
      return "the learned stage has not been fitted";
    case Status::kCloudInconsistent:
      return "a cloud channel (colours, normals, labels) does not have one entry per point";
    case Status::kTooFewPoints:
      return "too few points in the cloud or body part";
    case Status::kImplausiblePose:
      return "implausible pose (torso against legs, legs against each other, or joints out of range)";
    case Status::kBadKeypoint:
      return "keypoint position, radius or angle not finite, or radius not positive";
    case Status::kNoModel:
      return "no model enrolled for this identity";
    case Status::kNoKeypoints:
      return "no keypoint detected (empty person mask or featureless region)";
    case Status::kNotFrontFacing:
      return "no frontal face near the head joint";
  }
  return "unknown status";
}

}  // namespace reid
