// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
//
// reid_eval's methods on the person's point cloud (cloud_method_list()): their pipelines, compiled
// here. Each is an SpsPipeline whose descriptor is a 3D policy (compute(FrameCloud&, ...)).

#include "reid/descriptors3d/colour_histogram.hpp"
#include "sps_methods_impl.hpp"

namespace reid_eval {

namespace {
template <class Desc, class JointPolicy>
using CloudSps = reid::SpsPipeline<SkeletonSource, Desc, reid::Bhattacharyya, JointPolicy, reid::Vote>;

template <class P>
SpsRunner cloud_runner(const std::string& name) {
  auto m = std::make_shared<SpsMethod<P>>();
  m->name = name;
  return runner_of(std::move(m));
}
}  // namespace

std::optional<SpsRunner> make_cloud_method(const std::string& name) {
  if (name == "hist-global") return cloud_runner<CloudSps<reid::GlobalRgbHistogram<8>, reid::WholePerson>>(name);
  if (name == "hist-local") return cloud_runner<CloudSps<reid::PartRgbHistograms<4>, reid::AllJoints>>(name);
  return std::nullopt;
}

}  // namespace reid_eval
