// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The PCM pipeline (PCM paper Sec. IV-VIII) assembled from policies at compile time, no virtual call:
//
//   enrol   frames -> filter -> person cloud -> segmentation -> warp (standard pose of the first
//           accepted frame, kept) -> ModelBuilder::add ... finish -> Gallery::enrol
//           frames -> filter -> skeleton descriptor ...                -> SkeletonGallery::enrol
//   match   frame -> (the same, standard pose from the probe itself) -> Gallery::match  -> PCM scores
//                                                                   -> skeleton scores
//           Fusion(PCM, skeleton) -> fused scores (Eq. 5)
//           a sequence: the three per-frame scores each fed to the Aggregator (Vote: R1-Multi).
//
// Policy contracts (each a plain struct; the defaults are in brackets):
//   CloudSource      Status operator()(const Frame<JS>&, Cloud& out) const            [MaskedDepthCloud]
//   Filter           PoseVerdict operator()(const Frame<JS>&) const                   [PoseFilter]
//   Segmentation     Status operator()(const Skeleton<JS>&, Cloud& labelled) const    [NearestLinkSegmentation]
//   PoseNormaliser   state_type; Status reference(const Skeleton<JS>&, state_type&) const;
//                    Status operator()(const Cloud&, const Skeleton<JS>&, const state_type&, Cloud&) const
//                                                                                     [StandardPoseWarp]
//   ModelBuilder     Status add(const Cloud& warped); Status finish(Cloud& model); void reset();
//   Gallery          Status enrol(IdentityId, Cloud model);
//                    void match(const Cloud& warped_probe, IdentityScores&) const  (fitness, smaller better)
//   SkeletonDescriptor  dims; Vector; Status operator()(const Skeleton<JS>&, const pcm::GroundPlane&, Vector&) const
//                                                                                     [SkeletonD13]
//   Fusion           void operator()(const IdentityScores& pcm, const IdentityScores& skel, IdentityScores&) const
//                                                                                     [ProductFusion]
//   Aggregator       the aggregator contract of reid/aggregators/aggregators.hpp          [Vote]
// ModelBuilder and Gallery come first (they have no default here: registration, voxel grid and MLS
// live in their own headers).

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "reid/aggregators/aggregators.hpp"
#include "reid/core/cloud.hpp"
#include "reid/core/config_name.hpp"
#include "reid/core/error.hpp"
#include "reid/core/frame.hpp"
#include "reid/core/identity_scores.hpp"
#include "reid/core/person_cloud.hpp"
#include "reid/matching/fusion.hpp"
#include "reid/pcm/frame_filter.hpp"
#include "reid/pcm/ground_plane.hpp"
#include "reid/pcm/segmentation.hpp"
#include "reid/pcm/skeleton_descriptor.hpp"
#include "reid/pcm/skeleton_gallery.hpp"
#include "reid/pcm/standard_pose.hpp"

namespace reid::pcm {

namespace detail {
template <class B, class = void>
struct is_model_builder : std::false_type {};
template <class B>
struct is_model_builder<
    B, std::void_t<decltype(std::declval<Status&>() = std::declval<B&>().add(std::declval<const Cloud&>())),
                   decltype(std::declval<Status&>() = std::declval<B&>().finish(std::declval<Cloud&>())),
                   decltype(std::declval<B&>().reset())>> : std::true_type {};
template <class G, class = void>
struct is_cloud_gallery : std::false_type {};
template <class G>
struct is_cloud_gallery<
    G, std::void_t<decltype(std::declval<Status&>() = std::declval<G&>().enrol(IdentityId{}, std::declval<Cloud>())),
                   decltype(std::declval<const G&>().match(std::declval<const Cloud&>(),
                                                           std::declval<IdentityScores&>()))>> : std::true_type {};
}  // namespace detail

/// What enrol() did: the status of each half (kOk when that gallery got the identity) and frame counts.
/// A plain value type: copy it freely between threads.
struct EnrolReport {
  Status pcm = Status::kOk;       ///< PCM model: kOk, or why no model was enrolled
  Status skeleton = Status::kOk;  ///< skeleton descriptors: kOk, or why none was enrolled
  std::size_t frames = 0;         ///< frames given
  std::size_t accepted = 0;       ///< frames that passed the filter
  std::size_t warped = 0;         ///< frames whose warped cloud went into the model builder
  std::size_t described = 0;      ///< frames with a skeleton descriptor
  [[nodiscard]] bool ok() const noexcept { return pcm == Status::kOk && skeleton == Status::kOk; }
};

/// Scores of one probe frame or sequence: PCM (model fitness), skeleton and fused, each with its
/// own status; the filter's verdict on the (last) frame. Reuse one object: no allocation once sized.
/// A plain value type: const access is safe from several threads, filling it needs exclusive access.
struct PcmMatch {
  IdentityScores pcm, skeleton, fused;
  PoseVerdict verdict;
};

/// The PCM re-identification pipeline (see the header comment for the stages and the policy
/// contracts). Every stage is a public policy member or a constructor argument; no virtual call.
/// Thread safety: const members (match, match_sequence, galleries) may run concurrently, each
/// caller with its own Workspace; enrol() needs exclusive access.
template <class JS, class ModelBuilder, class Gallery, class Segmentation = NearestLinkSegmentation<JS>,
          class PoseNormaliser = StandardPoseWarp<JS>, class SkeletonDescriptor = SkeletonD13<JS>,
          class Fusion = ProductFusion, class Aggregator = Vote, class Filter = PoseFilter<JS>,
          class CloudSource = MaskedDepthCloud<JS>>
class PcmPipeline {
  static_assert(
      detail::is_model_builder<ModelBuilder>::value,
      "reid: a PCM model builder needs `Status add(const Cloud&)`, `Status finish(Cloud&)` and `void reset()`");
  static_assert(detail::is_cloud_gallery<Gallery>::value,
                "reid: a PCM gallery needs `Status enrol(IdentityId, Cloud)` and "
                "`void match(const Cloud&, IdentityScores&) const`");

 public:
  using joint_set = JS;
  using pose_state = typename PoseNormaliser::state_type;
  using descriptor_type = typename SkeletonDescriptor::Vector;
  using skeleton_gallery_type = SkeletonGallery<SkeletonDescriptor::dims>;

  /// Flat settings with defaults.
  struct Setting {
    /// The skeleton gallery's metric: Euclidean nearest neighbour, as PCM Sec. VII.
    typename skeleton_gallery_type::Setting skeleton_gallery{SkeletonMetric::kEuclidean};
  };

  /// Reused buffers of one caller (clouds, descriptor, scratch): pass the same one to every call and
  /// the steady state allocates nothing in the pipeline itself. One per thread: not shareable.
  struct Workspace {
    Cloud person, warped;
    pose_state pose;
    descriptor_type descriptor;
    Eigen::VectorXf scratch;
    PcmMatch frame;
  };

  CloudSource cloud_source;
  Filter filter;
  Segmentation segmentation;
  PoseNormaliser normaliser;
  SkeletonDescriptor descriptor;
  Fusion fusion;
  Aggregator aggregator;

  PcmPipeline() = default;
  explicit PcmPipeline(ModelBuilder builder, Gallery gallery = Gallery{}, Setting setting = {})
      : builder_(std::move(builder)), gallery_(std::move(gallery)), skeleton_gallery_(setting.skeleton_gallery) {}

  [[nodiscard]] const Gallery& gallery() const noexcept { return gallery_; }
  /// The configuration that makes this pipeline's models and skeleton descriptors, as gallery
  /// files record it (io/gallery_file.hpp): "pcm(<cloud source>,<filter>,<segmentation>,<pose
  /// normaliser>,<model builder>,<skeleton descriptor>)", each reid::policy_config_name() of the
  /// policy (config_name(), else kName, else "unnamed"). Save both galleries with it.
  [[nodiscard]] std::string config_name() const {
    return "pcm(" + policy_config_name(cloud_source) + "," + policy_config_name(filter) + "," +
           policy_config_name(segmentation) + "," + policy_config_name(normaliser) + "," +
           policy_config_name(builder_) + "," + policy_config_name(descriptor) + ")";
  }
  [[nodiscard]] const skeleton_gallery_type& skeleton_gallery() const noexcept { return skeleton_gallery_; }

  /// Warps one frame: filter, person cloud, segmentation, then the warp to `pose` (measured from this
  /// frame's skeleton first when `pose` is not yet valid, as normaliser.reference() says). The
  /// warped cloud is ws.warped; the verdict ws.frame.verdict. Returns the first failing stage's status.
  [[nodiscard]] Status warp(const Frame<JS>& f, pose_state& pose, Workspace& ws) const {
    ws.warped.clear();
    ws.frame.verdict = filter(f);
    if (!ws.frame.verdict.ok()) return ws.frame.verdict.status;
    if (const Status st = cloud_source(f, ws.person); st != Status::kOk) return st;
    if (const Status st = segmentation(*f.skeleton, ws.person); st != Status::kOk) return st;
    if (!pose.valid)
      if (const Status st = normaliser.reference(*f.skeleton, pose); st != Status::kOk) return st;
    return normaliser(ws.person, *f.skeleton, pose, ws.warped);
  }

  /// The skeleton descriptor of frame f into ws.descriptor (the frame's ground plane, oriented up
  /// by the torso; none given: an invalid plane, which descriptors that need one refuse). Runs the
  /// filter first (an implausible pose gives implausible lengths too).
  [[nodiscard]] Status describe(const Frame<JS>& f, Workspace& ws) const {
    const PoseVerdict v = filter(f);
    if (!v.ok()) return v.status;
    GroundPlane g;
    if (f.ground_plane) {
      TorsoFrame tf;
      const auto plane = GroundPlane::from_coefficients(*f.ground_plane);
      if (plane) g = torso_frame(*f.skeleton, tf) == Status::kOk ? plane->towards(tf.axes.col(1)) : *plane;
    }
    return descriptor(*f.skeleton, g, ws.descriptor);
  }

  /// Enrols identity `id` from a sequence of frames (any range of Frame<JS>): the PCM model from
  /// every frame that passes the filter and warps (standard pose measured on the first of them and
  /// kept), and the skeleton descriptors of every frame that passes the filter. Each half is
  /// enrolled when it has at least one frame; EnrolReport says which and why not (the status of the
  /// last failing frame, kEmptyCloud / kTooFewJoints when no frame was given).
  template <class Frames>
  EnrolReport enrol(IdentityId id, const Frames& frames) {
    EnrolReport r;
    Workspace ws;
    pose_state pose{};
    std::vector<descriptor_type> descriptors;
    Status pcm_fail = Status::kEmptyCloud, skel_fail = Status::kTooFewJoints;
    builder_.reset();
    for (const Frame<JS>& f : frames) {
      ++r.frames;
      const Status ws_st = warp(f, pose, ws);
      if (ws.frame.verdict.ok()) ++r.accepted;
      if (ws_st == Status::kOk) {
        const Status add = builder_.add(ws.warped);
        if (add == Status::kOk)
          ++r.warped;
        else
          pcm_fail = add;
      } else {
        pcm_fail = ws_st;
      }
      if (const Status st = describe(f, ws); st == Status::kOk) {
        descriptors.push_back(ws.descriptor);
        ++r.described;
      } else {
        skel_fail = st;
      }
    }
    if (r.warped == 0) {
      r.pcm = pcm_fail;
    } else {
      Cloud model;
      r.pcm = builder_.finish(model);
      if (r.pcm == Status::kOk) r.pcm = gallery_.enrol(id, std::move(model));
    }
    builder_.reset();
    r.skeleton = descriptors.empty() ? skel_fail : skeleton_gallery_.enrol(id, descriptors);
    return r;
  }

  /// Scores of one probe frame (its own standard pose) into `out`: out.pcm from the gallery (status
  /// of the failing stage and no scores when the frame cannot be warped), out.skeleton from the
  /// skeleton gallery, out.fused = fusion(pcm, skeleton).
  void match(const Frame<JS>& f, PcmMatch& out, Workspace& ws) const {
    ws.pose = pose_state{};
    match_frame(f, ws.pose, out, ws);
  }
  /// match() with its own workspace.
  void match(const Frame<JS>& f, PcmMatch& out) const {
    Workspace ws;
    match(f, out, ws);
  }

  /// Scores of a probe sequence (any range of Frame<JS>): the standard pose is measured on its first
  /// frame that warps and kept; each frame's PCM, skeleton and fused scores are aggregated (the
  /// Aggregator, per channel). A channel with no usable frame has the aggregator's status
  /// (kNoUsableJoints).
  template <class Frames>
  void match_sequence(const Frames& frames, PcmMatch& out, Workspace& ws) const {
    auto acc_pcm = aggregator.start(), acc_skel = aggregator.start(), acc_fused = aggregator.start();
    ws.pose = pose_state{};
    for (const Frame<JS>& f : frames) {
      match_frame(f, ws.pose, ws.frame, ws);
      acc_pcm.add(ws.frame.pcm);
      acc_skel.add(ws.frame.skeleton);
      acc_fused.add(ws.frame.fused);
      out.verdict = ws.frame.verdict;
    }
    acc_pcm.result(out.pcm);
    acc_skel.result(out.skeleton);
    acc_fused.result(out.fused);
  }
  /// match_sequence() with its own workspace.
  template <class Frames>
  void match_sequence(const Frames& frames, PcmMatch& out) const {
    Workspace ws;
    match_sequence(frames, out, ws);
  }

 private:
  void match_frame(const Frame<JS>& f, pose_state& pose, PcmMatch& out, Workspace& ws) const {
    const Status st = warp(f, pose, ws);
    out.verdict = ws.frame.verdict;
    if (st == Status::kOk) {
      gallery_.match(ws.warped, out.pcm);
    } else {
      out.pcm.clear();
      out.pcm.status = st;
    }
    if (const Status ds = describe(f, ws); ds == Status::kOk) {
      skeleton_gallery_.match_frame(ws.descriptor, out.skeleton, ws.scratch);
    } else {
      out.skeleton.clear();
      out.skeleton.status = ds;
    }
    fusion(out.pcm, out.skeleton, out.fused);
  }

  ModelBuilder builder_;
  Gallery gallery_;
  skeleton_gallery_type skeleton_gallery_;
};

}  // namespace reid::pcm
