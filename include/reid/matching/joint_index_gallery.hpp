// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/core/identity_scores.hpp"
#include "reid/core/joint_mask.hpp"
#include "reid/core/signature.hpp"
#include "reid/distances/distance.hpp"
#include "reid/matching/gallery.hpp"

namespace reid {

namespace detail {
/// Per-thread buffers of JointIndexGallery::match, grown but never shrunk.
struct JointIndexScratch {
  std::vector<float> table;               // probe row -> centroid distance, kMaxJoints x kMaxCells
  std::vector<float> projected;           // a probe row in the coarse space (float rows)
  std::vector<std::uint16_t> order;       // cell order of one joint
  std::vector<std::uint32_t> mark;        // signature -> epoch << 8 | votes (this query's when epoch matches)
  std::vector<std::uint32_t> candidates;  // signatures to estimate
  std::vector<float> estimate;            // their estimated distances
  std::vector<std::uint32_t> rank;        // candidate positions, ordered by estimate
  std::uint32_t epoch = 0;
};

/// The calling thread's scratch (one per thread, shared by every JointIndexGallery).
[[nodiscard]] inline JointIndexScratch& joint_index_scratch() {
  thread_local JointIndexScratch scratch;
  return scratch;
}

/// Estimate of a row distance from the probe-to-centroid distance q and the row-to-centroid
/// distance r (both in Dist::row units), the residual treated as independent of the probe.
/// Euclidean (squared L2): q + r, the expected value for an orthogonal residual. Hamming on
/// `bits` bits: q + r - 2qr/bits, the expected count when the bits that differ are independent.
/// Any other distance: q (the cell alone).
template <class Dist>
[[nodiscard]] inline float cell_estimate(float q, float r, float inv_bits) noexcept {
  if constexpr (std::is_same_v<Dist, Euclidean>) {
    (void)inv_bits;
    return q + r;
  } else if constexpr (std::is_same_v<Dist, Hamming>) {
    return q + r - 2.f * q * r * inv_bits;
  } else {
    (void)r;
    (void)inv_bits;
    return q;
  }
}
}  // namespace detail

/// What one JointIndexGallery::match looked at: signatures taken as candidates (step 2 of the
/// scheme) and signatures re-ranked exactly (step 4). Both are size() for a brute-force match.
struct JointIndexMatchStats {
  std::size_t candidates = 0;  ///< signatures filed in the visited cells (each counted once)
  std::size_t reranked = 0;    ///< signatures scored with reid::signature_distance
};

/// A gallery with the interface of reid::Gallery whose search serves arbitrary joint masks: an
/// inverted-file index per joint, candidates from the probe's own joints, exact re-ranking.
///
/// Scheme (an inverted file per joint, after the coarse quantiser of Jegou et al., "Product
/// quantization for nearest neighbor search", PAMI 2011, with the joints as sub-spaces, and a
/// vote over the joints in the spirit of multi-index hashing, Norouzi et al., CVPR 2012). Each
/// joint j has a codebook of up to `cells` centroids: k-means (Lloyd, `train_iterations` rounds
/// on `train_per_cell` x cells sampled rows of j), means for float rows, bitwise majority for
/// binary rows. Euclidean rows are quantised in a random +-1 projection to `projected_dims`
/// values (Johnson-Lindenstrauss: squared distances kept in expectation), which makes training
/// and the probe's table about 8 times cheaper at 128 values; binary rows as they are, under
/// Hamming. Every enrolled row of j is filed under its nearest centroid, with its distance to
/// it. A probe
///  1. computes its distance to every centroid of each of its joints (a table),
///  2. takes as candidates the signatures filed in the `probe_cells` nearest cells of any of its
///     joints, counting for each the probe joints that proposed it (its votes),
///  3. keeps the `vote_keep` x `rerank` candidates with most votes per joint shared with the
///     probe, and orders those by votes per shared joint minus an estimate of their distance
///     from the table (detail::cell_estimate per shared joint, averaged, scaled by the table's
///     mean): one person's frames fall in the probe's cells on most joints, others on a few,
///  4. re-ranks the `rerank` first exactly, with reid::signature_distance, and keeps per
///     identity the minimum, as reid::Gallery does.
/// Masks on either side are served as they are: a joint missing from the probe just adds no
/// candidates and no vote, one missing from a gallery signature is not in that joint's lists,
/// and the votes are counted per joint the two share.
///
/// What is approximate. Steps 2 and 3: the gallery's nearest signature is found when it lies in
/// one of the probe's visited cells and survives the vote and the estimate. Every score that is
/// reported is exact (reid::signature_distance of a real pair), so a score is never lower than
/// reid::Gallery's, and an identity none of whose signatures was re-ranked scores +infinity: it
/// ranks after every identity that was found (as in reid::flann::FlannGallery). With
/// `probe_cells >= cells` and `rerank <= 0` the search is exhaustive and the scores are
/// reid::Gallery's exactly.
/// Galleries smaller than `min_indexed` signatures have no index: they match by brute force.
/// The codebooks are trained once the gallery reaches `min_indexed` and again whenever it has
/// doubled since the last training; between trainings enrol() files the new rows under the
/// existing centroids, and remove() only drops rows. Training is deterministic (`seed`).
/// Measured in benchmarks/bench_scale.cpp (benchmarks/README.md, "Galleries at scale").
///
/// Cost. A probe with p joints costs p projections and p x cells coarse distances for the
/// table, the candidates' votes (about p x probe_cells x size / cells), the estimates of
/// vote_keep x rerank of them, and `rerank` exact signature distances. Memory per signature beyond reid::Gallery's: per
/// enrolled joint one byte (cell), one float (distance to the centroid) and a 4-byte list entry, plus a mask and an
/// owner slot.
///
/// Threads. match() and the other const members may run concurrently on any number of threads;
/// they take no lock and modify nothing shared (each thread has its own scratch). enrol(),
/// remove(), assignment and moves need exclusive access (no concurrent match), as for std
/// containers; enrol() may retrain the codebooks (size() x cells coarse distances: the enrol
/// that reaches 65,536 float signatures takes seconds). The index is plain data, so copies hold
/// the same index and copying may run concurrently with matches on the source.
/// Memory. match(probe, out) reuses `out` and a per-thread scratch (grown, never shrunk): in the
/// steady state it allocates nothing.
/// Bad input gives a Status, as reid::Gallery: kLengthMismatch, kEmptyGallery, kNoUsableJoints,
/// kNonFiniteDescriptor (enrolled rows, and here also probe rows: a NaN would disorder the
/// candidates' estimates).
template <class T, class JS, class Dist = typename detail::default_distance<T>::type>
class JointIndexGallery {
  static_assert(std::is_same_v<typename Dist::value_type, T>,
                "reid: the distance's value_type differs from the gallery's element type; Hamming needs std::uint8_t "
                "rows, Euclidean float rows");
  static_assert(std::is_same_v<T, float> || std::is_same_v<T, std::uint8_t>,
                "reid: JointIndexGallery trains its codebooks on float rows (means) or packed binary rows "
                "(bitwise majority); use reid::Gallery for other element types");

 public:
  using signature_type = Signature<T, JS>;
  using distance_type = Dist;
  /// Most cells per joint (a cell number fits in one byte).
  static constexpr int kMaxCells = 256;

  /// The gallery's configuration: a plain value, fixed at construction.
  struct Setting {
    int min_common_joints = 1;  ///< pairs sharing fewer joints score +infinity (as reid::Gallery)
    int cells = 256;            ///< centroids per joint (at most kMaxCells, at most the rows of the joint)
    /// Cells visited per probe joint (>= cells: every cell). Binary rows need one more than float
    /// rows for 99 % agreement (benchmarks/bench_scale.cpp).
    int probe_cells = std::is_same_v<T, float> ? 2 : 3;
    int rerank = 64;                 ///< candidates re-ranked exactly (<= 0: every candidate)
    int vote_keep = 4;               ///< candidates estimated after the vote: vote_keep x rerank
    int min_indexed = 2048;          ///< smaller galleries match by brute force
    int train_iterations = 4;        ///< k-means (Lloyd) iterations per codebook
    int train_per_cell = 16;         ///< k-means sample: this many rows per cell (all rows if fewer)
    int projected_dims = 16;         ///< Euclidean: cells live in a random +-1 projection of this many dims
                                     ///< (<= 0 or >= the row length: in the rows themselves)
    std::uint64_t seed = 0x5EEDull;  ///< k-means initialisation and sampling
  };

  JointIndexGallery() = default;
  explicit JointIndexGallery(Setting s, Dist d = Dist{})
      : setting_(s), store_(typename store_type::Setting{s.min_common_joints}, d) {}

  /// Adds a signature of identity `id`, filing its rows in the index (and training the codebooks
  /// when the gallery reaches min_indexed or has doubled since they were trained). Refuses what
  /// reid::Gallery refuses (kLengthMismatch, kNoUsableJoints, kNonFiniteDescriptor), leaving the
  /// gallery unchanged. Needs exclusive access.
  [[nodiscard]] Status enrol(IdentityId id, signature_type sig) {
    const std::uint32_t mask = sig.mask().bits();
    const std::size_t ids_before = store_.identities();
    const Status s = store_.enrol(id, std::move(sig));
    if (s != Status::kOk) return s;
    std::uint32_t slot;
    if (store_.identities() > ids_before) {
      slot = static_cast<std::uint32_t>(ids_before);
      slots_.emplace(id, slot);
    } else {
      slot = slots_.at(id);
    }
    slot_.push_back(slot);
    mask_.push_back(mask);
    codes_.resize(codes_.size() + kJoints);
    resid_.resize(resid_.size() + kJoints);
    const std::size_t i = store_.size() - 1;
    if (trained_) file(i);
    const std::size_t n = store_.size();
    if (n >= static_cast<std::size_t>(std::max(1, setting_.min_indexed)) && (!trained_ || n >= 2 * trained_size_))
      train();
    return Status::kOk;
  }

  /// Removes an identity and all its signatures; kUnknownIdentity when absent. The codebooks are
  /// kept (the lists are refiled). Needs exclusive access.
  Status remove(IdentityId id) {
    const auto it = slots_.find(id);
    if (it == slots_.end()) return Status::kUnknownIdentity;
    const std::uint32_t gone = it->second;
    const Status s = store_.remove(id);
    if (s != Status::kOk) return s;
    std::size_t w = 0;
    for (std::size_t r = 0; r < slot_.size(); ++r) {
      if (slot_[r] == gone) continue;
      slot_[w] = slot_[r] > gone ? slot_[r] - 1u : slot_[r];
      mask_[w] = mask_[r];
      std::copy_n(codes_.begin() + static_cast<std::ptrdiff_t>(r * kJoints), kJoints,
                  codes_.begin() + static_cast<std::ptrdiff_t>(w * kJoints));
      std::copy_n(resid_.begin() + static_cast<std::ptrdiff_t>(r * kJoints), kJoints,
                  resid_.begin() + static_cast<std::ptrdiff_t>(w * kJoints));
      ++w;
    }
    slot_.resize(w);
    mask_.resize(w);
    codes_.resize(w * kJoints);
    resid_.resize(w * kJoints);
    slots_.clear();
    const auto& ids = store_.identity_ids();
    for (std::size_t k = 0; k < ids.size(); ++k) slots_.emplace(ids[k], static_cast<std::uint32_t>(k));
    if (store_.size() == 0) {
      untrain();
    } else if (trained_) {
      for (auto& l : lists_) l.clear();
      for (std::size_t k = 0; k < store_.size(); ++k) refile(k);
    }
    return Status::kOk;
  }

  /// Per-identity nearest-neighbour distances of `probe`, ids in identity_ids() order.
  [[nodiscard]] IdentityScores match(const signature_type& probe) const {
    IdentityScores out;
    match(probe, out);
    return out;
  }

  /// The same into `out`, reusing its capacity and this thread's scratch (no allocation in the
  /// steady state). Returns out.status.
  Status match(const signature_type& probe, IdentityScores& out) const {
    JointIndexMatchStats unused;
    return match(probe, out, unused);
  }

  /// The same, also reporting what the search looked at in `stats`.
  Status match(const signature_type& probe, IdentityScores& out, JointIndexMatchStats& stats) const {
    stats = JointIndexMatchStats{};
    out.status = Status::kOk;
    const auto& ids = store_.identity_ids();
    out.ids.assign(ids.begin(), ids.end());
    out.scores.assign(ids.size(), std::numeric_limits<float>::infinity());
    if (store_.size() == 0) return out.status = Status::kEmptyGallery;
    if (probe.empty()) return out.status = Status::kNoUsableJoints;
    if (probe.dims() != store_.dims()) return out.status = Status::kLengthMismatch;
    if constexpr (std::is_floating_point_v<T>) {
      for (const T v : probe.data())
        if (!std::isfinite(v)) return out.status = Status::kNonFiniteDescriptor;
    }
    if (!trained_) {
      stats.candidates = stats.reranked = store_.size();
      return store_.match(probe, out);
    }

    const Dist& d = store_.distance();
    const int dims = store_.dims();
    const float inv_bits = 1.f / static_cast<float>(8 * dims);
    const std::size_t n = store_.size();
    detail::JointIndexScratch& sc = detail::joint_index_scratch();
    if (sc.table.size() < kTable) sc.table.resize(kTable);
    if (sc.order.size() < static_cast<std::size_t>(kMaxCells)) sc.order.resize(kMaxCells);
    if (sc.mark.size() < n) sc.mark.resize(n, 0u);
    if (++sc.epoch >= (1u << 24)) {  // the epoch has 24 bits: forget every old mark
      std::fill(sc.mark.begin(), sc.mark.end(), 0u);
      sc.epoch = 1;
    }
    const std::uint32_t epoch = sc.epoch;
    sc.candidates.clear();

    // 1-2: the table, and the signatures filed in each probe joint's nearest cells.
    const JointMask pm = probe.mask();
    double table_sum = 0;  // the table's mean scales the estimates against the votes
    int table_count = 0;
    std::uint32_t bits = pm.bits();
    while (bits) {
      const int j = __builtin_ctz(bits);
      bits &= bits - 1u;
      const int cells = cells_[static_cast<std::size_t>(j)];
      if (cells == 0) continue;  // no codebook: the joint adds no candidate
      float* t = sc.table.data() + static_cast<std::size_t>(j) * kMaxCells;
      const T* row = probe.row(j);
      if constexpr (std::is_same_v<T, float>) {
        if (sc.projected.size() < static_cast<std::size_t>(cdims_))
          sc.projected.resize(static_cast<std::size_t>(cdims_));
        row = coarse(row, sc.projected.data());
      }
      cell_distances(j, row, t);
      for (int c = 0; c < cells; ++c) table_sum += static_cast<double>(t[c]);
      table_count += cells;
      const int visit = std::min(cells, std::max(1, setting_.probe_cells));
      std::uint16_t* order = sc.order.data();
      for (int c = 0; c < cells; ++c) order[c] = static_cast<std::uint16_t>(c);
      if (visit < cells)
        std::nth_element(order, order + visit, order + cells,
                         [t](std::uint16_t a, std::uint16_t b) { return t[a] < t[b] || (t[a] == t[b] && a < b); });
      for (int v = 0; v < visit; ++v) {
        for (const std::uint32_t s : lists_[list_of(j, order[v])]) {
          // mark = epoch << 8 | votes (the probe joints whose visited cells hold s; <= 32).
          std::uint32_t& mk = sc.mark[s];
          if ((mk >> 8) == epoch) {
            ++mk;
            continue;
          }
          mk = (epoch << 8) | 1u;
          sc.candidates.push_back(s);
        }
      }
    }
    const std::size_t nc = sc.candidates.size();
    stats.candidates = nc;
    if (nc == 0) return out.status;

    // 3: rank the candidates by their votes per shared joint (what separates one person's frames
    // from the rest), keep vote_keep x rerank of them, and order those by votes and estimate.
    const std::size_t keep = setting_.rerank <= 0 ? nc : std::min(nc, static_cast<std::size_t>(setting_.rerank));
    if (keep < nc) {
      if (sc.estimate.size() < nc) sc.estimate.resize(nc);
      if (sc.rank.size() < nc) sc.rank.resize(nc);
      const int min_common = setting_.min_common_joints;
      constexpr float kInf = std::numeric_limits<float>::infinity();
      float* e = sc.estimate.data();
      for (std::size_t k = 0; k < nc; ++k) {
        const std::uint32_t s = sc.candidates[k];
        const int shared = __builtin_popcount(mask_[s] & pm.bits());
        e[k] = shared < min_common ? kInf : -static_cast<float>(sc.mark[s] & 255u) / static_cast<float>(shared);
        sc.rank[k] = static_cast<std::uint32_t>(k);
      }
      auto by_key = [e](std::uint32_t x, std::uint32_t y) { return e[x] < e[y] || (e[x] == e[y] && x < y); };
      const std::size_t pre = std::min(nc, keep * static_cast<std::size_t>(std::max(1, setting_.vote_keep)));
      if (pre < nc)
        std::nth_element(sc.rank.begin(), sc.rank.begin() + static_cast<std::ptrdiff_t>(pre),
                         sc.rank.begin() + static_cast<std::ptrdiff_t>(nc), by_key);
      // The estimate, scaled by the table's mean, breaks ties among equal votes and weighs
      // near-equal ones.
      const float scale =
          table_count > 0 && table_sum > 0 ? static_cast<float>(static_cast<double>(table_count) / table_sum) : 1.f;
      for (std::size_t r = 0; r < pre; ++r) {
        const std::uint32_t k = sc.rank[r];
        if (e[k] == kInf) continue;
        const std::uint32_t s = sc.candidates[k];
        std::uint32_t common = mask_[s] & pm.bits();
        const int shared = __builtin_popcount(common);
        const std::uint8_t* code = codes_.data() + static_cast<std::size_t>(s) * kJoints;
        const float* res = resid_.data() + static_cast<std::size_t>(s) * kJoints;
        float sum = 0.f;
        while (common) {
          const int j = __builtin_ctz(common);
          common &= common - 1u;
          if (cells_[static_cast<std::size_t>(j)] == 0) continue;
          sum += detail::cell_estimate<Dist>(sc.table[static_cast<std::size_t>(j) * kMaxCells + code[j]], res[j],
                                             inv_bits);
        }
        e[k] += sum / static_cast<float>(shared) * scale;
      }
      std::nth_element(sc.rank.begin(), sc.rank.begin() + static_cast<std::ptrdiff_t>(keep),
                       sc.rank.begin() + static_cast<std::ptrdiff_t>(pre), by_key);
      for (std::size_t k = 0; k < keep; ++k) sc.rank[k] = sc.candidates[sc.rank[k]];
    }
    const std::uint32_t* chosen = keep < nc ? sc.rank.data() : sc.candidates.data();
    stats.reranked = keep;

    // 4: exact re-ranking, per-identity minimum.
    const auto& sigs = store_.signatures();
    for (std::size_t k = 0; k < keep; ++k) {
      const std::uint32_t s = chosen[k];
      float& best = out.scores[slot_[s]];
      best = std::min(best, signature_distance(d, probe, sigs[s], setting_.min_common_joints));
    }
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
  /// True once the codebooks are trained (size() reached min_indexed); before, match() is brute force.
  [[nodiscard]] bool indexed() const noexcept { return trained_; }
  /// Bytes the index holds beyond the signatures (codebooks, cells, distances, lists, slots).
  [[nodiscard]] std::size_t index_bytes() const noexcept {
    std::size_t b = codes_.capacity() + resid_.capacity() * sizeof(float) +
                    (slot_.capacity() + mask_.capacity()) * sizeof(std::uint32_t);
    b += proj_.capacity() * sizeof(float);
    for (const auto& c : centroids_) b += c.capacity() * sizeof(T);
    b += lists_.capacity() * sizeof(typename decltype(lists_)::value_type);  // the lists' own headers
    for (const auto& l : lists_) b += l.capacity() * sizeof(std::uint32_t);
    return b;
  }

 private:
  using store_type = Gallery<T, JS, Dist>;
  static constexpr std::size_t kJoints = static_cast<std::size_t>(detail::joint_count_or_one<JS>());
  static constexpr std::size_t kTable = kJoints * static_cast<std::size_t>(kMaxCells);

  [[nodiscard]] static std::size_t list_of(int j, int c) noexcept {
    return static_cast<std::size_t>(j) * kMaxCells + static_cast<std::size_t>(c);
  }

  /// True when the cells live in a projection of the rows (Euclidean, projected_dims < dims).
  [[nodiscard]] bool projecting() const noexcept {
    return std::is_same_v<Dist, Euclidean> && setting_.projected_dims > 0 && setting_.projected_dims < store_.dims();
  }

  /// `row` in the coarse space: the row itself, or its projection written to `buf` (cdims_ values).
  [[nodiscard]] const T* coarse(const T* row, T* buf) const noexcept {
    if constexpr (std::is_same_v<T, float>) {
      if (!proj_.empty()) {
        const auto dims = static_cast<Eigen::Index>(store_.dims());
        using M = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
        Eigen::Map<Eigen::VectorXf>(buf, cdims_).noalias() =
            M(proj_.data(), cdims_, dims) * Eigen::Map<const Eigen::VectorXf>(row, dims);
        return buf;
      }
    }
    (void)buf;
    return row;
  }

  /// Distance in the coarse space: squared L2 for Euclidean (projected or not), else Dist::row.
  [[nodiscard]] float coarse_distance(const T* a, const T* b) const noexcept {
    if constexpr (std::is_same_v<Dist, Euclidean>) {
      using V = Eigen::Map<const Eigen::VectorXf>;
      return (V(a, cdims_) - V(b, cdims_)).squaredNorm();
    } else {
      return store_.distance().row(a, b, cdims_);
    }
  }

  /// Distances of a coarse row to every centroid of joint j, into out[0 .. cells). Euclidean:
  /// |c|^2 - 2 c.x + |x|^2 with one matrix-vector product (clamped at 0).
  void cell_distances(int j, const T* row, float* out) const noexcept {
    const auto ju = static_cast<std::size_t>(j);
    const int cells = cells_[ju];
    const T* cen = centroids_[ju].data();
    if constexpr (std::is_same_v<Dist, Euclidean>) {
      using M = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
      const Eigen::Map<const Eigen::VectorXf> x(row, cdims_);
      Eigen::Map<Eigen::VectorXf> o(out, cells);
      o.noalias() = M(cen, cells, cdims_) * x;
      const float xx = x.squaredNorm();
      const float* cn = cnorm_[ju].data();
      for (int c = 0; c < cells; ++c) out[c] = std::max(0.f, cn[c] - 2.f * out[c] + xx);
    } else {
      for (int c = 0; c < cells; ++c)
        out[c] = coarse_distance(row, cen + static_cast<std::size_t>(c) * static_cast<std::size_t>(cdims_));
    }
  }

  /// Nearest centroid of joint j to `row` (in the coarse space), and the distance to it.
  [[nodiscard]] std::pair<int, float> nearest(int j, const T* row) const noexcept {
    std::array<float, kMaxCells> dist;
    cell_distances(j, row, dist.data());
    int best = 0;
    float bd = std::numeric_limits<float>::infinity();
    for (int c = 0; c < cells_[static_cast<std::size_t>(j)]; ++c) {
      const float v = dist[static_cast<std::size_t>(c)];
      if (v < bd) {
        bd = v;
        best = c;
      }
    }
    return {best, bd};
  }

  /// Encodes signature i under the current codebooks and files it in the lists.
  void file(std::size_t i) {
    const signature_type& sig = store_.signatures()[i];
    std::uint32_t bits = mask_[i];
    while (bits) {
      const int j = __builtin_ctz(bits);
      bits &= bits - 1u;
      if (cells_[static_cast<std::size_t>(j)] == 0) continue;
      const auto [c, r] = nearest(j, coarse(sig.row(j), buf_.data()));
      codes_[i * kJoints + static_cast<std::size_t>(j)] = static_cast<std::uint8_t>(c);
      resid_[i * kJoints + static_cast<std::size_t>(j)] = r;
    }
    refile(i);
  }

  /// Files signature i (already encoded) in the lists of its joints.
  void refile(std::size_t i) {
    std::uint32_t bits = mask_[i];
    while (bits) {
      const int j = __builtin_ctz(bits);
      bits &= bits - 1u;
      if (cells_[static_cast<std::size_t>(j)] == 0) continue;
      lists_[list_of(j, codes_[i * kJoints + static_cast<std::size_t>(j)])].push_back(static_cast<std::uint32_t>(i));
    }
  }

  void untrain() {
    trained_ = false;
    trained_size_ = 0;
    cells_.fill(0);
    for (auto& c : centroids_) c.clear();
    for (auto& c : cnorm_) c.clear();
    proj_.clear();
    cdims_ = 0;
    for (auto& l : lists_) l.clear();
  }

  /// splitmix64 step: the training's deterministic generator.
  [[nodiscard]] static std::uint64_t next(std::uint64_t& s) noexcept {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  /// Centroid c of joint j := the mean (float) or bitwise majority (binary) of `members` rows.
  void update_centroid(int j, int c, const std::vector<const T*>& members) {
    const auto udims = static_cast<std::size_t>(cdims_);
    T* out = centroids_[static_cast<std::size_t>(j)].data() + static_cast<std::size_t>(c) * udims;
    if constexpr (std::is_same_v<T, float>) {
      std::vector<double> acc(udims, 0.0);
      for (const T* r : members)
        for (std::size_t k = 0; k < udims; ++k) acc[k] += r[k];
      for (std::size_t k = 0; k < udims; ++k) out[k] = static_cast<float>(acc[k] / static_cast<double>(members.size()));
    } else {
      std::vector<std::uint32_t> ones(udims * 8u, 0u);
      for (const T* r : members)
        for (std::size_t k = 0; k < udims; ++k)
          for (unsigned b = 0; b < 8u; ++b) ones[k * 8u + b] += (r[k] >> b) & 1u;
      for (std::size_t k = 0; k < udims; ++k) {
        unsigned v = 0;
        for (unsigned b = 0; b < 8u; ++b)
          if (2u * ones[k * 8u + b] > members.size()) v |= 1u << b;
        out[k] = static_cast<std::uint8_t>(v);
      }
    }
  }

  /// The squared norms of joint j's centroids (Euclidean's cell_distances).
  void update_norms(int j) {
    const auto ju = static_cast<std::size_t>(j);
    if constexpr (std::is_same_v<Dist, Euclidean>) {
      cnorm_[ju].resize(static_cast<std::size_t>(cells_[ju]));
      for (int c = 0; c < cells_[ju]; ++c)
        cnorm_[ju][static_cast<std::size_t>(c)] =
            Eigen::Map<const Eigen::VectorXf>(
                centroids_[ju].data() + static_cast<std::size_t>(c) * static_cast<std::size_t>(cdims_), cdims_)
                .squaredNorm();
    }
  }

  /// Trains every joint's codebook on a sample of its rows (k-means, Lloyd) and refiles all.
  void train() {
    const auto& sigs = store_.signatures();
    const std::size_t n = sigs.size();
    const int want_cells = std::clamp(setting_.cells, 1, kMaxCells);
    std::uint64_t rng = setting_.seed;
    // The coarse space: a random +-1 / sqrt(p) projection (Johnson-Lindenstrauss) for
    // Euclidean rows, which keeps squared distances in expectation, or the rows themselves.
    proj_.clear();
    cdims_ = store_.dims();
    if (projecting()) {
      cdims_ = setting_.projected_dims;
      proj_.resize(static_cast<std::size_t>(cdims_) * static_cast<std::size_t>(store_.dims()));
      const float a = 1.f / std::sqrt(static_cast<float>(cdims_));
      for (float& v : proj_) v = (next(rng) & 1u) ? a : -a;
    }
    buf_.assign(static_cast<std::size_t>(cdims_), T{});
    const auto udims = static_cast<std::size_t>(cdims_);
    std::vector<const T*> rows, sample;
    std::vector<T> sample_rows;
    std::vector<int> assign;
    std::vector<std::vector<const T*>> members(static_cast<std::size_t>(want_cells));
    for (std::size_t ju = 0; ju < kJoints; ++ju) {
      const int j = static_cast<int>(ju);
      rows.clear();
      for (std::size_t i = 0; i < n; ++i)
        if ((mask_[i] >> j) & 1u) rows.push_back(sigs[i].row(j));
      const int cells = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(want_cells), rows.size()));
      cells_[ju] = cells;
      centroids_[ju].assign(static_cast<std::size_t>(cells) * udims, T{});
      if (cells == 0) continue;
      // The sample: a partial Fisher-Yates shuffle of the rows.
      const std::size_t m = std::min(rows.size(), static_cast<std::size_t>(cells) *
                                                      static_cast<std::size_t>(std::max(1, setting_.train_per_cell)));
      for (std::size_t k = 0; k < m; ++k) std::swap(rows[k], rows[k + next(rng) % (rows.size() - k)]);
      sample_rows.resize(m * udims);
      sample.resize(m);
      for (std::size_t k = 0; k < m; ++k) {
        T* dst = sample_rows.data() + k * udims;
        const T* c = coarse(rows[k], dst);
        if (c != dst) std::copy_n(c, udims, dst);
        sample[k] = dst;
      }
      for (int c = 0; c < cells; ++c)  // initial centroids: the first sample rows (distinct positions)
        std::copy_n(sample[static_cast<std::size_t>(c)], udims,
                    centroids_[ju].data() + static_cast<std::size_t>(c) * udims);
      assign.assign(m, -1);
      update_norms(j);
      for (int it = 0; it < std::max(0, setting_.train_iterations); ++it) {
        bool changed = false;
        for (std::size_t k = 0; k < m; ++k) {
          const int c = nearest(j, sample[k]).first;
          changed = changed || c != assign[k];
          assign[k] = c;
        }
        if (!changed) break;
        for (auto& mb : members) mb.clear();
        for (std::size_t k = 0; k < m; ++k) members[static_cast<std::size_t>(assign[k])].push_back(sample[k]);
        for (int c = 0; c < cells; ++c) {
          auto& mb = members[static_cast<std::size_t>(c)];
          if (mb.empty()) {  // an empty cell takes a random sample row
            std::copy_n(sample[next(rng) % m], udims, centroids_[ju].data() + static_cast<std::size_t>(c) * udims);
          } else {
            update_centroid(j, c, mb);
          }
        }
        update_norms(j);
      }
    }
    for (auto& l : lists_) l.clear();
    for (std::size_t i = 0; i < n; ++i) file(i);
    trained_ = true;
    trained_size_ = n;
  }

  Setting setting_;
  store_type store_{typename store_type::Setting{setting_.min_common_joints}};
  std::unordered_map<IdentityId, std::uint32_t> slots_;  // identity -> position in identity_ids()
  std::vector<std::uint32_t> slot_;                      // signature -> position of its identity
  std::vector<std::uint32_t> mask_;                      // signature -> joint mask bits
  std::vector<std::uint8_t> codes_;                      // signature x joint -> cell
  std::vector<float> resid_;                             // signature x joint -> distance to its centroid
  std::array<int, kJoints> cells_{};                     // joint -> trained centroids (0: none)
  std::array<std::vector<T>, kJoints> centroids_;        // joint -> cells x cdims_
  std::array<std::vector<float>, kJoints> cnorm_;        // joint -> squared centroid norms (Euclidean)
  std::vector<std::vector<std::uint32_t>> lists_ = std::vector<std::vector<std::uint32_t>>(kTable);
  int cdims_ = 0;            // row length in the coarse space
  std::vector<float> proj_;  // cdims_ x dims, row-major (empty: no projection)
  std::vector<T> buf_;       // one coarse row (enrol / train only)
  bool trained_ = false;
  std::size_t trained_size_ = 0;
};

}  // namespace reid
