// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The benchmark matrix of examples/bench_configs.cpp: every descriptor x joint policy x gallery x
// aggregator, from explicit type lists (fold expressions, no recursive templates). Each descriptor
// family registers its part in its own translation unit (bench_configs_*.cpp), so no unit compiles
// the whole matrix. A configuration is named <descriptor>-<joints>-<gallery>-<aggregator>, e.g.
// sift-nhf-flann-vote; its benchmarks are extract/<name>, match/<name>/<size>, aggregate/<name>.

#include <string>
#include <string_view>
#include <type_traits>

#include "reid/aggregators/aggregators.hpp"
#include "reid/bench/pipeline_bench.hpp"
#include "reid/descriptors/window_border.hpp"
#include "reid/flann/flann_gallery.hpp"
#include "reid/joints/joint_policy.hpp"
#include "reid/keypoints/crop_joints.hpp"
#include "reid/keypoints/skeleton_joints.hpp"
#include "reid/pipeline/sps_pipeline.hpp"

namespace bench_configs {

using JS = reid::KinectV1;
using Options = reid::bench::Options<JS>;

template <class... Ts>
struct List {};

/// The gallery maker of reid::flann::FlannGallery (approximate, default setting: all joints indexed,
/// signatures that miss a joint matched by brute force, as reid_eval's --matcher flann).
struct Flann {
  static constexpr std::string_view kName = "flann";
  template <class P>
  [[nodiscard]] static auto make(const P&) {
    using Dist = std::decay_t<decltype(std::declval<const P&>().distance)>;
    return reid::flann::FlannGallery<typename P::value_type, typename P::joint_set, Dist>{};
  }
};

using JointPolicies = List<reid::TrackedJoints, reid::AllJoints, reid::NoHandsFeet<reid::TrackedJoints>>;
using Galleries = List<reid::bench::BruteForce, Flann>;
using Aggregators = List<reid::SingleFrame, reid::Vote>;

template <class T, class = void>
struct has_border_setting : std::false_type {};
template <class T>
struct has_border_setting<T, std::void_t<decltype(std::declval<T&>().setting.border)>> : std::true_type {};

template <class J>
constexpr const char* joint_name() {
  if constexpr (std::is_same_v<J, reid::TrackedJoints>) return "tj";
  if constexpr (std::is_same_v<J, reid::AllJoints>) return "aj";
  if constexpr (std::is_same_v<J, reid::NoHandsFeet<reid::TrackedJoints>>) return "nhf";
  if constexpr (std::is_same_v<J, reid::NoHandsFeet<reid::AllJoints>>) return "aj-nhf";
}

/// Hook on a registered fixture (e.g. a 3D descriptor's cloud stride); the default does nothing.
struct NoTweak {
  template <class B>
  void operator()(B&) const {}
};

template <class Source, class D, class J, class A, class Tweak, class... G>
void register_galleries(const std::string& base, const Options& o, const Tweak& tweak, List<G...>) {
  using P = reid::SpsPipeline<Source, D, reid::default_distance_t<D>, J, A>;
  (tweak(*reid::bench::register_pipeline<P, G>(base + "-" + std::string(G::kName) + "-" + std::string(A::kName), o)),
   ...);
}
template <class Source, class D, class J, class Tweak, class... A>
void register_aggregators(const std::string& base, const Options& o, const Tweak& tweak, List<A...>) {
  (register_galleries<Source, D, J, A>(base, o, tweak, Galleries{}), ...);
}
template <class Source, class D, class Tweak, class... J>
void register_joints(const std::string& name, const Options& o, const Tweak& tweak, List<J...>) {
  (register_aggregators<Source, D, J>(name + "-" + joint_name<J>(), o, tweak, Aggregators{}), ...);
}

/// Registers the 12 configurations of descriptor D on skeletons (3 joint policies x 2 galleries x 2
/// aggregators).
template <class D, class Tweak = NoTweak>
void register_descriptor(const std::string& name, const Options& o, const Tweak& tweak = {}) {
  register_joints<reid::SkeletonJoints<JS>, D>(name, o, tweak, JointPolicies{});
}

/// Joint policies of crops: the joints placed from the image (CropJoints) are all "tracked", so TJ
/// is AJ there; AJ and AJ without hands and feet, as reid_eval's crop methods.
using CropJointPolicies = List<reid::AllJoints, reid::NoHandsFeet<reid::AllJoints>>;

/// Windows that leave a small crop are described from a reflected border (reid_eval's crop methods).
template <class Tweak>
struct CropBorder {
  Tweak inner;
  template <class B>
  void operator()(B& b) const {
    if constexpr (has_border_setting<std::decay_t<decltype(b.pipeline.descriptor)>>::value)
      b.pipeline.descriptor.setting.border = reid::WindowBorder::kReflect101;
    inner(b);
  }
};

/// Registers the 8 crop configurations of 2D descriptor D (<name>-crop-aj / -crop-nhf x 2 galleries
/// x 2 aggregators): joints placed from the person crop (reid::CropJoints), for crop data sets such
/// as VIPeR or CAVIAR4REID that have no skeletons. On skeleton data they run too (the placement
/// ignores the skeleton); the skeleton configurations skip crop data ("the frame has no skeleton").
template <class D, class Tweak = NoTweak>
void register_crop_descriptor(const std::string& name, const Options& o, const Tweak& tweak = {}) {
  register_joints<reid::CropJoints<JS>, D>(name + "-crop", o, CropBorder<Tweak>{tweak}, CropJointPolicies{});
}

// One per translation unit (bench_configs_<family>.cpp).
void register_sift(const Options& o);
void register_surf(const Options& o);
void register_binary(const Options& o);  // BRIEF, ORB
void register_freak(const Options& o);
void register_custom(const Options& o);  // examples/custom_descriptor.hpp
void register_3d(const Options& o);      // FPFH, SHOT

}  // namespace bench_configs
