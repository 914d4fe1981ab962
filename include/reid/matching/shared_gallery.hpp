// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// A gallery that many threads match against while one thread (or several, in turn) enrols and
// removes identities: immutable snapshots published through one pointer.
//
// SharedGallery<Gallery<T, JS, Dist>> keeps the signatures in shared, immutable segments: a new
// snapshot shares every segment with the one before it, so an enrolment costs O(identities +
// segments) words (the identity tables and the segment list), never a copy of rows; a removal
// marks the identity dead in the new snapshot's identity table and copies only the live rows of
// segments that became at least half dead. Scores are those of a Gallery with the same enrolments
// and removals, in the same order (tests/test_shared_gallery.cpp checks it against one).
//
// SharedGallery<G> for any other copyable gallery G (FlannGallery, RatioTestGallery, PcmGallery,
// ...) is copy-on-write: each update copies the whole gallery, applies the changes to the copy and
// publishes it, after calling G::build() when G has one. For FlannGallery that means every update
// copies the rows and rebuilds the index (the copy drops it), on the writer's thread, before any
// reader sees the snapshot, so no match waits on the index mutex; batch changes with update(f) to
// pay for one rebuild per batch, not per enrolment.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <type_traits>
#include <utility>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/core/identity_scores.hpp"
#include "reid/core/signature.hpp"
#include "reid/distances/distance.hpp"
#include "reid/matching/gallery.hpp"

namespace reid {

namespace detail {

/// Publishes a std::shared_ptr<const S> to many readers. A reader copies the pointer under a
/// mutex held only for that copy (one reference-count increment); a writer swaps in a new pointer
/// under the same mutex and releases the old one after unlocking. So a reader can wait only for
/// another thread's pointer copy or swap, never for an enrolment, a removal, a save, an index
/// build or the destruction of an old snapshot. The same code under C++17 and C++20 (the
/// std::atomic_load/store overloads for shared_ptr are deprecated in C++20; libstdc++'s
/// std::atomic<std::shared_ptr> takes a lock too).
template <class S>
class SnapshotSlot {
 public:
  explicit SnapshotSlot(std::shared_ptr<const S> s) : current_(std::move(s)) {}
  [[nodiscard]] std::shared_ptr<const S> load() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return current_;
  }
  /// Publishes `s`; returns the previous snapshot so that the caller drops it outside the lock.
  [[nodiscard]] std::shared_ptr<const S> exchange(std::shared_ptr<const S> s) {
    const std::lock_guard<std::mutex> lock(mutex_);
    current_.swap(s);
    return s;
  }

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const S> current_;
};

template <class G, class = void>
struct has_build : std::false_type {};
template <class G>
struct has_build<G, std::void_t<decltype(std::declval<const G&>().build())>> : std::true_type {};

}  // namespace detail

/// Copy-on-write sharing of any copyable gallery G with enrol / remove / match (FlannGallery,
/// RatioTestGallery, PcmGallery, ...). snapshot() returns the current immutable gallery; update(f)
/// copies it (O(size) rows: use it where enrolments are rare or galleries small), runs f on the
/// copy, calls build() when G has one (FlannGallery: the index is built before publication) and
/// publishes the copy in one step.
/// Thread safety: every member may be called from any number of threads at once. Readers
/// (snapshot, match) wait only for a pointer copy (see detail::SnapshotSlot); writers (update,
/// enrol, remove) are serialised by a mutex of their own and never block readers.
template <class G>
class SharedGallery {
 public:
  using gallery_type = G;
  using snapshot_type = G;

  explicit SharedGallery(G g = G{}) : slot_(std::make_shared<const G>(std::move(g))) {}

  /// The current gallery: a consistent view that stays valid (and unchanged) as long as it is held.
  [[nodiscard]] std::shared_ptr<const G> snapshot() const { return slot_.load(); }

  /// Applies f(G&) to a copy of the current gallery and publishes it; returns what f returns.
  /// If f throws, nothing is published.
  template <class F>
  decltype(auto) update(F&& f) {
    const std::lock_guard<std::mutex> lock(writer_);
    auto next = std::make_shared<G>(*slot_.load());
    if constexpr (std::is_void_v<decltype(f(*next))>) {
      f(*next);
      publish(std::move(next));
    } else {
      auto r = f(*next);
      publish(std::move(next));
      return r;
    }
  }
  /// Enrols through a copy, published when G::enrol accepts (arguments as G::enrol).
  template <class... A>
  Status enrol(IdentityId id, A&&... a) {
    return apply([&](G& g) { return static_cast<Status>(g.enrol(id, std::forward<A>(a)...)); });
  }
  /// Removes through a copy; kUnknownIdentity when absent (nothing is published then).
  Status remove(IdentityId id) {
    return apply([&](G& g) { return static_cast<Status>(g.remove(id)); });
  }

 private:
  template <class F>
  Status apply(F&& f) {
    const std::lock_guard<std::mutex> lock(writer_);
    auto next = std::make_shared<G>(*slot_.load());
    const Status st = f(*next);
    if (st == Status::kOk) publish(std::move(next));
    return st;
  }
  void publish(std::shared_ptr<G> next) {
    if constexpr (detail::has_build<G>::value) next->build();
    std::shared_ptr<const G> old = slot_.exchange(std::move(next));
    (void)old;  // the old gallery dies here (outside the slot's lock) unless a reader still holds it
  }

  detail::SnapshotSlot<G> slot_;
  std::mutex writer_;
};

/// Sharing of a brute-force Gallery<T, JS, Dist> without copying rows: matching is `const`, takes
/// no lock but the one around a pointer copy, and is safe from any number of threads while other
/// threads enrol and remove identities.
///
/// Scheme. The current state is an immutable Snapshot published through one pointer. An update
/// (enrol, remove, or several changes in one update(f) call) builds a new Snapshot from the
/// current one and publishes it in one step; a reader sees either all of an update or none of
/// it. Signatures live in segments of `segment_capacity` slots shared by all snapshots: an
/// enrolment writes the next free slot of the last segment (a slot no published snapshot covers)
/// and publishes a snapshot whose count includes it, so it copies the segment list and the
/// identity tables (O(identities + segments) words), not rows. A removal marks the identity's key
/// dead in the new snapshot's table (matching skips its rows); segments at least half dead are
/// rewritten with their live rows only, so after every publication each segment holds fewer dead
/// slots than live ones, and the copying is amortised over the removed signatures. Old snapshots (and the segments only
/// they use) are freed when the last reader drops them.
///
/// What a reader can wait for: the mutex around the pointer copy in snapshot() (held by another
/// thread for one reference-count increment or one pointer swap). Never an enrolment, removal,
/// compaction or save. Writers wait for each other (one writer mutex), never for readers. The
/// one piece of writer-made work a reader can run: the thread that drops the last reference to
/// an old snapshot frees it, with the segments only it held (after a compaction); keep snapshots
/// short-lived or drop them off the hot path.
///
/// Thread safety: every member function may be called concurrently from any number of threads;
/// Snapshot is immutable and all its members are const.
template <class T, class JS, class Dist>
class SharedGallery<Gallery<T, JS, Dist>> {
  static constexpr std::uint32_t kDead = std::numeric_limits<std::uint32_t>::max();

 public:
  using gallery_type = Gallery<T, JS, Dist>;
  using signature_type = Signature<T, JS>;
  using Setting = typename gallery_type::Setting;
  static constexpr std::size_t kDefaultSegmentCapacity = 256;

  /// Fixed-capacity storage shared by snapshots. Slots below a snapshot's count are never
  /// written again; the writer fills the slots above it.
  struct Segment {
    explicit Segment(std::size_t capacity) : signatures(capacity), keys(capacity) {}
    std::vector<signature_type> signatures;  ///< sized once, never resized
    std::vector<std::uint32_t> keys;         ///< identity key of each slot
  };

  /// A consistent, immutable view of the gallery: match many probes against it, save it
  /// (to_gallery), count it. Thread safety: immutable; every member is const and thread-safe.
  class Snapshot {
   public:
    /// Per-identity nearest-neighbour distances of `probe`, as Gallery::match.
    [[nodiscard]] IdentityScores match(const signature_type& probe) const {
      IdentityScores out;
      match(probe, out);
      return out;
    }
    /// The same into `out`, reusing its capacity (no allocation in the steady state).
    Status match(const signature_type& probe, IdentityScores& out) const {
      out.status = Status::kOk;
      out.ids.assign(ids_.begin(), ids_.end());
      out.scores.assign(ids_.size(), std::numeric_limits<float>::infinity());
      if (live_ == 0) return out.status = Status::kEmptyGallery;
      if (probe.empty()) return out.status = Status::kNoUsableJoints;
      if (probe.dims() != dims_) return out.status = Status::kLengthMismatch;
      for (const SegmentRef& r : segments_) {
        const Segment& s = *r.data;
        for (std::size_t i = 0; i < r.count; ++i) {
          const std::uint32_t slot = slot_of_key_[s.keys[i]];
          if (slot == kDead) continue;
          const float d = signature_distance(dist_, probe, s.signatures[i], setting_.min_common_joints);
          float& best = out.scores[slot];
          best = std::min(best, d);
        }
      }
      return out.status;
    }
    /// Calls f(IdentityId, const signature_type&) for every live signature, in enrolment order.
    template <class F>
    void for_each_signature(F&& f) const {
      for (const SegmentRef& r : segments_)
        for (std::size_t i = 0; i < r.count; ++i) {
          const std::uint32_t slot = slot_of_key_[r.data->keys[i]];
          if (slot != kDead) f(ids_[slot], r.data->signatures[i]);
        }
    }
    /// A Gallery with the same signatures in the same order (same scores), e.g. for
    /// io::save_gallery(path, snapshot->to_gallery(), descriptor). Copies the rows.
    [[nodiscard]] gallery_type to_gallery() const {
      gallery_type g(setting_, dist_);
      for_each_signature([&g](IdentityId id, const signature_type& s) {
        const Status st = g.enrol(id, s);  // accepted here already, so accepted again
        REID_ASSERT(st == Status::kOk, "a snapshot signature was refused by Gallery");
        (void)st;
      });
      return g;
    }
    /// True when `id` is enrolled in this snapshot.
    [[nodiscard]] bool contains(IdentityId id) const noexcept { return find(id) != index_.end(); }
    [[nodiscard]] std::size_t identities() const noexcept { return ids_.size(); }
    /// Live signatures.
    [[nodiscard]] std::size_t size() const noexcept { return live_; }
    /// Identities in the order of match()'s scores (enrolment order, as Gallery).
    [[nodiscard]] const std::vector<IdentityId>& identity_ids() const noexcept { return ids_; }
    [[nodiscard]] int dims() const noexcept { return dims_; }
    [[nodiscard]] const Setting& setting() const noexcept { return setting_; }
    [[nodiscard]] const Dist& distance() const noexcept { return dist_; }
    /// Publications before this snapshot (0 for the empty gallery a SharedGallery starts with):
    /// a later snapshot has a larger version, so a cached answer can tell it is stale.
    [[nodiscard]] std::uint64_t version() const noexcept { return version_; }
    /// Segments referenced (live and dead slots), for memory accounting.
    [[nodiscard]] std::size_t segments() const noexcept { return segments_.size(); }
    /// Slots referenced, live or dead (size() <= slots() <= 2 size() + segments()).
    [[nodiscard]] std::size_t slots() const noexcept {
      std::size_t n = 0;
      for (const SegmentRef& r : segments_) n += r.count;
      return n;
    }

   private:
    friend class SharedGallery;
    struct SegmentRef {
      std::shared_ptr<const Segment> data;
      std::size_t count = 0;  // slots of data this snapshot covers
    };
    using IndexEntry = std::pair<IdentityId, std::uint32_t>;  // id -> key, sorted by id

    typename std::vector<IndexEntry>::const_iterator find(IdentityId id) const noexcept {
      const auto it = std::lower_bound(index_.begin(), index_.end(), id,
                                       [](const IndexEntry& e, IdentityId v) { return e.first < v; });
      return it != index_.end() && it->first == id ? it : index_.end();
    }

    Setting setting_;
    Dist dist_;
    int dims_ = 0;
    std::size_t live_ = 0;
    std::uint64_t version_ = 0;
    std::vector<SegmentRef> segments_;
    std::vector<IdentityId> ids_;             // output order
    std::vector<std::uint32_t> key_of_slot_;  // key of ids_[i]
    std::vector<std::uint32_t> slot_of_key_;  // index in ids_, kDead for a removed identity
    std::vector<IndexEntry> index_;
  };

  /// The changes of one update(), published together. enrol and remove behave as Gallery's
  /// (same refusals, same identity order) and are visible to later calls of the same Builder.
  /// Thread safety: lives only inside update(f), on the writer's thread; not copyable.
  class Builder {
   public:
    /// As Gallery::enrol: refuses (kNoUsableJoints) an empty signature, (kLengthMismatch) a row
    /// length other than the gallery's and (kNonFiniteDescriptor) a NaN or infinite element.
    [[nodiscard]] Status enrol(IdentityId id, signature_type sig) {
      if (sig.empty()) return Status::kNoUsableJoints;
      if (s_.live_ != 0 && sig.dims() != s_.dims_) return Status::kLengthMismatch;
      if constexpr (std::is_floating_point_v<T>) {
        for (const T v : sig.data())
          if (!std::isfinite(v)) return Status::kNonFiniteDescriptor;
      }
      std::uint32_t key;
      const auto it = s_.find(id);
      if (it != s_.index_.end()) {
        key = it->second;
      } else {
        key = new_key();
        const auto pos = std::lower_bound(s_.index_.begin(), s_.index_.end(), id,
                                          [](const auto& e, IdentityId v) { return e.first < v; });
        s_.index_.insert(pos, {id, key});
        s_.slot_of_key_[key] = static_cast<std::uint32_t>(s_.ids_.size());
        s_.ids_.push_back(id);
        s_.key_of_slot_.push_back(key);
      }
      if (s_.segments_.empty() || s_.segments_.back().data != tail_ || s_.segments_.back().count == capacity_) {
        tail_ = std::make_shared<Segment>(capacity_);
        s_.segments_.push_back({tail_, 0});
      }
      auto& ref = s_.segments_.back();
      tail_->signatures[ref.count] = std::move(sig);
      tail_->keys[ref.count] = key;
      ++ref.count;
      ++entries_of_key_[key];
      s_.dims_ = tail_->signatures[ref.count - 1].dims();
      ++s_.live_;
      changed_ = true;
      return Status::kOk;
    }
    /// As Gallery::remove: kUnknownIdentity when absent.
    Status remove(IdentityId id) {
      const auto it = s_.find(id);
      if (it == s_.index_.end()) return Status::kUnknownIdentity;
      const std::uint32_t key = it->second;
      const std::uint32_t slot = s_.slot_of_key_[key];
      s_.index_.erase(it);
      s_.ids_.erase(s_.ids_.begin() + static_cast<std::ptrdiff_t>(slot));
      s_.key_of_slot_.erase(s_.key_of_slot_.begin() + static_cast<std::ptrdiff_t>(slot));
      for (std::size_t i = slot; i < s_.ids_.size(); ++i)
        s_.slot_of_key_[s_.key_of_slot_[i]] = static_cast<std::uint32_t>(i);
      s_.slot_of_key_[key] = kDead;
      s_.live_ -= entries_of_key_[key];
      if (s_.live_ == 0) s_.dims_ = 0;
      removed_ = changed_ = true;
      return Status::kOk;
    }
    /// The state as it will be published (read-only).
    [[nodiscard]] const Snapshot& view() const noexcept { return s_; }

    Builder(const Builder&) = delete;
    Builder& operator=(const Builder&) = delete;

   private:
    friend class SharedGallery;
    Builder(const Snapshot& s, std::shared_ptr<Segment> tail, std::vector<std::uint32_t> entries,
            std::vector<std::uint32_t> free_keys, std::size_t capacity)
        : s_(s),
          tail_(std::move(tail)),
          entries_of_key_(std::move(entries)),
          free_keys_(std::move(free_keys)),
          capacity_(capacity) {}

    std::uint32_t new_key() {
      if (!free_keys_.empty()) {
        const std::uint32_t k = free_keys_.back();
        free_keys_.pop_back();
        return k;
      }
      const auto k = static_cast<std::uint32_t>(s_.slot_of_key_.size());
      s_.slot_of_key_.push_back(kDead);
      entries_of_key_.push_back(0);
      return k;
    }

    // Rewrites the segments that are at least half dead with their live slots only, and frees
    // the keys no segment of the new snapshot refers to any more.
    void compact() {
      if (!removed_) return;
      std::vector<typename Snapshot::SegmentRef> kept;
      kept.reserve(s_.segments_.size());
      for (auto& r : s_.segments_) {
        std::size_t dead = 0;
        for (std::size_t i = 0; i < r.count; ++i) dead += s_.slot_of_key_[r.data->keys[i]] == kDead;
        if (dead == 0 || 2 * dead < r.count) {
          kept.push_back(std::move(r));
          continue;
        }
        const std::size_t live = r.count - dead;
        std::shared_ptr<Segment> fresh = live == 0 ? nullptr : std::make_shared<Segment>(live);
        std::size_t n = 0;
        for (std::size_t i = 0; i < r.count; ++i) {
          const std::uint32_t key = r.data->keys[i];
          if (s_.slot_of_key_[key] == kDead) {
            if (--entries_of_key_[key] == 0) free_keys_.push_back(key);
            continue;
          }
          fresh->signatures[n] = r.data->signatures[i];
          fresh->keys[n] = key;
          ++n;
        }
        if (fresh) kept.push_back({std::move(fresh), n});
      }
      s_.segments_ = std::move(kept);
      if (s_.segments_.empty() || s_.segments_.back().data != tail_) tail_.reset();  // not appendable any more
      removed_ = false;
    }

    Snapshot s_;
    std::shared_ptr<Segment> tail_;
    std::vector<std::uint32_t> entries_of_key_;  // slots in s_.segments_ holding each key
    std::vector<std::uint32_t> free_keys_;       // keys no slot of s_.segments_ holds
    std::size_t capacity_;
    bool removed_ = false;
    bool changed_ = false;
  };

  /// An empty gallery. `segment_capacity` (>= 1) is the number of signatures per segment: larger
  /// means fewer segment pointers per snapshot, smaller means less preallocated room in the last one.
  explicit SharedGallery(Setting s = Setting{}, Dist d = Dist{}, std::size_t segment_capacity = kDefaultSegmentCapacity)
      : capacity_(segment_capacity == 0 ? 1 : segment_capacity), slot_(make_empty(s, d)) {}

  /// A shared gallery holding `g`'s signatures in its order (e.g. one from io::load_gallery).
  explicit SharedGallery(const gallery_type& g, std::size_t segment_capacity = kDefaultSegmentCapacity)
      : SharedGallery(g.setting(), g.distance(), segment_capacity) {
    update([&g](Builder& b) {
      for (std::size_t i = 0; i < g.size(); ++i) (void)b.enrol(g.owner(i), g.signatures()[i]);
    });
  }

  /// The current snapshot: consistent and unchanged as long as it is held; freed when the last
  /// holder drops it. Waits only for another thread's pointer copy (see the class comment).
  [[nodiscard]] std::shared_ptr<const Snapshot> snapshot() const { return slot_.load(); }

  /// snapshot()->match(probe).
  [[nodiscard]] IdentityScores match(const signature_type& probe) const { return snapshot()->match(probe); }
  /// snapshot()->match(probe, out).
  Status match(const signature_type& probe, IdentityScores& out) const { return snapshot()->match(probe, out); }

  /// Runs f(Builder&) and publishes all its changes as one snapshot (nothing when f changed
  /// nothing, e.g. every enrol was refused); returns what f returns. If f throws, nothing is
  /// published and the gallery is unchanged.
  template <class F>
  decltype(auto) update(F&& f) {
    const std::lock_guard<std::mutex> lock(writer_);
    Builder b(*slot_.load(), tail_, entries_of_key_, free_keys_, capacity_);
    if constexpr (std::is_void_v<decltype(f(b))>) {
      f(b);
      commit(b);
    } else {
      auto r = f(b);
      commit(b);
      return r;
    }
  }
  /// One enrolment, published at once (update() batches several).
  [[nodiscard]] Status enrol(IdentityId id, signature_type sig) {
    return update([&](Builder& b) { return b.enrol(id, std::move(sig)); });
  }
  /// One removal, published at once; kUnknownIdentity when absent.
  Status remove(IdentityId id) {
    return update([&](Builder& b) { return b.remove(id); });
  }

 private:
  static std::shared_ptr<const Snapshot> make_empty(Setting s, Dist d) {
    auto snap = std::make_shared<Snapshot>();
    snap->setting_ = s;
    snap->dist_ = d;
    return snap;
  }

  // Publishes b's snapshot and keeps its writer state; everything that can throw happens first.
  void commit(Builder& b) {
    if (!b.changed_) return;
    b.compact();
    ++b.s_.version_;
    auto next = std::make_shared<const Snapshot>(std::move(b.s_));
    std::shared_ptr<const Snapshot> old = slot_.exchange(std::move(next));
    tail_ = std::move(b.tail_);
    entries_of_key_ = std::move(b.entries_of_key_);
    free_keys_ = std::move(b.free_keys_);
    (void)old;  // dies here unless a reader still holds it
  }

  std::size_t capacity_;
  detail::SnapshotSlot<Snapshot> slot_;
  std::mutex writer_;  // serialises updates; guards the members below
  std::shared_ptr<Segment> tail_;
  std::vector<std::uint32_t> entries_of_key_;
  std::vector<std::uint32_t> free_keys_;
};

}  // namespace reid
