// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "reid/core/assert.hpp"
#include "reid/core/joint_mask.hpp"

namespace reid {

/// Most joints a joint set may have (joint masks are 32-bit).
inline constexpr int kMaxJoints = 32;

/// Why a joint yields no keypoint.
enum class KeypointIssue : std::uint8_t {
  kNone = 0,
  kMissing,       ///< position NaN / infinite / absent, or never filled by the keypoint source
  kBehindCamera,  ///< z <= 0 in the colour frame
  kOutsideImage,  ///< projected outside the image (or closer to the border than allowed)
  kBadRadius,     ///< Eq. 1 gave a non-finite or non-positive radius
};

/// A keypoint at a skeleton joint: where a descriptor is evaluated (2D descriptors at (x, y) with
/// `radius`, 3D descriptors at `point` with their own metric radius).
/// `radius` is r of SPS Eq. 1 (pixels): the half-width of the neighbourhood the descriptor
/// should describe. Each descriptor policy maps it to its own scale parameter.
/// A plain value type: safe to copy and share between threads.
struct Keypoint {
  int joint = -1;                              ///< joint index in the joint set
  float x = 0.f, y = 0.f;                      ///< pixel position in the colour image
  float radius = 0.f;                          ///< neighbourhood radius in pixels (Eq. 1)
  float angle = 0.f;                           ///< orientation in degrees, counter-clockwise (0 = upright person)
  bool tracked = false;                        ///< the tracker's state for this joint (I of SPS Eq. 2)
  KeypointIssue issue = KeypointIssue::kNone;  ///< kNone when the keypoint is usable
  /// The joint in 3D, in the depth camera frame (metres; the frame of the person's cloud), where
  /// 3D descriptors are evaluated. NaN when the source has no 3D position (joints placed from a
  /// crop's image, skeletons with pixel positions only).
  Eigen::Vector3f point = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());

  [[nodiscard]] bool usable() const noexcept { return issue == KeypointIssue::kNone; }
};

/// Frame-level flags of the keypoint source (SPS Sec. II-A and footnote 7).
struct FrameFlags {
  bool partly_outside = false;  ///< some joint projects outside the image
  bool too_far = false;         ///< the person is farther than the source's limit
  float distance = 0.f;         ///< distance used for the too-far test (metres; 0 when unknown)
};

/// One keypoint per joint, indexed by joint, in a fixed array: no allocation, and no index of
/// a joint set (at most kMaxJoints joints) can fall outside it. Entry j starts as joint j with
/// issue kMissing, so a keypoint source that fills fewer joints than its joint set has leaves
/// the rest unusable instead of out of bounds. `size()` is the number of joints the source
/// declared with `resize` (iteration covers those); indexing is valid for any j < kMaxJoints.
class JointKeypoints {
 public:
  JointKeypoints() noexcept {
    for (int j = 0; j < kMaxJoints; ++j) {
      items_[static_cast<std::size_t>(j)].joint = j;
      items_[static_cast<std::size_t>(j)].issue = KeypointIssue::kMissing;
    }
  }
  /// Declares the joint count (at most kMaxJoints; larger counts are a programmer error).
  void resize(std::size_t n) {
    REID_CHECK(n <= static_cast<std::size_t>(kMaxJoints), "a joint set has at most 32 joints");
    size_ = n;
  }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  /// Keypoint of joint j; j must be below kMaxJoints (checked, always in bounds).
  [[nodiscard]] Keypoint& operator[](std::size_t j) {
    REID_CHECK(j < static_cast<std::size_t>(kMaxJoints), "joint index out of range");
    return items_[j];
  }
  [[nodiscard]] const Keypoint& operator[](std::size_t j) const {
    REID_CHECK(j < static_cast<std::size_t>(kMaxJoints), "joint index out of range");
    return items_[j];
  }
  [[nodiscard]] Keypoint* begin() noexcept { return items_.data(); }
  [[nodiscard]] Keypoint* end() noexcept { return items_.data() + size_; }
  [[nodiscard]] const Keypoint* begin() const noexcept { return items_.data(); }
  [[nodiscard]] const Keypoint* end() const noexcept { return items_.data() + size_; }
  [[nodiscard]] const Keypoint* data() const noexcept { return items_.data(); }
  /// The declared keypoints as a vector (allocates; for tests and batch reference code).
  [[nodiscard]] std::vector<Keypoint> to_vector() const { return {begin(), end()}; }

 private:
  std::array<Keypoint, kMaxJoints> items_{};
  std::size_t size_ = 0;
};

/// All keypoints of one person in one frame, one per joint (indexed by joint).
/// Keypoint source contract: fill `points[j]` for j < JS::kCount (and `points.resize(JS::kCount)`);
/// joints it does not fill stay kMissing.
struct Keypoints {
  JointKeypoints points;
  FrameFlags flags;

  [[nodiscard]] JointMask usable_mask() const noexcept {
    JointMask m;
    for (int j = 0; j < kMaxJoints; ++j)
      if (points.data()[j].usable()) m.set(j);
    return m;
  }
};

}  // namespace reid
