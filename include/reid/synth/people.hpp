// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// reid's built-in synthetic RGB-D people: Kinect-like frames of textured, articulated people
// walking and turning in a room, with registered depth, a person mask and a 20-joint Kinect v1
// skeleton whose joint states come from the z-buffer. Needs only std, Eigen and reid core.
//
//   reid::synth::Generator gen({/*identities=*/10});
//   for (reid::IdentityId id = 0; id < 10; ++id)
//     for (int i = 0; i < gen.setting().frames; ++i) {
//       const reid::synth::Frame f = gen.frame(id, reid::synth::SequenceKind::kGallery, i);
//       // f.rgb, f.depth, f.mask, f.skeleton, f.camera
//     }

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "reid/core/assert.hpp"
#include "reid/core/camera.hpp"
#include "reid/core/identity_scores.hpp"
#include "reid/core/image_view.hpp"
#include "reid/core/joint_set.hpp"
#include "reid/core/skeleton.hpp"
#include "reid/synth/detail/body.hpp"
#include "reid/synth/detail/look.hpp"
#include "reid/synth/detail/noise.hpp"
#include "reid/synth/detail/random.hpp"
#include "reid/synth/detail/raster.hpp"
#include "reid/synth/detail/scene.hpp"
#include "reid/synth/detail/shading.hpp"

namespace reid::synth {

/// What to generate. Every knob has a default; the defaults give a Kinect v1 at 640x480.
struct Setting {
  int identities = 10;               ///< N distinct people, ids 0..N-1
  int width = 640, height = 480;     ///< image size; the focal length scales with the width (525 px at 640)
  int frames = 20;                   ///< frames per sequence
  std::uint64_t seed = 42;           ///< everything is a function of the seed
  bool illumination_change = false;  ///< probe sequences get another gain, colour cast, tone curve and light direction
  bool occlusion = false;            ///< probe sequences get a counter or pillar in front of part of the body
  bool back_views = false;           ///< probe sequences may turn away from the camera (views the gallery never shows)
  float near_m = 1.6f;               ///< paths stay farther than this (feet leave the image below ~2 m)
  float far_m = 3.5f;                ///< gallery sequences start here (SPS: the tracker is poor beyond 3.5 m)
  float path_length_m = 2.0f;        ///< distance walked per sequence (the gait phase follows it)
  float camera_height_m = 0.95f;     ///< level camera at this height above the floor (a robot's sensor)
  float rgb_noise = 2.0f;            ///< standard deviation of the colour noise, grey levels
  float depth_noise = 1.2e-3f;       ///< k of the depth noise sigma = k z^2 (metres)
  bool background_depth = true;  ///< measure the room (floor, walls) too; false leaves 0 off the person and occluder
};

/// Which of the two sequences of an identity.
enum class SequenceKind { kGallery, kProbe };

/// One rendered RGB-D frame of one person.
struct Frame {
  Image rgb;  ///< PixelFormat::kRGB8, width x height
  /// Metres along the optical axis (z), quantised to 1 mm, with noise growing as z^2;
  /// 0 = no measurement (only off the person when Setting::background_depth is false).
  DepthImage depth;
  Image mask;  ///< PixelFormat::kGray8: 255 where the person is visible, 0 elsewhere (also under the occluder)
  /// Joints in the camera frame (metres, x right, y down, z forward), exact (no tracker noise);
  /// Left/Right are the person's own sides. States: kTracked when visible, kInferred when
  /// hidden by another body part or the occluder, kNotTracked when the joint projects outside
  /// the image (its position is still given). `pixel` holds the projection.
  Skeleton<KinectV1> skeleton;
  PinholeCamera camera;  ///< intrinsics of this image (registered: T_rgb_depth is the identity)
  IdentityId identity = 0;
  SequenceKind kind = SequenceKind::kGallery;
  int index = 0;
};

/// Renders the frames of a synthetic re-identification data set on demand. Each identity has
/// its own body (height, widths, limb lengths and thicknesses, gait) and clothes (shirt and
/// trousers with their own colours and patterns, a front print, skin, hair, shoes). Gallery
/// sequences walk towards the camera, frontal or diagonal, from `far_m`; probe sequences enter
/// from a side of the image in profile and turn towards or away from the camera.
///
/// A frame is made in three stages, each in its own detail header: rasterising (raster.hpp:
/// the z-buffer and the joint states), shading (shading.hpp: albedo, light, tone, the room and
/// the contact shadow) and sensor noise (noise.hpp).
///
/// Thread-safe: frame() is const and keeps no state, so concurrent calls are safe. The
/// constructor renders the empty room once per lighting (a few MB at 640x480).
class Generator {
 public:
  explicit Generator(Setting s = {}) : setting_(s) {
    REID_CHECK(s.identities > 0 && s.width > 0 && s.height > 0 && s.frames > 0,
               "reid: synth::Setting needs positive identities, width, height and frames");
    REID_CHECK(s.near_m > 0.5f && s.far_m > s.near_m + 0.5f, "reid: synth::Setting needs 0.5 < near_m < far_m - 0.5");
    camera_.fx = camera_.fy = 525.f * static_cast<float>(s.width) / 640.f;
    camera_.cx = 0.5f * static_cast<float>(s.width) - 0.5f;
    camera_.cy = 0.5f * static_cast<float>(s.height) - 0.5f;
    camera_.width = s.width;
    camera_.height = s.height;
    screen_ = detail::Screen(camera_);
    room_ = detail::make_room(s.seed, s.camera_height_m, s.far_m, 0.5f * static_cast<float>(s.width) / camera_.fx);
    light_[0] = detail::base_lighting(s.seed);
    light_[1] = s.illumination_change ? detail::changed_lighting(s.seed) : light_[0];
    tone_[0].build(light_[0]);
    tone_[1].build(light_[1]);
    std::vector<detail::Look> looks;
    for (int i = 0; i < s.identities; ++i) {
      // Person i depends on persons 0..i-1 only (it must differ from them), not on N.
      detail::Rng r(detail::hash_keys(s.seed, kPersonKey, static_cast<std::uint64_t>(i)));
      Person p;
      for (int attempt = 0; attempt < 64; ++attempt) {
        p.body = detail::make_body(r);
        const bool twin = std::any_of(people_.begin(), people_.end(), [&](const Person& o) {
          return detail::body_difference(o.body, p.body) < 0.015f;
        });
        if (!twin) break;
      }
      p.look = detail::make_look(r, looks);
      p.body.long_hair = r.chance(0.3f);
      looks.push_back(p.look);
      people_.push_back(p);
    }
    for (int li = 0; li < (s.illumination_change ? 2 : 1); ++li) {
      const bool first = background_depth_.empty();  // the room's depth does not depend on the light
      detail::render_room(screen_, room_, light_[static_cast<std::size_t>(li)], tone_[static_cast<std::size_t>(li)],
                          background_rgb_[static_cast<std::size_t>(li)], first ? &background_depth_ : nullptr);
    }
    detail::Rng nr(detail::hash_keys(s.seed, kNoiseKey));
    noise_ = detail::SensorNoise(nr, s.rgb_noise, s.depth_noise);
  }

  [[nodiscard]] const Setting& setting() const noexcept { return setting_; }
  /// The camera every frame is rendered with.
  [[nodiscard]] const PinholeCamera& camera() const noexcept { return camera_; }

  /// Renders frame `index` (0..frames-1) of the gallery or probe sequence of identity `id`
  /// (0..identities-1). The same (setting, id, kind, index) gives the same bytes in any call order.
  [[nodiscard]] Frame frame(IdentityId id, SequenceKind kind, int index) const {
    Frame f;
    frame(id, kind, index, f);
    return f;
  }

  /// The same, rendered into `f`, whose image buffers are reused (saves the page faults of
  /// fresh allocations when a loop renders many frames).
  void frame(IdentityId id, SequenceKind kind, int index, Frame& f) const {
    REID_CHECK(id >= 0 && id < static_cast<IdentityId>(setting_.identities), "reid: synth identity out of range");
    REID_CHECK(index >= 0 && index < setting_.frames, "reid: synth frame index out of range");
    using detail::Vec3;
    const int W = setting_.width, H = setting_.height;
    const std::size_t N = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
    const bool probe = kind == SequenceKind::kProbe;
    const int li = probe && setting_.illumination_change ? 1 : 0;
    const Person& person = people_[static_cast<std::size_t>(id)];
    const std::uint64_t kind_key = probe ? 1u : 0u;

    // Where the person is: the sequence's path at this frame.
    detail::Rng path_rng(detail::hash_keys(setting_.seed, kPathKey, static_cast<std::uint64_t>(id), kind_key));
    detail::PathLimits lim;
    lim.near_m = setting_.near_m;
    lim.far_m = setting_.far_m;
    lim.length_m = setting_.path_length_m;
    lim.half_tan = 0.5f * static_cast<float>(W) / camera_.fx;
    lim.turn_away = setting_.back_views;
    detail::Path path = probe ? detail::probe_path(path_rng, lim) : detail::gallery_path(path_rng, lim);
    path.phase0 = path_rng.uniform(0.f, 2.f * detail::kPi);
    const float s = setting_.frames > 1 ? static_cast<float>(index) / static_cast<float>(setting_.frames - 1) : 0.f;
    const float ell = s * path.length;
    float px, pz, psi;
    path.at(ell, px, pz, psi);
    detail::Placement pl;
    pl.root = Vec3(px, room_.floor_y, pz);
    pl.phase = path.phase0 + 2.f * detail::kPi * ell / person.body.stride;
    pl.heading = psi + 0.04f * std::sin(pl.phase);
    const detail::Pose pose = detail::make_pose(person.body, pl);
    detail::Occluder occ;
    if (probe && setting_.occlusion) {
      detail::Rng occ_rng(detail::hash_keys(setting_.seed, kOccluderKey, static_cast<std::uint64_t>(id)));
      occ = detail::make_occluder(occ_rng, path, room_);
    }

    f.identity = id;
    f.kind = kind;
    f.index = index;
    f.camera = camera_;
    f.skeleton = Skeleton<KinectV1>{};
    f.rgb.width = f.mask.width = f.depth.width = W;
    f.rgb.height = f.mask.height = f.depth.height = H;
    f.rgb.format = PixelFormat::kRGB8;
    f.mask.format = PixelFormat::kGray8;
    f.rgb.pixels = background_rgb_[static_cast<std::size_t>(li)];
    f.mask.pixels.assign(N, 0);
    if (setting_.background_depth) {
      f.depth.metres = background_depth_;
    } else {
      f.depth.metres.assign(N, 0.f);
    }

    // Rasterising: the nearest surface at every pixel near the person.
    detail::ZBuffer zb;
    detail::rasterise(screen_, pose, occ, zb);

    // Shading: a soft contact shadow on the floor around the feet, then the visible surfaces.
    detail::floor_shadow(screen_, room_.floor_y, background_depth_, zb, pose, f.rgb.pixels);
    detail::shade_visible(screen_, zb, pose, occ, person.look, person.body, light_[static_cast<std::size_t>(li)],
                          tone_[static_cast<std::size_t>(li)], {f.rgb.pixels, f.depth.metres, f.mask.pixels});

    // Sensor noise on every pixel: the generator's noise tables read from an offset drawn from
    // (seed, id, kind, index), so frames differ and each frame is reproducible.
    detail::Rng noise_rng(detail::hash_keys(setting_.seed, kNoiseKey, static_cast<std::uint64_t>(id), kind_key,
                                            static_cast<std::uint64_t>(index)));
    const std::size_t colour_offset = detail::SensorNoise::offset(noise_rng);
    const std::size_t depth_offset = detail::SensorNoise::offset(noise_rng);
    noise_.add_colour(f.rgb.pixels, colour_offset);
    noise_.add_depth(f.depth.metres, depth_offset);

    detail::joint_states(screen_, pose, zb, f.skeleton);
  }

 private:
  static constexpr std::uint64_t kPersonKey = 0x9E0F1Eu, kPathKey = 0x9A7Bu, kOccluderKey = 0x0CC1u,
                                 kNoiseKey = 0x9015Eu;

  struct Person {
    detail::BodyShape body;
    detail::Look look;
  };

  Setting setting_;
  PinholeCamera camera_;
  detail::Screen screen_;
  detail::Room room_;
  std::array<detail::Lighting, 2> light_;
  std::array<detail::ToneCurve, 2> tone_;
  std::vector<Person> people_;
  std::array<std::vector<std::uint8_t>, 2> background_rgb_;
  std::vector<float> background_depth_;
  detail::SensorNoise noise_;
};

}  // namespace reid::synth
