// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Streaming re-identification: frames of tracked people arrive one at a time, each with the
// tracker's track id (and a time stamp). For every frame the re-identifier answers twice:
//   - the frame's own open-set answer (reid::decide of the frame's per-identity scores under
//     Setting::frame_rule: the nearest identity, or unknown when too far or ambiguous);
//   - the track's answer: SPS Sec. II-F's vote ("every frame votes for its nearest identity, the
//     sequence goes to the identity with most votes") run over the track's recent frames (a
//     window of at most Setting::history_frames frames, and at most Setting::history_seconds old).
//     Open-set on the track level: a frame whose own answer is unknown votes "unknown", and the
//     track names the leading identity only when it has at least `min_votes` votes, strictly more
//     votes than every other identity and than "unknown", and at least `min_share` of the votes.
// Confidence of a track answer: `share` = the leader's votes / the frames that voted in the window,
// and `margin` = (leader's votes - the votes of the strongest rival, another identity or
// "unknown") / the frames that voted; both in [0, 1].
//
// A track that ends is forgotten: end_track(), or expiry of tracks not seen for
// Setting::track_timeout_s seconds (automatic in observe() with a stamp, or expire(now)).
// A new identity can be enrolled from a track's kept probes (enrol_track); the track's votes are
// then recounted against the grown gallery.
//
// What turns a frame into scores is a policy (see StreamPolicy below, and stream/policies.hpp for
// the SPS pipelines and the skeleton descriptor); the gallery is the caller's, referred to, not
// owned. No virtual call anywhere: the policy and the gallery are template parameters.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/core/identity_scores.hpp"
#include "reid/matching/open_set.hpp"

namespace reid::stream {

/// The tracker's id of one tracked person (a new id for the same person coming back is a new track).
using TrackId = std::int64_t;

/// "No time stamp": frames observed without one never age by time and their tracks never expire
/// by time (only end_track() forgets them).
inline constexpr double kNoStamp = std::numeric_limits<double>::quiet_NaN();

/// Flat settings of a Reidentifier, with defaults. A plain value type: safe to share between threads.
struct Setting {
  /// The open-set rule of a frame's answer (matching/open_set.hpp); the default accepts every
  /// finite nearest identity.
  OpenSetRule frame_rule;
  /// Frames a track keeps (its probes and votes), at least 1: the vote window and what
  /// enrol_track() enrols.
  int history_frames = 30;
  /// Frames older than this (seconds, relative to the track's newest frame) leave the window;
  /// +infinity: only history_frames bounds it.
  double history_seconds = std::numeric_limits<double>::infinity();
  /// A track not seen for longer than this (seconds) is forgotten; +infinity: never by time.
  double track_timeout_s = 2.0;
  /// A track names nobody before this many of its window's frames voted.
  int min_votes = 3;
  /// Smallest share of the window's votes the leading identity needs, in [0, 1].
  float min_share = 0.5f;
};

/// Why a track answer is what it is.
enum class TrackOutcome : std::uint8_t {
  kKnown,            ///< the leading identity passed every track-level test
  kNoVotes,          ///< no frame of the window voted (every frame failed or the gallery is empty)
  kTooFewVotes,      ///< fewer votes than Setting::min_votes
  kUnknownMajority,  ///< "unknown" has at least as many votes as the leading identity
  kSplitVote,        ///< another identity has as many votes, or the leader's share is below min_share
};

/// A short English description of a track outcome, for messages.
[[nodiscard]] constexpr std::string_view to_string(TrackOutcome o) noexcept {
  switch (o) {
    case TrackOutcome::kKnown:
      return "known";
    case TrackOutcome::kNoVotes:
      return "unknown: no votes";
    case TrackOutcome::kTooFewVotes:
      return "unknown: too few votes";
    case TrackOutcome::kUnknownMajority:
      return "unknown: most frames unknown";
    case TrackOutcome::kSplitVote:
      return "unknown: split vote";
  }
  return "unknown outcome";
}

/// A track's running vote (see the header comment). `id` is set only for kKnown; `leader` is the
/// identity with most votes whatever the outcome, so a caller can log what was refused.
/// A plain value type: safe to share between threads.
struct TrackAnswer {
  std::optional<IdentityId> id;      ///< the accepted identity; empty: unknown
  std::optional<IdentityId> leader;  ///< the identity with most votes (ties: smaller mean distance)
  int votes = 0;                     ///< the leader's votes
  int unknown_votes = 0;             ///< frames of the window whose own answer was unknown
  int voters = 0;                    ///< frames of the window that voted (known or unknown)
  float share = 0.f;                 ///< votes / voters: the confidence
  float margin = 0.f;                ///< (votes - strongest rival's votes) / voters
  /// Mean distance of the frames that voted for the leader (+infinity without a leader).
  float distance = std::numeric_limits<float>::infinity();
  TrackOutcome outcome = TrackOutcome::kNoVotes;

  [[nodiscard]] bool known() const noexcept { return outcome == TrackOutcome::kKnown; }
};

/// What observe() says about one frame. A plain value type: safe to share between threads.
struct Observation {
  TrackId track = 0;
  /// kOk, or why the frame gave no answer: the policy's describe status (kNoSkeleton,
  /// kNoUsableJoints, kImplausibleScale, ...) or the gallery's match status (kEmptyGallery, ...).
  /// A frame that was described but not matched still keeps its probe (for enrol_track).
  Status status = Status::kOk;
  OpenSetAnswer frame;  ///< this frame's open-set answer (kNoComparableScore unless status is kOk)
  TrackAnswer answer;   ///< the track's running vote after this frame
  /// The track's decision (its `answer.id`, or unknown) differs from the one after the track's
  /// previous frame; true on a track's first frame.
  bool changed = false;
  bool new_track = false;  ///< this frame started the track (new id, or one that had expired)
};

/// The streaming re-identifier over a policy (see the header comment) and a gallery of type
/// `GalleryT`, the caller's (a reid::Gallery, a shared gallery, a skeleton gallery...), referred
/// to and not owned: it must outlive the re-identifier.
///
/// The policy contract (stream/policies.hpp has the library's): a plain struct, no base class,
/// const and thread-safe members.
///   using frame_type;    // what observe() takes, e.g. reid::Frame<JS>
///   using probe_type;    // one frame's description: default-constructible and swappable; its
///                        // buffers are reused from frame to frame
///   using scratch_type;  // per-re-identifier scratch (default-constructible)
///   using gallery_type;  // the gallery make_gallery() returns (the default GalleryT)
///   Status describe(const frame_type&, probe_type& out, scratch_type&) const;  // out valid on kOk
///   template <class G> Status match(const G&, const probe_type&, IdentityScores&, scratch_type&) const;
///   template <class G> Status enrol(G&, IdentityId, const std::vector<const probe_type*>&) const;
/// describe() and match() run on every frame: make them allocation-free once warm.
///
/// Steady state: observe() allocates nothing once each kept track's window has wrapped and the
/// scores have held the gallery's identities (a new track, a new identity, enrolment allocate).
///
/// Thread safety: not internally locked. Use one Reidentifier per perception thread (it owns the
/// per-track state and scratch); observe() only reads the gallery, through the policy's const
/// match, so several re-identifiers on several threads may share one gallery as far as the
/// gallery allows concurrent const matching (reid::Gallery: only while nobody enrols or removes).
/// enrol_track() writes the gallery and needs whatever exclusive access the gallery requires.
template <class Policy, class GalleryT = typename Policy::gallery_type>
class Reidentifier {
 public:
  using policy_type = Policy;
  using gallery_type = GalleryT;
  using frame_type = typename Policy::frame_type;
  using probe_type = typename Policy::probe_type;

  /// A re-identifier matching against `gallery` (kept by reference). history_frames below 1 is
  /// taken as 1.
  explicit Reidentifier(GalleryT& gallery, Policy policy = Policy{}, Setting setting = Setting{})
      : policy_(std::move(policy)), gallery_(&gallery), setting_(setting) {
    setting_.history_frames = std::max(1, setting_.history_frames);
    tally_.reserve(static_cast<std::size_t>(setting_.history_frames) + 1);
  }

  /// One frame of track `track` at `stamp` (seconds, any epoch; non-decreasing per track). With a
  /// stamp, tracks not seen for longer than Setting::track_timeout_s are forgotten first. A stamp
  /// earlier than the track's last one (a replay that looped) restarts the track's history.
  /// Never throws on bad frames: the status says what failed.
  Observation observe(TrackId track, const frame_type& frame, double stamp = kNoStamp) {
    if (!std::isnan(stamp)) (void)expire(stamp);
    Observation obs;
    obs.track = track;
    Track& t = find_or_start(track, obs.new_track);
    if (!std::isnan(stamp)) {
      if (!std::isnan(t.last_seen) && stamp < t.last_seen) t.count = 0;
      t.last_seen = stamp;
    }
    ++t.frames;
    obs.status = policy_.describe(frame, probe_, scratch_);
    if (obs.status == Status::kOk) {
      // Described into probe_ first: a failed frame must not spoil the oldest probe of a full ring.
      Slot& slot = t.slots[t.head];
      using std::swap;
      swap(slot.probe, probe_);
      slot.stamp = stamp;
      slot.voted = false;
      t.head = (t.head + 1) % t.slots.size();
      t.count = std::min(t.count + 1, t.slots.size());
      obs.status = policy_.match(*gallery_, slot.probe, scores_, scratch_);
      if (obs.status == Status::kOk) {
        obs.frame = decide(scores_, setting_.frame_rule);
        record_vote(slot, obs.frame);
      }
    } else {
      ++t.failed;
    }
    obs.answer = tally(t, stamp);
    obs.changed = !t.answered || t.decision != obs.answer.id;
    t.answered = true;
    t.decision = obs.answer.id;
    return obs;
  }

  /// Forgets track `track` (its probes and votes); false when there is no such track.
  bool end_track(TrackId track) noexcept {
    Track* t = find(track);
    if (!t) return false;
    t->active = false;
    return true;
  }

  /// Forgets every track last seen more than Setting::track_timeout_s before `now`, calling
  /// `on_forget(TrackId)` for each; returns how many. Tracks never stamped are kept.
  template <class F>
  std::size_t expire(double now, F&& on_forget) {
    std::size_t n = 0;
    for (Track& t : tracks_) {
      if (!t.active || std::isnan(t.last_seen) || !(now - t.last_seen > setting_.track_timeout_s)) continue;
      t.active = false;
      ++n;
      on_forget(t.id);
    }
    return n;
  }
  /// The same without a callback.
  std::size_t expire(double now) {
    return expire(now, [](TrackId) {});
  }

  /// Enrols identity `id` into the gallery from the probes of track `track`'s window (the frames
  /// that were described, at most history_frames, no older than history_seconds), then recounts
  /// the track's votes against the grown gallery (other tracks keep theirs). kUnknownIdentity when
  /// there is no such track, kNoUsableJoints when the track has no probe, else the gallery's status.
  [[nodiscard]] Status enrol_track(TrackId track, IdentityId id) {
    Track* t = find(track);
    if (!t) return Status::kUnknownIdentity;
    std::vector<const probe_type*> probes;
    for_each_in_window(*t, t->last_seen, [&](Slot& s) { probes.push_back(&s.probe); });
    if (probes.empty()) return Status::kNoUsableJoints;
    const Status st = policy_.enrol(*gallery_, id, probes);
    if (st != Status::kOk) return st;
    for_each_in_window(*t, t->last_seen, [&](Slot& s) {
      s.voted = false;
      if (policy_.match(*gallery_, s.probe, scores_, scratch_) == Status::kOk)
        record_vote(s, decide(scores_, setting_.frame_rule));
    });
    t->decision = tally(*t, t->last_seen).id;
    return Status::kOk;
  }

  /// The running vote of track `track` now; empty when there is no such track.
  [[nodiscard]] std::optional<TrackAnswer> track_answer(TrackId track) {
    Track* t = find(track);
    if (!t) return std::nullopt;
    return tally(*t, t->last_seen);
  }

  /// Whether track `track` is kept.
  [[nodiscard]] bool has_track(TrackId track) const noexcept {
    return std::any_of(tracks_.begin(), tracks_.end(), [&](const Track& t) { return t.active && t.id == track; });
  }
  /// How many tracks are kept.
  [[nodiscard]] std::size_t tracks() const noexcept {
    return static_cast<std::size_t>(
        std::count_if(tracks_.begin(), tracks_.end(), [](const Track& t) { return t.active; }));
  }
  /// Probes kept for track `track` (0 when there is no such track).
  [[nodiscard]] std::size_t kept_probes(TrackId track) const noexcept {
    for (const Track& t : tracks_)
      if (t.active && t.id == track) return t.count;
    return 0;
  }

  [[nodiscard]] const Setting& setting() const noexcept { return setting_; }
  [[nodiscard]] const Policy& policy() const noexcept { return policy_; }
  [[nodiscard]] GalleryT& gallery() const noexcept { return *gallery_; }

 private:
  struct Slot {
    probe_type probe;
    double stamp = kNoStamp;
    bool voted = false;              // the frame matched and answered (known or unknown)
    std::optional<IdentityId> vote;  // its accepted identity; empty: unknown
    float distance = std::numeric_limits<float>::infinity();
  };
  struct Track {
    TrackId id = 0;
    bool active = false;
    double last_seen = kNoStamp;
    std::vector<Slot> slots;  // ring of history_frames slots
    std::size_t head = 0;     // next slot to write
    std::size_t count = 0;    // filled slots (the newest `count` before head)
    std::size_t frames = 0, failed = 0;
    bool answered = false;
    std::optional<IdentityId> decision;
  };
  struct Bucket {
    std::optional<IdentityId> id;
    int votes = 0;
    double distance_sum = 0.0;
  };

  static void record_vote(Slot& s, const OpenSetAnswer& a) noexcept {
    s.voted = a.outcome != OpenSetOutcome::kNoComparableScore;
    s.vote = a.id;
    s.distance = a.distance;
  }

  Track* find(TrackId id) noexcept {
    for (Track& t : tracks_)
      if (t.active && t.id == id) return &t;
    return nullptr;
  }

  Track& find_or_start(TrackId id, bool& started) {
    started = false;
    if (Track* t = find(id)) return *t;
    started = true;
    Track* t = nullptr;
    for (Track& c : tracks_)
      if (!c.active) {
        t = &c;
        break;
      }
    if (!t) t = &tracks_.emplace_back();
    t->id = id;
    t->active = true;
    t->last_seen = kNoStamp;
    t->slots.resize(static_cast<std::size_t>(setting_.history_frames));  // reused slots keep their buffers
    t->head = t->count = 0;
    t->frames = t->failed = 0;
    t->answered = false;
    t->decision.reset();
    return *t;
  }

  /// Calls f(slot) for the filled slots of `t`, newest first, that are within history_seconds of `now`.
  template <class F>
  void for_each_in_window(Track& t, double now, F&& f) {
    const std::size_t n = t.slots.size();
    for (std::size_t k = 0; k < t.count; ++k) {
      Slot& s = t.slots[(t.head + n - 1 - k) % n];
      if (!std::isnan(now) && !std::isnan(s.stamp) && now - s.stamp > setting_.history_seconds) break;
      f(s);
    }
  }

  /// The running vote of `t` at time `now` (SPS Sec. II-F over the window, open-set, see the
  /// header comment). Allocation-free: tally_ holds at most history_frames + 1 buckets.
  TrackAnswer tally(Track& t, double now) {
    tally_.clear();
    TrackAnswer a;
    for_each_in_window(t, now, [&](const Slot& s) {
      if (!s.voted) return;
      ++a.voters;
      if (!s.vote) {
        ++a.unknown_votes;
        return;
      }
      auto it = std::find_if(tally_.begin(), tally_.end(), [&](const Bucket& b) { return b.id == s.vote; });
      if (it == tally_.end()) {
        tally_.push_back(Bucket{s.vote, 0, 0.0});
        it = tally_.end() - 1;
      }
      ++it->votes;
      it->distance_sum += static_cast<double>(s.distance);
    });
    if (a.voters == 0) return a;
    const auto mean = [](const Bucket& b) { return b.distance_sum / static_cast<double>(b.votes); };
    const Bucket* lead = nullptr;
    int rival = a.unknown_votes;
    for (const Bucket& b : tally_) {
      if (!lead || b.votes > lead->votes || (b.votes == lead->votes && mean(b) < mean(*lead))) {
        if (lead) rival = std::max(rival, lead->votes);
        lead = &b;
      } else {
        rival = std::max(rival, b.votes);
      }
    }
    const auto voters = static_cast<float>(a.voters);
    if (lead) {
      a.leader = lead->id;
      a.votes = lead->votes;
      a.distance = static_cast<float>(mean(*lead));
    }
    a.share = static_cast<float>(a.votes) / voters;
    a.margin = std::max(0.f, static_cast<float>(a.votes - rival) / voters);
    if (a.voters < setting_.min_votes)
      a.outcome = TrackOutcome::kTooFewVotes;
    else if (!lead || a.unknown_votes >= a.votes)
      a.outcome = TrackOutcome::kUnknownMajority;
    else if (rival >= a.votes || a.share < setting_.min_share)
      a.outcome = TrackOutcome::kSplitVote;
    else {
      a.outcome = TrackOutcome::kKnown;
      a.id = a.leader;
    }
    return a;
  }

  Policy policy_;
  GalleryT* gallery_;
  Setting setting_;
  std::vector<Track> tracks_;
  typename Policy::scratch_type scratch_;
  probe_type probe_;  // the frame being described
  IdentityScores scores_;
  std::vector<Bucket> tally_;
};

}  // namespace reid::stream
