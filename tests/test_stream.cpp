// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// The streaming re-identifier (stream/reidentifier.hpp), its policies (stream/policies.hpp), the
// runtime choice of a pipeline (runtime/pipelines.hpp) and the parameter file (io/stream_config.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "reid/io/stream_config.hpp"
#include "reid/runtime/pipelines.hpp"
#include "reid/stream/policies.hpp"
#include "reid/stream/reidentifier.hpp"
#include "reid/synth/people.hpp"

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// ---- a policy over hand-made scores: a "frame" is the scores (or a failure) -------------------------

struct ScoreFrame {
  reid::Status status = reid::Status::kOk;
  reid::IdentityScores scores;
};

/// Gallery of the score policy: counts what was enrolled.
struct CountingGallery {
  std::vector<reid::IdentityId> enrolled;
  reid::Status enrol(reid::IdentityId id, const reid::IdentityScores& /*probe*/) {
    enrolled.push_back(id);
    return reid::Status::kOk;
  }
};

struct ScorePolicy {
  using frame_type = ScoreFrame;
  using probe_type = reid::IdentityScores;
  using gallery_type = CountingGallery;
  struct scratch_type {};
  reid::Status describe(const ScoreFrame& f, reid::IdentityScores& out, scratch_type&) const {
    if (f.status != reid::Status::kOk) return f.status;
    out = f.scores;
    return reid::Status::kOk;
  }
  template <class G>
  reid::Status match(const G&, const reid::IdentityScores& p, reid::IdentityScores& out, scratch_type&) const {
    out = p;
    return out.status;
  }
  template <class G>
  reid::Status enrol(G& g, reid::IdentityId id, const std::vector<const reid::IdentityScores*>& probes) const {
    for (const auto* p : probes) (void)g.enrol(id, *p);
    return reid::Status::kOk;
  }
};

/// A frame whose nearest identity is `id` at distance `d` among identities 1..3 (others at 1.0).
ScoreFrame near(reid::IdentityId id, float d = 0.2f) {
  ScoreFrame f;
  for (reid::IdentityId i = 1; i <= 3; ++i) {
    f.scores.ids.push_back(i);
    f.scores.scores.push_back(i == id ? d : 1.f);
  }
  return f;
}
ScoreFrame failed(reid::Status s) {
  ScoreFrame f;
  f.status = s;
  return f;
}

using ScoreReid = reid::stream::Reidentifier<ScorePolicy>;

reid::stream::Setting setting(int history = 30, int min_votes = 1) {
  reid::stream::Setting s;
  s.history_frames = history;
  s.min_votes = min_votes;
  return s;
}

TEST(Stream, RunningVoteNamesTheMajorityWithItsShareAndMargin) {
  CountingGallery g;
  ScoreReid re(g, {}, setting());
  reid::stream::Observation o;
  for (const reid::IdentityId id : {1, 1, 2, 1}) o = re.observe(7, near(id));
  ASSERT_TRUE(o.answer.known());
  EXPECT_EQ(*o.answer.id, 1);
  EXPECT_EQ(o.answer.votes, 3);
  EXPECT_EQ(o.answer.voters, 4);
  EXPECT_FLOAT_EQ(o.answer.share, 0.75f);
  EXPECT_FLOAT_EQ(o.answer.margin, 0.5f);  // (3 - 1) / 4
  EXPECT_FLOAT_EQ(o.answer.distance, 0.2f);
  // The last frame's own answer is the open-set decision of its scores.
  ASSERT_TRUE(o.frame.known());
  EXPECT_EQ(*o.frame.id, 1);
}

TEST(Stream, EqualVotesGoToTheSmallerMeanDistanceButTheTrackStaysUnknown) {
  CountingGallery g;
  ScoreReid re(g, {}, setting());
  (void)re.observe(1, near(2, 0.3f));
  const auto o = re.observe(1, near(3, 0.1f));
  EXPECT_EQ(*o.answer.leader, 3);
  EXPECT_FALSE(o.answer.known());
  EXPECT_EQ(o.answer.outcome, reid::stream::TrackOutcome::kSplitVote);
  EXPECT_FLOAT_EQ(o.answer.margin, 0.f);
}

TEST(Stream, TrackNamesNobodyBeforeMinVotes) {
  CountingGallery g;
  ScoreReid re(g, {}, setting(30, 3));
  EXPECT_EQ(re.observe(1, near(2)).answer.outcome, reid::stream::TrackOutcome::kTooFewVotes);
  EXPECT_FALSE(re.observe(1, near(2)).answer.known());
  const auto o = re.observe(1, near(2));
  ASSERT_TRUE(o.answer.known());
  EXPECT_EQ(*o.answer.id, 2);
  EXPECT_FLOAT_EQ(o.answer.share, 1.f);
}

TEST(Stream, FramesTooFarVoteUnknownAndAStrangersTrackStaysUnknown) {
  CountingGallery g;
  auto s = setting();
  s.frame_rule.max_distance = 0.5f;
  ScoreReid re(g, {}, s);
  reid::stream::Observation o;
  for (int i = 0; i < 5; ++i) o = re.observe(4, near(1 + i % 2, 0.8f));  // nearest, but too far
  EXPECT_EQ(o.frame.outcome, reid::OpenSetOutcome::kTooFar);
  EXPECT_FALSE(o.frame.id.has_value());
  EXPECT_EQ(o.answer.outcome, reid::stream::TrackOutcome::kUnknownMajority);
  EXPECT_EQ(o.answer.unknown_votes, 5);
  EXPECT_FALSE(o.answer.id.has_value());
  // Two close frames do not outvote three unknown ones.
  (void)re.observe(4, near(1, 0.1f));
  o = re.observe(4, near(1, 0.1f));
  EXPECT_EQ(o.answer.outcome, reid::stream::TrackOutcome::kUnknownMajority);
}

TEST(Stream, AmbiguousFramesAreUnknownAtTheFrameAndTrackLevels) {
  CountingGallery g;
  auto s = setting();
  s.frame_rule.min_margin = 0.3f;
  ScoreReid re(g, {}, s);
  reid::stream::Observation o;
  for (int i = 0; i < 3; ++i) o = re.observe(1, near(2, 0.9f));  // margin 0.1 to the others at 1.0
  EXPECT_EQ(o.frame.outcome, reid::OpenSetOutcome::kAmbiguous);
  EXPECT_EQ(*o.frame.nearest, 2);
  EXPECT_FALSE(o.answer.known());
}

TEST(Stream, ShareBelowTheMinimumIsASplitVote) {
  CountingGallery g;
  auto s = setting();
  s.min_share = 0.6f;
  ScoreReid re(g, {}, s);
  reid::stream::Observation o;
  for (const reid::IdentityId id : {1, 1, 2, 3}) o = re.observe(1, near(id));  // 1 leads with 0.5
  EXPECT_EQ(*o.answer.leader, 1);
  EXPECT_EQ(o.answer.outcome, reid::stream::TrackOutcome::kSplitVote);
}

TEST(Stream, TheVoteCoversOnlyTheLastHistoryFrames) {
  CountingGallery g;
  ScoreReid re(g, {}, setting(3));
  reid::stream::Observation o;
  for (const reid::IdentityId id : {1, 1, 1, 1, 2, 2}) o = re.observe(1, near(id));
  EXPECT_EQ(o.answer.voters, 3);
  EXPECT_EQ(*o.answer.id, 2);  // 1, 2, 2 in the window
  EXPECT_EQ(re.kept_probes(1), 3u);
}

TEST(Stream, TheVoteCoversOnlyTheLastHistorySeconds) {
  CountingGallery g;
  auto s = setting();
  s.history_seconds = 1.0;
  s.track_timeout_s = 100.0;
  ScoreReid re(g, {}, s);
  for (int i = 0; i < 5; ++i) (void)re.observe(1, near(1), 0.1 * i);  // t = 0 .. 0.4
  auto o = re.observe(1, near(2), 1.2);                               // window (0.2, 1.2]
  EXPECT_EQ(o.answer.voters, 4);
  o = re.observe(1, near(2), 2.0);  // window: 1.2 and 2.0
  EXPECT_EQ(o.answer.voters, 2);
  EXPECT_EQ(*o.answer.id, 2);
}

TEST(Stream, ChangedIsSetOnTheFirstFrameAndWhenTheDecisionChanges) {
  CountingGallery g;
  ScoreReid re(g, {}, setting(3, 1));
  std::vector<bool> changed;
  for (const reid::IdentityId id : {1, 1, 2, 2, 2, 2}) changed.push_back(re.observe(1, near(id)).changed);
  // 1 | 1 | 1,1,2 -> 1 | 1,2,2 -> 2 | 2 | 2
  EXPECT_EQ(changed, (std::vector<bool>{true, false, false, true, false, false}));
}

TEST(Stream, FailedFramesGiveTheirStatusAndNeitherVoteNorSpoilTheHistory) {
  CountingGallery g;
  ScoreReid re(g, {}, setting(2));
  (void)re.observe(1, near(3));
  (void)re.observe(1, near(3));
  const auto o = re.observe(1, failed(reid::Status::kNoSkeleton));
  EXPECT_EQ(o.status, reid::Status::kNoSkeleton);
  EXPECT_EQ(o.frame.outcome, reid::OpenSetOutcome::kNoComparableScore);
  EXPECT_FALSE(o.changed);
  EXPECT_EQ(*o.answer.id, 3);
  EXPECT_EQ(o.answer.voters, 2);
  EXPECT_EQ(re.kept_probes(1), 2u);
  // A frame matched to nothing comparable (all +inf) is kept but does not vote.
  ScoreFrame none = near(1);
  for (float& v : none.scores.scores) v = kInf;
  const auto n = re.observe(1, none);
  EXPECT_EQ(n.status, reid::Status::kOk);
  EXPECT_EQ(n.answer.voters, 1);
}

TEST(Stream, TracksNotSeenForTheTimeoutAreForgotten) {
  CountingGallery g;
  auto s = setting();
  s.track_timeout_s = 1.0;
  ScoreReid re(g, {}, s);
  (void)re.observe(1, near(1), 0.0);
  (void)re.observe(2, near(2), 0.5);
  EXPECT_EQ(re.tracks(), 2u);
  (void)re.observe(2, near(2), 1.4);  // track 1 last seen 1.4 s ago: forgotten
  EXPECT_FALSE(re.has_track(1));
  EXPECT_TRUE(re.has_track(2));
  std::vector<reid::stream::TrackId> forgotten;
  EXPECT_EQ(re.expire(3.0, [&](reid::stream::TrackId t) { forgotten.push_back(t); }), 1u);
  EXPECT_EQ(forgotten, std::vector<reid::stream::TrackId>{2});
  EXPECT_EQ(re.tracks(), 0u);
  // A track that comes back after expiry starts afresh.
  const auto o = re.observe(2, near(3), 3.1);
  EXPECT_TRUE(o.new_track);
  EXPECT_EQ(o.answer.voters, 1);
}

TEST(Stream, EndTrackForgetsItAndTheSameIdLaterIsANewTrack) {
  CountingGallery g;
  ScoreReid re(g, {}, setting());
  (void)re.observe(5, near(1));
  EXPECT_TRUE(re.end_track(5));
  EXPECT_FALSE(re.end_track(5));
  EXPECT_FALSE(re.track_answer(5).has_value());
  const auto o = re.observe(5, near(2));
  EXPECT_TRUE(o.new_track);
  EXPECT_TRUE(o.changed);
  EXPECT_EQ(*o.answer.id, 2);
  EXPECT_EQ(o.answer.voters, 1);
}

TEST(Stream, AStampEarlierThanTheTracksLastRestartsItsHistory) {
  CountingGallery g;
  ScoreReid re(g, {}, setting());
  (void)re.observe(1, near(1), 10.0);
  (void)re.observe(1, near(1), 10.1);
  const auto o = re.observe(1, near(2), 0.0);  // a replay that looped
  EXPECT_EQ(o.answer.voters, 1);
  EXPECT_EQ(*o.answer.id, 2);
}

TEST(Stream, EnrolTrackHandsTheWindowsProbesToTheGallery) {
  CountingGallery g;
  ScoreReid re(g, {}, setting(3));
  for (int i = 0; i < 5; ++i) (void)re.observe(1, near(1));
  EXPECT_EQ(re.enrol_track(1, 42), reid::Status::kOk);
  EXPECT_EQ(g.enrolled, std::vector<reid::IdentityId>(3, 42));
  EXPECT_EQ(re.enrol_track(9, 42), reid::Status::kUnknownIdentity);  // no such track
  (void)re.observe(2, failed(reid::Status::kNoUsableJoints));
  EXPECT_EQ(re.enrol_track(2, 43), reid::Status::kNoUsableJoints);  // no probe kept
}

// ---- the library's policies on the demo generator -----------------------------------------------

const reid::synth::Generator& demo() {
  static const reid::synth::Generator g{[] {
    reid::synth::Setting s;
    s.identities = 4;
    s.frames = 8;
    return s;
  }()};
  return g;
}

reid::Frame<reid::KinectV1> view(const reid::synth::Frame& f) {
  reid::Frame<reid::KinectV1> v;
  v.colour = f.rgb.view();
  v.depth = reid::DepthView(f.depth);
  v.mask = f.mask.view();
  v.skeleton = &f.skeleton;
  v.camera = f.camera;
  return v;
}

/// Enrols demo people 0..n-1 from tracks of their gallery sequences, then replays the probe
/// sequence of `person` as a new track; returns the last observation.
template <class Policy>
reid::stream::Observation enrol_then_recognise(const Policy& policy, int people, reid::IdentityId person) {
  auto gallery = policy.make_gallery();
  reid::stream::Setting s;
  s.min_votes = 3;
  reid::stream::Reidentifier<Policy> re(gallery, policy, s);
  for (int id = 0; id < people; ++id) {
    for (int i = 0; i < demo().setting().frames; ++i) {
      const auto f = demo().frame(id, reid::synth::SequenceKind::kGallery, i);
      (void)re.observe(100 + id, view(f));
    }
    EXPECT_EQ(re.enrol_track(100 + id, id), reid::Status::kOk) << "person " << id;
    EXPECT_TRUE(re.end_track(100 + id));
  }
  reid::stream::Observation last;
  for (int i = 0; i < demo().setting().frames; ++i) {
    const auto f = demo().frame(person, reid::synth::SequenceKind::kProbe, i);
    const auto o = re.observe(7, view(f));
    if (o.status == reid::Status::kOk) last = o;
  }
  return last;
}

using SpsSift = reid::runtime::SpsPolicy<reid::KinectV1, reid::Sift, reid::TrackedJoints>;
using Skel = reid::runtime::SkeletonPolicy<reid::KinectV1>;

TEST(StreamPolicies, SpsTrackEnrolledIntoAnEmptyGalleryIsThenRecognised) {
  // The first frames of the first person meet an empty gallery: described, kept, not matched.
  SpsSift policy;
  auto gallery = policy.make_gallery();
  reid::stream::Reidentifier<SpsSift> re(gallery, policy);
  const auto f = demo().frame(0, reid::synth::SequenceKind::kGallery, 0);
  const auto o = re.observe(1, view(f));
  EXPECT_EQ(o.status, reid::Status::kEmptyGallery);
  EXPECT_EQ(re.kept_probes(1), 1u);
  EXPECT_EQ(re.enrol_track(1, 0), reid::Status::kOk);
  EXPECT_EQ(gallery.identities(), 1u);
  // Recounted after enrolment: the track's own frame now votes for the new identity.
  EXPECT_EQ(re.track_answer(1)->voters, 1);
  EXPECT_EQ(*re.track_answer(1)->leader, 0);

  for (const reid::IdentityId person : {0, 2}) {
    const auto last = enrol_then_recognise(SpsSift{}, 4, person);
    ASSERT_TRUE(last.answer.known()) << to_string(last.answer.outcome);
    EXPECT_EQ(*last.answer.id, person);
    EXPECT_GT(last.answer.share, 0.5f);
  }
}

TEST(StreamPolicies, SkeletonTrackEnrolledThenRecognised) {
  for (const reid::IdentityId person : {1, 3}) {
    const auto last = enrol_then_recognise(Skel{}, 4, person);
    ASSERT_TRUE(last.answer.known()) << to_string(last.answer.outcome);
    EXPECT_EQ(*last.answer.id, person);
  }
}

/// A caller's own gallery type (as a shared gallery would be): only enrol(id, sig) and
/// match(probe, scores) const, here counting the calls around a reid::Gallery.
struct WrappedGallery {
  reid::Gallery<float, reid::KinectV1> inner;
  int enrolled = 0;
  mutable int matched = 0;
  reid::Status enrol(reid::IdentityId id, reid::Signature<float, reid::KinectV1> sig) {
    ++enrolled;
    return inner.enrol(id, std::move(sig));
  }
  reid::Status match(const reid::Signature<float, reid::KinectV1>& probe, reid::IdentityScores& out) const {
    ++matched;
    return inner.match(probe, out);
  }
};

TEST(StreamPolicies, TheGalleryIsTheCallersOwnTypeWithEnrolAndMatch) {
  WrappedGallery g;
  reid::stream::Reidentifier<SpsSift, WrappedGallery> re(g);
  for (int i = 0; i < 3; ++i) (void)re.observe(1, view(demo().frame(2, reid::synth::SequenceKind::kGallery, i)));
  ASSERT_EQ(re.enrol_track(1, 2), reid::Status::kOk);
  EXPECT_EQ(g.enrolled, 3);
  EXPECT_EQ(g.inner.identities(), 1u);
  const int before = g.matched;
  const auto o = re.observe(2, view(demo().frame(2, reid::synth::SequenceKind::kGallery, 5)));
  EXPECT_EQ(g.matched, before + 1);  // one match per frame, through the caller's gallery
  ASSERT_TRUE(o.frame.known());
  EXPECT_EQ(*o.frame.id, 2);
}

template <class Policy>
void expect_failed_frames_give_a_status(const Policy& policy) {
  auto gallery = policy.make_gallery();
  reid::stream::Reidentifier<Policy> re(gallery, policy);
  const auto f = demo().frame(0, reid::synth::SequenceKind::kGallery, 2);
  auto v = view(f);
  v.skeleton = nullptr;
  EXPECT_EQ(re.observe(1, v).status, reid::Status::kNoSkeleton);
  reid::Skeleton<reid::KinectV1> nan_joints;  // every joint NaN, not tracked
  v.skeleton = &nan_joints;
  EXPECT_NE(re.observe(1, v).status, reid::Status::kOk);
  auto mm = f.skeleton;  // millimetres
  for (auto& p : mm.position) p *= 1000.f;
  v.skeleton = &mm;
  EXPECT_EQ(re.observe(1, v).status, reid::Status::kImplausibleScale);
  auto one_nan = f.skeleton;
  one_nan.position[3] = Eigen::Vector3f::Constant(std::nanf(""));
  v.skeleton = &one_nan;
  const auto o = re.observe(1, v);  // SPS drops the joint, the skeleton descriptor refuses the frame
  EXPECT_TRUE(o.status == reid::Status::kOk || o.status == reid::Status::kEmptyGallery ||
              o.status == reid::Status::kTooFewJoints)
      << reid::to_string(o.status);
  EXPECT_FALSE(o.answer.known());
}

TEST(StreamPolicies, FailedFramesGiveAStatusAndNeverACrash) {
  expect_failed_frames_give_a_status(SpsSift{});
  expect_failed_frames_give_a_status(Skel{});
  // Without colour the SPS pipeline refuses the frame; the skeleton policy does not need it.
  const auto f = demo().frame(0, reid::synth::SequenceKind::kGallery, 2);
  auto v = view(f);
  v.colour = reid::ImageView{};
  SpsSift sps;
  auto g = sps.make_gallery();
  reid::stream::Reidentifier<SpsSift> re(g, sps);
  EXPECT_EQ(re.observe(1, v).status, reid::Status::kEmptyImage);
}

// ---- the runtime choice -----------------------------------------------------------------------

TEST(Runtime, EveryNameBuildsItsPipelineAndRecognisesAnEnrolledTrack) {
  std::set<std::string> ran;
  for (const std::string_view name : reid::runtime::kPipelineNames) {
    const auto choice = reid::runtime::with_pipeline<reid::KinectV1>(name, [&](auto& policy) {
      auto gallery = policy.make_gallery();
      reid::stream::Setting s;
      s.min_votes = 1;
      reid::stream::Reidentifier re(gallery, policy, s);
      for (int i = 0; i < 3; ++i) (void)re.observe(1, view(demo().frame(1, reid::synth::SequenceKind::kGallery, i)));
      ASSERT_EQ(re.enrol_track(1, 1), reid::Status::kOk) << name;
      const auto o = re.observe(2, view(demo().frame(1, reid::synth::SequenceKind::kGallery, 4)));
      ASSERT_EQ(o.status, reid::Status::kOk) << name << ": " << reid::to_string(o.status);
      ASSERT_TRUE(o.frame.known()) << name;
      EXPECT_EQ(*o.frame.id, 1) << name;
      ran.insert(std::string(name));
    });
    EXPECT_TRUE(choice.ok) << choice.error;
    EXPECT_TRUE(reid::runtime::is_pipeline(name));
  }
  EXPECT_EQ(ran.size(), reid::runtime::kPipelineNames.size());  // every name is its own pipeline run
}

TEST(Runtime, AnUnknownNameCallsNothingAndListsTheNames) {
  bool called = false;
  const auto choice = reid::runtime::with_pipeline<reid::KinectV1>("sps-nothing", [&](auto&) { called = true; });
  EXPECT_FALSE(choice);
  EXPECT_FALSE(called);
  EXPECT_NE(choice.error.find("unknown pipeline 'sps-nothing'"), std::string::npos) << choice.error;
  for (const std::string_view name : reid::runtime::kPipelineNames)
    EXPECT_NE(choice.error.find(std::string(name)), std::string::npos) << name;
  EXPECT_FALSE(reid::runtime::is_pipeline("SPS-SIFT"));
}

// ---- the parameter file -----------------------------------------------------------------------

TEST(StreamConfig, ReadsEveryKeyWithCommentsAndQuotes) {
  const auto c = reid::io::parse_stream_config(
      "# a node's parameters\n"
      "---\n"
      "pipeline: \"sps-orb-aj\"   # quoted\n"
      "max_distance: 0.45\n"
      "min_margin: 0.1\n"
      "\n"
      "history_frames: 12\n"
      "history_seconds: .inf\n"
      "track_timeout: 1.5\n"
      "min_votes: 4\n"
      "min_share: 0.6\n"
      "gallery: '/tmp/a gallery#1.bin'\r\n");
  EXPECT_EQ(c.pipeline, "sps-orb-aj");
  EXPECT_FLOAT_EQ(c.max_distance, 0.45f);
  EXPECT_FLOAT_EQ(c.min_margin, 0.1f);
  EXPECT_EQ(c.history_frames, 12);
  EXPECT_TRUE(std::isinf(c.history_seconds));
  EXPECT_DOUBLE_EQ(c.track_timeout, 1.5);
  EXPECT_EQ(c.min_votes, 4);
  EXPECT_FLOAT_EQ(c.min_share, 0.6f);
  EXPECT_EQ(c.gallery, "/tmp/a gallery#1.bin");
  const auto s = c.stream_setting();
  EXPECT_FLOAT_EQ(s.frame_rule.max_distance, 0.45f);
  EXPECT_EQ(s.history_frames, 12);
  EXPECT_DOUBLE_EQ(s.track_timeout_s, 1.5);
  // Nothing given: the defaults.
  const auto d = reid::io::parse_stream_config("# empty\n");
  EXPECT_EQ(d.pipeline, "sps-sift");
  EXPECT_TRUE(std::isinf(d.max_distance));
}

void expect_config_error(const std::string& text, const std::string& what) {
  try {
    (void)reid::io::parse_stream_config(text, "node.yaml");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const reid::Error& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(StreamConfig, ErrorsNameTheFileTheLineAndWhatWasWrong) {
  expect_config_error("pipeline: sps-sift\nthreshold: 3\n",
                      "node.yaml:2: unknown key 'threshold'; keys: pipeline, max_distance, min_margin");
  expect_config_error("\n\nmax_distance: far\n",
                      "node.yaml:3: max_distance: expected a non-negative number or .inf, got 'far'");
  expect_config_error("max_distance: -1\n", "node.yaml:1: max_distance: expected a non-negative number");
  expect_config_error("min_margin: 1.5\n", "node.yaml:1: min_margin: expected a number in [0, 1], got '1.5'");
  expect_config_error("min_share: nan\n", "node.yaml:1: min_share: expected a number in [0, 1]");
  expect_config_error("history_frames: 2.5\n",
                      "node.yaml:1: history_frames: expected a whole number in [1, 100000], got '2.5'");
  expect_config_error("history_frames: 0\n", "node.yaml:1: history_frames: expected a whole number in [1, 100000]");
  expect_config_error("pipeline: sps-nothing\n", "node.yaml:1: unknown pipeline 'sps-nothing'; pipelines: sps-sift, ");
  expect_config_error("min_votes: 3\nmin_votes: 4\n", "node.yaml:2: key 'min_votes' given twice");
  expect_config_error("pipeline sps-sift\n", "node.yaml:1: expected 'key: value', got 'pipeline sps-sift'");
  expect_config_error("gallery:\n", "node.yaml:1: key 'gallery' has no value");
  expect_config_error("gallery: \"/tmp/x\n", "node.yaml:1: unterminated quote");
  expect_config_error("reid:\n  pipeline: sps-sift\n", "node.yaml:1: unknown key 'reid'");  // no nesting
}

TEST(StreamConfig, AMissingFileIsAnErrorNamingIt) {
  try {
    (void)reid::io::read_stream_config(std::filesystem::path("/nowhere/node.yaml"));
    ADD_FAILURE() << "no error";
  } catch (const reid::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nowhere/node.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
