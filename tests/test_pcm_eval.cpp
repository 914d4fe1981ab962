// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// The PCM pipeline with the library's own stages (ModelBuilder, PcmGallery) end to end on the demo, as
// reid_eval --method pcm runs it, and the ground plane estimated from the depth frames' floor points.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "reid/pcm/cloud_ground_plane.hpp"
#include "reid/pcm/model_builder.hpp"
#include "reid/pcm/pcm_gallery.hpp"
#include "reid/pcm/pipeline.hpp"
#include "reid/synth/people.hpp"

namespace {

using reid::KinectV1;
using reid::Status;
using Frame1 = reid::Frame<KinectV1>;

const reid::synth::Generator& demo() {
  static const reid::synth::Generator g([] {
    reid::synth::Setting s;
    s.identities = 4;
    s.frames = 8;
    return s;
  }());
  return g;
}

std::vector<reid::synth::Frame> demo_frames(reid::IdentityId id, reid::synth::SequenceKind kind, int n, int first = 0,
                                            int step = 1) {
  std::vector<reid::synth::Frame> out;
  for (int i = 0; i < n; ++i) out.push_back(demo().frame(static_cast<int>(id), kind, first + i * step));
  return out;
}

Frame1 view(const reid::synth::Frame& d, bool with_floor) {
  Frame1 f;
  f.colour = d.rgb.view();
  f.depth = reid::DepthView(d.depth);
  f.mask = d.mask.view();
  f.skeleton = &d.skeleton;
  f.camera = d.camera;
  if (with_floor) f.ground_plane = reid::GroundPlane(0.f, -1.f, 0.f, demo().setting().camera_height_m);
  return f;
}

std::vector<Frame1> views(const std::vector<reid::synth::Frame>& d, bool with_floor = true) {
  std::vector<Frame1> out;
  for (const auto& f : d) out.push_back(view(f, with_floor));
  return out;
}

using LibraryPipeline = reid::pcm::PcmPipeline<KinectV1, reid::pcm::ModelBuilder, reid::pcm::PcmGallery>;

TEST(PcmPipelineWithLibraryStages, PipelineAndGalleryHeadersCompileTogetherAndReidentifyTheDemo) {
  // pipeline.hpp and pcm_gallery.hpp both defined reid::pcm::PcmMatch: no program could use both.
  LibraryPipeline p;
  p.cloud_source.setting.stride = 2;
  std::vector<std::vector<reid::synth::Frame>> kept;
  for (reid::IdentityId id = 0; id < 4; ++id) {
    kept.push_back(demo_frames(id, reid::synth::SequenceKind::kGallery, 4, 0, 2));  // frames 0 2 4 6
    const auto r = p.enrol(id, views(kept.back()));
    ASSERT_EQ(r.pcm, Status::kOk) << id;
    ASSERT_EQ(r.warped, 4u) << id;
  }
  ASSERT_EQ(p.gallery().size(), 4u);
  int pcm_right = 0, fused_right = 0, frames = 0;
  reid::pcm::PcmMatch m;
  LibraryPipeline::Workspace ws;
  for (reid::IdentityId id = 0; id < 4; ++id) {
    // Held-out frames of the same walk (1 3 5): the model holds the surface they show. (The demo's
    // probe sequences walk in profile past a gallery seen from the front: a model of the front cannot
    // hold a side view, and reid_eval's figures show what that costs.)
    const auto probe = demo_frames(id, reid::synth::SequenceKind::kGallery, 3, 1, 2);
    for (const auto& f : probe) {
      p.match(view(f, true), m, ws);
      ASSERT_EQ(m.pcm.status, Status::kOk);
      ASSERT_EQ(m.fused.status, Status::kOk);
      ++frames;
      pcm_right += m.pcm.best() == std::optional<reid::IdentityId>(id) ? 1 : 0;
      fused_right += m.fused.best() == std::optional<reid::IdentityId>(id) ? 1 : 0;
    }
  }
  // Chance is 1 in 4; the demo's bodies differ in shape.
  EXPECT_GE(pcm_right, frames * 3 / 4);
  EXPECT_GE(fused_right, frames * 3 / 4);
}

// The demo room's floor is y = camera height in the camera frame (y down): normal (0, -1, 0) up,
// offset camera_height_m. Stated tolerance: 1 degree and 1 cm (the rendered depth is exact; the
// floor's points are a few metres away).
void expect_demo_floor(const reid::pcm::GroundPlaneFit& fit) {
  ASSERT_EQ(fit.quality, reid::pcm::PlaneQuality::kFitted);
  const float angle = std::acos(std::min(1.f, fit.plane.normal.dot(Eigen::Vector3f(0.f, -1.f, 0.f))));
  EXPECT_LT(angle, 1.f * 3.14159265f / 180.f);
  EXPECT_NEAR(fit.plane.offset, demo().setting().camera_height_m, 0.01f);
  EXPECT_GE(fit.inliers, 200u);
}

TEST(CloudGroundPlane, FindsTheDemoFloorFromTheDepthOffThePersonMask) {
  const auto frames = demo_frames(2, reid::synth::SequenceKind::kGallery, 3);
  auto acc = reid::pcm::CloudGroundPlane{}.start<KinectV1>();
  for (const auto& f : frames) acc.add(view(f, false));
  expect_demo_floor(acc.result());
}

TEST(CloudGroundPlane, FindsTheFloorFromOneFrameWithoutSkeletonOrMask) {
  const auto frames = demo_frames(1, reid::synth::SequenceKind::kProbe, 1);
  Frame1 f = view(frames[0], false);
  f.skeleton = nullptr;  // up hint: the camera's
  f.mask = reid::ImageView{};
  auto acc = reid::pcm::CloudGroundPlane{}.start<KinectV1>();
  acc.add(f);
  expect_demo_floor(acc.result());
}

TEST(CloudGroundPlane, NoDepthOrPersonOnlyDepthGivesNoPlaneNotAGuess) {
  auto acc = reid::pcm::CloudGroundPlane{}.start<KinectV1>();
  EXPECT_EQ(acc.result().status(), Status::kNoGroundPlane);  // nothing fed
  const auto frames = demo_frames(0, reid::synth::SequenceKind::kGallery, 1);
  Frame1 no_depth = view(frames[0], false);
  no_depth.depth = reid::DepthView{};
  acc.add(no_depth);
  EXPECT_EQ(acc.result().status(), Status::kNoGroundPlane);
  // Depth of the person alone (the mask covers every reading): no floor in view.
  reid::synth::Frame only = frames[0];
  for (std::size_t i = 0; i < only.depth.metres.size(); ++i) {
    const int u = static_cast<int>(i % static_cast<std::size_t>(only.depth.width));
    const int v = static_cast<int>(i / static_cast<std::size_t>(only.depth.width));
    if (*only.mask.view().pixel(u, v) == 0) only.depth.metres[i] = 0.f;
  }
  acc.add(view(only, false));
  EXPECT_EQ(acc.result().status(), Status::kNoGroundPlane);
}

}  // namespace
