// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The pipelines behind reid_eval's SPS methods (sps_methods.hpp has the tables): SpsMethod<P> keeps a
// pipeline and the signatures it extracted, evaluate_sps runs the trials, make_sps_runner<D> builds
// the method of descriptor D for a name. Included only by the sps_*.cpp units, one per descriptor
// family, each instantiating make_sps_runner for its descriptors.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "evaluate.hpp"
#include "options.hpp"
#include "reid/aggregators/aggregators.hpp"
#include "reid/descriptors/shifted.hpp"
#include "reid/descriptors/window_border.hpp"
#include "reid/distances/shift_tolerant.hpp"
#include "reid/flann/flann_gallery.hpp"
#include "reid/keypoints/crop_joints.hpp"
#include "reid/keypoints/skeleton_joints.hpp"
#include "reid/matching/learned_metric.hpp"
#include "reid/pipeline/sps_pipeline.hpp"
#include "sps_methods.hpp"

// The metric's fit (its Eigen decompositions) is compiled once, in sps_sift.cpp, not in each unit.
extern template reid::Status reid::LearnedMetric::fit<double>(const Eigen::MatrixXf&,
                                                              const std::vector<reid::IdentityId>&);

namespace reid_eval {

template <class Source, class Desc, class JointPolicy>
using Sps = reid::SpsPipeline<Source, Desc, reid::default_distance_t<Desc>, JointPolicy, reid::Vote>;

/// The pipeline of a crop method: joints placed from the image (CropJoints) are estimates, so SIFT
/// there is RootSIFT described at the joint and around it (Shifted), matched shift-tolerantly with
/// the per-joint mean of L2 distances (EuclideanPerJoint);
/// the other descriptors are as on skeletons. Measured on CAVIAR4REID M = 5 (README "Real data").
template <class Source, class Desc, class JointPolicy>
struct crop_pipeline {
  using type = Sps<Source, Desc, JointPolicy>;
};
template <class Source, class JointPolicy>
struct crop_pipeline<Source, reid::Sift, JointPolicy> {
  using type = reid::SpsPipeline<Source, reid::Shifted<reid::Sift>, reid::ShiftTolerant<reid::EuclideanPerJoint>,
                                 JointPolicy, reid::Vote>;
};

template <class T, class = void>
struct has_border_setting : std::false_type {};
template <class T>
struct has_border_setting<T, std::void_t<decltype(std::declval<T&>().setting.border)>> : std::true_type {};

/// One SPS method: its pipeline and the signatures of the frames it described.
template <class P>
struct SpsMethod {
  using pipeline_type = P;
  using Sig = typename P::signature_type;
  std::string name;
  P pipeline;
  bool learned_metric = false;  // match in a MetricGallery fitted on each trial's training people
  typename P::Extraction scratch;
  std::map<FrameKey, std::optional<Sig>> sigs;
  double extraction_ms = 0;
  std::size_t extracted = 0, failed = 0;
  std::map<reid::Status, std::size_t> rejected;  // why frames gave no signature

  void extract(const reid::Frame<JS>& f, FrameKey key) {
    const auto t0 = Clock::now();
    const reid::Status s = pipeline.extract(f, scratch);
    extraction_ms += ms_since(t0);
    ++extracted;
    if (s == reid::Status::kOk) {
      sigs[key] = scratch.signature;
    } else {
      sigs[key] = std::nullopt;
      ++failed;
      ++rejected[s];
    }
  }

  /// Windows that leave the image are described from a reflected border (person crops are small:
  /// at 64x128 every SIFT window at a joint reaches past the border).
  void use_border_model() {
    auto set = [](auto& d) {
      using T = std::decay_t<decltype(d)>;
      if constexpr (has_border_setting<T>::value) d.setting.border = reid::WindowBorder::kReflect101;
      if constexpr (std::is_same_v<T, reid::Shifted<reid::Sift>>) {
        d.inner.setting.border = reid::WindowBorder::kReflect101;
        d.inner.setting.root = true;
      }
    };
    using Dsc = std::decay_t<decltype(pipeline.descriptor)>;
    if constexpr (std::is_same_v<Dsc, Fused> || std::is_same_v<Dsc, FusedOrb>) {
      set(pipeline.descriptor.a);
    } else {
      set(pipeline.descriptor);
    }
  }

  void set_radius(float r) {
    if constexpr (std::is_same_v<std::decay_t<decltype(pipeline.keypoints)>, reid::SkeletonJoints<JS>>)
      pipeline.keypoints.setting.radius_m = r;
  }
};

using SkeletonSource = reid::SkeletonJoints<JS>;
using CropSource = reid::CropJoints<JS>;

/// Evaluates SPS method `m` over the trials (brute force, or FLANN with --matcher flann).
template <class M>
reid::eval::MethodResult evaluate_sps(const M& m, const std::vector<reid::datasets::Sequence>& seqs,
                                      const reid::datasets::Protocol& p,
                                      const std::vector<reid::datasets::Trial>& trials, const Options& o) {
  reid::eval::MethodResult r;
  using Sig = typename M::Sig;
  if constexpr (std::is_same_v<typename Sig::value_type, float>) {
    if (m.learned_metric) {
      std::string why;
      const auto make_gallery = [&](const reid::datasets::Trial& t) {
        // The metric of this trial, fitted on its training people only (never a test identity).
        std::vector<Sig> train;
        std::vector<reid::IdentityId> labels;
        for (const auto& pk : t.training)
          for (std::size_t f : pk.frames) {
            const auto it = m.sigs.find({pk.sequence, f});
            if (it == m.sigs.end() || !it->second) continue;
            train.push_back(*it->second);
            labels.push_back(seqs[pk.sequence].identity);
          }
        auto metric = std::make_shared<reid::LearnedMetric>();
        const reid::Status s = reid::fit_metric(*metric, train, labels);
        if (s != reid::Status::kOk)
          throw reid::Error(m.name, 0,
                            std::string("cannot learn the metric from the trial's training people (") +
                                std::to_string(train.size()) + " signatures): " + reid::to_string(s) +
                                (t.training.empty() ? "; this protocol has no training people (VIPeR has)" : ""));
        return reid::MetricGallery<JS>(std::move(metric));
      };
      r = evaluate_trials(m.sigs, seqs, p, trials, make_gallery, o.open_set);
      r.method = m.name;
      r.extraction_ms_per_frame = m.extracted ? m.extraction_ms / static_cast<double>(m.extracted) : 0.0;
      r.figures.emplace_back("frames_extracted", static_cast<double>(m.extracted));
      r.figures.emplace_back("frames_without_signature", static_cast<double>(m.failed));
      return r;
    }
  }
  using Dist = std::decay_t<decltype(m.pipeline.distance)>;
  if (o.flann) {
    if constexpr (std::is_same_v<Dist, reid::Euclidean> || std::is_same_v<Dist, reid::Hamming>) {
      using G = reid::flann::FlannGallery<typename M::Sig::value_type, JS, Dist>;
      r = evaluate_trials(
          m.sigs, seqs, p, trials, [](const reid::datasets::Trial&) { return G{}; }, o.open_set);
    } else {
      throw reid::Error(m.name, 0,
                        std::string("--matcher flann indexes Euclidean or Hamming rows; this method matches with ") +
                            std::string(Dist::kName) + " (use --matcher bruteforce)");
    }
  } else {
    r = evaluate_trials(
        m.sigs, seqs, p, trials, [&](const reid::datasets::Trial&) { return m.pipeline.make_gallery(); }, o.open_set);
  }
  r.method = m.name + (o.flann ? "+flann" : "");
  r.extraction_ms_per_frame = m.extracted ? m.extraction_ms / static_cast<double>(m.extracted) : 0.0;
  r.figures.emplace_back("frames_extracted", static_cast<double>(m.extracted));
  r.figures.emplace_back("frames_without_signature", static_cast<double>(m.failed));
  for (const auto& [status, count] : m.rejected)
    r.figures.emplace_back(std::string("rejected: ") + reid::to_string(status), static_cast<double>(count));
  return r;
}

/// The runner of a method (its pipeline kept alive by the calls).
template <class M>
SpsRunner runner_of(std::shared_ptr<M> m) {
  SpsRunner r;
  r.name = m->name;
  r.extract = [m](const reid::Frame<JS>& f, FrameKey key) { m->extract(f, key); };
  r.set_radius = [m](float radius) { m->set_radius(radius); };
  r.evaluate = [m](const std::vector<reid::datasets::Sequence>& seqs, const reid::datasets::Protocol& p,
                   const std::vector<reid::datasets::Trial>& trials,
                   const Options& o) { return evaluate_sps(*m, seqs, p, trials, o); };
  return r;
}

template <class D>
std::optional<SpsRunner> make_sps_runner(const std::string& full_name, bool crops) {
  std::optional<SpsRunner> out;
  const std::string suffix = "-kissme";
  const bool kissme = full_name.size() > suffix.size() &&
                      full_name.compare(full_name.size() - suffix.size(), suffix.size(), suffix) == 0;
  const std::string name = kissme ? full_name.substr(0, full_name.size() - suffix.size()) : full_name;
  auto try_one = [&](auto j) {
    using J = typename decltype(j)::type;
    if (out || name != std::string("sps-") + descriptor_name<D>() + joint_suffix<J>()) return;
    if (crops) {
      if constexpr (std::is_same_v<J, reid::AllJoints> || std::is_same_v<J, reid::NoHandsFeet<reid::AllJoints>>) {
        auto m = std::make_shared<SpsMethod<typename crop_pipeline<CropSource, D, J>::type>>();
        m->name = full_name;
        m->use_border_model();
        if constexpr (std::is_same_v<typename D::value_type, float>) {
          m->learned_metric = kissme;
        } else {
          if (kissme) return;
        }
        out = runner_of(std::move(m));
      }
    } else if (!kissme) {
      auto m = std::make_shared<SpsMethod<Sps<SkeletonSource, D, J>>>();
      m->name = name;
      out = runner_of(std::move(m));
    }
  };
  for_each_joint_policy(try_one, JointPolicies{});
  return out;
}

}  // namespace reid_eval
