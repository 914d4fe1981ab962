// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// PCM methods for reid_eval (PCM paper Sec. IV-VIII), on data with depth, person masks and skeletons:
//   pcm           per gallery identity a body model (reid::pcm::ModelBuilder over the warped clouds of its
//                 gallery frames, MLS-smoothed), per probe frame the warped cloud matched by ICP and the
//                 fitness of Eq. 1-2 (reid::pcm::PcmGallery; the smallest wins); R1-Multi by voting over
//                 the probe sequence's frames (reid::Vote), as the other methods.
//   pcm+skeleton  Eq. 5: per identity the PCM fitness times the distance of the 13-element skeleton
//                 descriptor (reid::ProductFusion of PcmGallery's and SkeletonGallery's scores).
//
// The stages are PcmPipeline's own (reid/pcm/pipeline.hpp): each frame a protocol uses is read once and
// PcmPipeline::warp() (filter, person cloud, segmentation, warp to the standard pose) runs on it then; the
// standard pose of a sequence is measured on its first frame that warps and kept for the sequence's other
// frames, as PcmPipeline::enrol() and match_sequence() do. The warped cloud is kept voxel-grid filtered to
// the model builder's voxel (1 cm; the builder filters every frame to it anyway and the gallery's probe voxels
// are coarser). Per trial, the gallery is then built from the trial's gallery frames (one model per
// identity, all its gallery frames merged) and every probe frame matched: the same ModelBuilder,
// PcmGallery, SkeletonGallery and ProductFusion calls as PcmPipeline::enrol() / match(), without reading
// the frames once per trial.
// Ground plane of the skeleton descriptor: the data's when it gives one, else the floor of the sequence's
// depth frames (reid::pcm::CloudGroundPlane over its first SequenceFloors::kFramesPerSequence frames),
// else fitted to the sequence's feet (reid::pcm::FootGroundPlane).
// Header-only; includes reid headers and the standard library only.

#include <algorithm>
#include <cstddef>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "evaluate.hpp"
#include "reid/core/frame.hpp"
#include "reid/core/identity_scores.hpp"
#include "reid/datasets/dataset.hpp"
#include "reid/eval/cmc.hpp"
#include "reid/matching/fusion.hpp"
#include "reid/pcm/cloud_ground_plane.hpp"
#include "reid/pcm/ground_plane.hpp"
#include "reid/pcm/model_builder.hpp"
#include "reid/pcm/pcm_gallery.hpp"
#include "reid/pcm/pipeline.hpp"
#include "reid/pcm/voxel_grid.hpp"

namespace reid_eval {

/// The PCM methods: name and one-line description.
inline const std::vector<std::pair<std::string, std::string>>& pcm_method_list() {
  static const std::vector<std::pair<std::string, std::string>> m = {
      {"pcm", "PCM body models (standard pose, ICP, fitness Eq. 1-2), smallest fitness per frame, voting"},
      {"pcm+skeleton", "PCM fitness x 13-element skeleton distance per identity (Eq. 5), voting"},
  };
  return m;
}

/// True for a name of pcm_method_list().
[[nodiscard]] inline bool is_pcm_method(const std::string& name) {
  const auto& l = pcm_method_list();
  return std::any_of(l.begin(), l.end(), [&](const auto& e) { return e.first == name; });
}

/// Why the PCM methods cannot run on data with contents `c` (empty when they can).
[[nodiscard]] inline std::string pcm_refusal(const reid::datasets::Contents& c) {
  std::string missing;
  const auto add = [&](bool has, const char* what) {
    if (!has) missing += (missing.empty() ? "" : ", ") + std::string(what);
  };
  add(c.depth, "depth images");
  add(c.mask, "person masks");
  add(c.skeleton, "skeletons (segmentation and the standard pose need the joints)");
  return missing.empty() ? std::string() : "it needs " + missing;
}

/// The floor of each sequence from its depth frames (reid::pcm::CloudGroundPlane), for data that gives
/// no ground plane: the first kFramesPerSequence frames of a sequence that have depth are fed (a static
/// camera; more frames add little to a plane fitted to thousands of points).
/// Thread safety: add() needs exclusive access; plane() is const.
template <class JS>
class SequenceFloors {
 public:
  static constexpr std::size_t kFramesPerSequence = 3;

  /// Feeds frame f of sequence `seq` (ignored once the sequence has its frames, or without depth).
  void add(std::size_t seq, const reid::Frame<JS>& f) {
    if (!f.has_depth()) return;
    auto it = acc_.find(seq);
    if (it == acc_.end()) it = acc_.emplace(seq, Entry{reid::pcm::CloudGroundPlane{}.template start<JS>(), 0}).first;
    if (it->second.frames >= kFramesPerSequence) return;
    it->second.acc.add(f);
    ++it->second.frames;
  }
  /// Fits every sequence's plane (call once after the frames).
  void fit() {
    for (auto& [seq, e] : acc_) {
      const auto r = e.acc.result();
      if (r.quality == reid::pcm::PlaneQuality::kFitted)
        planes_[seq] = reid::GroundPlane(r.plane.normal.x(), r.plane.normal.y(), r.plane.normal.z(), r.plane.offset);
      ++quality_[r.quality];
    }
  }
  /// The plane of sequence `seq` (a x + b y + c z + d = 0, normal up), when its floor was found.
  [[nodiscard]] std::optional<reid::GroundPlane> plane(std::size_t seq) const {
    const auto it = planes_.find(seq);
    return it == planes_.end() ? std::nullopt : std::optional<reid::GroundPlane>(it->second);
  }
  /// Sequences whose floor was found (kFitted) or not (kNone).
  [[nodiscard]] const std::map<reid::pcm::PlaneQuality, std::size_t>& quality() const noexcept { return quality_; }

 private:
  struct Entry {
    typename reid::pcm::CloudGroundPlane::Accumulator<JS> acc;
    std::size_t frames = 0;
  };
  std::map<std::size_t, Entry> acc_;
  std::map<std::size_t, reid::GroundPlane> planes_;
  std::map<reid::pcm::PlaneQuality, std::size_t> quality_;
};

/// What the PCM methods keep of one frame.
/// Thread safety: a plain value type.
template <class JS>
struct PcmFrame {
  reid::Cloud warped;                          ///< standard-pose cloud (1 cm voxels), empty when the warp failed
  reid::Status warp = reid::Status::kOk;       ///< PcmPipeline::warp()'s status
  std::optional<reid::Skeleton<JS>> skeleton;  ///< for the skeleton descriptor
  std::optional<reid::GroundPlane> ground_plane;
  std::optional<typename reid::pcm::SkeletonD13<JS>::Vector> descriptor;  ///< set by finish_sequences()
  reid::Status describe = reid::Status::kOk;                              ///< PcmPipeline::describe()'s status
};

/// The PCM methods' frame pass and evaluation (see the top of this header).
/// Thread safety: extract()/finish_sequences() need exclusive access; evaluate() is const.
template <class JS>
class PcmMethods {
 public:
  using Pipeline = reid::pcm::PcmPipeline<JS, reid::pcm::ModelBuilder, reid::pcm::PcmGallery>;
  using Descriptor = typename reid::pcm::SkeletonD13<JS>::Vector;

  PcmMethods() {
    // Every other depth pixel: a person at 2-4 m still gives thousands of points, more than the 1 cm
    // model voxels and the 4 cm probe voxels keep.
    pipeline_.cloud_source.setting.stride = 2;
  }

  /// Warps frame `f` (sequence key.first) to its sequence's standard pose and keeps the result.
  void extract(const reid::Frame<JS>& f, const FrameKey& key) {
    const auto t0 = Clock::now();
    auto& pose = poses_[key.first];
    PcmFrame<JS> out;
    out.warp = pipeline_.warp(f, pose, ws_);
    if (out.warp == reid::Status::kOk) {
      const reid::Status vs = reid::pcm::voxel_grid(ws_.warped, kStoreVoxel, out.warped, scratch_);
      if (vs != reid::Status::kOk) out.warp = vs;
    }
    if (f.skeleton) out.skeleton = *f.skeleton;
    out.ground_plane = f.ground_plane;
    if (!f.ground_plane) floors_.add(key.first, f);
    ++rejected_[out.warp];
    frames_.emplace(key, std::move(out));
    extraction_ms_ += ms_since(t0);
    ++extracted_;
  }

  /// After the frame pass: the ground plane of each sequence (the data's, else its floor from depth,
  /// else fitted to its feet) and the skeleton descriptor of every frame.
// g++ 12 -O3 still reports the frame copy below as maybe-uninitialized when inlining changes (the
// payload is written first, see there): a false positive, silenced here only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
  void finish_sequences() {
    const auto t0 = Clock::now();
    floors_.fit();
    for (auto& [key, pf] : frames_)
      if (!pf.ground_plane) pf.ground_plane = floors_.plane(key.first);
    std::map<std::size_t, reid::pcm::FootGroundPlane::Accumulator<JS>> feet;
    for (const auto& [key, pf] : frames_)
      if (pf.skeleton && !pf.ground_plane) {
        auto it = feet.find(key.first);
        if (it == feet.end()) it = feet.emplace(key.first, reid::pcm::FootGroundPlane{}.template start<JS>()).first;
        it->second.add(*pf.skeleton);
      }
    std::map<std::size_t, std::optional<reid::GroundPlane>> fitted;
    for (const auto& [seq, acc] : feet) {
      const auto fit = acc.result();
      ++planes_[fit.quality];
      if (fit.status() == reid::Status::kOk)
        fitted[seq] =
            reid::GroundPlane(fit.plane.normal.x(), fit.plane.normal.y(), fit.plane.normal.z(), fit.plane.offset);
      else
        fitted[seq] = std::nullopt;
    }
    for (auto& [key, pf] : frames_) {
      if (!pf.skeleton) {
        pf.describe = reid::Status::kNoSkeleton;
        continue;
      }
      reid::Frame<JS> f;
      f.skeleton = &*pf.skeleton;
      // The optional's payload is written before it is disengaged: copies of a frame whose plane was
      // never set read uninitialised bytes otherwise, which g++ 12 -O3 flags (maybe-uninitialized).
      f.ground_plane = reid::GroundPlane::Zero();
      f.ground_plane.reset();
      const std::optional<reid::GroundPlane>& plane = pf.ground_plane ? pf.ground_plane : fitted[key.first];
      if (plane) f.ground_plane.emplace(*plane);
      pf.describe = pipeline_.describe(f, ws_);
      if (pf.describe == reid::Status::kOk) pf.descriptor = ws_.descriptor;
    }
    extraction_ms_ += ms_since(t0);
  }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

  /// Method `name` ("pcm" or "pcm+skeleton") over the trials of `protocol`.
  [[nodiscard]] reid::eval::MethodResult evaluate(const std::string& name,
                                                  const std::vector<reid::datasets::Sequence>& seqs,
                                                  const reid::datasets::Protocol& protocol,
                                                  const std::vector<reid::datasets::Trial>& trials) const {
    const bool fused = name == "pcm+skeleton";
    using Sig = const PcmFrame<JS>*;
    std::map<FrameKey, std::optional<Sig>> sigs;
    std::size_t without = 0;
    for (const auto& [key, pf] : frames_) {
      const bool ok = pf.warp == reid::Status::kOk && (!fused || pf.descriptor);
      if (ok)
        sigs[key] = &pf;
      else
        ++without;
    }
    double build_ms = 0;
    std::size_t built_frames = 0, models = 0;
    std::map<reid::Status, std::size_t> model_failures;
    auto make_gallery = [&](const reid::datasets::Trial& trial) {
      const auto t0 = Clock::now();
      TrialGallery g(fused, pipeline_);
      // One model per identity: every gallery frame of it that warped (sequence order, frame order).
      std::map<reid::IdentityId, std::vector<const PcmFrame<JS>*>> by_id;
      for (const auto& pk : trial.gallery)
        for (std::size_t f : pk.frames) {
          const auto it = frames_.find({pk.sequence, f});
          if (it != frames_.end()) by_id[seqs[pk.sequence].identity].push_back(&it->second);
        }
      for (const auto& [id, fs] : by_id) {
        const reid::Status st = g.enrol_frames(id, fs, built_frames);
        if (st == reid::Status::kOk)
          ++models;
        else
          ++model_failures[st];
      }
      build_ms += ms_since(t0);
      return g;
    };
    auto r = evaluate_trials(sigs, seqs, protocol, trials, make_gallery);
    r.method = name;
    r.extraction_ms_per_frame = extracted_ ? extraction_ms_ / static_cast<double>(extracted_) : 0.0;
    r.figures.emplace_back("frames_extracted", static_cast<double>(extracted_));
    r.figures.emplace_back("frames_without_signature", static_cast<double>(without));
    r.figures.emplace_back("models_enrolled", static_cast<double>(models));
    r.figures.emplace_back("model_build_ms_per_frame",
                           built_frames ? build_ms / static_cast<double>(built_frames) : 0.0);
    for (const auto& [st, n] : rejected_)
      if (st != reid::Status::kOk)
        r.figures.emplace_back(std::string("warp rejected: ") + reid::to_string(st), static_cast<double>(n));
    for (const auto& [st, n] : model_failures)
      r.figures.emplace_back(std::string("model refused: ") + reid::to_string(st), static_cast<double>(n));
    if (fused) {
      for (const auto& [q, n] : floors_.quality())
        r.figures.emplace_back(std::string("ground_plane from depth: ") + plane_quality_name(q),
                               static_cast<double>(n));
      for (const auto& [q, n] : planes_)
        r.figures.emplace_back(std::string("ground_plane fitted to feet: ") + plane_quality_name(q),
                               static_cast<double>(n));
    }
    r.notes.emplace_back("pcm",
                         "ModelBuilder (1 cm voxels, per-part ICP, MLS) per gallery identity; PcmGallery "
                         "(probe 4 cm, ICP, Eq. 1-2 fitness); standard pose per sequence");
    if (fused) r.notes.emplace_back("fusion", "Eq. 5: PCM fitness x SkeletonD13 Euclidean distance (ProductFusion)");
    return r;
  }

  /// Frames kept so far.
  [[nodiscard]] std::size_t frames() const noexcept { return frames_.size(); }

 private:
  static constexpr float kStoreVoxel = 0.01f;

  static const char* plane_quality_name(reid::pcm::PlaneQuality q) {
    switch (q) {
      case reid::pcm::PlaneQuality::kGiven:
        return "given";
      case reid::pcm::PlaneQuality::kFitted:
        return "fitted";
      case reid::pcm::PlaneQuality::kFromBodyAxis:
        return "body-axis";
      case reid::pcm::PlaneQuality::kNone:
        return "none";
    }
    return "?";
  }

  /// One trial's galleries, in evaluate_trials()'s gallery shape: enrolled by enrol_frames() when it is
  /// made (evaluate_trials()'s per-frame enrol() is a no-op: a model is built from all frames at once).
  class TrialGallery {
   public:
    TrialGallery(bool fused, const Pipeline& p)
        : fused_(fused),
          pipeline_(&p),
          skeleton_(typename Pipeline::skeleton_gallery_type::Setting{reid::pcm::SkeletonMetric::kEuclidean}) {}

    reid::Status enrol_frames(reid::IdentityId id, const std::vector<const PcmFrame<JS>*>& fs, std::size_t& used) {
      reid::pcm::ModelBuilder builder;
      std::size_t added = 0;
      reid::Status last = reid::Status::kEmptyCloud;
      std::vector<Descriptor> ds;
      for (const auto* f : fs) {
        if (f->descriptor) ds.push_back(*f->descriptor);
        if (f->warp != reid::Status::kOk) {
          last = f->warp;
          continue;
        }
        const reid::Status st = builder.add(f->warped);
        if (st == reid::Status::kOk)
          ++added;
        else
          last = st;
      }
      used += fs.size();
      if (!ds.empty()) (void)skeleton_.enrol(id, ds);
      if (added == 0) return last;
      reid::Cloud model;
      if (const reid::Status st = builder.finish(model); st != reid::Status::kOk) return st;
      const reid::Status st = pcm_.enrol(id, model);
      if (st == reid::Status::kOk) ids_.push_back(id);
      return st;
    }
    /// No-op (see the class comment).
    reid::Status enrol(reid::IdentityId, const PcmFrame<JS>*) { return reid::Status::kOk; }
    /// PCM scores (fitness, m), or Eq. 5's fused scores.
    reid::IdentityScores match(const PcmFrame<JS>* f) {
      reid::IdentityScores pcm;
      pcm_.match(f->warped, pcm, ws_);
      if (!fused_) return pcm;
      reid::IdentityScores skel, out;
      if (f->descriptor)
        skeleton_.match_frame(*f->descriptor, skel, scratch_);
      else
        skel.status = reid::Status::kNoSkeleton;
      pipeline_->fusion(pcm, skel, out);
      return out;
    }
    [[nodiscard]] const std::vector<reid::IdentityId>& identity_ids() const noexcept { return ids_; }

   private:
    bool fused_;
    const Pipeline* pipeline_;
    reid::pcm::PcmGallery pcm_;
    reid::pcm::PcmGallery::Workspace ws_;
    typename Pipeline::skeleton_gallery_type skeleton_;
    Eigen::VectorXf scratch_;
    std::vector<reid::IdentityId> ids_;
  };

  Pipeline pipeline_;
  typename Pipeline::Workspace ws_;
  reid::pcm::VoxelGridScratch scratch_;
  std::map<std::size_t, typename Pipeline::pose_state> poses_;
  std::map<FrameKey, PcmFrame<JS>> frames_;
  std::map<reid::Status, std::size_t> rejected_;
  std::map<reid::pcm::PlaneQuality, std::size_t> planes_;
  SequenceFloors<JS> floors_;
  double extraction_ms_ = 0;
  std::size_t extracted_ = 0;
};

}  // namespace reid_eval
