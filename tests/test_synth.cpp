// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <thread>
#include <vector>

#include "reid/core/assert.hpp"
#include "reid/synth/people.hpp"

namespace {

using reid::JointState;
using reid::KinectV1;
using reid::synth::Frame;
using reid::synth::Generator;
using reid::synth::SequenceKind;
using reid::synth::Setting;

Setting small_setting() {
  Setting s;
  s.width = 320;
  s.height = 240;
  return s;
}

std::size_t count_mask(const Frame& f) {
  return static_cast<std::size_t>(std::count(f.mask.pixels.begin(), f.mask.pixels.end(), std::uint8_t{255}));
}

bool on_mask(const Frame& f, const Eigen::Vector2f& uv) {
  const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
  if (u < 0 || v < 0 || u >= f.mask.width || v >= f.mask.height) return false;
  return f.mask.pixels[static_cast<std::size_t>(v) * static_cast<std::size_t>(f.mask.width) +
                       static_cast<std::size_t>(u)] == 255;
}

/// Colour statistics of the masked pixels in a box around the chest (between Spine and
/// ShoulderCenter, 8 cm either side of the spine).
struct TorsoStats {
  std::size_t pixels = 0;
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  float grey_std = 0.f;
};

TorsoStats torso_stats(const Frame& f) {
  TorsoStats st;
  const Eigen::Vector3f a = f.skeleton.position[KinectV1::kSpine], b = f.skeleton.position[KinectV1::kShoulderCenter];
  const auto pa = f.camera.project(a), pb = f.camera.project(b);
  if (!pa || !pb) return st;
  const float half = f.camera.fx * 0.08f / (0.5f * (a.z() + b.z()));
  const int u0 = static_cast<int>(std::min(pa->x(), pb->x()) - half),
            u1 = static_cast<int>(std::max(pa->x(), pb->x()) + half);
  const int v0 = static_cast<int>(std::min(pa->y(), pb->y())), v1 = static_cast<int>(std::max(pa->y(), pb->y()));
  double g = 0, g2 = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int v = std::max(v0, 0); v <= std::min(v1, f.rgb.height - 1); ++v)
    for (int u = std::max(u0, 0); u <= std::min(u1, f.rgb.width - 1); ++u) {
      const std::size_t i =
          static_cast<std::size_t>(v) * static_cast<std::size_t>(f.rgb.width) + static_cast<std::size_t>(u);
      if (f.mask.pixels[i] != 255) continue;
      const std::uint8_t* p = f.rgb.pixels.data() + 3 * i;
      sum += Eigen::Vector3d(p[0], p[1], p[2]);
      const double grey = f.rgb.view().gray(u, v);
      g += grey;
      g2 += grey * grey;
      ++st.pixels;
    }
  if (st.pixels == 0) return st;
  const double n = static_cast<double>(st.pixels);
  st.mean = (sum / n).cast<float>();
  st.grey_std = static_cast<float>(std::sqrt(std::max(0.0, g2 / n - (g / n) * (g / n))));
  return st;
}

double mean_grey(const Frame& f) {
  double s = 0;
  for (std::uint8_t p : f.rgb.pixels) s += p;
  return s / static_cast<double>(f.rgb.pixels.size());
}

// ---- the primitive ----------------------------------------------------------------------------

TEST(SynthRoundCone, RayHitsMatchABruteForceMarchThroughTheHullOfTwoBalls) {
  using reid::synth::detail::RoundCone;
  reid::synth::detail::Rng r(7);
  int checked = 0, disagree = 0, hits = 0;
  for (int c = 0; c < 40; ++c) {
    const float ra = r.uniform(0.02f, 0.2f), rb = r.uniform(0.02f, 0.2f);
    const float h = c % 10 == 0 ? 0.f : r.uniform(0.f, 0.5f);  // includes spheres and nested balls
    const RoundCone cone = RoundCone::make(ra, rb, h);
    for (int k = 0; k < 30; ++k) {
      // A ray from a point 1 m away towards a random point near the cone.
      const Eigen::Vector3f target(r.uniform(-0.25f, 0.25f), r.uniform(-0.25f, 0.25f), r.uniform(-0.25f, h + 0.25f));
      Eigen::Vector3f dir(r.normal(), r.normal(), r.normal());
      dir.normalize();
      const Eigen::Vector3f o = target - dir * 1.f;
      const float scale = r.uniform(0.5f, 2.f);  // the direction need not be unit length
      const auto hit = reid::synth::detail::intersect(cone, o, dir * scale);
      float march = std::numeric_limits<float>::infinity();
      for (float t = 0.f; t < 1.6f; t += 0.001f)
        if (reid::synth::detail::inside_by_sampling(cone, o + t * dir, 200)) {
          march = t;
          break;
        }
      ++checked;
      hits += std::isfinite(hit.t);
      const float analytic = hit.t * scale;  // back to metres
      const bool both_miss = !std::isfinite(analytic) && !std::isfinite(march);
      if (!both_miss && !(std::fabs(analytic - march) < 0.003f)) ++disagree;
    }
  }
  // Grazing rays may disagree within the march's resolution; anything else is a bug.
  EXPECT_LE(disagree, checked / 200) << disagree << " of " << checked;
  EXPECT_GT(hits, checked / 4);  // not vacuous
  EXPECT_LT(hits, checked * 3 / 4);
}

// ---- determinism, sizes, formats ----------------------------------------------------------------

TEST(SynthGenerator, SameKeysGiveTheSameBytesInAnyOrder) {
  Setting s = small_setting();
  s.occlusion = s.illumination_change = true;
  const Generator g(s);
  const Frame a = g.frame(3, SequenceKind::kProbe, 7);
  const Frame other = g.frame(1, SequenceKind::kGallery, 2);
  const Frame b = Generator(s).frame(3, SequenceKind::kProbe, 7);
  const Frame c = g.frame(3, SequenceKind::kProbe, 7);
  for (const Frame* f : {&b, &c}) {
    EXPECT_EQ(a.rgb.pixels, f->rgb.pixels);
    EXPECT_EQ(a.depth.metres, f->depth.metres);
    EXPECT_EQ(a.mask.pixels, f->mask.pixels);
    for (int j = 0; j < KinectV1::kCount; ++j) {
      EXPECT_EQ(a.skeleton.position[static_cast<std::size_t>(j)], f->skeleton.position[static_cast<std::size_t>(j)]);
      EXPECT_EQ(a.skeleton.state[static_cast<std::size_t>(j)], f->skeleton.state[static_cast<std::size_t>(j)]);
    }
  }
  EXPECT_NE(a.rgb.pixels, other.rgb.pixels);
}

TEST(SynthGenerator, ConcurrentCallsGiveTheSameBytesAsSequentialOnes) {
  const Generator g(small_setting());
  std::vector<Frame> seq, par(4);
  for (int k = 0; k < 4; ++k) seq.push_back(g.frame(k, SequenceKind::kProbe, 3 * k));
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&g, &par, k] { par[static_cast<std::size_t>(k)] = g.frame(k, SequenceKind::kProbe, 3 * k); });
  for (std::thread& t : threads) t.join();
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(seq[k].rgb.pixels, par[k].rgb.pixels);
    EXPECT_EQ(seq[k].depth.metres, par[k].depth.metres);
  }
}

TEST(SynthGenerator, RenderingIntoAFrameReusesItAndGivesTheSameBytes) {
  const Generator g(small_setting());
  Frame f = g.frame(2, SequenceKind::kGallery, 0);
  const std::uint8_t* buffer = f.rgb.pixels.data();
  g.frame(5, SequenceKind::kProbe, 11, f);
  EXPECT_EQ(f.rgb.pixels.data(), buffer);
  const Frame fresh = g.frame(5, SequenceKind::kProbe, 11);
  EXPECT_EQ(f.rgb.pixels, fresh.rgb.pixels);
  EXPECT_EQ(f.mask.pixels, fresh.mask.pixels);
  EXPECT_EQ(f.depth.metres, fresh.depth.metres);
  EXPECT_EQ(f.skeleton.state, fresh.skeleton.state);
  EXPECT_EQ(f.identity, 5);
  EXPECT_EQ(f.index, 11);
}

TEST(SynthGenerator, DifferentSeedsGiveDifferentPeopleAndFrames) {
  Setting s = small_setting();
  const Frame a = Generator(s).frame(0, SequenceKind::kGallery, 0);
  s.seed += 1;
  const Frame b = Generator(s).frame(0, SequenceKind::kGallery, 0);
  EXPECT_NE(a.rgb.pixels, b.rgb.pixels);
  EXPECT_NE(a.skeleton.position[KinectV1::kHead], b.skeleton.position[KinectV1::kHead]);
}

TEST(SynthGenerator, NoiseDiffersBetweenFramesOfTheSameScene) {
  const Generator g(small_setting());
  const Frame a = g.frame(0, SequenceKind::kGallery, 0), b = g.frame(0, SequenceKind::kGallery, 1);
  // The top-left corner is ceiling in both frames: only the sensor noise can differ there.
  int differ = 0;
  for (int v = 0; v < 10; ++v)
    for (int u = 0; u < 10; ++u) differ += a.rgb.view().pixel(u, v)[0] != b.rgb.view().pixel(u, v)[0];
  EXPECT_GT(differ, 20);
}

TEST(SynthGenerator, ImagesHaveTheSettingSizesAndFormatsAndTheCameraScalesWithThem) {
  for (int w : {320, 640, 1280}) {
    Setting s;
    s.identities = 2;
    s.width = w;
    s.height = w * 3 / 4;
    const Frame f = Generator(s).frame(1, SequenceKind::kProbe, 4);
    EXPECT_EQ(f.rgb.width, w);
    EXPECT_EQ(f.rgb.height, w * 3 / 4);
    EXPECT_EQ(f.rgb.format, reid::PixelFormat::kRGB8);
    EXPECT_EQ(f.rgb.pixels.size(), static_cast<std::size_t>(w * w * 3 / 4 * 3));
    EXPECT_EQ(f.mask.format, reid::PixelFormat::kGray8);
    EXPECT_EQ(f.mask.pixels.size(), static_cast<std::size_t>(w * w * 3 / 4));
    EXPECT_EQ(f.depth.width, w);
    EXPECT_EQ(f.depth.metres.size(), static_cast<std::size_t>(w * w * 3 / 4));
    EXPECT_FLOAT_EQ(f.camera.fx, 525.f * static_cast<float>(w) / 640.f);
    EXPECT_EQ(f.camera.width, w);
    EXPECT_EQ(f.identity, 1);
    EXPECT_EQ(f.kind, SequenceKind::kProbe);
    EXPECT_EQ(f.index, 4);
    if (w == 1280) {  // the same scene at twice the resolution: the camera is PinholeCamera::scaled(2)
      const reid::PinholeCamera ref = reid::PinholeCamera{}.scaled(2.f);
      EXPECT_FLOAT_EQ(f.camera.cx, ref.cx);
      EXPECT_FLOAT_EQ(f.camera.cy, ref.cy);
    }
  }
}

TEST(SynthGenerator, TheMaskGrowsWithTheSquareOfTheResolution) {
  Setting s;
  s.identities = 1;
  const std::size_t a = count_mask(Generator(s).frame(0, SequenceKind::kGallery, 3));
  s.width = 1280;
  s.height = 960;
  const std::size_t b = count_mask(Generator(s).frame(0, SequenceKind::kGallery, 3));
  EXPECT_NEAR(static_cast<double>(b) / static_cast<double>(a), 4.0, 0.25);
}

TEST(SynthGenerator, OutOfRangeArgumentsAreProgrammerErrors) {
  const Generator g(small_setting());
  EXPECT_THROW((void)g.frame(-1, SequenceKind::kGallery, 0), reid::AssertionError);
  EXPECT_THROW((void)g.frame(10, SequenceKind::kGallery, 0), reid::AssertionError);
  EXPECT_THROW((void)g.frame(0, SequenceKind::kGallery, 20), reid::AssertionError);
  Setting bad;
  bad.identities = 0;
  EXPECT_THROW(Generator{bad}, reid::AssertionError);
}

// ---- mask, depth, skeleton ------------------------------------------------------------------------

TEST(SynthGenerator, MaskIsNonEmptyAndDepthIsFiniteAndInRangeOnIt) {
  const Generator g(small_setting());
  for (reid::IdentityId id = 0; id < 10; id += 3)
    for (SequenceKind k : {SequenceKind::kGallery, SequenceKind::kProbe})
      for (int i = 0; i < 20; i += 6) {
        const Frame f = g.frame(id, k, i);
        EXPECT_GT(count_mask(f), 500u) << id << " " << i;
        for (std::size_t p = 0; p < f.mask.pixels.size(); ++p) {
          const float z = f.depth.metres[p];
          if (f.mask.pixels[p] == 255) {
            ASSERT_TRUE(std::isfinite(z));
            ASSERT_GT(z, 1.f);
            ASSERT_LT(z, 4.5f);
          } else {
            ASSERT_TRUE(std::isfinite(z));
            ASSERT_GE(z, 0.f);
          }
        }
      }
}

TEST(SynthGenerator, DepthOnTheMaskMatchesTheSkeletonsDistance) {
  const Generator g(small_setting());
  const Frame f = g.frame(2, SequenceKind::kGallery, 5);
  const float hip_z = f.skeleton.position[KinectV1::kHipCenter].z();
  double s = 0;
  for (std::size_t p = 0; p < f.mask.pixels.size(); ++p)
    if (f.mask.pixels[p] == 255) s += std::fabs(f.depth.metres[p] - hip_z);
  EXPECT_LT(s / static_cast<double>(count_mask(f)), 0.25);  // a body is a few decimetres deep
}

TEST(SynthGenerator, WithoutBackgroundDepthOnlyThePersonIsMeasured) {
  Setting s = small_setting();
  s.background_depth = false;
  const Frame f = Generator(s).frame(0, SequenceKind::kGallery, 0);
  for (std::size_t p = 0; p < f.mask.pixels.size(); ++p) EXPECT_EQ(f.mask.pixels[p] == 255, f.depth.metres[p] > 0.f);
}

TEST(SynthGenerator, TrackedTorsoJointsLandOnMaskPixelsAndMostTrackedJointsDo) {
  const Generator g(small_setting());
  int tracked = 0, on = 0;
  for (reid::IdentityId id = 0; id < 10; ++id)
    for (SequenceKind k : {SequenceKind::kGallery, SequenceKind::kProbe})
      for (int i = 0; i < 20; i += 4) {
        const Frame f = g.frame(id, k, i);
        for (int j : {KinectV1::kHipCenter, KinectV1::kSpine, KinectV1::kShoulderCenter, KinectV1::kHead})
          if (f.skeleton.tracked(j)) {
            EXPECT_TRUE(on_mask(f, f.skeleton.pixel[static_cast<std::size_t>(j)])) << id << " " << i;
          }
        for (int j = 0; j < KinectV1::kCount; ++j) {
          if (!f.skeleton.tracked(j)) continue;
          ++tracked;
          on += on_mask(f, f.skeleton.pixel[static_cast<std::size_t>(j)]);
        }
      }
  EXPECT_GT(on, tracked * 95 / 100) << on << " of " << tracked;
}

TEST(SynthGenerator, JointStatesFollowVisibility) {
  Setting s = small_setting();
  s.occlusion = true;
  const Generator g(s);
  for (reid::IdentityId id = 0; id < 10; ++id)
    for (SequenceKind k : {SequenceKind::kGallery, SequenceKind::kProbe})
      for (int i = 0; i < 20; i += 3) {
        const Frame f = g.frame(id, k, i);
        for (int j = 0; j < KinectV1::kCount; ++j) {
          const std::size_t js = static_cast<std::size_t>(j);
          ASSERT_TRUE(f.skeleton.has_position(j));
          const auto uv = f.camera.project(f.skeleton.position[js]);
          ASSERT_TRUE(uv.has_value());
          const bool inside = f.camera.inside(*uv);
          EXPECT_EQ(f.skeleton.state[js] == JointState::kNotTracked, !inside) << id << " " << i << " " << j;
          if (f.skeleton.state[js] == JointState::kInferred) {
            // Something is in front of a hidden joint: its pixel's depth is nearer than the joint.
            const int u = static_cast<int>(std::lround(uv->x())), v = static_cast<int>(std::lround(uv->y()));
            EXPECT_LT(f.depth.at(u, v), f.skeleton.position[js].z()) << id << " " << i << " " << j;
          }
        }
      }
}

TEST(SynthGenerator, TurningSidewaysHidesJointsBehindTheBody) {
  const Generator g(small_setting());
  int frames_with_hidden = 0, probe_frames = 0;
  for (reid::IdentityId id = 0; id < 10; ++id)
    for (int i = 0; i < 20; ++i) {
      const Frame f = g.frame(id, SequenceKind::kProbe, i);  // no occluder: only self-occlusion
      ++probe_frames;
      frames_with_hidden += std::count(f.skeleton.state.begin(), f.skeleton.state.end(), JointState::kInferred) > 0;
    }
  EXPECT_GT(frames_with_hidden, probe_frames / 5) << frames_with_hidden << " of " << probe_frames;
}

TEST(SynthGenerator, JointsLeaveTheImageNearItsBorders) {
  const Generator g(small_setting());
  int frames_outside = 0;
  for (reid::IdentityId id = 0; id < 10; ++id)
    for (SequenceKind k : {SequenceKind::kGallery, SequenceKind::kProbe})
      for (int i : {0, 19}) {
        const Frame f = g.frame(id, k, i);
        frames_outside += std::count(f.skeleton.state.begin(), f.skeleton.state.end(), JointState::kNotTracked) > 0;
      }
  EXPECT_GT(frames_outside, 3);
  // A person close to the camera has the feet below the image (the vertical field of view).
  Setting s = small_setting();
  s.near_m = 1.0f;
  s.far_m = 1.6f;
  const Frame f = Generator(s).frame(0, SequenceKind::kGallery, 19);
  EXPECT_EQ(f.skeleton.state[KinectV1::kFootLeft], JointState::kNotTracked);
  EXPECT_EQ(f.skeleton.state[KinectV1::kFootRight], JointState::kNotTracked);
  EXPECT_TRUE(f.skeleton.has_position(KinectV1::kFootLeft));
}

TEST(SynthGenerator, FeetStayOnTheFloor) {
  const Setting s = small_setting();
  const Generator g(s);
  for (reid::IdentityId id : {0, 4, 7})
    for (int i = 0; i < 20; ++i) {
      const Frame f = g.frame(id, SequenceKind::kGallery, i);
      float lowest = 1e9f;  // height above the floor of the lowest ankle or foot joint
      for (int j : {KinectV1::kAnkleLeft, KinectV1::kAnkleRight, KinectV1::kFootLeft, KinectV1::kFootRight})
        lowest = std::min(lowest, s.camera_height_m - f.skeleton.position[static_cast<std::size_t>(j)].y());
      EXPECT_GT(lowest, 0.02f);
      EXPECT_LT(lowest, 0.12f);  // one foot is always on the floor
    }
}

// ---- bodies and motion ----------------------------------------------------------------------------

TEST(SynthGenerator, IdentitiesHaveDistinctBodyDimensions) {
  const Generator g(small_setting());
  std::vector<Eigen::Vector4f> dims;  // torso, shoulder width, leg, arm
  for (reid::IdentityId id = 0; id < 10; ++id) {
    const auto& p = g.frame(id, SequenceKind::kGallery, 0).skeleton.position;
    auto len = [&p](int a, int b) { return (p[static_cast<std::size_t>(a)] - p[static_cast<std::size_t>(b)]).norm(); };
    dims.emplace_back(
        len(KinectV1::kHead, KinectV1::kHipCenter), len(KinectV1::kShoulderLeft, KinectV1::kShoulderRight),
        len(KinectV1::kHipLeft, KinectV1::kKneeLeft) + len(KinectV1::kKneeLeft, KinectV1::kAnkleLeft),
        len(KinectV1::kShoulderLeft, KinectV1::kElbowLeft) + len(KinectV1::kElbowLeft, KinectV1::kWristLeft));
  }
  for (int k = 0; k < 4; ++k) {
    float lo = 1e9f, hi = -1e9f;
    for (const auto& d : dims) {
      lo = std::min(lo, d[k]);
      hi = std::max(hi, d[k]);
    }
    EXPECT_GT(hi - lo, 0.02f) << k;
  }
  for (std::size_t a = 0; a < dims.size(); ++a)
    for (std::size_t b = a + 1; b < dims.size(); ++b)
      EXPECT_GT((dims[a] - dims[b]).cwiseAbs().maxCoeff(), 0.01f) << a << " " << b;
}

TEST(SynthGenerator, WalkingSwingsTheLegsBackAndForth) {
  const Generator g(small_setting());
  int sign_changes = 0;
  float previous = 0.f;
  for (int i = 0; i < 20; ++i) {
    const Frame f = g.frame(5, SequenceKind::kGallery, i);
    const auto& p = f.skeleton.position;
    // Forward (towards the camera) distance between the ankles.
    const float d = p[KinectV1::kAnkleRight].z() - p[KinectV1::kAnkleLeft].z();
    if (i > 0 && (d > 0.f) != (previous > 0.f)) ++sign_changes;
    previous = d;
  }
  EXPECT_GE(sign_changes, 2);
}

TEST(SynthGenerator, GalleryWalksTowardsTheCameraAndProbesTurnAcross) {
  const Generator g(small_setting());
  auto facing = [](const Frame& f) {  // angle of the shoulder line to the image plane
    const Eigen::Vector3f d =
        f.skeleton.position[KinectV1::kShoulderRight] - f.skeleton.position[KinectV1::kShoulderLeft];
    return std::atan2(std::fabs(d.z()), std::fabs(d.x()));
  };
  int gallery_frontal = 0, gallery = 0, probe_profile = 0, probe = 0;
  for (reid::IdentityId id = 0; id < 10; ++id) {
    const Frame g0 = g.frame(id, SequenceKind::kGallery, 0), g1 = g.frame(id, SequenceKind::kGallery, 19);
    EXPECT_LT(g1.skeleton.position[KinectV1::kHipCenter].z(), g0.skeleton.position[KinectV1::kHipCenter].z() - 1.f);
    for (int i = 0; i < 20; i += 2) {
      ++gallery;
      gallery_frontal += facing(g.frame(id, SequenceKind::kGallery, i)) < 0.7f;
      ++probe;
      probe_profile += facing(g.frame(id, SequenceKind::kProbe, i)) > 0.9f;
    }
    // The probe person turns: the heading changes by more than 45 degrees over the sequence.
    const Frame p0 = g.frame(id, SequenceKind::kProbe, 0), p1 = g.frame(id, SequenceKind::kProbe, 19);
    auto heading = [](const Frame& f) {
      const Eigen::Vector3f d =
          f.skeleton.position[KinectV1::kShoulderRight] - f.skeleton.position[KinectV1::kShoulderLeft];
      return std::atan2(d.z(), d.x());
    };
    float turn = std::fabs(heading(p1) - heading(p0));
    turn = std::min(turn, 2.f * 3.14159265f - turn);
    EXPECT_GT(turn, 0.8f) << id;
  }
  EXPECT_GT(gallery_frontal, gallery * 9 / 10);
  EXPECT_GT(probe_profile, probe / 4);
}

// ---- appearance ------------------------------------------------------------------------------------

TEST(SynthGenerator, IdentitiesDifferInTorsoColourForMostPairs) {
  const Generator g(small_setting());
  std::vector<Eigen::Vector3f> mean;
  for (reid::IdentityId id = 0; id < 10; ++id) mean.push_back(torso_stats(g.frame(id, SequenceKind::kGallery, 2)).mean);
  int pairs = 0, distinct = 0;
  for (std::size_t a = 0; a < mean.size(); ++a)
    for (std::size_t b = a + 1; b < mean.size(); ++b) {
      ++pairs;
      distinct += (mean[a] - mean[b]).norm() > 15.f;
    }
  EXPECT_GE(distinct, pairs * 8 / 10) << distinct << " of " << pairs;
}

TEST(SynthGenerator, TorsoColourOfAnIdentityIsStableAcrossFrames) {
  const Generator g(small_setting());
  std::vector<Eigen::Vector3f> first, later;
  for (reid::IdentityId id = 0; id < 10; ++id) {
    first.push_back(torso_stats(g.frame(id, SequenceKind::kGallery, 2)).mean);
    later.push_back(torso_stats(g.frame(id, SequenceKind::kGallery, 9)).mean);
  }
  int nearest_is_self = 0;
  for (std::size_t a = 0; a < 10; ++a) {
    std::size_t best = 0;
    for (std::size_t b = 1; b < 10; ++b)
      if ((later[a] - first[b]).norm() < (later[a] - first[best]).norm()) best = b;
    nearest_is_self += best == a;
    EXPECT_LT((later[a] - first[a]).norm(), 30.f) << a;
  }
  EXPECT_GE(nearest_is_self, 8);
}

TEST(SynthGenerator, ClothingIsTexturedNotFlat) {
  Setting s;
  s.identities = 10;
  const Generator g(s);
  // A flat colour under this lighting varies by the sensor noise and the slow shading only.
  for (reid::IdentityId id = 0; id < 10; ++id) {
    const TorsoStats t = torso_stats(g.frame(id, SequenceKind::kGallery, 2));
    ASSERT_GT(t.pixels, 200u);
    EXPECT_GT(t.grey_std, 3.f * s.rgb_noise + 6.f) << id;
  }
}

TEST(SynthGenerator, IlluminationChangeAltersProbeColoursButNotGeometry) {
  Setting s = small_setting();
  const Generator plain(s);
  s.illumination_change = true;
  const Generator changed(s);
  for (reid::IdentityId id : {0, 5}) {
    const Frame a = plain.frame(id, SequenceKind::kProbe, 8), b = changed.frame(id, SequenceKind::kProbe, 8);
    EXPECT_EQ(a.mask.pixels, b.mask.pixels);
    EXPECT_GT(std::fabs(mean_grey(a) - mean_grey(b)), 15.0);
    // The colour balance changes too: the red / blue ratio of the image moves.
    auto red_blue = [](const Frame& f) {
      double r = 1, b = 1;
      for (std::size_t p = 0; p < f.rgb.pixels.size(); p += 3) {
        r += f.rgb.pixels[p];
        b += f.rgb.pixels[p + 2];
      }
      return std::log(r / b);
    };
    EXPECT_GT(std::fabs(red_blue(a) - red_blue(b)), 0.1);
    // The gallery is not affected.
    EXPECT_EQ(plain.frame(id, SequenceKind::kGallery, 8).rgb.pixels,
              changed.frame(id, SequenceKind::kGallery, 8).rgb.pixels);
  }
}

TEST(SynthGenerator, OccluderHidesPartOfTheProbePerson) {
  Setting s = small_setting();
  const Generator plain(s);
  s.occlusion = true;
  const Generator occluded(s);
  for (reid::IdentityId id = 0; id < 10; ++id) {
    double hidden_max = 0;
    bool some_joint_hidden = false;
    for (int i = 0; i < 20; i += 2) {
      const Frame a = plain.frame(id, SequenceKind::kProbe, i), b = occluded.frame(id, SequenceKind::kProbe, i);
      std::size_t only_b = 0;
      for (std::size_t p = 0; p < a.mask.pixels.size(); ++p)
        only_b += b.mask.pixels[p] == 255 && a.mask.pixels[p] != 255;
      EXPECT_EQ(only_b, 0u);  // the occluder only removes pixels of the person
      const double na = static_cast<double>(count_mask(a)), nb = static_cast<double>(count_mask(b));
      hidden_max = std::max(hidden_max, 1.0 - nb / na);
      for (int j = 0; j < KinectV1::kCount; ++j)
        some_joint_hidden |=
            a.skeleton.tracked(j) && b.skeleton.state[static_cast<std::size_t>(j)] == JointState::kInferred;
    }
    EXPECT_GT(hidden_max, 0.12) << id;
    EXPECT_TRUE(some_joint_hidden) << id;
    EXPECT_EQ(plain.frame(id, SequenceKind::kGallery, 4).mask.pixels,
              occluded.frame(id, SequenceKind::kGallery, 4).mask.pixels);
  }
}

// ---- pinned output ------------------------------------------------------------------------------

/// FNV-1a 64 over raw bytes, chained through `h`.
std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 0xCBF29CE484222325ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001B3ull;
  return h;
}

/// Hashes of the four outputs of a frame (floats by their bit patterns, NaN included).
struct FrameHashes {
  std::uint64_t rgb, depth, mask, skeleton;
};

FrameHashes hashes(const Frame& f) {
  FrameHashes h{};
  h.rgb = fnv1a(f.rgb.pixels.data(), f.rgb.pixels.size());
  h.depth = fnv1a(f.depth.metres.data(), f.depth.metres.size() * sizeof(float));
  h.mask = fnv1a(f.mask.pixels.data(), f.mask.pixels.size());
  std::uint64_t s = 0xCBF29CE484222325ull;
  for (std::size_t j = 0; j < static_cast<std::size_t>(KinectV1::kCount); ++j) {
    s = fnv1a(f.skeleton.position[j].data(), 3 * sizeof(float), s);
    s = fnv1a(f.skeleton.pixel[j].data(), 2 * sizeof(float), s);
    s = fnv1a(&f.skeleton.state[j], sizeof(JointState), s);
  }
  h.skeleton = s;
  return h;
}

// The demo's figures and the README's numbers come from these frames: a refactoring of the
// renderer must leave every byte as it was. The hashes were taken from the renderer before
// people.hpp was split into detail/ (g++ 12, x86-64 SSE2; -O0 and -O3 agree). Floating-point
// results may legitimately differ with FMA contraction (-march=native), another libm or another
// compiler (clang 14 rounds some of the shading differently), so the pin holds only where it was
// taken: g++ is the compiler of the README test command, which always runs it.
TEST(SynthGenerator, RenderedFramesAreBitIdenticalToThePinnedHashes) {
#if !defined(__x86_64__) || defined(__FMA__) || !defined(__GLIBC__) || !defined(__GNUC__) || defined(__clang__)
  GTEST_SKIP() << "the pinned hashes were taken with g++ on x86-64 without FMA, with glibc's libm";
#endif
  struct Case {
    const char* what;
    Setting setting;
    reid::IdentityId id;
    SequenceKind kind;
    int index;
    FrameHashes expected;
  };
  Setting hard = small_setting();
  hard.illumination_change = hard.occlusion = hard.back_views = true;
  Setting no_background = small_setting();
  no_background.background_depth = false;
  no_background.seed = 7;
  const Case cases[] = {
      {"default 640x480, gallery",
       Setting{},
       0,
       SequenceKind::kGallery,
       0,
       {0xF71443FAB38A6A25ull, 0x2820FBE03FA0300Cull, 0x2242558E4D64E9E8ull, 0xA6B6FFFDF03E2AB0ull}},
      {"default 640x480, probe",
       Setting{},
       9,
       SequenceKind::kProbe,
       10,
       {0x36F500767E556AFFull, 0x67CDCB1978C18D08ull, 0x49983C62177A20BEull, 0xB9155C2313E2A673ull}},
      {"hard 320x240, probe",
       hard,
       3,
       SequenceKind::kProbe,
       7,
       {0x2AD73F9703521BFBull, 0x7FCCD0977B8FB0ADull, 0xC5825BDB9ECD97CDull, 0x03CF2D80662DCC85ull}},
      {"no background depth, seed 7",
       no_background,
       5,
       SequenceKind::kProbe,
       19,
       {0xAB89CCB4BFC4AE4Eull, 0x9367F2DAFFB10DD0ull, 0x601F5E0B9ECB49DDull, 0x8EB7F9F043F287CCull}},
  };
  for (const Case& c : cases) {
    const FrameHashes h = hashes(Generator(c.setting).frame(c.id, c.kind, c.index));
    EXPECT_EQ(h.rgb, c.expected.rgb) << c.what << ": colour";
    EXPECT_EQ(h.depth, c.expected.depth) << c.what << ": depth";
    EXPECT_EQ(h.mask, c.expected.mask) << c.what << ": mask";
    EXPECT_EQ(h.skeleton, c.expected.skeleton) << c.what << ": skeleton";
  }
}

}  // namespace
