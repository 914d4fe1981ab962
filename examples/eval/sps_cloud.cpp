// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
//
// reid_eval's methods on the person's point cloud (cloud_method_list()): their pipelines, compiled
// here. Each is an SpsPipeline whose descriptor is a 3D policy (compute(FrameCloud&, ...)), at the
// skeleton's joints.

#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "reid/descriptors3d/colour_histogram.hpp"
#include "reid/descriptors3d/fpfh.hpp"
#include "reid/descriptors3d/pfh.hpp"
#include "reid/descriptors3d/shot.hpp"
#include "sps_methods_impl.hpp"

namespace reid_eval {

namespace {

/// A 3D descriptor of the table: its name part, its description.
template <class D>
struct Cloud3D {
  using type = D;
  const char* name;
  const char* what;
};

/// SPS Table I's 3D descriptors, each with TJ and NHF (default distance: Euclidean).
auto cloud_descriptors() {
  return std::make_tuple(Cloud3D<reid::Pfh>{"pfh", "PFH (ours, equal to PCL's PFHEstimation), R = 0.10 m"},
                         Cloud3D<reid::PfhRgb>{"pfhrgb", "PFHRGB (ours, equal to PCL's PFHRGBEstimation)"},
                         Cloud3D<reid::Fpfh>{"fpfh", "FPFH (ours, equal to PCL's FPFHEstimation)"},
                         Cloud3D<reid::Shot>{"shot", "SHOT (ours, equal to PCL's SHOTEstimation)"},
                         Cloud3D<reid::ShotRgb>{"shotrgb", "SHOTRGB (ours, equal to PCL's SHOTColorEstimation)"});
}
using CloudJointPolicies = TypeList<reid::TrackedJoints, reid::NoHandsFeet<reid::TrackedJoints>>;

template <class F>
void for_each_cloud_method(F&& f) {
  std::apply(
      [&](auto... d) {
        auto one = [&](auto entry) {
          auto per_joint = [&](auto j) { f(entry, j); };
          for_each_joint_policy(per_joint, CloudJointPolicies{});
        };
        (one(d), ...);
      },
      cloud_descriptors());
}

/// The person's cloud of a 3D method: every second depth pixel in x and y (a quarter of the points,
/// a 320x240 cloud from a 640x480 sensor). PFH's cost grows with the square of the points within R
/// (4 million pairs a joint on a full-resolution demo person, 120 ms a frame; FPFH 460 ms): at a
/// quarter of the points the demo's whole table runs in minutes, and R keeps its metric meaning.
constexpr int kCloudStride = 2;

template <class P>
SpsRunner cloud_runner(const std::string& name) {
  auto m = std::make_shared<SpsMethod<P>>();
  m->name = name;
  m->scratch.cloud.setting.cloud.stride = kCloudStride;
  return runner_of(std::move(m));
}

template <class Desc, class JointPolicy>
using HistSps = reid::SpsPipeline<SkeletonSource, Desc, reid::Bhattacharyya, JointPolicy, reid::Vote>;

}  // namespace

std::vector<MethodInfo> cloud_method_list() {
  std::vector<MethodInfo> out;
  for_each_cloud_method([&](auto d, auto j) {
    using J = typename decltype(j)::type;
    out.push_back({std::string("sps-") + d.name + joint_suffix<J>(),
                   std::string("SPS, ") + d.what + ", " + joint_what<J>(), false, true, true});
  });
  out.push_back({"hist-global", "global RGB histogram of the person's points (8 bins a channel), Bhattacharyya", true,
                 true, true});
  out.push_back({"hist-local",
                 "RGB histograms of the body parts (points nearest each joint, 4 bins a channel), Bhattacharyya, AJ",
                 true, true, true});
  return out;
}

std::vector<std::string> default_cloud_methods() {
  std::vector<std::string> out;
  for_each_cloud_method([&](auto d, auto j) {
    using J = typename decltype(j)::type;
    if (std::is_same_v<J, reid::NoHandsFeet<reid::TrackedJoints>>) out.push_back(std::string("sps-") + d.name + "-nhf");
  });
  out.emplace_back("hist-global");
  out.emplace_back("hist-local");
  return out;
}

std::optional<SpsRunner> make_cloud_method(const std::string& name) {
  std::optional<SpsRunner> out;
  for_each_cloud_method([&](auto d, auto j) {
    using D = typename decltype(d)::type;
    using J = typename decltype(j)::type;
    if (!out && name == std::string("sps-") + d.name + joint_suffix<J>())
      out = cloud_runner<Sps<SkeletonSource, D, J>>(name);
  });
  if (out) return out;
  if (name == "hist-global") return cloud_runner<HistSps<reid::GlobalRgbHistogram<8>, reid::WholePerson>>(name);
  if (name == "hist-local") return cloud_runner<HistSps<reid::PartRgbHistograms<4>, reid::AllJoints>>(name);
  return std::nullopt;
}

}  // namespace reid_eval
