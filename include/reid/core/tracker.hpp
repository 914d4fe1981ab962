// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Getting a tracker's skeleton in: reid::Skeleton wants metres in the camera frame with x right,
// y down and z forward; skeletal trackers give millimetres or metres with y up. from_tracker()
// builds a Skeleton from a tracker's own arrays with the unit, the axes and the confidences as
// arguments, and convert_joints() maps a skeleton from one joint set to another.
//
//   // Kinect for Windows SDK 2.0: Joint joints[JointType_Count]; body->GetJoints(JointType_Count, joints);
//   const auto s = reid::from_tracker<reid::KinectV2>(
//       {&joints[0].Position.X, JointType_Count, sizeof(Joint)}, reid::TrackerFrame::kinect_sdk(),
//       reid::TrackerStates<TrackingState>{&joints[0].TrackingState, JointType_Count, sizeof(Joint)});
//
//   // NiTE2: copy the 15 joints, indexed by nite::JointType, into xyz[45] and confidence[15].
//   const auto s = reid::from_tracker<reid::Nite2>({xyz, 15}, reid::TrackerFrame::openni(),
//                                                  reid::TrackerConfidences{confidence, 15});

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "reid/core/assert.hpp"
#include "reid/core/joint_set.hpp"
#include "reid/core/skeleton.hpp"

namespace reid {

/// Length unit of a tracker's joint positions.
enum class LengthUnit : std::uint8_t {
  kMetres,       ///< Kinect SDK v1 and v2, reid
  kMillimetres,  ///< OpenNI 1 / NITE 1, OpenNI 2 / NiTE2
};

/// How a tracker reports its joints, relative to reid's camera frame (metres, x right, y down,
/// z forward, so that PinholeCamera::project puts a joint where the tracker's image shows it:
/// u = fx x / z + cx, v = fy y / z + cy). Each flag negates one axis after the unit conversion.
/// A plain value type: safe to share between threads.
struct TrackerFrame {
  LengthUnit unit = LengthUnit::kMetres;
  bool negate_x = false;  ///< the tracker's x grows towards the image's left
  bool negate_y = false;  ///< the tracker's y grows up (Kinect SDK, OpenNI, NiTE: all of them)
  bool negate_z = false;  ///< the tracker's z grows towards the camera
  /// Confidence at or above which a joint is JointState::kTracked (NiTE reports 1 for tracked,
  /// 0.5 for uncertain, 0 for lost).
  float tracked_confidence = 0.75f;
  /// Confidence at or above which a joint below tracked_confidence is kInferred; lower is kNotTracked.
  float inferred_confidence = 0.25f;
  /// When true, joints that end up kNotTracked get NaN positions (trackers report (0, 0, 0) or
  /// stale values for joints they lost, which would otherwise look like joints at the camera centre).
  bool drop_not_tracked = true;

  /// Kinect for Windows SDK v1 and v2 camera space: metres, y up, x and z as reid's (x grows to
  /// the sensor's left, which is the right of the SDK's mirrored images). TrackingState values
  /// (0 not tracked, 1 inferred, 2 tracked) are JointState's.
  [[nodiscard]] static constexpr TrackerFrame kinect_sdk() noexcept {
    TrackerFrame f;
    f.negate_y = true;
    return f;
  }
  /// OpenNI 1 / NITE 1 and OpenNI 2 / NiTE2 real-world coordinates: millimetres, y up, x to the
  /// right of the images OpenNI delivers (they are mirrored by default, like the SDK's), z forward.
  [[nodiscard]] static constexpr TrackerFrame openni() noexcept {
    TrackerFrame f;
    f.unit = LengthUnit::kMillimetres;
    f.negate_y = true;
    return f;
  }
  /// Positions already in reid's frame (metres, x right, y down, z forward).
  [[nodiscard]] static constexpr TrackerFrame camera() noexcept { return TrackerFrame{}; }
};

/// A read-only view of per-joint values in the tracker's own memory: `count` values, the first
/// at `first`, each `stride_bytes` after the previous one (sizeof(T) for a plain array, the size
/// of the tracker's joint struct for an array of structs). The memory must outlive the call.
/// A view: concurrent reads are safe while nobody writes the tracker's memory.
template <class T>
struct TrackerValues {
  static_assert(std::is_trivially_copyable_v<T>, "reid: tracker values must be plain numbers or enums");
  const T* first = nullptr;
  std::size_t count = 0;
  std::size_t stride_bytes = sizeof(T);

  /// Value of joint j (j < count).
  [[nodiscard]] T operator[](std::size_t j) const noexcept {
    T v;
    std::memcpy(&v, reinterpret_cast<const unsigned char*>(first) + j * stride_bytes, sizeof(T));
    return v;
  }
};

/// Per-joint confidences in [0, 1] (NiTE's positionConfidence, OpenNI's fConfidence).
using TrackerConfidences = TrackerValues<float>;
/// Per-joint tracking states in the Kinect SDK's numbering (0 not tracked, 1 inferred, 2 tracked),
/// of any integer or enum type S (TrackingState, NUI_SKELETON_POSITION_TRACKING_STATE, int).
template <class S>
using TrackerStates = TrackerValues<S>;

/// Per-joint positions: joint j's x, y and z are three consecutive floats starting at
/// first + j * stride_bytes (3 * sizeof(float) for a plain float[3 * count] array).
/// A view: concurrent reads are safe while nobody writes the tracker's memory.
struct TrackerPositions {
  const float* first = nullptr;
  std::size_t count = 0;
  std::size_t stride_bytes = 3 * sizeof(float);

  /// Position of joint j (j < count), as the tracker gives it.
  [[nodiscard]] Eigen::Vector3f operator[](std::size_t j) const noexcept {
    float v[3];
    std::memcpy(v, reinterpret_cast<const unsigned char*>(first) + j * stride_bytes, sizeof v);
    return {v[0], v[1], v[2]};
  }
};

namespace detail {
/// The tracker position p converted into reid's frame.
[[nodiscard]] inline Eigen::Vector3f to_reid_frame(const Eigen::Vector3f& p, const TrackerFrame& f) noexcept {
  const float k = f.unit == LengthUnit::kMillimetres ? 0.001f : 1.f;
  return {(f.negate_x ? -k : k) * p.x(), (f.negate_y ? -k : k) * p.y(), (f.negate_z ? -k : k) * p.z()};
}

/// The state of a joint of confidence c.
[[nodiscard]] inline JointState state_of_confidence(float c, const TrackerFrame& f) noexcept {
  if (c >= f.tracked_confidence) return JointState::kTracked;
  if (c >= f.inferred_confidence) return JointState::kInferred;
  return JointState::kNotTracked;  // also NaN
}

/// The state of a joint of SDK tracking state s (anything but 1 or 2 is not tracked).
template <class S>
[[nodiscard]] JointState state_of_sdk(S s) noexcept {
  static_assert(std::is_integral_v<S> || std::is_enum_v<S>,
                "reid: tracker states must be an integer or enum type (0 not tracked, 1 inferred, 2 tracked); "
                "pass float confidences as TrackerConfidences");
  const long long v = static_cast<long long>(s);
  return v == 2 ? JointState::kTracked : (v == 1 ? JointState::kInferred : JointState::kNotTracked);
}

template <class JS, class StateOf>
[[nodiscard]] Skeleton<JS> from_tracker_impl(const TrackerPositions& xyz, const TrackerFrame& f, std::size_t n_states,
                                             StateOf state_of) {
  static_assert(is_joint_set_v<JS>, "reid: from_tracker needs a joint set type such as reid::Nite2");
  REID_CHECK(xyz.first != nullptr && xyz.count == static_cast<std::size_t>(JS::kCount),
             "reid: from_tracker needs one position per joint of the joint set, in its order");
  REID_CHECK(n_states == static_cast<std::size_t>(JS::kCount),
             "reid: from_tracker needs one confidence or state per joint of the joint set, in its order");
  Skeleton<JS> s;
  // Bounded by both counts, so a handler that returns from a failed check cannot cause an overflow.
  std::size_t n = xyz.first ? xyz.count : 0;
  n = n < n_states ? n : n_states;
  n = n < static_cast<std::size_t>(JS::kCount) ? n : static_cast<std::size_t>(JS::kCount);
  for (std::size_t j = 0; j < n; ++j) {
    const Eigen::Vector3f p = to_reid_frame(xyz[j], f);
    JointState st = state_of(j);
    if (!p.allFinite()) st = JointState::kNotTracked;
    s.state[j] = st;
    if (st != JointState::kNotTracked || !f.drop_not_tracked) s.position[j] = p;
  }
  return s;
}
}  // namespace detail

/// A Skeleton<JS> from a tracker's positions (in JS's joint order, one per joint) in frame `f`,
/// every joint with a finite position JointState::kTracked (for trackers without per-joint state).
/// Non-finite positions become NaN and kNotTracked. Wrong counts or a null pointer are programmer
/// errors (REID_CHECK): the joint set must be the tracker's own.
template <class JS>
[[nodiscard]] Skeleton<JS> from_tracker(const TrackerPositions& xyz, const TrackerFrame& f) {
  return detail::from_tracker_impl<JS>(xyz, f, xyz.count, [](std::size_t) { return JointState::kTracked; });
}

/// The same, with per-joint confidences mapped to states by f.tracked_confidence and
/// f.inferred_confidence (NiTE, OpenNI). A null confidence pointer is a programmer error.
template <class JS>
[[nodiscard]] Skeleton<JS> from_tracker(const TrackerPositions& xyz, const TrackerFrame& f,
                                        const TrackerConfidences& confidence) {
  const std::size_t n = confidence.first ? confidence.count : 0;
  return detail::from_tracker_impl<JS>(xyz, f, n,
                                       [&](std::size_t j) { return detail::state_of_confidence(confidence[j], f); });
}

/// The same, with per-joint states in the Kinect SDK's numbering (0 not tracked, 1 inferred,
/// 2 tracked; any other value is not tracked), of integer or enum type S.
template <class JS, class S, std::enable_if_t<!std::is_same_v<S, float>, int> = 0>
[[nodiscard]] Skeleton<JS> from_tracker(const TrackerPositions& xyz, const TrackerFrame& f,
                                        const TrackerStates<S>& states) {
  const std::size_t n = states.first ? states.count : 0;
  return detail::from_tracker_impl<JS>(xyz, f, n, [&](std::size_t j) { return detail::state_of_sdk(states[j]); });
}

/// Skeleton s of joint set From in joint set To: every joint of To that has a counterpart in From
/// (the same common index, see map_joint) takes its position, pixel and state; the others are
/// missing (NaN, kNotTracked). Positions are copied, not adjusted: a NiTE neck becomes the
/// Kinect v1 ShoulderCenter as it is.
template <class To, class From>
[[nodiscard]] Skeleton<To> convert_joints(const Skeleton<From>& s) {
  Skeleton<To> out;
  for (int j = 0; j < To::kCount; ++j) {
    const int i = map_joint<To, From>(j);
    if (i < 0) continue;
    const auto ju = static_cast<std::size_t>(j), iu = static_cast<std::size_t>(i);
    out.position[ju] = s.position[iu];
    out.pixel[ju] = s.pixel[iu];
    out.state[ju] = s.state[iu];
  }
  return out;
}

}  // namespace reid
