// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "reid/aggregators/aggregators.hpp"
#include "reid/core/camera.hpp"
#include "reid/core/concepts.hpp"
#include "reid/core/config_name.hpp"
#include "reid/core/error.hpp"
#include "reid/core/frame.hpp"
#include "reid/core/image_view.hpp"
#include "reid/core/signature.hpp"
#include "reid/core/skeleton.hpp"
#include "reid/core/skeleton_check.hpp"
#include "reid/descriptors3d/frame_cloud.hpp"
#include "reid/distances/distance.hpp"
#include "reid/joints/joint_policy.hpp"
#include "reid/keypoints/skeleton_joints.hpp"
#include "reid/matching/gallery.hpp"

namespace reid {

namespace detail {

/// Every policy check of SpsPipeline, each giving at most one `reid:` message.
template <class KeypointSource, class Descriptor, class Distance, class JointPolicy, class Aggregator>
constexpr bool check_sps() {
  constexpr bool source = check_keypoint_source<KeypointSource>();
  constexpr bool descriptor = check_descriptor<Descriptor>();
  constexpr bool distance = check_distance<Descriptor, Distance>();
  constexpr bool aggregator = check_aggregator<Aggregator>();
  if constexpr (source) {
    constexpr bool joints = check_joint_policy<JointPolicy, typename KeypointSource::joint_set>();
    return descriptor && distance && aggregator && joints;
  } else {
    return false;
  }
}

/// The Extraction member of a 2D pipeline where a 3D one keeps its FrameCloud: nothing.
struct NoFrameCloud {};

/// What SpsPipeline derives from when a policy check failed: nothing, so the `reid:` message
/// is the only error.
struct InvalidSpsPipeline {};

/// The SPS pipeline body (see SpsPipeline).
template <class KeypointSource, class Descriptor, class Distance, class JointPolicy, class Aggregator>
class SpsPipelineImpl {
 public:
  using joint_set = typename KeypointSource::joint_set;
  using value_type = typename Descriptor::value_type;
  using signature_type = Signature<value_type, joint_set>;
  using gallery_type = Gallery<value_type, joint_set, Distance>;
  using skeleton_type = Skeleton<joint_set>;
  using frame_type = Frame<joint_set>;
  /// Whether the descriptor is a 3D one (describes the frame's point cloud, not its image).
  static constexpr bool kDescribesCloud = has_cloud_compute<Descriptor>::value;

  struct Setting {
    int min_joints = 1;                 ///< fewer rows than this: no signature (kTooFewJoints)
    bool reject_flagged_frames = true;  ///< skip frames flagged partly outside / too far (SPS fn. 7)
    /// Refuse an image whose size differs from the camera's (kImageSizeMismatch): the joints
    /// would be projected with the wrong intrinsics. A camera of size 0 x 0 is not checked.
    bool check_image_size = true;
    /// Refuse a skeleton that is not in metres with y down (kImplausibleScale, see
    /// reid::check_skeleton_scale): millimetres or y up otherwise give "too far" on every
    /// frame, or "ok" with meaningless signatures.
    bool check_skeleton_scale = true;
    ScaleLimits scale_limits;  ///< the limits of that check
  };

  KeypointSource keypoints;
  Descriptor descriptor;
  Distance distance;
  JointPolicy joints;
  Aggregator aggregator;
  Setting setting;

  /// Result of extracting one frame's signature. Reused through
  /// `extract(image, skeleton, camera, extraction)`, it also keeps the scratch buffers, so the
  /// steady state allocates nothing (the descriptor's own scratch is its business).
  struct Extraction {
    Status status = Status::kOk;
    signature_type signature;
    Keypoints keypoints;
    [[nodiscard]] bool ok() const noexcept { return status == Status::kOk; }

    // Scratch of the extraction (capacity kept between frames).
    std::vector<Keypoint> todo;
    std::vector<value_type> rows;
    std::vector<std::uint8_t> described;
    /// A 3D descriptor's per-frame cloud, kd-tree and normals (built only when the frame has joints
    /// to describe); its setting says how the cloud is taken and normals estimated.
    std::conditional_t<kDescribesCloud, FrameCloud, NoFrameCloud> cloud;
  };

  /// Elements per descriptor row.
  [[nodiscard]] int dims() const {
    if constexpr (Descriptor::dims > 0) {
      return Descriptor::dims;
    } else {
      return descriptor.runtime_dims();
    }
  }

  /// The signature of the person with skeleton `skel` in colour image `image` seen by `cam`.
  [[nodiscard]] Extraction extract(const ImageView& image, const skeleton_type& skel, const PinholeCamera& cam) const {
    Extraction ex;
    extract(image, skel, cam, ex);
    return ex;
  }

  /// The same into a reused `ex` (no allocation once it has held a frame's rows). Returns ex.status.
  Status extract(const ImageView& image, const skeleton_type& skel, const PinholeCamera& cam, Extraction& ex) const {
    frame_type f;
    f.colour = image;
    f.skeleton = &skel;
    f.camera = cam;
    return extract(f, ex);
  }

  /// The signature of one frame (colour, and the skeleton when the keypoint source needs one).
  [[nodiscard]] Extraction extract(const frame_type& frame) const {
    Extraction ex;
    extract(frame, ex);
    return ex;
  }

  /// The same into a reused `ex`. Returns ex.status: kNoSkeleton when the keypoint source needs a
  /// skeleton and the frame has none, kEmptyImage without colour (2D descriptors), kNoDepth without
  /// depth and the person-cloud outcomes of FrameCloud::prepare (3D descriptors), and the checks of
  /// Setting.
  Status extract(const frame_type& frame, Extraction& ex) const {
    const int n = dims();
    if (n <= 0) return ex.status = Status::kLengthMismatch;
    ex.signature.reset(n);
    ex.keypoints = Keypoints{};
    ex.status = Status::kOk;
    const ImageView& image = frame.colour;
    const PinholeCamera& cam = frame.camera;
    if constexpr (kDescribesCloud) {
      if (!frame.has_depth()) return ex.status = Status::kNoDepth;
    } else {
      if (image.empty()) return ex.status = Status::kEmptyImage;
    }
    if (setting.check_image_size && cam.width > 0 && cam.height > 0 && !image.empty() &&
        (image.width != cam.width || image.height != cam.height))
      return ex.status = Status::kImageSizeMismatch;
    if (frame.skeleton && setting.check_skeleton_scale &&
        reid::check_skeleton_scale(*frame.skeleton, setting.scale_limits) != Status::kOk)
      return ex.status = Status::kImplausibleScale;
    if constexpr (detail::is_frame_keypoint_source<KeypointSource>::value) {
      ex.keypoints = keypoints(frame);
    } else {
      if (!frame.skeleton) return ex.status = Status::kNoSkeleton;
      ex.keypoints = keypoints(*frame.skeleton, cam);
    }
    if (setting.reject_flagged_frames) {
      if (ex.keypoints.flags.partly_outside) return ex.status = Status::kPersonOutOfImage;
      if (ex.keypoints.flags.too_far) return ex.status = Status::kPersonTooFar;
    }
    const JointPlan plan = joints.template plan<joint_set>(ex.keypoints);
    std::array<int, kMaxJoints> slot;
    slot.fill(-1);
    ex.todo.clear();
    for (int j = 0; j < joint_set::kCount; ++j) {
      if (!plan.describe.test(j)) continue;
      slot[static_cast<std::size_t>(j)] = static_cast<int>(ex.todo.size());
      ex.todo.push_back(ex.keypoints.points[static_cast<std::size_t>(j)]);
    }
    ex.rows.resize(ex.todo.size() * static_cast<std::size_t>(n));
    ex.described.assign(ex.todo.size(), 0);
    if constexpr (kDescribesCloud) {
      if (!ex.todo.empty()) {
        ex.cloud.bind(frame);
        const Status cs = ex.cloud.prepare();
        if (cs != Status::kOk) return ex.status = cs;
        descriptor.compute(ex.cloud, ex.todo, ex.rows.data(), ex.described.data());
      }
    } else if constexpr (detail::has_batch_compute<Descriptor>::value) {
      if (!ex.todo.empty()) descriptor.compute(image, ex.todo, ex.rows.data(), ex.described.data());
    } else {
      for (std::size_t i = 0; i < ex.todo.size(); ++i)
        ex.described[i] = descriptor(image, ex.todo[i], ex.rows.data() + i * static_cast<std::size_t>(n)) ? 1 : 0;
    }
    ex.signature.reserve(joint_set::kCount);
    for (int j = 0; j < joint_set::kCount; ++j) {
      const int from = plan.source[static_cast<std::size_t>(j)];
      if (from < 0 || from >= kMaxJoints) continue;
      const int s = slot[static_cast<std::size_t>(from)];
      if (s < 0 || !ex.described[static_cast<std::size_t>(s)]) continue;
      ex.signature.push_row(j, ex.rows.data() + static_cast<std::size_t>(s) * static_cast<std::size_t>(n));
    }
    if (ex.signature.empty())
      ex.status = Status::kNoUsableJoints;
    else if (ex.signature.joints() < setting.min_joints)
      ex.status = Status::kTooFewJoints;
    return ex.status;
  }

  /// The configuration that makes this pipeline's signatures, as gallery files record it
  /// (io/gallery_file.hpp): "sps(<keypoint source>,<descriptor>,<joint policy>,<distance>)", each
  /// part reid::policy_config_name() of the policy (config_name(), else kName, else "unnamed").
  [[nodiscard]] std::string config_name() const {
    return "sps(" + policy_config_name(keypoints) + "," + policy_config_name(descriptor) + "," +
           policy_config_name(joints) + "," + policy_config_name(distance) + ")";
  }

  /// An empty gallery configured for this pipeline's distance.
  [[nodiscard]] gallery_type make_gallery(typename gallery_type::Setting s = {}) const {
    return gallery_type(s, distance);
  }
};

}  // namespace detail

/// The SPS pipeline assembled from policies at compile time (no virtual call anywhere):
///   Frame -(KeypointSource)-> Keypoints -(JointPolicy)-> plan -(Descriptor)-> Signature
///   Signature -(Distance, Gallery)-> IdentityScores -(Aggregator)-> sequence decision.
/// Policies are public members; each has a nested Setting with in-class defaults. A policy
/// that does not meet its contract gives one `reid:` message (core/concepts.hpp) and nothing else.
/// Thread safety: `extract` is const and safe to call concurrently (each thread with its own
/// Extraction when reusing one); changing the policies or the setting needs exclusive access.
template <class KeypointSource, class Descriptor, class Distance = default_distance_t<Descriptor>,
          class JointPolicy = TrackedJoints, class Aggregator = Vote>
class SpsPipeline
    : public std::conditional_t<detail::check_sps<KeypointSource, Descriptor, Distance, JointPolicy, Aggregator>(),
                                detail::SpsPipelineImpl<KeypointSource, Descriptor, Distance, JointPolicy, Aggregator>,
                                detail::InvalidSpsPipeline> {};

}  // namespace reid
