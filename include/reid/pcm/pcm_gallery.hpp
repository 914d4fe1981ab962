// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// PCM matching (Sec. IV): a probe cloud against every enrolled body model. Per model: the rough
// alignment (`initial`; the identity between two standard-pose clouds, whose origin is the hip centre
// and whose axes are the hip centre's: x to the person's left, y up, z forward out of the chest), ICP
// refinement (registration/icp.hpp) and the asymmetric fitness f_{probe->model} of Eq. 1-2
// (pcm/fitness.hpp); the smallest fitness wins. IdentityScores::scores are those fitness values
// (metres, smaller is better).
//
// Cost: each model's search structures are built once, at enrolment: a kd-tree over the whole model
// (Eq. 1 is always against every model point) and one over a copy voxel-grid filtered to
// Setting::icp_model_voxel, where ICP finds its pairs (alignment needs no more). The probe is downsampled twice with a
// voxel grid: to Setting::icp_voxel for ICP (alignment needs few points) and to Setting::probe_voxel for Eq. 1 (those
// points are the test cloud P2 of Eq. 1; a voxel grid keeps the shape and evens the density, so the score is the
// paper's on a uniformly resampled probe). ICP stops on convergence (Setting::icp, whose epsilons here are 1 mm / 1
// mrad / 0.1 % of the mean squared distance: finer steps than the probe's voxels cannot change a winner, and
// point-to-point ICP creeps in sub-millimetre steps).
//
// Early abandonment (Setting::early_abandonment, off by default): models are evaluated in enrolment
// order and the fitness pass of each is bounded by the best fitness so far (pcm/fitness.hpp): it stops
// once the partial sum proves the model's fitness exceeds the best. The winner is then exactly the
// one a full evaluation gives (the abandoned model's fitness is > the best so far >= the final best;
// ties go to the first in enrolment order either way: IdentityScores::best()). The scores of abandoned
// models are lower bounds of their fitness (all above the winner's), so ranks below 1 and score fusion
// (Eq. 5) need it off. Only the fitness pass is abandoned: no bound on the fitness after ICP exists
// before ICP has run.
//
// Bad input gives a status, never a silent winner: kEmptyGallery; kCloudInconsistent, kEmptyCloud,
// kTooFewPoints (fewer than Setting::min_probe_points after the Eq. 1 voxel grid) for the probe, with every
// score +infinity; kNotConverged when the ICP of no model converged (a probe far from every model, or
// not a person): the scores are then the fitness at the transforms reached, and match_details() says
// per model what ICP did.
//
// Allocation: match() with a Workspace (one per calling thread, reused) allocates nothing once the
// workspace and `out` have held a probe and a gallery of that size (the probe's positions are copied into
// the workspace, the two voxel grids and ICP's pair list reuse its buffers); without one, each call builds
// a workspace.
//
// Thread safety: const members (match) are safe to call concurrently, each caller with its own
// Workspace; enrol/remove need exclusive access.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "reid/core/cloud.hpp"
#include "reid/core/error.hpp"
#include "reid/core/identity_scores.hpp"
#include "reid/pcm/fitness.hpp"
#include "reid/pcm/voxel_grid.hpp"
#include "reid/registration/icp.hpp"

namespace reid::pcm {

/// Settings of PcmGallery. A flat value type.
struct PcmGallerySetting {
  float probe_voxel = 0.04f;          ///< voxel side (m) of the probe for Eq. 1 (the test cloud P2)
  float icp_voxel = 0.06f;            ///< voxel side (m) of the probe for ICP (coarser: alignment only)
  float icp_model_voxel = 0.02f;      ///< voxel side (m) of the model's ICP copy (0: ICP on the whole model)
  std::size_t min_probe_points = 30;  ///< fewer probe points after the voxel grid: kTooFewPoints
  std::size_t min_model_points = 30;  ///< enrol refuses smaller models (kTooFewPoints)
  bool early_abandonment = false;     ///< see the top of this header (exact rank 1, lower-bound scores)
  registration::IcpSetting icp{30, 0.05f, 1e-3f, 1e-3f, 1e-3f, 10};  ///< the refinement (5 cm pairs, 30 iterations)
};

/// What matching one probe against one model gave. A plain value type.
struct ModelMatch {
  IdentityId id = 0;
  registration::IcpResult icp;  ///< transform T_model_probe, converged, iterations, ICP fitness (m^2)
  FitnessResult fitness;        ///< Eq. 1 at icp.transform (abandoned: a lower bound)
};

/// The enrolled models and their search structures (see the top of this header).
/// Thread safety: const members are safe to call concurrently; enrol/remove need exclusive access.
class PcmGallery {
 public:
  using Setting = PcmGallerySetting;

  /// Reused buffers of one matching caller (see the top of this header). One per thread: not shareable.
  struct Workspace {
    Cloud positions, small, coarse;
    VoxelGridScratch voxel;
    registration::IcpScratch icp;
  };

  explicit PcmGallery(Setting setting = {}) : setting_(setting) {}

  /// Enrols (or replaces) the model of `id`; builds its kd-tree once. Returns kCloudInconsistent,
  /// kEmptyCloud (no finite point) or kTooFewPoints (fewer than Setting::min_model_points) and keeps
  /// the gallery unchanged then.
  Status enrol(IdentityId id, const Cloud& model) {
    if (!model.consistent()) return Status::kCloudInconsistent;
    std::vector<Eigen::Vector3f> pts;
    pts.reserve(model.size());
    for (const auto& p : model.points)
      if (p.allFinite()) pts.push_back(p);
    if (pts.empty()) return Status::kEmptyCloud;
    if (pts.size() < setting_.min_model_points) return Status::kTooFewPoints;
    // Two search structures: a coarser copy for ICP's pairs (alignment), the whole model for Eq. 1.
    Cloud whole, coarse;
    whole.points = pts;
    if (!(setting_.icp_model_voxel > 0.f) || voxel_grid(whole, setting_.icp_model_voxel, coarse) != Status::kOk ||
        coarse.size() < setting_.min_model_points)
      coarse.points = pts;
    auto entry =
        std::make_unique<Entry>(Entry{id, registration::IcpTarget(std::move(coarse.points)), search::KdTree(pts)});
    for (auto& e : entries_)
      if (e->id == id) {
        e = std::move(entry);
        return Status::kOk;
      }
    entries_.push_back(std::move(entry));
    return Status::kOk;
  }

  /// Removes identity `id`; false when it is not enrolled.
  bool remove(IdentityId id) {
    for (std::size_t i = 0; i < entries_.size(); ++i)
      if (entries_[i]->id == id) {
        entries_.erase(entries_.begin() + static_cast<std::ptrdiff_t>(i));
        return true;
      }
    return false;
  }

  [[nodiscard]] std::size_t size() const noexcept { return entries_.size(); }
  /// The identity of the model at `i` (enrolment order, i < size()).
  [[nodiscard]] IdentityId model_id(std::size_t i) const noexcept { return entries_[i]->id; }
  /// The model at `i` as enrolled (its finite points, in their order): enrolling them again under
  /// model_id(i) with this Setting rebuilds the same model (what io/gallery_file.hpp saves).
  [[nodiscard]] std::vector<Eigen::Vector3f> model_points(std::size_t i) const {
    return entries_[i]->model.input_points();
  }
  [[nodiscard]] const Setting& setting() const noexcept { return setting_; }

  /// Scores of `warped_probe` (standard pose) against every model from the identity alignment.
  void match(const Cloud& warped_probe, IdentityScores& out) const {
    match(warped_probe, Eigen::Isometry3f::Identity(), out, nullptr);
  }

  /// Scores from the rough alignment `T_model_probe` (the same for every model), with the per-model
  /// details in `details` when given (one entry per enrolled model, in enrolment order).
  void match(const Cloud& probe, const Eigen::Isometry3f& T_model_probe, IdentityScores& out,
             std::vector<ModelMatch>* details) const {
    Workspace ws;
    match(probe, T_model_probe, out, details, ws);
  }
  /// match() from the identity alignment with reused buffers: no allocation in the steady state.
  void match(const Cloud& warped_probe, IdentityScores& out, Workspace& ws) const {
    match(warped_probe, Eigen::Isometry3f::Identity(), out, nullptr, ws);
  }
  /// match() with reused buffers `ws` (and `details`, when given, reused too).
  void match(const Cloud& probe, const Eigen::Isometry3f& T_model_probe, IdentityScores& out,
             std::vector<ModelMatch>* details, Workspace& ws) const {
    out.clear();
    if (details) details->clear();
    for (const auto& e : entries_) {
      out.ids.push_back(e->id);
      out.scores.push_back(std::numeric_limits<float>::infinity());
    }
    if (entries_.empty()) {
      out.status = Status::kEmptyGallery;
      return;
    }
    if (!probe.consistent()) {
      out.status = Status::kCloudInconsistent;
      return;
    }
    // Matching uses positions only: the channels are not carried (copied into reused capacity).
    Cloud& positions = ws.positions;
    Cloud& small = ws.small;
    Cloud& coarse = ws.coarse;
    positions.clear();
    positions.points.assign(probe.points.begin(), probe.points.end());
    Status vs = voxel_grid(positions, setting_.probe_voxel, small, ws.voxel);
    if (vs == Status::kOk) vs = voxel_grid(positions, setting_.icp_voxel, coarse, ws.voxel);
    if (vs != Status::kOk) {
      out.status = vs;
      return;
    }
    if (small.size() < setting_.min_probe_points) {
      out.status = Status::kTooFewPoints;
      return;
    }
    float best = std::numeric_limits<float>::infinity();
    bool any_converged = false;
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      const Entry& e = *entries_[i];
      ModelMatch m;
      m.id = e.id;
      m.icp = registration::icp(coarse.points, e.target, T_model_probe, setting_.icp, ws.icp);
      any_converged = any_converged || m.icp.converged;
      const float bound = setting_.early_abandonment ? best : std::numeric_limits<float>::infinity();
      m.fitness = fitness(small.points, e.model, m.icp.transform, bound);
      if (m.fitness.status == Status::kOk) {
        out.scores[i] = m.fitness.value;
        if (!m.fitness.abandoned && m.fitness.value < best) best = m.fitness.value;
      }
      if (details) details->push_back(m);
    }
    out.status = any_converged ? Status::kOk : Status::kNotConverged;
  }

 private:
  struct Entry {
    IdentityId id;
    registration::IcpTarget target;  // the ICP copy (Setting::icp_model_voxel)
    search::KdTree model;            // the whole model, for Eq. 1
  };

  Setting setting_;
  std::vector<std::unique_ptr<Entry>> entries_;
};

}  // namespace reid::pcm
