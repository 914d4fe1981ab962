// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// reid_eval's SPS methods: every descriptor x joint policy, each a pipeline fixed at compile time.
// This header holds the tables and names; the pipelines are instantiated in one translation unit per
// descriptor family (sps_*.cpp, from sps_methods_impl.hpp), so no unit compiles them all. A method
// is handed to reid_eval as an SpsRunner: its name and three calls into its compiled pipeline. The
// per-frame work inside a pipeline has no virtual call; reid_eval picks the pipeline at run time
// with one indirect call per frame and method. The keypoint source is the skeleton's joints when
// the data has skeletons, and joints placed from the image (reid::CropJoints) on person crops.

#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "evaluate.hpp"
#include "options.hpp"
#include "reid/descriptors/brief.hpp"
#include "reid/descriptors/colour.hpp"
#include "reid/descriptors/concat.hpp"
#include "reid/descriptors/freak.hpp"
#include "reid/descriptors/orb.hpp"
#include "reid/descriptors/sift.hpp"
#include "reid/descriptors/surf.hpp"
#include "reid/joints/joint_policy.hpp"

namespace reid_eval {

using JS = reid::KinectV1;

/// A descriptor of the method table: its name part and its type.
template <class D>
struct DescEntry {
  using type = D;
};
template <class J>
struct JointEntry {
  using type = J;
};

template <class... Ts>
struct TypeList {};

// The tables: names of each entry are given by name_of below, in the same order.
using Fused = reid::Concat<reid::Sift, reid::JointColour>;
using FusedOrb = reid::Concat<reid::Orb, reid::JointColour>;
using Brief = reid::Brief<256>;
/// The 2D descriptors of SPS Table I (ours, core-only) and the colour ones. Each has its own
/// translation unit (sps_*.cpp), so reid_eval compiles in parallel and no unit holds them all.
using Descriptors = TypeList<reid::Sift, reid::Surf, Brief, reid::Orb, reid::Freak, reid::JointColour, Fused, FusedOrb>;
using JointPolicies = TypeList<reid::TrackedJoints, reid::NoHandsFeet<reid::TrackedJoints>, reid::AllJoints,
                               reid::NoHandsFeet<reid::AllJoints>>;
/// On person crops every placed joint counts as tracked, so TJ equals AJ: only the AJ policies.
using CropJointPolicies = TypeList<reid::AllJoints, reid::NoHandsFeet<reid::AllJoints>>;

template <class D>
constexpr const char* descriptor_name() {
  if constexpr (std::is_same_v<D, reid::Sift>) return "sift";
  if constexpr (std::is_same_v<D, reid::Surf>) return "surf";
  if constexpr (std::is_same_v<D, Brief>) return "brief";
  if constexpr (std::is_same_v<D, reid::Orb>) return "orb";
  if constexpr (std::is_same_v<D, reid::Freak>) return "freak";
  if constexpr (std::is_same_v<D, reid::JointColour>) return "colour";
  if constexpr (std::is_same_v<D, Fused>) return "fused";
  if constexpr (std::is_same_v<D, FusedOrb>) return "fused-orb";
}
template <class D>
constexpr const char* descriptor_what() {
  if constexpr (std::is_same_v<D, reid::Sift>) return "SIFT (ours), Euclidean";
  if constexpr (std::is_same_v<D, reid::Surf>) return "SURF-64 (ours, oriented), Euclidean";
  if constexpr (std::is_same_v<D, Brief>) return "BRIEF-256 (ours), Hamming";
  if constexpr (std::is_same_v<D, reid::Orb>) return "ORB (ours, bit-identical to OpenCV's), Hamming";
  if constexpr (std::is_same_v<D, reid::Freak>) return "FREAK (ours, oriented), Hamming";
  if constexpr (std::is_same_v<D, reid::JointColour>) return "joint colour histograms (hue-saturation + brightness)";
  if constexpr (std::is_same_v<D, Fused>) return "SIFT + joint colour (Concat, 1:1)";
  if constexpr (std::is_same_v<D, FusedOrb>) return "ORB + joint colour (Concat, 1:1)";
}
template <class J>
constexpr const char* joint_suffix() {
  if constexpr (std::is_same_v<J, reid::TrackedJoints>) return "";
  if constexpr (std::is_same_v<J, reid::NoHandsFeet<reid::TrackedJoints>>) return "-nhf";
  if constexpr (std::is_same_v<J, reid::AllJoints>) return "-aj";
  if constexpr (std::is_same_v<J, reid::NoHandsFeet<reid::AllJoints>>) return "-aj-nhf";
}
template <class J>
constexpr const char* joint_what() {
  if constexpr (std::is_same_v<J, reid::TrackedJoints>) return "tracked joints (TJ)";
  if constexpr (std::is_same_v<J, reid::NoHandsFeet<reid::TrackedJoints>>) return "TJ without hands and feet (NHF)";
  if constexpr (std::is_same_v<J, reid::AllJoints>) return "all joints, symmetric substitution (AJ)";
  if constexpr (std::is_same_v<J, reid::NoHandsFeet<reid::AllJoints>>) return "AJ without hands and feet";
}

template <class D, class F, class... J>
void for_each_joint(F& f, TypeList<J...>) {
  (f(DescEntry<D>{}, JointEntry<J>{}), ...);
}
/// Calls f(DescEntry<D>{}) for every descriptor D of a list.
template <class F, class... D>
void for_each_descriptor(F& f, TypeList<D...>) {
  (f(DescEntry<D>{}), ...);
}
/// Calls f(JointEntry<J>{}) for every joint policy J of a list.
template <class F, class... J>
void for_each_joint_policy(F& f, TypeList<J...>) {
  (f(JointEntry<J>{}), ...);
}
/// Calls f(DescEntry<D>{}, JointEntry<J>{}) for every descriptor D and joint policy J of the tables.
template <class F, class... D, class JL>
void for_each_combo(F& f, TypeList<D...>, JL jl) {
  (for_each_joint<D>(f, jl), ...);
}

/// A method as reid_eval runs it: the calls into its compiled pipeline (sps_methods_impl.hpp).
struct SpsRunner {
  std::string name;
  /// Describes one frame (kept under `key` for the trials).
  std::function<void(const reid::Frame<JS>&, FrameKey)> extract;
  /// Sets the metric joint radius R of Eq. 1 (skeleton keypoints only; crops ignore it).
  std::function<void(float)> set_radius;
  /// Evaluates the described frames over the trials (brute force, or FLANN with --matcher flann).
  std::function<reid::eval::MethodResult(const std::vector<reid::datasets::Sequence>&, const reid::datasets::Protocol&,
                                         const std::vector<reid::datasets::Trial>&, const Options&)>
      evaluate;
};

/// The method called `full_name` whose descriptor is D, or nothing (defined in sps_methods_impl.hpp,
/// instantiated for each D of Descriptors in its sps_*.cpp).
template <class D>
std::optional<SpsRunner> make_sps_runner(const std::string& full_name, bool crops);

/// The SPS method names with their descriptions (what --help lists).
inline std::vector<MethodInfo> sps_method_list() {
  std::vector<MethodInfo> out;
  auto add = [&](auto d, auto j) {
    using D = typename decltype(d)::type;
    using J = typename decltype(j)::type;
    out.push_back({std::string("sps-") + descriptor_name<D>() + joint_suffix<J>(),
                   std::string("SPS, ") + descriptor_what<D>() + ", " + joint_what<J>(), true, false});
  };
  for_each_combo(add, Descriptors{}, JointPolicies{});
  for (const char* base : {"sps-colour-aj", "sps-fused-aj"})
    out.push_back({std::string(base) + "-kissme",
                   std::string("as ") + base +
                       ", matched with a KISSME metric learned on each trial's training people (VIPeR's other half)",
                   true, false});
  return out;
}

/// The methods on the person's point cloud (depth and mask): SPS Table I's 3D descriptors at the
/// joints' 3D points (TJ, and NHF as the paper runs them) and its colour-histogram baselines,
/// matched with the Bhattacharyya distance (their pipelines in sps_cloud.cpp; the person's cloud at
/// every second depth pixel in x and y).
std::vector<MethodInfo> cloud_method_list();
/// The names of cloud_method_list() that run on RGB-D data when no --method is given.
std::vector<std::string> default_cloud_methods();
/// The method called `name` of cloud_method_list(), or nothing (sps_cloud.cpp).
std::optional<SpsRunner> make_cloud_method(const std::string& name);

/// The method called `name` (one of sps_method_list()), with the skeleton's joints as keypoints,
/// or, when `crops` is set, joints placed from the image (CropJoints, AJ policies only, windows past
/// the border described from a reflected border). Empty when there is no such method.
inline std::optional<SpsRunner> make_sps_method(const std::string& full_name, bool crops) {
  std::optional<SpsRunner> out;
  auto try_desc = [&](auto d) {
    using D = typename decltype(d)::type;
    if (!out) out = make_sps_runner<D>(full_name, crops);
  };
  for_each_descriptor(try_desc, Descriptors{});
  if (!out && !crops) out = make_cloud_method(full_name);
  return out;
}

}  // namespace reid_eval
