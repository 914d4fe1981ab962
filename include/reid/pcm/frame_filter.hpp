// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// PCM Sec. VIII frame filters: a frame is used for PCM only when the joints the warp needs are
// there and the pose is one a human body can take. OpenNI/NiTE in particular "sometimes estimates
// implausible poses, e.g. with legs turned backwards when the torso is turned forwards or with legs
// crossing and compenetrating"; the paper detects them "by comparing the orientation of the torso
// with those of the legs and by comparing the relative orientation of the two legs against the
// physically possible range". The checks below do that from joint positions, each with the range
// it allows and why (PoseFilter<JS>::Setting). The front-facing check with a face detector near the
// head (Sec. VIII-A) needs OpenCV: reid/opencv/face_filter.hpp (FaceFilter, which runs this filter first).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

#include "reid/core/error.hpp"
#include "reid/core/frame.hpp"
#include "reid/core/skeleton.hpp"
#include "reid/pcm/body_parts.hpp"
#include "reid/pcm/segmentation.hpp"
#include "reid/pcm/standard_pose.hpp"

namespace reid::pcm {

/// Which check rejected a frame (PoseVerdict::failed).
enum class PoseCheck {
  kNone,              ///< every check passed
  kMissingJoint,      ///< a needed joint is missing (or not tracked under require_tracked)
  kTorsoFrame,        ///< no torso frame (trunk too short, or left-right direction lost)
  kTorsoTwist,        ///< shoulder line against hip line: twisted beyond the spine's range
  kHipRange,          ///< a thigh bent forward or backward beyond the hip's range
  kKneeBackwards,     ///< a knee bent the wrong way (leg turned backwards against the torso)
  kKneeRange,         ///< a knee bent beyond its flexion range
  kFootBackwards,     ///< a foot pointing backwards against the torso
  kLegsCompenetrate,  ///< the two legs' bones pass through each other
  kLegsCrossed,       ///< the legs swapped sides by more than a step can
  kElbowRange,        ///< an elbow bent beyond its flexion range
  kFrontFacing,       ///< the optional face check (reid/opencv/face_filter.hpp); the status says why
};

/// The verdict of PoseFilter: status (kOk, kNoSkeleton, kTooFewJoints, kImplausiblePose), the check
/// that failed and the measured value that failed it (degrees or metres). A plain value type: copy
/// it freely between threads.
struct PoseVerdict {
  Status status = Status::kOk;
  PoseCheck failed = PoseCheck::kNone;
  float value = 0.f;
  [[nodiscard]] bool ok() const noexcept { return status == Status::kOk; }
};

namespace detail {
[[nodiscard]] inline float angle_deg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) noexcept {
  const float c = a.normalized().dot(b.normalized());
  return std::acos(std::clamp(c, -1.f, 1.f)) * (180.f / 3.14159265358979f);
}
/// Smallest distance between segments [p0, p1] and [q0, q1] (clamped closest points).
[[nodiscard]] inline float segment_segment_distance(const Eigen::Vector3f& p0, const Eigen::Vector3f& p1,
                                                    const Eigen::Vector3f& q0, const Eigen::Vector3f& q1) noexcept {
  const Eigen::Vector3f d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const float a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  float s = 0.f, t = 0.f;
  if (a <= 1e-12f && e <= 1e-12f) return r.norm();
  if (a <= 1e-12f) {
    t = std::clamp(f / e, 0.f, 1.f);
  } else {
    const float c = d1.dot(r);
    if (e <= 1e-12f) {
      s = std::clamp(-c / a, 0.f, 1.f);
    } else {
      const float b = d1.dot(d2), den = a * e - b * b;
      s = den > 1e-12f ? std::clamp((b * f - c * e) / den, 0.f, 1.f) : 0.f;
      t = (b * s + f) / e;
      if (t < 0.f) {
        t = 0.f;
        s = std::clamp(-c / a, 0.f, 1.f);
      } else if (t > 1.f) {
        t = 1.f;
        s = std::clamp((b - c) / a, 0.f, 1.f);
      }
    }
  }
  return (p0 + s * d1 - (q0 + t * d2)).norm();
}
}  // namespace detail

/// The Sec. VIII frame filter, from joint positions (torso frame as in standard_pose.hpp: x left,
/// y up, z forward). Needed joints: both hips and shoulders (the torso frame), and every pivot and
/// link end of the legs and arms the joint set has (the parts PCM warps). Checks with their ranges:
///  - torso twist: the angle about the trunk axis between the shoulder line and the hip line.
///    The spine's axial rotation is about 45 degrees in total (thoracic ~35, lumbar ~10); 60 allows
///    tracker noise. NiTE's "legs turned backwards" flips the hips against the shoulders: ~180.
///  - hip: the thigh's angle in the sagittal plane, forward of straight down (flexion) at most 135
///    (hip flexion ~120 plus pelvic tilt) and behind it (extension) at most 45 (~20-30 plus tilt).
///  - knee backwards: the shin bent forward off the thigh's line (the knee bends only backwards;
///    hyperextension is 5-10 degrees): at most 25 degrees, measured in the torso's sagittal plane. The
///    margin also covers joint sets whose shin ends at a foot joint in front of the ankle (NiTE).
///  - knee flexion at most 160 degrees off straight (the knee flexes ~150).
///  - foot: ankle -> foot on the floor plane at most 120 degrees from the torso's forward direction
///    (feet turn out ~45 degrees, plus the torso twist).
///  - legs compenetrate: the two thighs, the two shins and each thigh with the other shin are at
///    least 4 cm apart (bone to bone; two touching legs keep about a leg's thickness, 8-15 cm).
///  - legs crossed: the left knee and ankle are no more than 15 cm to the right of the right ones
///    (torso x), a cross-over step stays within that.
///  - elbow flexion at most 165 degrees off straight (flexion ~150 plus noise). The elbow's bending
///    direction is not checked: without the upper arm's twist every direction is reachable.
/// Thread safety: stateless apart from its setting; the const call operator is safe concurrently.
template <class JS>
struct PoseFilter {
  using joint_set = JS;
  using topology = BodyTopology<JS>;

  /// The allowed ranges (degrees, metres), see the class comment for why.
  struct Setting {
    bool require_tracked = false;  ///< needed joints must be JointState::kTracked (Sec. VIII-A, Kinect SDK)
    float max_torso_twist_deg = 60.f;
    float max_hip_flexion_deg = 135.f;
    float max_hip_extension_deg = 45.f;
    float max_knee_backwards_deg = 25.f;
    float max_knee_flexion_deg = 160.f;
    float max_foot_turn_deg = 120.f;
    float min_leg_gap_m = 0.04f;
    float max_leg_cross_m = 0.15f;
    float max_elbow_flexion_deg = 165.f;
  };
  Setting setting;

  /// The verdict on skeleton s.
  [[nodiscard]] PoseVerdict operator()(const Skeleton<JS>& s) const noexcept {
    PoseVerdict v;
    const auto fail = [&v](Status st, PoseCheck c, float value) {
      v.status = st;
      v.failed = c;
      v.value = value;
      return v;
    };
    const auto need = [&](int j) {
      return detail::joint_ok(s, j) &&
             (!setting.require_tracked || s.state[static_cast<std::size_t>(j)] == JointState::kTracked);
    };
    for (const int j : {topology::kHipLeft, topology::kHipRight, topology::kShoulderLeft, topology::kShoulderRight})
      if (!need(j)) return fail(Status::kTooFewJoints, PoseCheck::kMissingJoint, static_cast<float>(j));
    for (int k = 2; k < kBodyParts; ++k) {  // arms and legs
      const auto part = static_cast<BodyPart>(k);
      if (!topology::has(part)) continue;
      for (const int j : {topology::pivot(part), topology::end(part)})
        if (!need(j)) return fail(Status::kTooFewJoints, PoseCheck::kMissingJoint, static_cast<float>(j));
    }
    TorsoFrame tf;
    if (const Status st = torso_frame(s, tf); st != Status::kOk) return fail(st, PoseCheck::kTorsoFrame, 0.f);
    const Eigen::Matrix3f Rt = tf.axes.transpose();
    const auto p = [&](int j) -> Eigen::Vector3f { return Rt * (s.position[static_cast<std::size_t>(j)] - tf.origin); };
    const auto flat = [](Eigen::Vector3f d) {
      d.y() = 0.f;
      return d;
    };

    // Torso against legs: shoulder line against hip line about the trunk axis (y).
    const Eigen::Vector3f sh = flat(p(topology::kShoulderLeft) - p(topology::kShoulderRight));
    const Eigen::Vector3f hp = flat(p(topology::kHipLeft) - p(topology::kHipRight));
    if (sh.norm() > 1e-3f && hp.norm() > 1e-3f) {
      const float twist = detail::angle_deg(sh, hp);
      if (twist > setting.max_torso_twist_deg) return fail(Status::kImplausiblePose, PoseCheck::kTorsoTwist, twist);
    }

    // Legs.
    struct Leg {
      BodyPart thigh, shin, foot;
    };
    const Leg legs[2] = {{BodyPart::kThighLeft, BodyPart::kShinLeft, BodyPart::kFootLeft},
                         {BodyPart::kThighRight, BodyPart::kShinRight, BodyPart::kFootRight}};
    for (const Leg& leg : legs) {
      if (!topology::has(leg.thigh)) continue;
      const Eigen::Vector3f hip = p(topology::pivot(leg.thigh)), knee = p(topology::end(leg.thigh));
      const Eigen::Vector3f t = knee - hip;
      // Sagittal angle of the thigh: forward (+z) of straight down (-y) is flexion.
      const float sag = std::atan2(t.z(), -t.y()) * (180.f / 3.14159265358979f);
      if (sag > setting.max_hip_flexion_deg) return fail(Status::kImplausiblePose, PoseCheck::kHipRange, sag);
      if (-sag > setting.max_hip_extension_deg) return fail(Status::kImplausiblePose, PoseCheck::kHipRange, sag);
      if (!topology::has(leg.shin)) continue;
      const Eigen::Vector3f ankle = p(topology::end(leg.shin));
      const Eigen::Vector3f sv = ankle - knee;
      const float flex = detail::angle_deg(t, sv);
      if (flex > setting.max_knee_flexion_deg) return fail(Status::kImplausiblePose, PoseCheck::kKneeRange, flex);
      // Knee bend direction in the sagittal plane (y, z): the shin's turn off the thigh's line,
      // positive when the shin swings forward of the thigh (the wrong way).
      const Eigen::Vector2f ts(-t.y(), t.z()), ss(-sv.y(), sv.z());
      if (ts.norm() > 1e-3f && ss.norm() > 1e-3f) {
        const float turn = std::atan2(ts.x() * ss.y() - ts.y() * ss.x(), ts.dot(ss)) * (180.f / 3.14159265358979f);
        if (turn > setting.max_knee_backwards_deg)
          return fail(Status::kImplausiblePose, PoseCheck::kKneeBackwards, turn);
      }
      if (!topology::has(leg.foot)) continue;
      const Eigen::Vector3f fd = flat(p(topology::end(leg.foot)) - ankle);
      if (fd.norm() > 0.03f) {
        const float turn = detail::angle_deg(fd, Eigen::Vector3f::UnitZ());
        if (turn > setting.max_foot_turn_deg) return fail(Status::kImplausiblePose, PoseCheck::kFootBackwards, turn);
      }
    }
    if (topology::has(BodyPart::kThighLeft) && topology::has(BodyPart::kThighRight)) {
      const auto bone = [&](BodyPart b, Eigen::Vector3f& a, Eigen::Vector3f& e) {
        a = p(topology::pivot(b));
        e = p(topology::end(b));
      };
      Eigen::Vector3f tl0, tl1, tr0, tr1;
      bone(BodyPart::kThighLeft, tl0, tl1);
      bone(BodyPart::kThighRight, tr0, tr1);
      float gap = detail::segment_segment_distance(tl0, tl1, tr0, tr1);
      const bool shins = topology::has(BodyPart::kShinLeft) && topology::has(BodyPart::kShinRight);
      Eigen::Vector3f sl0, sl1, sr0, sr1;
      if (shins) {
        bone(BodyPart::kShinLeft, sl0, sl1);
        bone(BodyPart::kShinRight, sr0, sr1);
        gap = std::min({gap, detail::segment_segment_distance(sl0, sl1, sr0, sr1),
                        detail::segment_segment_distance(tl0, tl1, sr0, sr1),
                        detail::segment_segment_distance(sl0, sl1, tr0, tr1)});
      }
      if (gap < setting.min_leg_gap_m) return fail(Status::kImplausiblePose, PoseCheck::kLegsCompenetrate, gap);
      float cross = tr1.x() - tl1.x();  // x is the person's left: left knee should have the larger x
      if (shins) cross = std::max(cross, sr1.x() - sl1.x());
      if (cross > setting.max_leg_cross_m) return fail(Status::kImplausiblePose, PoseCheck::kLegsCrossed, cross);
    }

    // Elbows.
    for (const auto& [upper, fore] : {std::pair{BodyPart::kUpperArmLeft, BodyPart::kForearmLeft},
                                      std::pair{BodyPart::kUpperArmRight, BodyPart::kForearmRight}}) {
      if (!topology::has(upper) || !topology::has(fore)) continue;
      const Eigen::Vector3f ua = p(topology::end(upper)) - p(topology::pivot(upper));
      const Eigen::Vector3f fa = p(topology::end(fore)) - p(topology::pivot(fore));
      const float flex = detail::angle_deg(ua, fa);
      if (flex > setting.max_elbow_flexion_deg) return fail(Status::kImplausiblePose, PoseCheck::kElbowRange, flex);
    }
    return v;
  }

  /// The verdict on frame f's skeleton: kNoSkeleton when it has none.
  [[nodiscard]] PoseVerdict operator()(const Frame<JS>& f) const noexcept {
    if (!f.has_skeleton()) return PoseVerdict{Status::kNoSkeleton, PoseCheck::kMissingJoint, 0.f};
    return (*this)(*f.skeleton);
  }
};

}  // namespace reid::pcm
