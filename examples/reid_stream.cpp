// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
//
// reid_stream: replays recorded people through the streaming re-identifier
// (reid/stream/reidentifier.hpp) and prints the decisions as they change, as a robot's
// perception node would see them: one frame of one tracked person at a time.
//
//   reid_stream [--demo] [--config FILE] [--pipeline NAME] [--every-frame]
//       The demo generator: people 0-4 enrolled from their gallery sequences, then tracks of
//       enrolled people and of a stranger (person 5) replayed at 30 frames a second, one person
//       leaving and coming back under a new track id.
//   reid_stream --utkinect DIR [--config FILE] [--every-frame]
//       UTKinect-Action3D skeletons (../shared/data/utkinect-joints), skeleton pipeline: gallery
//       from session e01 of subjects 1-9, then session e02 of every subject as one track each
//       (subject 10, not enrolled, is the stranger).
//
// The pipeline is picked at run time by name (--config's `pipeline:`, or --pipeline) through
// reid::runtime::with_pipeline: the replay loop below is compiled once per pipeline and runs
// without a virtual call. The open-set thresholds, the history and the timeout come from the
// configuration (io/stream_config.hpp); without --config the demo uses the values of
// kDemoConfig (or kUtkinectConfig) below.
// Output: one line per changed decision, "forgotten" lines for expired tracks, and one
// "summary" line per track (truth, final decision, the frame from which it was right).

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "reid/core/identity_book.hpp"
#include "reid/io/gallery_file.hpp"
#include "reid/io/stream_config.hpp"
#include "reid/io/utkinect.hpp"
#include "reid/runtime/pipelines.hpp"
#include "reid/stream/reidentifier.hpp"
#include "reid/synth/people.hpp"

namespace {

using JS = reid::KinectV1;
using reid::stream::TrackId;

/// The demo's configuration when no --config is given (open-set values measured on the demo:
/// see the report printed with --every-frame).
constexpr const char* kDemoConfig =
    "pipeline: sps-sift\n"
    "max_distance: .inf\n"
    "min_margin: 0.06\n"
    "history_frames: 15\n"
    "track_timeout: 0.5\n"
    "min_votes: 3\n"
    "min_share: 0.5\n";
/// The UTKinect run's configuration when no --config is given.
constexpr const char* kUtkinectConfig =
    "pipeline: skeleton\n"
    "max_distance: .inf\n"
    "min_margin: 0.1\n"
    "history_frames: 60\n"
    "track_timeout: 3.0\n"
    "min_votes: 10\n"
    "min_share: 0.5\n";

/// One frame of the replay: which track, when, the truth (empty: a stranger) and the frame.
struct Step {
  TrackId track = 0;
  double stamp = 0.0;
  int index = 0;  // frame number within the track
  reid::Frame<JS> frame;
};

std::string identity_text(const std::optional<reid::IdentityId>& id) {
  return id ? "person " + std::to_string(*id) : std::string("unknown");
}

/// What the summary says about one track.
struct TrackLog {
  std::optional<reid::IdentityId> truth;
  std::optional<reid::IdentityId> final_id;
  int frames = 0, failed = 0;
  int right = 0, wrong = 0, unknown = 0;  // frames by the track's decision after them
  int right_from = -1;  // first frame from which the decision stayed right (-1: never right at the end)
  bool ever_named = false;
};

/// The configuration recorded in a saved gallery file: the SPS pipeline's own config_name() (its
/// descriptor's setting values, keypoint source, joint policy, distance), else the run-time name.
template <class Policy, class = void>
struct has_pipeline_config : std::false_type {};
template <class Policy>
struct has_pipeline_config<Policy, std::void_t<decltype(std::declval<const Policy&>().pipeline.config_name())>>
    : std::true_type {};
template <class Policy>
std::string gallery_configuration(const Policy& policy, const std::string& name) {
  if constexpr (has_pipeline_config<Policy>::value)
    return policy.pipeline.config_name();
  else
    return "reid_stream:" + name;
}

/// The replay, compiled for one policy. `gallery_sequences` are (identity, frames) enrolled before
/// the replay; `steps` are replayed in order; `truth` gives each track's person.
template <class Policy>
int replay(Policy& policy, const reid::io::StreamConfig& cfg,
           const std::vector<std::pair<reid::IdentityId, std::vector<reid::Frame<JS>>>>& gallery_sequences,
           const std::vector<Step>& steps, const std::map<TrackId, std::optional<reid::IdentityId>>& truth,
           bool every_frame) {
  auto gallery = policy.make_gallery();
  // With `gallery: FILE` in the configuration: load it when it exists (a robot's restart), else
  // enrol and save it there (durably) for the next run. A file that cannot be loaded (corrupt, of
  // another pipeline) is an error that names it, and it is left as it is.
  const std::string conf = gallery_configuration(policy, cfg.pipeline);
  const bool load = !cfg.gallery.empty() && std::filesystem::exists(cfg.gallery);
  if (load) {
    reid::IdentityBook book;
    try {
      gallery = reid::io::load_gallery_as<decltype(gallery)>(cfg.gallery, conf, &book);
    } catch (const reid::Error& e) {
      std::fprintf(stderr, "reid_stream: cannot load the gallery: %s (the file is left as it is)\n", e.what());
      return 2;
    }
    std::printf("loaded gallery %s: %zu identities, %zu names\n", cfg.gallery.c_str(), gallery.identity_ids().size(),
                book.size());
  }
  // Enrol each gallery sequence through the policy (describe every frame, enrol them as one set).
  if (!load) {
    reid::IdentityBook book;
    typename Policy::scratch_type scratch;
    for (const auto& [id, frames] : gallery_sequences) {
      std::vector<typename Policy::probe_type> probes(frames.size());
      std::vector<const typename Policy::probe_type*> ok;
      for (std::size_t i = 0; i < frames.size(); ++i)
        if (policy.describe(frames[i], probes[i], scratch) == reid::Status::kOk) ok.push_back(&probes[i]);
      const reid::Status st = ok.empty() ? reid::Status::kNoUsableJoints : policy.enrol(gallery, id, ok);
      if (st != reid::Status::kOk) {
        std::fprintf(stderr, "reid_stream: cannot enrol person %lld: %s\n", static_cast<long long>(id),
                     reid::to_string(st));
        return 1;
      }
      std::printf("enrolled person %lld from %zu of %zu frames\n", static_cast<long long>(id), ok.size(),
                  frames.size());
      book.set(id, "person " + std::to_string(id), reid::IdentityBook::now_ns());
    }
    if (!cfg.gallery.empty()) {
      try {
        reid::io::save_gallery(cfg.gallery, gallery, conf, &book);
      } catch (const reid::Error& e) {
        std::fprintf(stderr, "reid_stream: cannot save the gallery: %s\n", e.what());
        return 2;
      }
      std::printf("saved gallery %s (%s)\n", cfg.gallery.c_str(), conf.c_str());
    }
  }
  reid::stream::Reidentifier<Policy> re(gallery, policy, cfg.stream_setting());
  std::map<TrackId, TrackLog> logs;
  double observe_ms = 0.0;
  for (const Step& s : steps) {
    (void)re.expire(s.stamp, [&](TrackId t) {
      std::printf("t=%.3f track %lld forgotten (not seen for %.1f s)\n", s.stamp, static_cast<long long>(t),
                  cfg.track_timeout);
    });
    const auto t0 = std::chrono::steady_clock::now();
    const auto o = re.observe(s.track, s.frame, s.stamp);
    observe_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    TrackLog& log = logs[s.track];
    log.truth = truth.at(s.track);
    ++log.frames;
    if (o.status != reid::Status::kOk) ++log.failed;
    const auto& a = o.answer;
    if (a.id) log.ever_named = true;
    const bool right = a.id == log.truth;
    ++(right ? log.right : a.id ? log.wrong : log.unknown);
    if (!right)
      log.right_from = -1;
    else if (log.right_from < 0)
      log.right_from = s.index;
    log.final_id = a.id;
    if (o.changed || every_frame) {
      std::printf("t=%.3f track %lld frame %d: %s", s.stamp, static_cast<long long>(s.track), s.index,
                  identity_text(a.id).c_str());
      if (!a.id) std::printf(" (%s)", std::string(to_string(a.outcome)).c_str());
      if (a.leader) std::printf(" leader %lld", static_cast<long long>(*a.leader));
      std::printf(" distance %.3f share %.2f margin %.2f votes %d/%d", a.distance, a.share, a.margin, a.votes,
                  a.voters);
      if (every_frame) {
        std::printf(" | frame: %s", o.status == reid::Status::kOk ? std::string(to_string(o.frame.outcome)).c_str()
                                                                  : reid::to_string(o.status));
        if (o.frame.nearest)
          std::printf(" nearest %lld at %.3f, second %.3f", static_cast<long long>(*o.frame.nearest), o.frame.distance,
                      o.frame.second);
      }
      std::printf("\n");
    }
  }
  std::printf("observed %zu frames in %.1f ms (%.3f ms a frame: describe, match, vote)\n", steps.size(), observe_ms,
              steps.empty() ? 0.0 : observe_ms / static_cast<double>(steps.size()));
  for (const auto& [track, log] : logs) {
    std::printf(
        "summary track=%lld truth=%s final=%s right_from_frame=%d ever_named=%s frames=%d failed=%d "
        "decisions right=%d wrong=%d unknown=%d\n",
        static_cast<long long>(track), log.truth ? std::to_string(*log.truth).c_str() : "stranger",
        log.final_id ? std::to_string(*log.final_id).c_str() : "unknown", log.right_from, log.ever_named ? "yes" : "no",
        log.frames, log.failed, log.right, log.wrong, log.unknown);
  }
  return 0;
}

/// A view of a rendered frame (kept alive by the caller).
reid::Frame<JS> view_of(const reid::synth::Frame& f) {
  reid::Frame<JS> v;
  v.colour = f.rgb.view();
  v.depth = reid::DepthView(f.depth);
  v.mask = f.mask.view();
  v.skeleton = &f.skeleton;
  v.camera = f.camera;
  return v;
}

int usage(const char* why) {
  if (why) std::fprintf(stderr, "reid_stream: %s\n", why);
  std::fprintf(why ? stderr : stdout,
               "usage: reid_stream [--demo | --utkinect DIR] [--config FILE] [--pipeline NAME] [--every-frame]\n"
               "pipelines: %s\n",
               reid::runtime::pipeline_list().c_str());
  return why ? 2 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::optional<std::string> config_path, pipeline, utkinect;
  bool every_frame = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::optional<std::string> {
      if (i + 1 >= argc) return std::nullopt;
      return std::string(argv[++i]);
    };
    if (a == "--demo") {
      continue;
    } else if (a == "--every-frame") {
      every_frame = true;
    } else if (a == "--help" || a == "-h") {
      return usage(nullptr);
    } else if (a == "--config" || a == "--pipeline" || a == "--utkinect") {
      const auto v = value();
      if (!v) return usage((a + " needs a value").c_str());
      (a == "--config" ? config_path : a == "--pipeline" ? pipeline : utkinect) = *v;
    } else {
      return usage(("unknown argument '" + a + "'").c_str());
    }
  }
  reid::io::StreamConfig cfg;
  try {
    cfg = config_path ? reid::io::read_stream_config(std::filesystem::path(*config_path))
                      : reid::io::parse_stream_config(utkinect ? kUtkinectConfig : kDemoConfig, "built-in");
  } catch (const reid::Error& e) {
    std::fprintf(stderr, "reid_stream: %s\n", e.what());
    return 2;
  }
  if (pipeline) cfg.pipeline = *pipeline;
  std::printf(
      "pipeline %s, max_distance %g, min_margin %g, history %d frames, timeout %g s, min_votes %d, "
      "min_share %g\n",
      cfg.pipeline.c_str(), static_cast<double>(cfg.max_distance), static_cast<double>(cfg.min_margin),
      cfg.history_frames, cfg.track_timeout, cfg.min_votes, static_cast<double>(cfg.min_share));

  std::vector<std::pair<reid::IdentityId, std::vector<reid::Frame<JS>>>> gallery;
  std::vector<Step> steps;
  std::map<TrackId, std::optional<reid::IdentityId>> truth;
  // Owners of what the views point to.
  std::vector<reid::synth::Frame> rendered;
  std::vector<std::vector<reid::io::UtkFrame>> rows;
  bool needs_images = true;

  if (!utkinect) {
    reid::synth::Setting gs;
    gs.identities = 6;
    gs.frames = 20;
    const reid::synth::Generator gen(gs);
    rendered.reserve(static_cast<std::size_t>(gs.identities * gs.frames * 2));
    for (int id = 0; id < 5; ++id) {  // person 5 is the stranger
      std::vector<reid::Frame<JS>> frames;
      for (int i = 0; i < gs.frames; ++i) {
        rendered.push_back(gen.frame(id, reid::synth::SequenceKind::kGallery, i));
        frames.push_back(view_of(rendered.back()));
      }
      gallery.emplace_back(id, std::move(frames));
    }
    std::map<std::pair<int, int>, std::size_t> probe;  // (person, index) -> rendered
    for (const int id : {0, 2, 3, 5})
      for (int i = 0; i < gs.frames; ++i) {
        rendered.push_back(gen.frame(id, reid::synth::SequenceKind::kProbe, i));
        probe[{id, i}] = rendered.size() - 1;
      }
    // Tracks: (track, person or stranger, first time step, frames in order).
    struct Plan {
      TrackId track;
      int person;
      bool stranger;
      int start;
      bool reversed;
    };
    const Plan plans[] = {{1, 0, false, 0, false},
                          {2, 3, false, 0, false},
                          {3, 5, true, 10, false},
                          {5, 2, false, 25, false},
                          {4, 0, false, 40, true}};  // person 0 back, walking the other way
    for (const Plan& p : plans) truth[p.track] = p.stranger ? std::nullopt : std::optional<reid::IdentityId>(p.person);
    for (int step = 0; step < 60; ++step)
      for (const Plan& p : plans) {
        const int k = step - p.start;
        if (k < 0 || k >= gs.frames) continue;
        const int index = p.reversed ? gs.frames - 1 - k : k;
        steps.push_back({p.track, step / 30.0, k, view_of(rendered[probe[{p.person, index}]])});
      }
  } else {
    needs_images = false;
    const std::filesystem::path dir(*utkinect);
    rows.reserve(20);
    try {
      for (int subject = 1; subject <= 10; ++subject)
        for (int session = 1; session <= 2; ++session) {
          char name[64];
          std::snprintf(name, sizeof name, "joints_s%02d_e%02d.txt", subject, session);
          rows.push_back(reid::io::read_utkinect_joints(dir / name));
        }
    } catch (const reid::Error& e) {
      std::fprintf(stderr, "reid_stream: %s\n", e.what());
      return 2;
    }
    const auto frame_of = [](const reid::io::UtkFrame& r) {
      reid::Frame<JS> f;
      f.skeleton = &r.skeleton;
      return f;
    };
    double offset = 0.0;
    for (int subject = 1; subject <= 10; ++subject) {
      const auto& e01 = rows[static_cast<std::size_t>((subject - 1) * 2)];
      const auto& e02 = rows[static_cast<std::size_t>((subject - 1) * 2 + 1)];
      if (subject <= 9) {
        std::vector<reid::Frame<JS>> frames;
        for (const auto& r : e01) frames.push_back(frame_of(r));
        gallery.emplace_back(subject, std::move(frames));
      }
      const TrackId track = 100 + subject;
      truth[track] = subject <= 9 ? std::optional<reid::IdentityId>(subject) : std::nullopt;
      int k = 0;
      for (const auto& r : e02) steps.push_back({track, offset + r.frame / 30.0, k++, frame_of(r)});
      offset = steps.back().stamp + 5.0;  // the next subject a few seconds later
    }
  }

  int rc = 0;
  const auto choice = reid::runtime::with_pipeline<JS>(cfg.pipeline, [&](auto& policy) {
    using P = std::decay_t<decltype(policy)>;
    if (P::kNeedsImages && !needs_images) {
      std::fprintf(stderr,
                   "reid_stream: pipeline '%s' needs colour images; the UTKinect files have skeletons only "
                   "(use pipeline: skeleton)\n",
                   cfg.pipeline.c_str());
      rc = 2;
      return;
    }
    rc = replay(policy, cfg, gallery, steps, truth, every_frame);
  });
  if (!choice) {
    std::fprintf(stderr, "reid_stream: %s\n", choice.error.c_str());
    return 2;
  }
  return rc;
}
