// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/core/identity_scores.hpp"
#include "reid/core/signature.hpp"

namespace reid {

/// The whole signature as one vector: the rows of joints 0 .. JS::kCount - 1, joint-major.
/// Needs every joint present (AJ on person crops gives each joint a row, so signatures are fixed
/// length); returns kTooFewJoints otherwise and kNoUsableJoints for an empty signature.
template <class JS>
[[nodiscard]] Status flatten_signature(const Signature<float, JS>& s, Eigen::VectorXf& out) {
  if (s.empty()) return Status::kNoUsableJoints;
  if (s.joints() != JS::kCount) return Status::kTooFewJoints;
  out.resize(static_cast<Eigen::Index>(s.data().size()));
  std::copy(s.data().begin(), s.data().end(), out.data());
  return Status::kOk;
}

/// A Mahalanobis metric learned from labelled people: KISSME (Koestinger et al., CVPR 2012).
/// Samples are PCA-reduced to `pca_dims`; with Sigma_S the covariance of differences of pairs of
/// one person and Sigma_D that of pairs of different people, M = inv(Sigma_S) - inv(Sigma_D)
/// (their Eq. 12), re-projected onto the cone of positive semi-definite matrices (clipping
/// negative eigenvalues), so that d(x, y) = ||W (x - y)||^2 with W = sqrt(Lambda+) U^T P.
/// Optionally (`xqda_dims` > 0) the PCA space is first reduced to the directions that best
/// separate the two covariances (XQDA's generalised eigenproblem Sigma_D w = lambda Sigma_S w,
/// Liao et al., CVPR 2015, Eq. 10), and the metric is learned there.
/// Thread safety: `project` and the other const members may run concurrently; `fit` needs
/// exclusive access.
class LearnedMetric {
 public:
  struct Setting {
    /// Dimensions kept by PCA (capped by the number of samples - 1 and the input length).
    /// With `regularisation`, chosen on VIPeR without test people (fit on half of a trial's 316
    /// training people, rank-1 on the other half, 3 trials), joint colour / SIFT + colour, AJ:
    /// pca 60: 25.5 / 25.5 %, 100: 24.9 / 21.3 %, 100 + ridge 0.1: 27.6 / 27.0 %,
    /// 150 + 0.1: 27.0 / 28.3 %, 200 + 0.2: 26.8 / 31.2 %.
    int pca_dims = 200;
    /// 0: plain KISSME in the PCA space; > 0: that many XQDA directions first.
    int xqda_dims = 0;
    /// Ridge added to Sigma_S, relative to its mean eigenvalue (0: none); chosen as pca_dims.
    double regularisation = 0.2;
    /// Fewer identities with two or more samples: kTooFewPeople.
    int min_identities = 2;
    /// Smallest / largest eigenvalue of a covariance below this: kSingularCovariance.
    double min_condition = 1e-9;
  };

  LearnedMetric() = default;
  explicit LearnedMetric(Setting s) : setting_(s) {}

  /// Learns the metric from `samples` (one sample per row) of the people `labels` (one per row).
  /// Refuses (kLengthMismatch) a label count other than the row count, (kNonFiniteDescriptor)
  /// NaN or infinite values, (kTooFewPeople) fewer than `min_identities` people with two
  /// samples or fewer than two people, and (kSingularCovariance) a covariance of differences that
  /// cannot be inverted. The metric is unchanged when it refuses.
  /// fit is a template (over `Real`, which must be double) only so that its Eigen decompositions (BDCSVD, the
  /// eigensolvers: 34 s of g++ -O3 per translation unit) are compiled where fit is called, not in every unit that
  /// includes this header; a program calling it from several units can instantiate it once with `extern template`
  /// (examples/eval/sps_methods_impl.hpp does).
  template <class Real = double>
  [[nodiscard]] Status fit(const Eigen::MatrixXf& samples, const std::vector<IdentityId>& labels) {
    static_assert(std::is_same_v<Real, double>, "reid: LearnedMetric::fit computes in double");
    const Eigen::Index n = samples.rows(), d = samples.cols();
    if (static_cast<std::size_t>(n) != labels.size()) return Status::kLengthMismatch;
    if (!samples.allFinite()) return Status::kNonFiniteDescriptor;
    std::unordered_map<IdentityId, std::vector<Eigen::Index>> members;
    for (Eigen::Index i = 0; i < n; ++i) members[labels[static_cast<std::size_t>(i)]].push_back(i);
    int paired = 0;
    for (const auto& [id, rows] : members)
      if (rows.size() >= 2) ++paired;
    if (members.size() < 2 || paired < std::max(1, setting_.min_identities) || d == 0) return Status::kTooFewPeople;

    using MatD = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;
    using VecD = Eigen::Matrix<Real, Eigen::Dynamic, 1>;
    const Eigen::Matrix<Real, 1, Eigen::Dynamic> mean = samples.cast<Real>().colwise().mean();
    const MatD centred = samples.cast<Real>().rowwise() - mean;
    const Eigen::Index k =
        std::min<Eigen::Index>({static_cast<Eigen::Index>(std::max(1, setting_.pca_dims)), n - 1, d});
    if (k < 1) return Status::kTooFewPeople;
    Eigen::BDCSVD<MatD> svd(centred, Eigen::ComputeThinV);
    MatD P = svd.matrixV().leftCols(k).transpose();  // k x d
    const MatD Y = centred * P.transpose();          // n x k

    // Sums over ordered pairs in closed form: sum_{i,j} (y_i - y_j)(y_i - y_j)^T = 2 m Y^T Y - 2 s s^T.
    const auto pair_sum = [](const MatD& Z) -> MatD {
      const VecD s = Z.colwise().sum().transpose();
      return 2.0 * static_cast<double>(Z.rows()) * (Z.transpose() * Z) - 2.0 * s * s.transpose();
    };
    MatD same = MatD::Zero(k, k);
    double same_pairs = 0;
    for (const auto& [id, rows] : members) {
      if (rows.size() < 2) continue;
      MatD Z(static_cast<Eigen::Index>(rows.size()), k);
      for (std::size_t r = 0; r < rows.size(); ++r) Z.row(static_cast<Eigen::Index>(r)) = Y.row(rows[r]);
      same += pair_sum(Z);
      same_pairs += static_cast<double>(rows.size()) * static_cast<double>(rows.size() - 1);
    }
    double all_pairs = static_cast<double>(n) * static_cast<double>(n - 1);
    const MatD diff = pair_sum(Y) - same;
    const double diff_pairs = all_pairs - same_pairs;
    MatD cov_s = same / same_pairs;
    MatD cov_d = diff / diff_pairs;
    if (setting_.regularisation > 0)
      cov_s += (setting_.regularisation * cov_s.trace() / static_cast<double>(k)) * MatD::Identity(k, k);

    if (setting_.xqda_dims > 0) {
      // XQDA: directions maximising w^T Sigma_D w / w^T Sigma_S w (Liao et al. Eq. 10).
      if (!well_conditioned(cov_s)) return Status::kSingularCovariance;
      Eigen::GeneralizedSelfAdjointEigenSolver<MatD> ge(cov_d, cov_s);
      if (ge.info() != Eigen::Success) return Status::kSingularCovariance;
      const Eigen::Index r = std::min<Eigen::Index>(setting_.xqda_dims, k);
      const MatD Wx = ge.eigenvectors().rightCols(r);  // k x r, largest ratios last
      cov_s = Wx.transpose() * cov_s * Wx;
      cov_d = Wx.transpose() * cov_d * Wx;
      P = Wx.transpose() * P;  // r x d
    }
    if (!well_conditioned(cov_s) || !well_conditioned(cov_d)) return Status::kSingularCovariance;
    // KISSME, Eq. 12: M = inv(Sigma_S) - inv(Sigma_D), then clipped to the PSD cone.
    const MatD M = cov_s.inverse() - cov_d.inverse();
    Eigen::SelfAdjointEigenSolver<MatD> es(0.5 * (M + M.transpose()));
    if (es.info() != Eigen::Success) return Status::kSingularCovariance;
    const VecD lambda = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    const MatD W = lambda.asDiagonal() * es.eigenvectors().transpose() * P;
    W_ = W.template cast<float>();
    mean_ = mean.transpose().template cast<float>();
    return Status::kOk;
  }

  /// Whether `fit` has succeeded.
  [[nodiscard]] bool fitted() const noexcept { return W_.size() > 0; }
  /// Length of the input vectors (0 before fit).
  [[nodiscard]] Eigen::Index input_dims() const noexcept { return W_.cols(); }
  /// Length of the projected vectors (0 before fit).
  [[nodiscard]] Eigen::Index output_dims() const noexcept { return W_.rows(); }
  [[nodiscard]] const Setting& setting() const noexcept { return setting_; }

  /// W (x - mean): squared Euclidean distances of projections are the learned distances.
  /// Precondition: fitted() and x.size() == input_dims().
  [[nodiscard]] Eigen::VectorXf project(const Eigen::VectorXf& x) const { return W_ * (x - mean_); }

  /// The learned distance d(x, y) = (x - y)^T M (x - y); +infinity when not fitted or when the
  /// lengths differ.
  [[nodiscard]] float distance(const Eigen::VectorXf& x, const Eigen::VectorXf& y) const {
    if (!fitted() || x.size() != W_.cols() || y.size() != W_.cols()) return std::numeric_limits<float>::infinity();
    return (project(x) - project(y)).squaredNorm();
  }

 private:
  template <class Mat>
  bool well_conditioned(const Mat& c) const {
    Eigen::SelfAdjointEigenSolver<Mat> es(c, Eigen::EigenvaluesOnly);
    if (es.info() != Eigen::Success) return false;
    const double lo = static_cast<double>(es.eigenvalues().minCoeff());
    const double hi = static_cast<double>(es.eigenvalues().maxCoeff());
    return std::isfinite(lo) && hi > 0 && lo > setting_.min_condition * hi;
  }

  Setting setting_;
  Eigen::MatrixXf W_;
  Eigen::VectorXf mean_;
};

/// Learns `metric` from labelled signatures (each flattened with flatten_signature). Returns the
/// first refusal of a signature (kTooFewJoints, kNoUsableJoints), kLengthMismatch for differing
/// lengths or label counts, or what LearnedMetric::fit returns.
template <class JS>
[[nodiscard]] Status fit_metric(LearnedMetric& metric, const std::vector<Signature<float, JS>>& sigs,
                                const std::vector<IdentityId>& labels) {
  if (sigs.size() != labels.size()) return Status::kLengthMismatch;
  if (sigs.empty()) return Status::kTooFewPeople;
  Eigen::MatrixXf X;
  Eigen::VectorXf v;
  for (std::size_t i = 0; i < sigs.size(); ++i) {
    if (const Status s = flatten_signature(sigs[i], v); s != Status::kOk) return s;
    if (i == 0) X.resize(static_cast<Eigen::Index>(sigs.size()), v.size());
    if (v.size() != X.cols()) return Status::kLengthMismatch;
    X.row(static_cast<Eigen::Index>(i)) = v.transpose();
  }
  return metric.fit(X, labels);
}

/// A gallery matched with a learned metric on whole signatures: enrolment flattens and projects
/// each signature once, matching is brute-force Euclidean in the projected space (the learned
/// distance), the minimum per identity, as Gallery does. Same enrol / match contract as Gallery.
/// Thread safety: `match` and the other const members may run concurrently; `enrol` needs
/// exclusive access. The metric is shared and never changed by the gallery.
template <class JS>
class MetricGallery {
 public:
  using signature_type = Signature<float, JS>;

  MetricGallery() = default;
  explicit MetricGallery(std::shared_ptr<const LearnedMetric> metric) : metric_(std::move(metric)) {}

  /// Adds a signature of identity `id`. Refuses (kNotTrained) without a fitted metric, what
  /// flatten_signature refuses, (kLengthMismatch) a length other than the metric's and
  /// (kNonFiniteDescriptor) NaN or infinite values; the gallery is unchanged then.
  [[nodiscard]] Status enrol(IdentityId id, const signature_type& sig) {
    Eigen::VectorXf v;
    if (const Status s = prepare(sig, v); s != Status::kOk) return s;
    const auto it = slots_.find(id);
    std::size_t slot = ids_.size();
    if (it == slots_.end()) {
      slots_.emplace(id, slot);
      ids_.push_back(id);
    } else {
      slot = it->second;
    }
    projected_.push_back(metric_->project(v));
    owner_.push_back(slot);
    return Status::kOk;
  }

  /// Per-identity minimum learned distances of `probe` (+infinity and a status when it cannot be
  /// matched: kEmptyGallery, kNotTrained, or what enrol would refuse).
  [[nodiscard]] IdentityScores match(const signature_type& probe) const {
    IdentityScores out;
    out.ids = ids_;
    out.scores.assign(ids_.size(), std::numeric_limits<float>::infinity());
    if (projected_.empty()) {
      out.status = Status::kEmptyGallery;
      return out;
    }
    Eigen::VectorXf v;
    if (const Status s = prepare(probe, v); s != Status::kOk) {
      out.status = s;
      return out;
    }
    const Eigen::VectorXf p = metric_->project(v);
    for (std::size_t i = 0; i < projected_.size(); ++i) {
      float& s = out.scores[owner_[i]];
      s = std::min(s, (projected_[i] - p).squaredNorm());
    }
    out.status = Status::kOk;
    return out;
  }

  [[nodiscard]] std::size_t identities() const noexcept { return ids_.size(); }
  [[nodiscard]] std::size_t size() const noexcept { return projected_.size(); }
  [[nodiscard]] const std::vector<IdentityId>& identity_ids() const noexcept { return ids_; }

 private:
  Status prepare(const signature_type& sig, Eigen::VectorXf& v) const {
    if (!metric_ || !metric_->fitted()) return Status::kNotTrained;
    if (const Status s = flatten_signature(sig, v); s != Status::kOk) return s;
    if (v.size() != metric_->input_dims()) return Status::kLengthMismatch;
    if (!v.allFinite()) return Status::kNonFiniteDescriptor;
    return Status::kOk;
  }

  std::shared_ptr<const LearnedMetric> metric_;
  std::vector<IdentityId> ids_;
  std::unordered_map<IdentityId, std::size_t> slots_;
  std::vector<Eigen::VectorXf> projected_;
  std::vector<std::size_t> owner_;
};

}  // namespace reid
