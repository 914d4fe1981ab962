// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The library's policies for stream::Reidentifier (contract in stream/reidentifier.hpp):
//   SpsStream<Pipeline>        any SpsPipeline (any keypoint source, descriptor, distance, joint
//                              policy): a frame's probe is its SPS signature, matched by the
//                              gallery's match(probe, IdentityScores&) (reid::Gallery, FlannGallery,
//                              a shared gallery), enrolled signature by signature with enrol(id, sig).
//   SkeletonStream<JS, Desc>   skeleton only (PCM Sec. VII): a frame's probe is a skeleton
//                              descriptor (all joint-pair distances by default), matched by a
//                              pcm::SkeletonGallery, a track enrolled as one sequence.
// A later policy (PCM's point-cloud models, fusion) is one more struct of the same shape.
//
// Thread safety: the policies are plain structs; their const members are safe to call
// concurrently (each caller with its own scratch and probe); changing a setting needs exclusive access.

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/core/frame.hpp"
#include "reid/core/identity_scores.hpp"
#include "reid/core/skeleton_check.hpp"
#include "reid/pcm/ground_plane.hpp"
#include "reid/pcm/skeleton_descriptor.hpp"
#include "reid/pcm/skeleton_gallery.hpp"

namespace reid::stream {

/// An SPS pipeline as a stream policy: probe = the frame's signature (Pipeline::extract), scores =
/// the gallery's per-identity nearest-neighbour distances. `Pipeline` is a reid::SpsPipeline (or
/// anything with its frame_type, signature_type, gallery_type, Extraction and extract(frame, ex)).
/// Thread safety: const members are safe to call concurrently, each caller with its own scratch.
template <class Pipeline>
struct SpsStream {
  using pipeline_type = Pipeline;
  using frame_type = typename Pipeline::frame_type;
  using probe_type = typename Pipeline::signature_type;
  using gallery_type = typename Pipeline::gallery_type;
  using scratch_type = typename Pipeline::Extraction;
  /// The input a frame needs: colour (2D descriptors) or depth (3D descriptors), and a skeleton.
  static constexpr bool kNeedsImages = true;

  Pipeline pipeline;  ///< its policies and setting are public, as everywhere

  /// The frame's signature into `out` (swapped out of the extraction, so no copy); the
  /// pipeline's status (kNoSkeleton, kEmptyImage, kNoUsableJoints, kImplausibleScale, ...).
  Status describe(const frame_type& frame, probe_type& out, scratch_type& ex) const {
    const Status s = pipeline.extract(frame, ex);
    if (s == Status::kOk) {
      using std::swap;
      swap(out, ex.signature);
    }
    return s;
  }
  /// `gallery.match(probe, out)`: any gallery of Gallery's matching interface.
  template <class G>
  Status match(const G& gallery, const probe_type& probe, IdentityScores& out, scratch_type& /*ex*/) const {
    return gallery.match(probe, out);
  }
  /// Enrols each probe with `gallery.enrol(id, signature)`; stops at the first refused one (the
  /// ones before it stay enrolled) and returns its status.
  template <class G>
  Status enrol(G& gallery, IdentityId id, const std::vector<const probe_type*>& probes) const {
    for (const probe_type* p : probes) {
      const Status s = gallery.enrol(id, *p);
      if (s != Status::kOk) return s;
    }
    return Status::kOk;
  }
  /// An empty gallery for this pipeline's distance.
  [[nodiscard]] gallery_type make_gallery() const { return pipeline.make_gallery(); }
};

/// Skeleton-only re-identification (PCM Sec. VII) as a stream policy: probe = the skeleton
/// descriptor `Desc` of the frame's skeleton (pcm::SkeletonDistances by default, or
/// pcm::SkeletonD13, which needs the frame's ground plane), scores = a pcm::SkeletonGallery's
/// nearest enrolled frame per identity (in its discriminant space by default). A track is enrolled
/// as one gallery sequence (its frames also train the discriminant metric).
/// Thread safety: const members are safe to call concurrently, each caller with its own scratch.
template <class JS, class Desc = pcm::SkeletonDistances<JS>>
struct SkeletonStream {
  using frame_type = Frame<JS>;
  using probe_type = typename Desc::Vector;
  using gallery_type = pcm::SkeletonGallery<Desc::dims>;
  /// The projected probe of SkeletonGallery::match_frame.
  struct scratch_type {
    Eigen::VectorXf projected;
  };
  static constexpr bool kNeedsImages = false;

  Desc descriptor;
  /// Refuse skeletons that are not in metres with y down (kImplausibleScale, reid::check_skeleton_scale).
  bool check_scale = true;
  ScaleLimits scale_limits;                        ///< the limits of that check
  typename gallery_type::Setting gallery_setting;  ///< what make_gallery() configures

  /// The descriptor of the frame's skeleton: kNoSkeleton without one, kImplausibleScale,
  /// kTooFewJoints for missing (NaN, zero) joints, kNoGroundPlane when Desc needs a plane and the
  /// frame has none, kNonFiniteDescriptor.
  Status describe(const frame_type& frame, probe_type& out, scratch_type& /*scratch*/) const {
    if (!frame.skeleton) return Status::kNoSkeleton;
    const Skeleton<JS>& s = *frame.skeleton;
    if (check_scale && check_skeleton_scale(s, scale_limits) != Status::kOk) return Status::kImplausibleScale;
    pcm::GroundPlane ground;
    if (frame.ground_plane) {
      const auto g = pcm::GroundPlane::from_coefficients(*frame.ground_plane);
      // y points down in reid's camera frame: "up" is -y.
      if (g) ground = g->towards(Eigen::Vector3f(0.f, -1.f, 0.f));
    }
    return descriptor(s, ground, out);
  }
  /// The gallery's per-identity distances of the probe (SkeletonGallery::match_frame).
  template <class G>
  Status match(const G& gallery, const probe_type& probe, IdentityScores& out, scratch_type& scratch) const {
    gallery.match_frame(probe, out, scratch.projected);
    return out.status;
  }
  /// Enrols the probes as one sequence of identity `id` (SkeletonGallery::enrol).
  template <class G>
  Status enrol(G& gallery, IdentityId id, const std::vector<const probe_type*>& probes) const {
    std::vector<probe_type> frames;
    frames.reserve(probes.size());
    for (const probe_type* p : probes) frames.push_back(*p);
    return gallery.enrol(id, frames);
  }
  /// An empty skeleton gallery with gallery_setting.
  [[nodiscard]] gallery_type make_gallery() const { return gallery_type(gallery_setting); }
};

}  // namespace reid::stream
