// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// FLANN adapter: a gallery whose nearest-neighbour search goes through a FLANN index
// (SPS Sec. III-E: KD-trees with FLANN, about ten times faster than brute force).
//
// Virtual calls. reid's own code makes none; this header is where reid meets FLANN's virtual
// interface, in exactly these places:
//  - FlannGallery builds the index through ::flann::NNIndex::buildIndex() (virtual), once per
//    (re)build, and destroys it through NNIndex's virtual destructor;
//  - every probe that goes through the index makes one call of the virtual
//    ::flann::NNIndex::findNeighbors();
//  - FLANN then reports candidates through ::flann::ResultSet, an abstract class: our
//    detail::KnnHits overrides its virtual full(), worstDist() and addPoint(), and FLANN calls
//    them once per candidate it examines (a handful per visited leaf).
// Brute-force fallbacks (partial probes, signatures outside the index) make no virtual call.

#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <flann/flann.hpp>
#include <limits>
#include <memory>
#include <mutex>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/core/identity_scores.hpp"
#include "reid/core/joint_mask.hpp"
#include "reid/core/signature.hpp"
#include "reid/distances/distance.hpp"
#include "reid/flann/detail/knn_search.hpp"
#include "reid/flann/stats.hpp"
#include "reid/matching/gallery.hpp"

/// The FLANN adapter (component reid::flann). Inside namespace reid, FLANN's own namespace is
/// spelled ::flann.
namespace reid::flann {

/// A gallery with the interface of reid::Gallery (enrol / remove at run time, per-identity
/// nearest-neighbour scores) whose search uses FLANN's C++ API.
///
/// What is indexed. A signature is a joint mask plus rows, but FLANN indexes fixed-length
/// vectors. So a signature whose mask covers `Setting::index_mask` (default: every joint of JS)
/// enters the index as its rows on those joints, concatenated in joint order. The index
/// distance is then Dist's sum over the same joints for every pair. So it is monotone in the
/// normalised distance sqrt(sum / n) (Euclidean) or sum / n (Hamming), which equals
/// reid::signature_distance on those joints.
///
/// What is brute force (counted in stats()). Gallery signatures that do not cover the mask are
/// compared with reid::signature_distance against every probe. Probes that do not cover the
/// mask are matched against the whole gallery by brute force, exactly as reid::Gallery does.
/// An empty index mask means "no index": everything is brute force.
/// For TJ probes (partial masks on both sides) see reid::JointIndexGallery (matching/joint_index_gallery.hpp).
///
/// Scores. They are on reid::Gallery's scale (our normalised distance). A retrieved signature
/// whose joints shared with the probe are exactly the index mask scores Dist::finish(FLANN
/// distance, |mask|). The sum order differs from reid's, so float rows can differ in the last
/// bits; Hamming scores are equal. If the two signatures share more joints than the mask, the
/// pair is scored again with reid::signature_distance. Only the `knn` nearest indexed signatures
/// are looked at: an identity with none among them (and no fallback signature) scores
/// +infinity, so it ranks after every identity that was found.
///
/// Exact mode: a linear scan (LinearIndex) for both row types. With knn >= size() the scores
/// are reid::Gallery's. An exact single KD-tree (KDTreeSingleIndex) does not pay off at these
/// dimensions. With 20 joints x 128 floats and 10,000 signatures it searched 2.2 times slower
/// than the scan and took 2 s to build. Exact mode is for checking; reid::Gallery is the fast
/// exact matcher.
/// Approximate mode: float rows use randomised KD-trees (KDTreeIndex, `trees` trees), binary
/// rows hierarchical clustering (HierarchicalClusteringIndex). Both stop after examining about
/// `checks` signatures. A KD-tree leaf holds one signature. Hierarchical clustering first
/// descends to one leaf per tree, so it examines at least about trees x leaf size.
/// FLANN seeds these builds from std::random_device, so two builds of one gallery can answer
/// differently.
/// Binary rows need a larger `checks` than float rows at large galleries.
/// benchmarks/bench_matching.cpp, clustered data, 10 signatures per identity, rank-1 agreement
/// with brute force:
///   float, checks 32: 100 % (1,000 signatures), 95-98 % (10,000);
///   binary, checks 32: 98 % (1,000), 70 % (10,000); binary, checks 256: 98 % (10,000).
/// The binary defaults (branching 16, leaves of 16) were chosen on that data. FLANN's defaults
/// (32, 100) gave 83 % at 1,000 signatures.
///
/// Threads. Once the index is built, match() takes no lock: the built index is an immutable
/// snapshot published through one atomic pointer (release store on build, acquire load on
/// match: a plain load on x86), and the stats() counters are relaxed atomic increments on a
/// cache line of the calling thread's own (16 shards, handed out in turn), so concurrent
/// matches neither lock nor contend. The index is still built lazily, on the first match after
/// an enrol or remove, or on build(): the first matches to find no index take a mutex, one of
/// them builds and publishes, the others wait for it and use it (double-checked).
/// match(), build(), stats() and the other const members may run concurrently on any number of
/// threads. enrol(), remove(), assignment and moves need exclusive access (no concurrent match
/// on either gallery), as for std containers; enrol, remove and assignment drop the index, a
/// move takes it along.
/// Memory. match(probe, out) reuses `out` and a per-thread scratch (the packed probe and the
/// hit buffer, grown but never shrunk), so in the steady state reid allocates nothing. FLANN's
/// own search allocates nothing in exact mode and in a KD-tree with unlimited checks. Its
/// best-bin-first search (approximate KD-tree, hierarchical clustering) allocates a branch heap
/// (two allocations) and a visited-point bitset per query, and hierarchical clustering one more
/// array per visited inner node: 3 and about 8 per match in tests/test_flann.cpp.
/// Virtual calls: see the top of this header (NNIndex::findNeighbors per indexed probe).
/// Bad input gives a Status (kLengthMismatch, kEmptyGallery, kNoUsableJoints,
/// kNonFiniteDescriptor). Nothing throws except std::bad_alloc while building the index.
template <class T, class JS, class Dist = typename reid::detail::default_distance<T>::type>
class FlannGallery {
  using flann_dist = typename detail::flann_distance<Dist>::type;
  using flann_result = typename flann_dist::ResultType;
  static_assert(std::is_same_v<typename Dist::value_type, T>,
                "reid: the distance's value_type differs from the gallery's element type; Hamming needs std::uint8_t "
                "rows, Euclidean float rows");

 public:
  using signature_type = Signature<T, JS>;
  using distance_type = Dist;

  /// The gallery's configuration: a plain value, fixed at construction.
  struct Setting {
    bool exact = false;  ///< exact search (see the class comment) instead of approximate
    int checks = 32;     ///< approximate mode: leaves FLANN visits per query (<= 0: unlimited)
    int knn = 32;        ///< signatures retrieved per probe; identities not among them score +infinity
    JointMask index_mask = JointMask::first(JS::kCount);  ///< joints the index holds (default: all)
    int min_common_joints = 1;  ///< pairs sharing fewer joints score +infinity (as reid::Gallery)
    int trees = 4;              ///< randomised KD-trees / parallel clustering trees (approximate mode)
    int branching = 16;         ///< hierarchical clustering branching factor (binary, approximate)
    int leaf_max_size = 16;     ///< hierarchical clustering leaf size (binary, approximate)
  };

  FlannGallery() = default;
  explicit FlannGallery(Setting s, Dist d = Dist{})
      : setting_(s), store_(typename store_type::Setting{s.min_common_joints}, d) {}

  /// A copy holds the same signatures; it builds its own index on first use and its counters
  /// start at zero. Copying may run concurrently with matches on `o`.
  FlannGallery(const FlannGallery& o) : setting_(o.setting_), store_(o.store_) {}
  /// Assignment needs exclusive access to this gallery; the index is built again on first use.
  FlannGallery& operator=(const FlannGallery& o) {
    if (this != &o) {
      setting_ = o.setting_;
      store_ = o.store_;
      invalidate();
    }
    return *this;
  }
  /// A move takes the built index and the counters along; `o` is left empty. Needs exclusive
  /// access to both.
  FlannGallery(FlannGallery&& o) noexcept : setting_(o.setting_), store_(std::move(o.store_)) { take(o); }
  /// As the move constructor.
  FlannGallery& operator=(FlannGallery&& o) noexcept {
    if (this != &o) {
      setting_ = o.setting_;
      store_ = std::move(o.store_);
      take(o);
    }
    return *this;
  }
  ~FlannGallery() = default;

  /// Adds a signature of identity `id` (the index is rebuilt on the next match). Refuses, as
  /// reid::Gallery does, a row length other than the gallery's (kLengthMismatch), an empty
  /// signature (kNoUsableJoints) and a row with NaN or infinite values (kNonFiniteDescriptor);
  /// a refused signature leaves the gallery and its index unchanged. Needs exclusive access.
  [[nodiscard]] Status enrol(IdentityId id, signature_type sig) {
    const Status s = store_.enrol(id, std::move(sig));
    if (s == Status::kOk) invalidate();
    return s;
  }

  /// Removes an identity and all its signatures; kUnknownIdentity when absent. Needs
  /// exclusive access.
  Status remove(IdentityId id) {
    const Status s = store_.remove(id);
    if (s == Status::kOk) invalidate();
    return s;
  }

  /// Builds the index now (if it is not built), so that the next match does not pay for it.
  /// Safe to call concurrently with match().
  void build() const { (void)built(); }

  /// Per-identity nearest-neighbour distances of `probe`, ids in identity_ids() order.
  [[nodiscard]] IdentityScores match(const signature_type& probe) const {
    IdentityScores out;
    match(probe, out);
    return out;
  }

  /// The same into `out`, reusing its capacity and this thread's scratch: no allocation by
  /// reid once `out` has held as many identities and this thread has matched against a
  /// gallery this large (FLANN's approximate searches still allocate: see the class comment).
  /// Returns out.status.
  Status match(const signature_type& probe, IdentityScores& out) const {
    out.status = Status::kOk;
    const auto& ids = store_.identity_ids();
    out.ids.assign(ids.begin(), ids.end());
    out.scores.assign(ids.size(), std::numeric_limits<float>::infinity());
    if (store_.size() == 0) return out.status = Status::kEmptyGallery;
    if (probe.empty()) return out.status = Status::kNoUsableJoints;
    if (probe.dims() != store_.dims()) return out.status = Status::kLengthMismatch;

    const Built& b = built();
    detail::CounterShard& counters = counters_[detail::counter_shard()];
    const JointMask m = index_mask();
    if (!b.nn || !covers(probe.mask(), m)) {
      counters.probes_fallback.fetch_add(1, std::memory_order_relaxed);
      counters.fallback_pairs.fetch_add(store_.size(), std::memory_order_relaxed);
      return store_.match(probe, out);
    }
    counters.probes_indexed.fetch_add(1, std::memory_order_relaxed);

    // The probe's vector on the index joints, laid out as the indexed rows (zero padding).
    auto& scratch = detail::match_scratch<T, flann_result>();
    if (scratch.query.size() < b.veclen) scratch.query.resize(b.veclen);
    if (scratch.hits.size() < b.k) scratch.hits.resize(b.k);
    T* const query = scratch.query.data();
    std::fill(pack(probe, m, query), query + b.veclen, T{});
    detail::KnnHits<flann_result> hits(scratch.hits.data(), b.k);
    try {
      b.nn->findNeighbors(hits, query, b.search);  // FLANN's virtual search (NNIndex)
    } catch (...) {  // FLANN's approximate searches allocate: on failure, answer by brute force
      return store_.match(probe, out);
    }

    const int n_mask = m.count();
    const Dist& d = store_.distance();
    const auto& sigs = store_.signatures();
    for (std::size_t r = 0; r < hits.size(); ++r) {
      if (hits[r].index >= b.row_sig.size()) continue;
      const std::size_t s = b.row_sig[hits[r].index];
      float score;
      if ((probe.mask() & sigs[s].mask()) == m) {
        score = n_mask < setting_.min_common_joints ? std::numeric_limits<float>::infinity()
                                                    : d.finish(static_cast<float>(hits[r].dist), n_mask);
      } else {
        score = signature_distance(d, probe, sigs[s], setting_.min_common_joints);
      }
      float& best = out.scores[b.owner_slot[s]];
      best = std::min(best, score);
    }
    for (const std::size_t s : b.fallback_sig) {
      float& best = out.scores[b.owner_slot[s]];
      best = std::min(best, signature_distance(d, probe, sigs[s], setting_.min_common_joints));
    }
    counters.fallback_pairs.fetch_add(b.fallback_sig.size(), std::memory_order_relaxed);
    return out.status;
  }

  [[nodiscard]] std::size_t identities() const noexcept { return store_.identities(); }
  [[nodiscard]] std::size_t size() const noexcept { return store_.size(); }
  [[nodiscard]] const std::vector<IdentityId>& identity_ids() const noexcept { return store_.identity_ids(); }
  [[nodiscard]] const std::vector<signature_type>& signatures() const noexcept { return store_.signatures(); }
  /// Identity of signature i.
  [[nodiscard]] IdentityId owner(std::size_t i) const noexcept { return store_.owner(i); }
  [[nodiscard]] int dims() const noexcept { return store_.dims(); }
  [[nodiscard]] const Setting& setting() const noexcept { return setting_; }
  [[nodiscard]] const Dist& distance() const noexcept { return store_.distance(); }
  /// The joints the index holds: Setting::index_mask restricted to the joint set.
  [[nodiscard]] JointMask index_mask() const noexcept { return setting_.index_mask & JointMask::first(JS::kCount); }

  /// Counters so far; the signature counts describe the current gallery. Safe to call
  /// concurrently with match(): each counter is exact, though a snapshot taken during matches
  /// may count a probe in one counter and not yet in another.
  [[nodiscard]] FlannGalleryStats stats() const {
    FlannGalleryStats s;
    const JointMask m = index_mask();
    for (const auto& sig : store_.signatures()) {
      if (!m.empty() && covers(sig.mask(), m))
        ++s.indexed_signatures;
      else
        ++s.fallback_signatures;
    }
    s.index_builds = index_builds_.load(std::memory_order_relaxed);
    for (const auto& c : counters_) {
      s.probes_indexed += c.probes_indexed.load(std::memory_order_relaxed);
      s.probes_fallback += c.probes_fallback.load(std::memory_order_relaxed);
      s.fallback_pairs += c.fallback_pairs.load(std::memory_order_relaxed);
    }
    return s;
  }

 private:
  using store_type = Gallery<T, JS, Dist>;
  using nn_index = ::flann::NNIndex<flann_dist>;

  /// An immutable built index: written once by the building thread before it is published,
  /// only read afterwards.
  struct Built {
    std::unique_ptr<nn_index> nn;           // null: every probe goes through the brute force
    std::vector<T> rows;                    // the indexed vectors; FLANN points into them
    std::vector<std::size_t> row_sig;       // index row -> signature
    std::vector<std::size_t> fallback_sig;  // signatures outside the index
    std::vector<std::size_t> owner_slot;    // signature -> position in identity_ids()
    std::size_t veclen = 0;                 // length of an indexed vector (padded)
    std::size_t k = 0;                      // neighbours retrieved per probe
    ::flann::SearchParams search;
  };

  [[nodiscard]] static bool covers(JointMask have, JointMask need) noexcept { return (have & need) == need; }

  /// Binary rows are padded to a multiple of 8 bytes (zeros in every vector, so no distance
  /// change), which keeps FLANN's 64-bit popcount loads aligned.
  [[nodiscard]] std::size_t vector_length(JointMask m) const noexcept {
    std::size_t len = static_cast<std::size_t>(m.count()) * static_cast<std::size_t>(store_.dims());
    if constexpr (std::is_same_v<T, std::uint8_t>) len = (len + 7u) / 8u * 8u;
    return len;
  }

  /// Writes the rows of `sig` on joints `m` one after the other into `out`; returns the end.
  static T* pack(const signature_type& sig, JointMask m, T* out) {
    const auto dims = static_cast<std::size_t>(sig.dims());
    std::uint32_t bits = m.bits();
    while (bits) {
      const int j = __builtin_ctz(bits);
      bits &= bits - 1u;
      std::memcpy(out, sig.row(j), dims * sizeof(T));
      out += dims;
    }
    return out;
  }

  /// Unlimited checks: FLANN's KD-tree then traverses fully. Hierarchical clustering has no
  /// "unlimited", so it gets every indexed point as its budget.
  [[nodiscard]] ::flann::SearchParams search_params(std::size_t indexed) const {
    int checks = setting_.checks;
    if (checks <= 0) {
      if constexpr (std::is_same_v<T, float>)
        checks = ::flann::FLANN_CHECKS_UNLIMITED;
      else
        checks = static_cast<int>(std::min<std::size_t>(indexed, std::numeric_limits<int>::max()));
    }
    ::flann::SearchParams p(checks);
    p.cores = 1;
    return p;
  }

  /// The FLANN index for `data` (not yet built). The concrete classes are those
  /// ::flann::Index would pick for the same parameters; holding the NNIndex directly lets a
  /// search take our own result set.
  [[nodiscard]] std::unique_ptr<nn_index> make_index(const ::flann::Matrix<T>& data) const {
    if (setting_.exact)
      return std::make_unique<::flann::LinearIndex<flann_dist>>(data, ::flann::LinearIndexParams(), flann_dist());
    if constexpr (std::is_same_v<T, float>) {
      // Unlimited checks traverse one tree fully; FLANN prints a warning for more trees.
      return std::make_unique<::flann::KDTreeIndex<flann_dist>>(
          data, ::flann::KDTreeIndexParams(setting_.checks > 0 ? std::max(1, setting_.trees) : 1), flann_dist());
    } else {
      return std::make_unique<::flann::HierarchicalClusteringIndex<flann_dist>>(
          data,
          ::flann::HierarchicalClusteringIndexParams(std::max(2, setting_.branching), ::flann::FLANN_CENTERS_RANDOM,
                                                     std::max(1, setting_.trees), std::max(1, setting_.leaf_max_size)),
          flann_dist());
    }
  }

  /// The published index, built first if there is none. Steady state: one acquire load.
  [[nodiscard]] const Built& built() const {
    if (const Built* b = published_.load(std::memory_order_acquire)) return *b;
    std::lock_guard<std::mutex> lock(build_mutex_);
    if (const Built* b = published_.load(std::memory_order_acquire)) return *b;  // another thread built it
    owned_ = rebuild();
    published_.store(owned_.get(), std::memory_order_release);
    index_builds_.fetch_add(1, std::memory_order_relaxed);  // after publishing: a thread that sees the count
    return *owned_;                                         // usually finds the index without the mutex
  }

  /// Drops the index; callers have exclusive access (enrol, remove, assignment).
  void invalidate() noexcept {
    published_.store(nullptr, std::memory_order_relaxed);
    owned_.reset();
  }

  /// Takes the index and counters of `o` (a move; exclusive access to both).
  void take(FlannGallery& o) noexcept {
    owned_ = std::move(o.owned_);
    published_.store(o.published_.load(std::memory_order_relaxed), std::memory_order_relaxed);
    o.published_.store(nullptr, std::memory_order_relaxed);
    index_builds_.store(o.index_builds_.load(std::memory_order_relaxed), std::memory_order_relaxed);
    for (std::size_t i = 0; i < detail::kCounterShards; ++i) {
      auto& to = counters_[i];
      auto& from = o.counters_[i];
      to.probes_indexed.store(from.probes_indexed.load(std::memory_order_relaxed), std::memory_order_relaxed);
      to.probes_fallback.store(from.probes_fallback.load(std::memory_order_relaxed), std::memory_order_relaxed);
      to.fallback_pairs.store(from.fallback_pairs.load(std::memory_order_relaxed), std::memory_order_relaxed);
    }
  }

  /// A new index over the stored signatures.
  [[nodiscard]] std::unique_ptr<Built> rebuild() const {
    auto b = std::make_unique<Built>();
    const auto& sigs = store_.signatures();
    const auto& ids = store_.identity_ids();
    std::unordered_map<IdentityId, std::size_t> slot;
    for (std::size_t i = 0; i < ids.size(); ++i) slot.emplace(ids[i], i);
    b->owner_slot.resize(sigs.size());
    for (std::size_t i = 0; i < sigs.size(); ++i) b->owner_slot[i] = slot[store_.owner(i)];

    const JointMask m = index_mask();
    b->veclen = m.empty() ? 0 : vector_length(m);
    for (std::size_t i = 0; i < sigs.size(); ++i) {
      if (b->veclen > 0 && covers(sigs[i].mask(), m))
        b->row_sig.push_back(i);
      else
        b->fallback_sig.push_back(i);
    }
    if (b->row_sig.empty()) {
      b->fallback_sig.clear();  // no index: every probe goes through the whole-gallery brute force
      return b;
    }
    const std::size_t n = b->row_sig.size();
    b->k = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, setting_.knn)), n);
    b->search = search_params(n);
    b->rows.assign(n * b->veclen, T{});
    for (std::size_t r = 0; r < n; ++r) pack(sigs[b->row_sig[r]], m, b->rows.data() + r * b->veclen);
    try {
      auto nn = make_index(::flann::Matrix<T>(b->rows.data(), n, b->veclen));
      nn->buildIndex();  // FLANN's virtual build (NNIndex)
      b->nn = std::move(nn);
    } catch (...) {  // FLANN could not build: every probe goes through brute force
      b->nn.reset();
    }
    return b;
  }

  Setting setting_;
  store_type store_{typename store_type::Setting{setting_.min_common_joints}};

  mutable std::atomic<const Built*> published_{nullptr};  // owned_.get() once built, else null
  mutable std::unique_ptr<Built> owned_;                  // written under build_mutex_ before publication
  mutable std::mutex build_mutex_;                        // taken only while no index is published
  mutable std::atomic<std::uint64_t> index_builds_{0};
  mutable std::array<detail::CounterShard, detail::kCounterShards> counters_{};
};

}  // namespace reid::flann

namespace reid {
/// Deprecated: the FLANN adapter's namespace before namespaces followed folders. Use
/// reid::flann; this alias keeps code written against reid::flann_adapter compiling and will be
/// removed in a later release.
namespace flann_adapter = flann;
}  // namespace reid
