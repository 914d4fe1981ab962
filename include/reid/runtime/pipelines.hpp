// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Choosing a pipeline at run time: a small fixed set of prebuilt stream policies
// (stream/policies.hpp), selected by name once, here, for a node that reads its configuration
// from a parameter file. with_pipeline(name, f) calls f with the compile-time policy of that name,
// so the caller's whole per-frame loop runs inside f, compiled for that policy: no virtual call
// and no per-frame dispatch. The names are reid_eval's (sps-DESCRIPTOR[-aj][-nhf]) plus
// "skeleton" (reid_eval's skeleton method: all joint-pair distances, discriminant metric).
//
//   const auto r = reid::runtime::with_pipeline<reid::KinectV1>(config.pipeline, [&](auto& policy) {
//     auto gallery = policy.make_gallery();
//     reid::stream::Reidentifier re(gallery, policy, config.stream_setting());
//     for (...) re.observe(track, frame, stamp);  // compiled for this policy
//   });
//   if (!r) fail(r.error);  // "unknown pipeline 'x'; pipelines: sps-sift, ..."
//
// Every policy of the table is instantiated wherever with_pipeline is: one translation unit of
// a program is enough. Core only (the descriptors are ours).

#include <array>
#include <string>
#include <string_view>

#include "reid/aggregators/aggregators.hpp"
#include "reid/descriptors/brief.hpp"
#include "reid/descriptors/freak.hpp"
#include "reid/descriptors/orb.hpp"
#include "reid/descriptors/sift.hpp"
#include "reid/descriptors/surf.hpp"
#include "reid/distances/distance.hpp"
#include "reid/joints/joint_policy.hpp"
#include "reid/keypoints/skeleton_joints.hpp"
#include "reid/pipeline/sps_pipeline.hpp"
#include "reid/stream/policies.hpp"

namespace reid::runtime {

/// The stream policy of SPS with descriptor D and joint policy J on skeleton joints of JS
/// (default distance of D: Euclidean for real, Hamming for binary descriptors; voting).
template <class JS, class D, class J>
using SpsPolicy = stream::SpsStream<SpsPipeline<SkeletonJoints<JS>, D, default_distance_t<D>, J, Vote>>;
/// The skeleton-only stream policy on JS.
template <class JS>
using SkeletonPolicy = stream::SkeletonStream<JS>;

/// The names with_pipeline knows, in the order --help lists them.
inline constexpr std::array<std::string_view, 13> kPipelineNames = {
    "sps-sift",     "sps-sift-nhf", "sps-sift-aj", "sps-sift-aj-nhf", "sps-surf",     "sps-surf-aj", "sps-brief",
    "sps-brief-aj", "sps-orb",      "sps-orb-aj",  "sps-freak",       "sps-freak-aj", "skeleton"};

/// Whether `name` is one of kPipelineNames.
[[nodiscard]] constexpr bool is_pipeline(std::string_view name) noexcept {
  for (const std::string_view n : kPipelineNames)
    if (n == name) return true;
  return false;
}

/// "sps-sift, sps-sift-nhf, ..., skeleton".
[[nodiscard]] inline std::string pipeline_list() {
  std::string s;
  for (const std::string_view n : kPipelineNames) {
    if (!s.empty()) s += ", ";
    s += n;
  }
  return s;
}

/// What with_pipeline did: `ok` when `name` was known and f ran; `error` says why not.
/// A plain value type: safe to share between threads.
struct Choice {
  bool ok = false;
  std::string error;  ///< "unknown pipeline 'x'; pipelines: sps-sift, ..." when !ok
  explicit operator bool() const noexcept { return ok; }
};

namespace detail {
template <class Policy, class F>
Choice run_with(F& f) {
  Policy policy;
  f(policy);
  return Choice{true, {}};
}
}  // namespace detail

/// Calls `f(policy)` with a default-constructed policy (a non-const lvalue: f may change its
/// settings) of the pipeline called `name`, on joint set JS. f is instantiated for every pipeline
/// of the table, so it must compile for each (use `if constexpr (P::kNeedsImages)` for what
/// differs); its return value is ignored (capture results). An unknown name calls nothing and
/// returns the error listing the names. Exceptions of f pass through.
/// Thread safety: keeps no state; safe to call from several threads at once (f's own business aside).
template <class JS, class F>
[[nodiscard]] Choice with_pipeline(std::string_view name, F&& f) {
  // The one dispatch: one line per entry of kPipelineNames, in the same order.
  if (name == "sps-sift") return detail::run_with<SpsPolicy<JS, Sift, TrackedJoints>>(f);
  if (name == "sps-sift-nhf") return detail::run_with<SpsPolicy<JS, Sift, NoHandsFeet<TrackedJoints>>>(f);
  if (name == "sps-sift-aj") return detail::run_with<SpsPolicy<JS, Sift, AllJoints>>(f);
  if (name == "sps-sift-aj-nhf") return detail::run_with<SpsPolicy<JS, Sift, NoHandsFeet<AllJoints>>>(f);
  if (name == "sps-surf") return detail::run_with<SpsPolicy<JS, Surf, TrackedJoints>>(f);
  if (name == "sps-surf-aj") return detail::run_with<SpsPolicy<JS, Surf, AllJoints>>(f);
  if (name == "sps-brief") return detail::run_with<SpsPolicy<JS, Brief<256>, TrackedJoints>>(f);
  if (name == "sps-brief-aj") return detail::run_with<SpsPolicy<JS, Brief<256>, AllJoints>>(f);
  if (name == "sps-orb") return detail::run_with<SpsPolicy<JS, Orb, TrackedJoints>>(f);
  if (name == "sps-orb-aj") return detail::run_with<SpsPolicy<JS, Orb, AllJoints>>(f);
  if (name == "sps-freak") return detail::run_with<SpsPolicy<JS, Freak, TrackedJoints>>(f);
  if (name == "sps-freak-aj") return detail::run_with<SpsPolicy<JS, Freak, AllJoints>>(f);
  if (name == "skeleton") return detail::run_with<SkeletonPolicy<JS>>(f);
  return Choice{false, "unknown pipeline '" + std::string(name) + "'; pipelines: " + pipeline_list()};
}

}  // namespace reid::runtime
