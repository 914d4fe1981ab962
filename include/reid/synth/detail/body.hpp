// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The articulated body of a synthetic person: per-identity dimensions, a walking gait that
// drives the 20 Kinect v1 joints, and the round-cone primitives (one per body part) hung on
// those joints.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "reid/core/joint_set.hpp"
#include "reid/synth/detail/random.hpp"
#include "reid/synth/detail/round_cone.hpp"

namespace reid::synth::detail {

using Vec3 = Eigen::Vector3f;
inline constexpr float kPi = 3.14159265358979f;

/// Body parts; each is one primitive. kHair exists only for long-haired people.
enum class Part : std::uint8_t {
  kPelvis,
  kChest,
  kNeck,
  kHead,
  kHair,
  kUpperArmL,
  kForearmL,
  kHandL,
  kUpperArmR,
  kForearmR,
  kHandR,
  kThighL,
  kShinL,
  kShoeL,
  kThighR,
  kShinR,
  kShoeR
};
inline constexpr int kMaxParts = 17;

/// Dimensions and gait style of one person (metres, radians).
struct BodyShape {
  float height = 1.75f;
  float thigh = 0.43f, shin = 0.44f, upper_arm = 0.32f, forearm = 0.26f, hand = 0.08f, foot = 0.26f;
  float spine_low = 0.17f, spine_high = 0.31f, neck_head = 0.19f;  ///< HipCenter-Spine-ShoulderCenter-Head
  float shoulder_half = 0.175f, hip_half = 0.09f, hip_drop = 0.045f;
  float waist_half = 0.14f, pelvis_half = 0.16f, depth_ratio = 0.62f;
  float r_upper_arm = 0.048f, r_elbow = 0.038f, r_wrist = 0.028f;
  float r_thigh = 0.078f, r_knee = 0.05f, r_ankle = 0.036f, r_neck = 0.055f;
  Vec3 head_radii{0.078f, 0.094f, 0.108f};  ///< lateral, front-back, vertical
  float stride = 1.3f;                      ///< length of one gait cycle (two steps)
  float hip_amp = 0.38f, arm_amp = 0.3f, lean = 0.05f, elbow_bias = 0.25f;
  bool long_hair = false;
};

/// Draws a plausible adult body.
[[nodiscard]] inline BodyShape make_body(Rng& r) {
  BodyShape b;
  const float H = std::clamp(1.73f + 0.085f * r.normal(), 1.55f, 1.95f);
  const float leg = r.uniform(0.95f, 1.05f), arm = r.uniform(0.94f, 1.06f);
  const float girth = r.uniform(0.85f, 1.3f), broad = r.uniform(0.9f, 1.12f);
  b.height = H;
  b.thigh = 0.245f * H * leg;
  b.shin = 0.25f * H * leg;
  b.upper_arm = 0.186f * H * arm;
  b.forearm = 0.146f * H * arm;
  b.hand = 0.046f * H;
  b.foot = 0.15f * H * r.uniform(0.95f, 1.05f);
  b.spine_low = 0.095f * H * r.uniform(0.93f, 1.07f);
  b.spine_high = 0.175f * H * r.uniform(0.95f, 1.05f);
  b.neck_head = 0.11f * H * r.uniform(0.95f, 1.05f);
  b.shoulder_half = 0.1f * H * broad;
  b.hip_half = 0.052f * H * r.uniform(0.9f, 1.12f);
  b.hip_drop = 0.045f;
  b.r_thigh = 0.082f * girth;
  b.r_knee = 0.054f * std::sqrt(girth);
  b.r_ankle = 0.038f;
  b.r_upper_arm = 0.05f * girth;
  b.r_elbow = 0.04f * std::sqrt(girth);
  b.r_wrist = 0.03f;
  b.r_neck = 0.052f * std::sqrt(girth);
  b.waist_half = std::max(0.075f * H * girth * r.uniform(0.92f, 1.05f), 0.11f);
  b.pelvis_half = std::max(b.hip_half + 0.9f * b.r_thigh, b.waist_half * 0.95f);
  b.depth_ratio = std::clamp(0.58f * std::pow(girth, 0.6f) * r.uniform(0.95f, 1.08f), 0.5f, 0.85f);
  const float hs = r.uniform(0.94f, 1.06f);
  b.head_radii = Vec3(0.077f, 0.094f, 0.107f) * hs;
  const float leg_length = b.thigh + b.shin;
  b.stride = 1.5f * leg_length * r.uniform(0.93f, 1.07f);
  b.hip_amp = std::asin(std::min(0.25f * b.stride / leg_length, 0.6f));
  b.arm_amp = r.uniform(0.18f, 0.45f);
  b.lean = r.uniform(0.02f, 0.1f);
  b.elbow_bias = r.uniform(0.12f, 0.4f);
  return b;
}

/// Largest difference (metres) between two bodies in a length a skeleton shows: shoulder width,
/// leg, arm or HipCenter-to-Head length.
[[nodiscard]] inline float body_difference(const BodyShape& a, const BodyShape& b) noexcept {
  return std::max({2.f * std::fabs(a.shoulder_half - b.shoulder_half), std::fabs(a.thigh + a.shin - b.thigh - b.shin),
                   std::fabs(a.upper_arm + a.forearm - b.upper_arm - b.forearm),
                   std::fabs(a.spine_low + a.spine_high + a.neck_head - b.spine_low - b.spine_high - b.neck_head)});
}

/// A placed primitive: a round cone in a local frame, with what the renderer needs precomputed.
struct Primitive {
  Eigen::Matrix3f A = Eigen::Matrix3f::Identity();  ///< camera-frame direction -> local (scaled) frame
  Vec3 q_o = Vec3::Zero();                          ///< camera centre in the local frame
  Eigen::Matrix3f R = Eigen::Matrix3f::Identity();  ///< local axes (x lateral, y, z along the part), camera frame
  Vec3 scale = Vec3::Ones();                        ///< metric length of one local unit along x, y, z
  RoundCone cone;
  Part part = Part::kPelvis;
  float axial_offset = 0.f;                         ///< texture axial coordinate at the local origin (metres)
  float circumference = 0.f;                        ///< nominal girth for wrapping textures (metres)
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();        ///< camera-frame bounding box
  Vec3 end_a = Vec3::Zero(), end_b = Vec3::Zero();  ///< camera-frame centres of the two spheres
  float r_max = 0.f;                                ///< radius of a ball around each centre that holds the sphere
};

/// Places a round cone from `a` along `axis` (unit) for `length`, radii ra at a and rb at the far
/// end, the local x axis as close to `hint` as possible, and per-axis scale `s`.
[[nodiscard]] inline Primitive make_primitive(const Vec3& a, const Vec3& axis, float length, const Vec3& hint, float ra,
                                              float rb, const Vec3& s, Part part, float axial_offset,
                                              float circumference) {
  Primitive p;
  const Vec3 z = axis.normalized();
  Vec3 x = hint - hint.dot(z) * z;
  if (x.squaredNorm() < 1e-8f) x = z.unitOrthogonal();
  x.normalize();
  const Vec3 y = z.cross(x);
  p.R.col(0) = x;
  p.R.col(1) = y;
  p.R.col(2) = z;
  p.scale = s;
  p.A.row(0) = x.transpose() / s.x();
  p.A.row(1) = y.transpose() / s.y();
  p.A.row(2) = z.transpose() / s.z();
  p.q_o = p.A * (-a);
  p.cone = RoundCone::make(ra, rb, length / s.z());
  p.part = part;
  p.axial_offset = axial_offset;
  p.circumference = circumference;
  const Eigen::Matrix3f M = p.R * s.asDiagonal();
  const Vec3 ext(M.row(0).norm(), M.row(1).norm(), M.row(2).norm());
  const Vec3 b = a + z * length;
  p.end_a = a;
  p.end_b = b;
  p.r_max = std::max(ra, rb) * s.maxCoeff();
  p.lo = (a - ext * ra).cwiseMin(b - ext * rb);
  p.hi = (a + ext * ra).cwiseMax(b + ext * rb);
  return p;
}

/// Where the body is and which way it faces. Heading 0 faces the camera (walks towards it),
/// pi/2 walks to the image right, pi walks away.
struct Placement {
  Vec3 root = Vec3::Zero();  ///< floor point under HipCenter, camera frame (y down)
  float heading = 0.f;       ///< rotation about the vertical axis, radians
  float phase = 0.f;         ///< gait phase of the left leg, radians (0 = left heel strike)
};

/// The posed body: joints (camera frame) and primitives.
struct Pose {
  std::array<Vec3, KinectV1::kCount> joints;
  std::array<Primitive, kMaxParts> parts;
  int count = 0;
  /// Per joint, the bit set of the parts the joint belongs to (its own surface).
  std::array<std::uint32_t, KinectV1::kCount> own{};
  Vec3 right = Vec3::UnitX(), up = -Vec3::UnitY(), forward = -Vec3::UnitZ();  ///< body axes, camera frame
};

namespace gait {
/// Periodic Gaussian bump of a cycle fraction f around c with width w.
[[nodiscard]] inline float bump(float f, float c, float w) noexcept {
  float d = f - c;
  d -= std::floor(d + 0.5f);
  return std::exp(-0.5f * d * d / (w * w));
}
/// Phase warp of the hip flexion: extension from heel strike to 50 % of the cycle, faster
/// flexion during swing to a maximum at 85 %, then held until the next heel strike.
[[nodiscard]] inline float hip_warp(float f) noexcept {
  f -= std::floor(f);
  if (f < 0.5f) return f;
  if (f < 0.85f) return 0.5f + (f - 0.5f) * (0.5f / 0.35f);
  return 1.f;
}
}  // namespace gait

/// Poses `b` for placement `pl`: leg and arm swing from the gait phase, torso lean and twist,
/// feet on the floor (the lowest sole touches y = root.y, which also gives the pelvis bob).
[[nodiscard]] inline Pose make_pose(const BodyShape& b, const Placement& pl) {
  using J = KinectV1;
  const float fL = pl.phase / (2.f * kPi);
  const float cL = std::cos(2.f * kPi * fL);
  // Body-local coordinates: x = right, y = up, z = forward.
  std::array<Vec3, J::kCount> j;
  const Vec3 hc(0.012f * std::sin(2.f * kPi * fL), 0.f, 0.f);
  const Vec3 spine_dir(0.f, std::cos(b.lean), std::sin(b.lean));
  const Vec3 chest_dir(0.f, std::cos(1.4f * b.lean), std::sin(1.4f * b.lean));
  const Vec3 neck_dir(0.f, std::cos(0.6f * b.lean), std::sin(0.6f * b.lean));
  j[J::kHipCenter] = hc;
  j[J::kSpine] = hc + b.spine_low * spine_dir;
  j[J::kShoulderCenter] = j[J::kSpine] + b.spine_high * chest_dir;
  j[J::kHead] = j[J::kShoulderCenter] + b.neck_head * neck_dir;
  const float twist = 0.07f * cL;  // shoulders counter-rotate with the arms

  struct Leg {
    Vec3 heel, toe, shin_dir, foot_dir, perp;
  };
  std::array<Leg, 2> legs;
  const float shoe_v = 0.75f, r_heel = 0.046f, r_toe = 0.041f;
  for (int side = 0; side < 2; ++side) {  // 0 left, 1 right
    const float s = side == 0 ? -1.f : 1.f;
    const float f = side == 0 ? fL : fL + 0.5f;
    const float theta = 0.09f + b.hip_amp * std::cos(2.f * kPi * gait::hip_warp(f));
    const float kappa = 0.09f + 0.22f * gait::bump(f, 0.13f, 0.07f) + 0.92f * gait::bump(f, 0.72f, 0.11f);
    const float gamma = 0.15f * std::cos(2.f * kPi * f) - 0.3f * gait::bump(f, 0.6f, 0.06f);
    const int hip = side == 0 ? J::kHipLeft : J::kHipRight, knee = side == 0 ? J::kKneeLeft : J::kKneeRight;
    const int ankle = side == 0 ? J::kAnkleLeft : J::kAnkleRight, foot = side == 0 ? J::kFootLeft : J::kFootRight;
    j[static_cast<std::size_t>(hip)] = hc + Vec3(s * b.hip_half, -b.hip_drop, 0.f);
    const Vec3 thigh_dir(0.f, -std::cos(theta), std::sin(theta));
    j[static_cast<std::size_t>(knee)] = j[static_cast<std::size_t>(hip)] + b.thigh * thigh_dir;
    const float beta = theta - kappa;
    const Vec3 shin_dir(0.f, -std::cos(beta), std::sin(beta));
    j[static_cast<std::size_t>(ankle)] = j[static_cast<std::size_t>(knee)] + b.shin * shin_dir;
    const Vec3 foot_dir(0.f, std::sin(beta + gamma), std::cos(beta + gamma));
    const Vec3 perp(0.f, -std::cos(beta + gamma), std::sin(beta + gamma));
    const Vec3 a = j[static_cast<std::size_t>(ankle)];
    Leg& L = legs[static_cast<std::size_t>(side)];
    L.heel = a + 0.04f * perp - 0.035f * foot_dir;
    L.toe = a + 0.04f * perp + (b.foot - 0.035f - r_heel - r_toe) * foot_dir;
    L.shin_dir = shin_dir;
    L.foot_dir = foot_dir;
    L.perp = perp;
    j[static_cast<std::size_t>(foot)] = a + 0.04f * perp + 0.5f * (b.foot - 0.1f) * foot_dir;

    // Arm of the same side swings with the opposite leg.
    const float swing = side == 0 ? -cL : cL;  // right arm forward when the left leg is
    const float sig = 0.05f + b.arm_amp * swing;
    const float eps = b.elbow_bias + 0.3f * (0.5f + 0.5f * swing);
    const float abd = 0.1f;
    const int sh = side == 0 ? J::kShoulderLeft : J::kShoulderRight, el = side == 0 ? J::kElbowLeft : J::kElbowRight;
    const int wr = side == 0 ? J::kWristLeft : J::kWristRight, ha = side == 0 ? J::kHandLeft : J::kHandRight;
    j[static_cast<std::size_t>(sh)] = j[J::kShoulderCenter] + Vec3(s * b.shoulder_half * std::cos(twist), -0.025f,
                                                                   s * b.shoulder_half * std::sin(twist));
    const Vec3 up_dir(s * std::sin(abd), -std::cos(abd) * std::cos(sig), std::cos(abd) * std::sin(sig));
    j[static_cast<std::size_t>(el)] = j[static_cast<std::size_t>(sh)] + b.upper_arm * up_dir;
    const Vec3 fo_dir(s * 0.6f * std::sin(abd), -std::cos(abd) * std::cos(sig + eps),
                      std::cos(abd) * std::sin(sig + eps));
    j[static_cast<std::size_t>(wr)] = j[static_cast<std::size_t>(el)] + b.forearm * fo_dir.normalized();
    const Vec3 ha_dir(s * 0.4f * std::sin(abd), -std::cos(sig + eps + 0.12f), std::sin(sig + eps + 0.12f));
    j[static_cast<std::size_t>(ha)] = j[static_cast<std::size_t>(wr)] + b.hand * ha_dir.normalized();
  }
  // Feet on the floor: shift so that the lowest sole point is at height 0. The shoe's sphere of
  // radius r, scaled by shoe_v across the sole (perp) and 1 along the foot, reaches r * drop down.
  float lowest = 1e9f;
  for (const Leg& L : legs) {
    const float drop = std::sqrt(shoe_v * shoe_v * L.perp.y() * L.perp.y() + L.foot_dir.y() * L.foot_dir.y());
    lowest = std::min({lowest, L.heel.y() - r_heel * drop, L.toe.y() - r_toe * drop});
  }
  const Vec3 lift(0.f, -lowest, 0.f);

  Pose pose;
  const Vec3 up_w(0.f, -1.f, 0.f);
  const Vec3 fwd_w(std::sin(pl.heading), 0.f, -std::cos(pl.heading));
  const Vec3 right_w = fwd_w.cross(up_w);
  pose.right = right_w;
  pose.up = up_w;
  pose.forward = fwd_w;
  auto W = [&](const Vec3& v) -> Vec3 { return pl.root + right_w * v.x() + up_w * v.y() + fwd_w * v.z(); };
  auto Wd = [&](const Vec3& v) -> Vec3 { return right_w * v.x() + up_w * v.y() + fwd_w * v.z(); };
  for (std::size_t k = 0; k < j.size(); ++k) pose.joints[k] = W(j[k] + lift);

  auto add = [&](const Vec3& a_local, const Vec3& b_local, const Vec3& hint_local, float ra, float rb, const Vec3& s,
                 Part part, float axial_offset, float circ) {
    const Vec3 a = W(a_local + lift), e = W(b_local + lift);
    const float len = (e - a).norm();
    const Vec3 axis = len > 1e-6f ? Vec3((e - a) / len) : up_w;
    pose.parts[static_cast<std::size_t>(pose.count++)] =
        make_primitive(a, axis, len, Wd(hint_local), ra, rb, s, part, axial_offset, circ);
    return pose.count - 1;
  };
  const Vec3 X(1.f, 0.f, 0.f);
  const Vec3 chest_x(std::cos(twist), 0.f, std::sin(twist));
  const float torso_circ = 2.f * kPi * b.waist_half * (1.f + b.depth_ratio) * 0.5f;
  const Vec3 pelvis_a = hc + Vec3(0.f, -b.hip_drop - 0.02f, 0.f);
  const int i_pelvis = add(pelvis_a, j[J::kSpine], X, b.pelvis_half, b.waist_half,
                           Vec3(1.f, b.depth_ratio * 1.08f, 0.45f), Part::kPelvis, -(b.hip_drop + 0.02f), torso_circ);
  const int i_chest =
      add(j[J::kSpine], j[J::kShoulderCenter] + Vec3(0.f, -0.01f, 0.f), chest_x, b.waist_half, b.shoulder_half + 0.03f,
          Vec3(1.f, b.depth_ratio, 0.36f), Part::kChest, b.spine_low, torso_circ);
  const Vec3 head_c = j[J::kHead];
  const int i_neck = add(j[J::kShoulderCenter] - 0.02f * chest_dir, head_c - 0.05f * neck_dir, X, b.r_neck,
                         b.r_neck * 0.95f, Vec3(1.f, 1.f, 1.f), Part::kNeck, 0.f, 2.f * kPi * b.r_neck);
  // Ellipsoidal head: a sphere of radius head_radii.x scaled along y (front) and z (up).
  const Vec3 hr = b.head_radii;
  const int i_head = [&] {
    const Vec3 a = W(head_c + Vec3(0.f, 0.f, 0.01f) + lift);
    pose.parts[static_cast<std::size_t>(pose.count++)] =
        make_primitive(a, Wd(neck_dir), 0.f, Wd(X), hr.x(), hr.x(), Vec3(1.f, hr.y() / hr.x(), hr.z() / hr.x()),
                       Part::kHead, 0.f, 2.f * kPi * hr.x());
    return pose.count - 1;
  }();
  int i_hair = -1;
  if (b.long_hair) {
    i_hair = add(head_c + Vec3(0.f, 0.02f, -0.035f), head_c + Vec3(0.f, -0.17f, -0.06f), X, hr.x() * 1.08f,
                 hr.x() * 0.95f, Vec3(1.f, 0.55f, 1.f), Part::kHair, 0.f, 2.f * kPi * hr.x());
  }
  std::array<int, 2> i_ua{}, i_fa{}, i_hand{}, i_th{}, i_sh{}, i_shoe{};
  for (int side = 0; side < 2; ++side) {
    const std::size_t sd = static_cast<std::size_t>(side);
    const bool left = side == 0;
    const std::size_t sh = left ? J::kShoulderLeft : J::kShoulderRight, el = left ? J::kElbowLeft : J::kElbowRight;
    const std::size_t wr = left ? J::kWristLeft : J::kWristRight, ha = left ? J::kHandLeft : J::kHandRight;
    const std::size_t hp = left ? J::kHipLeft : J::kHipRight, kn = left ? J::kKneeLeft : J::kKneeRight;
    const std::size_t an = left ? J::kAnkleLeft : J::kAnkleRight;
    const float arm_circ = 2.f * kPi * b.r_upper_arm, leg_circ = 2.f * kPi * b.r_thigh * 0.85f;
    i_ua[sd] = add(j[sh], j[el], X, b.r_upper_arm, b.r_elbow, Vec3(1.f, 1.f, 1.f),
                   left ? Part::kUpperArmL : Part::kUpperArmR, 0.f, arm_circ);
    i_fa[sd] = add(j[el], j[wr], X, b.r_elbow * 0.95f, b.r_wrist, Vec3(1.f, 1.f, 1.f),
                   left ? Part::kForearmL : Part::kForearmR, b.upper_arm, arm_circ);
    const Vec3 hd = (j[ha] - j[wr]).normalized();
    i_hand[sd] = add(j[wr], j[ha] + 0.045f * hd, X, 0.036f, 0.031f, Vec3(0.55f, 1.f, 1.f),
                     left ? Part::kHandL : Part::kHandR, 0.f, 0.15f);
    i_th[sd] = add(j[hp], j[kn], X, b.r_thigh, b.r_knee, Vec3(1.f, 1.f, 1.f), left ? Part::kThighL : Part::kThighR, 0.f,
                   leg_circ);
    i_sh[sd] = add(j[kn], j[an], X, b.r_knee * 0.95f, b.r_ankle, Vec3(1.f, 1.f, 1.f),
                   left ? Part::kShinL : Part::kShinR, b.thigh, leg_circ);
    const Leg& L = legs[sd];
    i_shoe[sd] =
        add(L.heel, L.toe, X, r_heel, r_toe, Vec3(0.9f, shoe_v, 1.f), left ? Part::kShoeL : Part::kShoeR, 0.f, 0.3f);
  }
  auto bit = [](int i) { return i < 0 ? 0u : (1u << static_cast<unsigned>(i)); };
  pose.own[J::kHipCenter] = bit(i_pelvis);
  pose.own[J::kSpine] = bit(i_pelvis) | bit(i_chest);
  pose.own[J::kShoulderCenter] = bit(i_chest) | bit(i_neck);
  pose.own[J::kHead] = bit(i_head) | bit(i_neck) | bit(i_hair);
  for (int side = 0; side < 2; ++side) {
    const std::size_t sd = static_cast<std::size_t>(side);
    const bool left = side == 0;
    pose.own[left ? J::kShoulderLeft : J::kShoulderRight] = bit(i_chest) | bit(i_ua[sd]);
    pose.own[left ? J::kElbowLeft : J::kElbowRight] = bit(i_ua[sd]) | bit(i_fa[sd]);
    pose.own[left ? J::kWristLeft : J::kWristRight] = bit(i_fa[sd]) | bit(i_hand[sd]);
    pose.own[left ? J::kHandLeft : J::kHandRight] = bit(i_hand[sd]);
    pose.own[left ? J::kHipLeft : J::kHipRight] = bit(i_pelvis) | bit(i_th[sd]);
    pose.own[left ? J::kKneeLeft : J::kKneeRight] = bit(i_th[sd]) | bit(i_sh[sd]);
    pose.own[left ? J::kAnkleLeft : J::kAnkleRight] = bit(i_sh[sd]) | bit(i_shoe[sd]);
    pose.own[left ? J::kFootLeft : J::kFootRight] = bit(i_shoe[sd]);
  }
  return pose;
}

}  // namespace reid::synth::detail
