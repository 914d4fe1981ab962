// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The gallery of skeleton descriptors (PCM Sec. VII): frames and sequences matched by nearest
// neighbour over the enrolled frames, Euclidean or in the gallery's discriminant space. The
// descriptors themselves are pcm/skeleton_descriptor.hpp.
//
// Thread safety: SkeletonGallery's const members may run concurrently, enrol() needs exclusive
// access.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/core/identity_scores.hpp"
#include "reid/pcm/skeleton_descriptor.hpp"

namespace reid::pcm {

/// How a SkeletonGallery compares descriptors.
enum class SkeletonMetric {
  /// Euclidean on the descriptor as it is: PCM Sec. VII's nearest neighbour.
  kEuclidean,
  /// Euclidean after the gallery's linear discriminant projection (Fisher LDA): descriptors are
  /// whitened by the pooled within-person covariance S_w (every frame minus the mean of its own
  /// gallery sequence), then projected on the K = min(identities - 1, dims) directions of largest
  /// between-person variance (eigenvectors of the whitened S_b of the sequence means). Elements,
  /// and combinations of elements, that the tracker measures repeatably for one person weigh more
  /// than those that vary with pose or noise, by exactly their measured variance; directions in
  /// which the gallery's people do not differ are dropped. With one identity (K = 0) it falls
  /// back to the whitened distance (Mahalanobis with S_w).
  kDiscriminant,
};

/// How SkeletonGallery::match_sequence() turns the frames of a probe sequence into one score per
/// identity.
enum class SequenceScore {
  kMeanDistance,    ///< mean over the probe's frames of the frame's distance to the identity
  kMedianDistance,  ///< median of the same (robust to a few mis-tracked frames)
};

/// A gallery of skeleton descriptor sequences (fixed length D), matched by nearest neighbour over
/// every enrolled frame: the score of an identity for a probe frame is the distance to its nearest
/// enrolled frame (PCM Sec. VII: "the minimum distance between the test skeleton descriptor and
/// the descriptors of the i-th person of the training set"), in the space of `metric`. The
/// discriminant projection is re-estimated at each enrol(), from the gallery data only.
/// Thread safety: const members (match_frame, match_sequence, projection, ...) may run
/// concurrently; enrol() needs exclusive access.
template <int D>
class SkeletonGallery {
 public:
  using Vector = Eigen::Matrix<float, D, 1>;

  /// Flat settings with defaults.
  struct Setting {
    SkeletonMetric metric = SkeletonMetric::kDiscriminant;
    SequenceScore sequence_score = SequenceScore::kMeanDistance;
    /// Smallest within-person standard deviation credited to any direction (descriptor units,
    /// metres for distances). 1 mm: below any skeletal tracker's repeatability, so a direction
    /// that happened to be constant in a small gallery cannot take all the weight, and a singular
    /// S_w (fewer frames than dims) stays invertible.
    float min_sigma = 1e-3f;
  };

  SkeletonGallery() = default;
  explicit SkeletonGallery(Setting s) : setting_(s) {}

  /// Enrols one sequence of identity `id`: its per-frame descriptors. kNoUsableJoints for no
  /// frame, kNonFiniteDescriptor when a frame holds NaN or infinity; the gallery is unchanged then.
  /// Costs O(frames D^2) for the scatter, plus, under kDiscriminant, two D x D eigen
  /// decompositions and the re-projection of every enrolled frame.
  [[nodiscard]] Status enrol(IdentityId id, const std::vector<Vector>& frames) {
    if (frames.empty()) return Status::kNoUsableJoints;
    for (const auto& f : frames)
      if (!f.allFinite()) return Status::kNonFiniteDescriptor;
    Eigen::Matrix<double, D, 1> mean = Eigen::Matrix<double, D, 1>::Zero();
    for (const auto& f : frames) mean += f.template cast<double>();
    mean /= static_cast<double>(frames.size());
    if (within_.size() == 0) within_ = Eigen::MatrixXd::Zero(D, D);
    for (const auto& f : frames) {
      const Eigen::Matrix<double, D, 1> d = f.template cast<double>() - mean;
      within_.noalias() += d * d.transpose();
    }
    within_frames_ += frames.size();
    std::size_t slot = ids_.size();
    for (std::size_t i = 0; i < ids_.size(); ++i)
      if (ids_[i] == id) slot = i;
    if (slot == ids_.size()) ids_.push_back(id);
    for (const auto& f : frames) {
      raw_.push_back(f);
      owner_.push_back(slot);
    }
    seq_means_.push_back(mean);
    seq_ends_.push_back(raw_.size());
    train();
    return Status::kOk;
  }

  /// Identities in enrolment order (the order of every score list).
  [[nodiscard]] const std::vector<IdentityId>& identity_ids() const noexcept { return ids_; }
  /// Enrolled sequences.
  [[nodiscard]] std::size_t sequences() const noexcept { return seq_means_.size(); }
  /// Enrolled frames.
  [[nodiscard]] std::size_t frames() const noexcept { return raw_.size(); }
  /// Every enrolled frame, in enrolment order (what io/gallery_file.hpp saves).
  [[nodiscard]] const std::vector<Vector>& enrolled_frames() const noexcept { return raw_; }
  /// The end (exclusive, an index into enrolled_frames()) of each enrolled sequence, in order.
  [[nodiscard]] const std::vector<std::size_t>& sequence_ends() const noexcept { return seq_ends_; }
  /// The identity of enrolled frame `i`.
  [[nodiscard]] IdentityId frame_identity(std::size_t i) const noexcept { return ids_[owner_[i]]; }
  [[nodiscard]] const Setting& setting() const noexcept { return setting_; }
  /// The projection applied before the Euclidean distance (K x D; the identity under kEuclidean).
  [[nodiscard]] const Eigen::MatrixXf& projection() const noexcept { return projection_; }

  /// Scores of one probe frame against every identity (smaller is better) into `out`, reused
  /// (allocation-free once `out` and `scratch` have the gallery's sizes). kEmptyGallery for an
  /// empty gallery, kNonFiniteDescriptor for a non-finite probe; all scores +inf then.
  void match_frame(const Vector& probe, IdentityScores& out, Eigen::VectorXf& scratch) const {
    reset(out);
    if (ids_.empty()) {
      out.status = Status::kEmptyGallery;
      return;
    }
    if (!probe.allFinite()) {
      out.status = Status::kNonFiniteDescriptor;
      return;
    }
    scratch.noalias() = projection_ * probe;
    for (Eigen::Index i = 0; i < projected_.cols(); ++i) {
      const float d = (projected_.col(i) - scratch).squaredNorm();
      float& s = out.scores[owner_[static_cast<std::size_t>(i)]];
      s = std::min(s, d);
    }
    for (float& s : out.scores) s = std::sqrt(s);
  }
  /// match_frame with its own scratch (allocates the projected probe).
  void match_frame(const Vector& probe, IdentityScores& out) const {
    Eigen::VectorXf scratch;
    match_frame(probe, out, scratch);
  }

  /// Scores of one probe sequence (its per-frame descriptors): per identity, the mean or median
  /// (Setting::sequence_score) of the frames' scores. kEmptyGallery for an empty gallery,
  /// kNoUsableJoints for no frame, kNonFiniteDescriptor when no frame is finite (all +inf then).
  void match_sequence(const std::vector<Vector>& frames, IdentityScores& out) const {
    reset(out);
    if (ids_.empty()) {
      out.status = Status::kEmptyGallery;
      return;
    }
    if (frames.empty()) {
      out.status = Status::kNoUsableJoints;
      return;
    }
    IdentityScores one;
    Eigen::VectorXf scratch;
    std::vector<std::vector<float>> per_id(ids_.size());
    for (const auto& f : frames) {
      match_frame(f, one, scratch);
      if (one.status != Status::kOk) continue;
      for (std::size_t i = 0; i < ids_.size(); ++i) per_id[i].push_back(one.scores[i]);
    }
    if (per_id.front().empty()) {
      out.status = Status::kNonFiniteDescriptor;
      return;
    }
    for (std::size_t i = 0; i < ids_.size(); ++i) {
      auto& v = per_id[i];
      if (setting_.sequence_score == SequenceScore::kMedianDistance) {
        out.scores[i] = detail::median_in_place(v.begin(), v.end());
      } else {
        double sum = 0;
        for (const float x : v) sum += static_cast<double>(x);
        out.scores[i] = static_cast<float>(sum / static_cast<double>(v.size()));
      }
    }
  }

 private:
  void reset(IdentityScores& out) const {
    out.status = Status::kOk;
    out.ids.assign(ids_.begin(), ids_.end());
    out.scores.assign(ids_.size(), std::numeric_limits<float>::infinity());
  }

  void train() {
    if (setting_.metric == SkeletonMetric::kEuclidean) {
      projection_ = Eigen::MatrixXf::Identity(D, D);
    } else {
      // Whitening of the pooled within-person scatter, eigenvalues floored at min_sigma^2.
      const Eigen::MatrixXd sw = within_ / static_cast<double>(std::max<std::size_t>(within_frames_, 1));
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ew(sw);
      const double floor = static_cast<double>(setting_.min_sigma) * static_cast<double>(setting_.min_sigma);
      const Eigen::VectorXd inv_sd = ew.eigenvalues().cwiseMax(floor).cwiseSqrt().cwiseInverse();
      const Eigen::MatrixXd whiten = inv_sd.asDiagonal() * ew.eigenvectors().transpose();
      // Between-person scatter of the sequence means, whitened; its leading eigenvectors.
      const auto k = static_cast<Eigen::Index>(std::min<std::size_t>(ids_.size() - 1, static_cast<std::size_t>(D)));
      if (k < 1) {
        projection_ = whiten.cast<float>();
      } else {
        Eigen::Matrix<double, D, 1> grand = Eigen::Matrix<double, D, 1>::Zero();
        for (const auto& m : seq_means_) grand += m;
        grand /= static_cast<double>(seq_means_.size());
        Eigen::MatrixXd sb = Eigen::MatrixXd::Zero(D, D);
        for (const auto& m : seq_means_) sb.noalias() += (m - grand) * (m - grand).transpose();
        sb /= static_cast<double>(seq_means_.size());
        const Eigen::MatrixXd b = whiten * sb * whiten.transpose();
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eb(b);  // eigenvalues ascending
        projection_ = (eb.eigenvectors().rightCols(k).transpose() * whiten).cast<float>();
      }
    }
    projected_.resize(projection_.rows(), static_cast<Eigen::Index>(raw_.size()));
    for (std::size_t i = 0; i < raw_.size(); ++i)
      projected_.col(static_cast<Eigen::Index>(i)).noalias() = projection_ * raw_[i];
  }

  Setting setting_;
  std::vector<IdentityId> ids_;
  std::vector<Vector> raw_;         // every enrolled frame
  std::vector<std::size_t> owner_;  // identity slot of each frame
  std::vector<Eigen::Matrix<double, D, 1>> seq_means_;
  std::vector<std::size_t> seq_ends_;  // end of each sequence in raw_
  Eigen::MatrixXd within_;             // sum over sequences of the centred frame scatter
  std::size_t within_frames_ = 0;
  Eigen::MatrixXf projection_, projected_;
};

}  // namespace reid::pcm
