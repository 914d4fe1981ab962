// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
//
// reid_eval: runs re-identification methods on a dataset with the dataset kind's evaluation
// protocol and reports the SPS paper's Table I figures (extraction ms, matching ms, rank-1, nAUC,
// R1-Multi), as a table, JSON, CSV and a CMC plot.
//
//   reid_eval (--demo | --dataset KIND:PATH) [--method NAME]... [--shots M] [--trials T]
//             [--seed S] [--json FILE] [--csv FILE] [--plot FILE.png] [--open-set [--held-out K]]
//
// --open-set runs the watch-list protocol (eval/open_set_eval.hpp): each trial holds K identities
// out of the gallery, every probe is scored, and the report adds DIR at FAR 1 % and 10 % with the
// max_distance that gives them (an OpenSetRule a robot can use as it is).
//
// Each frame a protocol uses is read once and handed to every method; trials then draw galleries
// and probes from what was described. The set of methods is fixed at compile time; the command
// line picks among prebuilt pipelines in one place (make_sps_method), and the per-frame work inside
// a pipeline has no virtual call (eval/sps_methods.hpp).

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "eval/datasets.hpp"
#include "eval/evaluate.hpp"
#include "eval/keypoint_methods.hpp"
#include "eval/options.hpp"
#include "eval/pcm_methods.hpp"
#include "eval/skeleton_datasets.hpp"
#include "eval/skeleton_methods.hpp"
#include "eval/sps_methods.hpp"
#include "reid/core/tracker.hpp"
#include "reid/eval/report.hpp"
#include "reid/opencv/plot.hpp"

namespace {

using reid_eval::Options;

std::vector<reid_eval::MethodInfo> all_methods() {
  auto out = reid_eval::sps_method_list();
  for (auto& m : reid_eval::cloud_method_list()) out.push_back(m);
  for (auto& m : reid_eval::keypoint_method_list()) out.push_back(m);
  for (const auto& [name, what] : reid_eval::skeleton_method_list()) out.push_back({name, what, false, true});
  for (const auto& [name, what] : reid_eval::pcm_method_list()) out.push_back({name, what, false, false});
  return out;
}

bool is_skeleton_method(const std::string& name) {
  const auto& l = reid_eval::skeleton_method_list();
  return std::any_of(l.begin(), l.end(), [&](const auto& e) { return e.first == name; });
}

/// What the skeleton methods keep of a frame.
template <class DJS>
struct SkeletonFrame {
  std::optional<reid::Skeleton<DJS>> skeleton;
  std::optional<reid::GroundPlane> ground_plane;
};

/// Skeleton method `name` over the trials: one run per trial, CMCs and R1-Multi averaged.
template <class DJS>
reid::eval::MethodResult evaluate_skeleton(const std::string& name, const std::string& title,
                                           const std::map<reid_eval::FrameKey, SkeletonFrame<DJS>>& frames,
                                           const std::vector<reid::datasets::Sequence>& seqs,
                                           const std::vector<reid::datasets::Trial>& trials, bool open_set) {
  reid_eval::OpenSetTally open;
  std::vector<reid::eval::Cmc> cmc, cmc_q;
  std::vector<double> r1m, ex_ms, match_ms;
  reid::eval::MethodResult first;
  std::size_t probes = 0, sequences = 0;
  for (std::size_t t = 0; t < trials.size(); ++t) {
    const auto split =
        reid_eval::skeleton_split<DJS>(seqs, trials[t], [&](std::size_t s, std::size_t f) -> const SkeletonFrame<DJS>& {
          return frames.at({s, f});
        });
    auto r = reid_eval::run_skeleton_method<DJS>(name, title, split.gallery, split.probes, open_set ? &open : nullptr);
    cmc.push_back(r.cmc);
    cmc_q.push_back(r.cmc_per_query);
    r1m.push_back(r.r1_multi);
    ex_ms.push_back(r.extraction_ms_per_frame);
    match_ms.push_back(r.matching_ms_per_frame);
    probes += r.probes;
    sequences += r.sequences;
    if (t == 0) first = std::move(r);
  }
  first.cmc = reid::eval::mean_cmc(cmc);
  first.cmc_per_query = reid::eval::mean_cmc(cmc_q);
  first.r1_multi = reid_eval::mean_std(r1m).first;
  first.extraction_ms_per_frame = reid_eval::mean_std(ex_ms).first;
  first.matching_ms_per_frame = reid_eval::mean_std(match_ms).first;
  first.probes = probes;
  first.sequences = sequences;
  first.method = name;
  first.figures.emplace_back("trials", static_cast<double>(trials.size()));
  if (open_set) open.report(first);
  return first;
}

void usage(std::ostream& os) {
  os << "usage: reid_eval (--demo | --dataset KIND:PATH) [--method NAME]... [--shots M] [--trials T]\n"
        "                 [--seed S] [--json FILE] [--csv FILE] [--plot FILE.png]\n"
        "                 [--identities N] [--frames F] [--size WxH] [--radius R]\n"
        "                 [--matcher bruteforce|flann] [--open-set [--held-out K]]\n"
        "  (every option also takes the form --option=VALUE)\n\n"
        "  --demo              the built-in synthetic RGB-D people, easy (same illumination) and hard\n"
        "                      (illumination change, partial occlusion and back views in the probes)\n"
        "  --dataset KIND:PATH a dataset (repeatable); each kind has its evaluation protocol as default\n"
        "  --method NAME       a method to run (repeatable; default: every method that applies to the data)\n"
        "  --shots M           gallery frames per identity per trial (and probe frames, for multi-shot crops);\n"
        "                      default: the protocol's (CAVIAR4REID runs M = 1, 3 and 5; VIPeR 1; others all)\n"
        "  --trials T          random trials (default: the protocol's; needs a random draw: --shots or a\n"
        "                      protocol that draws identities)\n"
        "  --seed S            seed of the generator and of the draws (default 42)\n"
        "  --identities N, --frames F, --size WxH   size of the generated data (default 10, 20, 640x480)\n"
        "  --radius R          metric radius R of Eq. 1 around each joint, metres (default 0.10)\n"
        "  --matcher M         bruteforce (default, exact) or flann (KD-tree for real rows, hierarchical\n"
        "                      clustering for binary rows; approximate, as in the SPS paper's timings)\n"
        "  --open-set          open-set identification (watch list): each trial holds identities out of the\n"
        "                      gallery and scores every probe; reports DIR (detection-and-identification\n"
        "                      rate) at FAR (false-accept rate) 1 % and 10 %, and the max_distance giving it\n"
        "  --held-out K        identities held out per trial, drawn with the seed (default: 30 % of the\n"
        "                      gallery identities, at least 1; at least 2 must stay enrolled)\n"
        "  --json FILE, --csv FILE, --plot FILE.png|.jpg|.bmp   write the results (checked before the run)\n\n"
        "dataset kinds:\n";
  for (const auto& k : reid_eval::kind_list())
    os << "  " << k.kind << std::string(14 - std::min<std::size_t>(13, k.kind.size()), ' ') << k.what << "\n";
  os << "\nmethods:\n";
  for (const auto& m : all_methods())
    os << "  " << m.name << std::string(18 - std::min<std::size_t>(17, m.name.size()), ' ') << m.what << "\n";
}

// ---- progress ----------------------------------------------------------------------------------
class Progress {
 public:
  Progress(std::string what, std::size_t total) : what_(std::move(what)), total_(total), tty_(isatty(2) != 0) {}
  ~Progress() {
    if (tty_) std::fprintf(stderr, "\r%*s\r", 72, "");
  }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  void step() {
    ++done_;
    if (!tty_ || total_ == 0) return;
    const int width = 30;
    const int filled =
        static_cast<int>(static_cast<double>(width) * static_cast<double>(done_) / static_cast<double>(total_));
    std::fprintf(stderr, "\r%-28.28s [%.*s%*s] %3d%%", what_.c_str(), filled, "##############################",
                 width - filled, "",
                 static_cast<int>(100.0 * static_cast<double>(done_) / static_cast<double>(total_)));
    std::fflush(stderr);
  }

 private:
  std::string what_;
  std::size_t total_, done_ = 0;
  bool tty_;
};

/// One table: a dataset under one protocol variant, and its rows.
struct Table {
  std::string title, description, protocol;
  std::size_t identities = 0;
  std::vector<reid::eval::MethodResult> rows;
  bool multi_shot = false;
};

/// The methods that apply to data with these contents, when none is asked for.
std::vector<std::string> default_methods(const reid::datasets::Contents& c) {
  std::vector<std::string> out;
  if (c.colour && c.skeleton)
    for (const char* d : {"sift", "surf", "brief", "orb", "freak"})  // SPS Table I's 2D descriptors
      for (const char* j : {"", "-nhf"}) out.push_back(std::string("sps-") + d + j);
  if (c.colour && !c.skeleton)  // person crops: joints placed from the image, AJ (the paper's choice there)
    for (const char* m : {"sps-sift-aj", "sps-surf-aj", "sps-brief-aj", "sps-orb-aj", "sps-freak-aj", "sps-colour-aj",
                          "sps-fused-aj", "sps-fused-orb-aj"})
      out.emplace_back(m);
  if (c.colour && c.skeleton && c.depth && c.mask)
    for (const auto& m : reid_eval::default_cloud_methods()) out.push_back(m);
  if (c.skeleton)
    for (const auto& [name, what] : reid_eval::skeleton_method_list()) out.push_back(name);
  return out;
}

/// The frame as the SPS methods (joint set reid_eval::JS) see it: its own view when the dataset has
/// that joint set, else a copy with the skeleton converted through the joint-set traits.
template <class DJS>
reid::Frame<reid_eval::JS> sps_view(const reid::FrameData<DJS>& fd, std::optional<reid::Skeleton<reid_eval::JS>>& tmp) {
  if constexpr (std::is_same_v<DJS, reid_eval::JS>) {
    (void)tmp;
    return fd.view();
  } else {
    const auto v = fd.view();
    reid::Frame<reid_eval::JS> f;
    f.colour = v.colour;
    f.depth = v.depth;
    f.mask = v.mask;
    f.camera = v.camera;
    f.ground_plane = v.ground_plane;
    if (fd.skeleton) {
      tmp = reid::convert_joints<reid_eval::JS>(*fd.skeleton);
      f.skeleton = &*tmp;
    }
    return f;
  }
}

template <class D>
void run_dataset(const D& ds, const std::string& spec, const Options& o, std::vector<Table>& tables) {
  const auto contents = ds.contents();
  const std::string name = std::string(ds.kind());
  auto base = ds.protocol();
  // Methods: those asked for (each must apply to the data), or every one that applies.
  std::vector<std::string> names = o.methods;
  for (const auto& m : names) {
    const auto all = all_methods();
    const auto it = std::find_if(all.begin(), all.end(), [&](const auto& e) { return e.name == m; });
    if (it->needs_colour && !contents.colour)
      reid_eval::bad_args("method " + m + " needs colour images; " + spec + " has none");
    if (it->needs_skeleton && !contents.skeleton)
      reid_eval::bad_args("method " + m + " needs skeletons; " + spec + " has none");
    if (it->needs_depth && !(contents.depth && contents.mask))
      reid_eval::bad_args("method " + m + " needs depth images and person masks (the person's point cloud); " + spec +
                          " has " + (contents.depth ? "no masks" : "no depth"));
    if (o.open_set && reid_eval::is_pcm_method(m))
      reid_eval::bad_args("--open-set covers the SPS, keypoint and skeleton methods; " + m +
                          " (PCM) has no open-set evaluation yet");
    if (reid_eval::is_pcm_method(m))
      if (const auto why = reid_eval::pcm_refusal(contents); !why.empty())
        reid_eval::bad_args("method " + m + " does not apply to " + spec + ": " + why);
  }
  if (names.empty()) {
    names = default_methods(contents);
    // Protocols that draw their test people leave the others for training: the learned metric applies.
    if (contents.colour && !contents.skeleton && base.identities > 0)
      for (const char* m : {"sps-colour-aj-kissme", "sps-fused-aj-kissme"}) names.emplace_back(m);
  }
  if (names.empty()) reid_eval::bad_args("no method of this build applies to " + spec);
  // Protocol variants: --shots replaces the kind's shot variants.
  std::vector<int> shots = base.shot_variants;
  if (o.shots > 0) shots = {o.shots};
  if (shots.empty()) shots = {base.gallery_shots};
  if (o.trials > 0) base.trials = o.trials;
  std::vector<reid::datasets::Protocol> variants;
  std::vector<std::vector<reid::datasets::Trial>> trials;
  for (int m : shots) {
    auto p = base;
    p.gallery_shots = m;
    if (p.group_probes_by_identity) p.probe_shots = m;
    const bool random = p.gallery_shots > 0 || p.probe_shots > 0 || p.identities > 0;
    if (p.trials > 1 && !random && !o.open_set)  // open set: each trial holds out other identities
      reid_eval::bad_args("--trials " + std::to_string(p.trials) + " on " + spec +
                          " would repeat identical runs: every trial uses all frames; give --shots M to draw M frames "
                          "per identity in each trial");
    variants.push_back(p);
    trials.push_back(reid::datasets::draw_trials(ds.sequences(), p, o.seed));
    if (o.open_set) {
      const auto [held, why] = reid_eval::hold_out(trials.back(), ds.sequences(), o.held_out, o.seed);
      if (!why.empty()) reid_eval::bad_args("--open-set on " + spec + ": " + why);
    }
  }
  std::set<reid_eval::FrameKey> used;
  for (const auto& t : trials)
    for (const auto& k : reid::datasets::frames_used(t)) used.insert(k);

  std::vector<reid_eval::SpsRunner> sps;
  const bool crops = !contents.skeleton;  // no skeleton: joints placed from the image
  for (const auto& n : names) {
    if (is_skeleton_method(n) || reid_eval::is_pcm_method(n)) continue;
    if (auto m = reid_eval::make_sps_method(n, crops)) {
      sps.push_back(std::move(*m));
    } else if (auto k = reid_eval::make_keypoint_method(n)) {
      sps.push_back(std::move(*k));
    } else {
      reid_eval::bad_args("method " + n + " does not apply to " + spec +
                          ": without skeletons every placed joint is tracked, use the -aj or -aj-nhf methods");
    }
  }
  if (o.radius_m > 0.f)
    for (auto& m : sps) m.set_radius(o.radius_m);
  using DJS = typename D::joint_set;
  std::vector<std::string> skeleton_methods;
  for (const auto& n : names)
    if (is_skeleton_method(n)) skeleton_methods.push_back(n);
  std::map<reid_eval::FrameKey, SkeletonFrame<DJS>> skeletons;
  std::vector<std::string> pcm_methods;
  for (const auto& n : names)
    if (reid_eval::is_pcm_method(n)) pcm_methods.push_back(n);
  std::optional<reid_eval::PcmMethods<DJS>> pcm;
  if (!pcm_methods.empty()) pcm.emplace();
  reid_eval::SequenceFloors<DJS> floors;  // skeleton methods on depth data without a ground plane

  {
    Progress bar(name + " (" + std::to_string(used.size()) + " frames)", used.size());
    std::optional<reid::Skeleton<reid_eval::JS>> tmp;
    for (const auto& key : used) {
      const auto fd = ds.frame(key.first, key.second);
      if (!sps.empty()) {
        const auto f = sps_view(fd, tmp);
        for (auto& m : sps) m.extract(f, key);
      }
      if (!skeleton_methods.empty()) {
        skeletons[key] = {fd.skeleton, fd.ground_plane};
        if (!fd.ground_plane) floors.add(key.first, fd.view());
      }
      if (pcm) pcm->extract(fd.view(), key);
      bar.step();
    }
    if (pcm) pcm->finish_sequences();
    floors.fit();
    for (auto& [key, sf] : skeletons)
      if (!sf.ground_plane) sf.ground_plane = floors.plane(key.first);
  }
  for (std::size_t v = 0; v < variants.size(); ++v) {
    Table t;
    t.title = name;
    if (variants.size() > 1 || variants[v].gallery_shots > 0)
      t.title += " M=" + std::to_string(variants[v].gallery_shots);
    t.description = ds.describe();
    t.protocol = variants[v].description + " (" + std::to_string(trials[v].size()) + " trial(s), seed " +
                 std::to_string(o.seed) + ")";
    t.multi_shot = reid_eval::minimum_scoring(variants[v]);
    {
      std::set<reid::IdentityId> gallery_ids;
      if (!trials[v].empty())
        for (const auto& pk : trials[v].front().gallery) gallery_ids.insert(ds.sequences()[pk.sequence].identity);
      t.identities = gallery_ids.size();
    }
    for (auto& m : sps) {
      auto r = m.evaluate(ds.sequences(), variants[v], trials[v], o);
      r.dataset = t.title;
      reid_eval::note_shots(r, variants[v], trials[v], ds.sequences());
      t.rows.push_back(std::move(r));
    }
    for (const auto& n : skeleton_methods) {
      auto r = evaluate_skeleton<DJS>(n, t.title, skeletons, ds.sequences(), trials[v], o.open_set);
      r.dataset = t.title;
      reid_eval::note_shots(r, variants[v], trials[v], ds.sequences());
      t.rows.push_back(std::move(r));
    }
    for (const auto& n : pcm_methods) {
      auto r = pcm->evaluate(n, ds.sequences(), variants[v], trials[v]);
      r.dataset = t.title;
      reid_eval::note_shots(r, variants[v], trials[v], ds.sequences());
      t.rows.push_back(std::move(r));
    }
    tables.push_back(std::move(t));
  }
}

void print_table(const Table& t) {
  std::printf("\n%s: %s\n  protocol: %s\n", t.title.c_str(), t.description.c_str(), t.protocol.c_str());
  std::printf("%-22s %14s %14s %8s %8s %9s %8s\n", "Approach", "Extraction ms", "Matching ms", "Rank-1", "nAUC",
              "R1-Multi", "Probes");
  for (const auto& r : t.rows) {
    char multi[16];
    if (std::isfinite(r.r1_multi))
      std::snprintf(multi, sizeof multi, "%9.1f", 100.0 * r.r1_multi);
    else
      std::snprintf(multi, sizeof multi, "%9s", "-");
    std::printf("%-22s %14.2f %14.5f %8.1f %8.2f %s %8zu\n", r.method.c_str(), r.extraction_ms_per_frame,
                r.matching_ms_per_frame, 100.0 * r.cmc.rank1, 100.0 * r.cmc.nauc, multi, r.probes);
  }
  std::printf("(%s; rank-1, nAUC and R1-Multi in %%, per subject then averaged over trials; chance rank-1 = %.1f %%)\n",
              t.multi_shot ? "multi-shot probes: rank-1/nAUC per probe of M frames" : "rank-1/nAUC per frame",
              100.0 / static_cast<double>(std::max<std::size_t>(1, t.identities)));
}

/// A figure of a result by name; NaN when absent.
double figure(const reid::eval::MethodResult& r, const std::string& key) {
  for (const auto& [k, v] : r.figures)
    if (k == key) return v;
  return std::nan("");
}

/// The open-set figures of a table (reid_eval --open-set): DIR at FAR 1 % and 10 % per frame and
/// per sequence, with the max_distance that gives them (means over the trials).
void print_open_set_table(const Table& t) {
  if (t.rows.empty()) return;
  const auto& r0 = t.rows.front();
  std::printf("\n%s, open set: %.1f identities enrolled, %.1f held out per trial (%g trials)\n", t.title.c_str(),
              figure(r0, "open_set_enrolled_identities"), figure(r0, "open_set_held_out_identities"),
              figure(r0, "open_set_trials"));
  std::printf("%-22s %-8s %9s %12s %9s %12s %9s %9s\n", "Approach", "Level", "DIR@FAR1", "max_dist@1", "DIR@FAR10",
              "max_dist@10", "Enrolled", "Held-out");
  const auto pct = [](double v) {
    char b[16];
    if (std::isfinite(v))
      std::snprintf(b, sizeof b, "%9.1f", 100.0 * v);
    else
      std::snprintf(b, sizeof b, "%9s", "-");
    return std::string(b);
  };
  const auto num = [](double v) {
    char b[16];
    if (std::isfinite(v))
      std::snprintf(b, sizeof b, "%12.5g", v);
    else
      std::snprintf(b, sizeof b, "%12s", "-");
    return std::string(b);
  };
  for (const auto& r : t.rows)
    for (const char* level : {"frame", "sequence"}) {
      const std::string p = std::string("open_set_") + level + "_";
      std::printf("%-22s %-8s %s %s %s %s %9.0f %9.0f\n", r.method.c_str(), level,
                  pct(figure(r, p + "far1_dir")).c_str(), num(figure(r, p + "far1_max_distance")).c_str(),
                  pct(figure(r, p + "far10_dir")).c_str(), num(figure(r, p + "far10_max_distance")).c_str(),
                  figure(r, p + "enrolled_probes"), figure(r, p + "held_out_probes"));
    }
  std::printf(
      "(DIR in %%: enrolled probes identified and accepted, at the most lenient max_distance whose false-accept\n"
      " rate on held-out probes is <= 1 %% / 10 %%; means over trials; probes summed over trials; sequence =\n"
      " mean of the frames' distances per identity; JSON: open_set_* figures in notes)\n");
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = reid_eval::parse(argc, argv, usage, all_methods(), reid_eval::kind_list());
  try {
    if (!o.plot.empty()) (void)reid::opencv::plot_format_of(o.plot);
  } catch (const std::exception& e) {
    reid_eval::bad_args("--plot: " + reid_eval::without_prefix(e.what()));
  }
  std::vector<Table> tables;
  try {
    for (const auto& spec : o.datasets) {
      const auto ds = reid_eval::open_dataset(spec, o);
      const std::size_t before = tables.size();
      std::visit([&](const auto& d) { run_dataset(d, spec, o, tables); }, ds);
      for (std::size_t i = before; i < tables.size(); ++i) {
        print_table(tables[i]);
        if (o.open_set) print_open_set_table(tables[i]);
      }
    }
    std::vector<reid::eval::MethodResult> all;
    for (const auto& t : tables) all.insert(all.end(), t.rows.begin(), t.rows.end());
    if (!o.json.empty()) reid::eval::write_json(o.json, all);
    if (!o.csv.empty()) reid::eval::write_csv(o.csv, all);
    if (!o.plot.empty()) {
      reid::opencv::PlotSetting ps;
      ps.title = "CMC, " + std::string(o.demo ? "built-in demo" : o.datasets.front());
      auto labelled = all;
      if (tables.size() > 1)
        for (auto& r : labelled) r.method += " (" + r.dataset + ")";
      reid::opencv::write_cmc_plot(o.plot, labelled, ps);
    }
  } catch (const std::exception& e) {
    std::cerr << "reid_eval: " << reid_eval::without_prefix(e.what()) << "\n";
    return 1;
  }
  return 0;
}
