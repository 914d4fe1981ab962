// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
//
// reid_eval: runs re-identification methods on a dataset and reports the SPS paper's Table I
// figures (extraction ms, matching ms, rank-1, nAUC, R1-Multi), as a table, JSON, CSV and a
// CMC plot.
//
//   reid_eval (--demo | --dataset KIND:PATH) [--method NAME]... [--shots M] [--trials T]
//             [--seed S] [--json FILE] [--csv FILE] [--plot FILE.png]
//
// The set of methods is fixed at compile time; the command line picks among prebuilt
// pipelines in one place (make_method), so the per-frame work has no virtual call.

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "reid/aggregators/aggregators.hpp"
#include "reid/descriptors/sift.hpp"
#include "reid/eval/cmc.hpp"
#include "reid/eval/report.hpp"
#include "reid/flann/flann_gallery.hpp"
#include "reid/opencv/orb.hpp"
#include "reid/opencv/plot.hpp"
#include "reid/pipeline/sps_pipeline.hpp"
#include "reid/synth/people.hpp"

namespace {

std::string decision_text(std::optional<reid::IdentityId> id) { return id ? std::to_string(*id) : std::string("none"); }

using Clock = std::chrono::steady_clock;
using JS = reid::KinectV1;
using Source = reid::SkeletonJoints<JS>;
template <class Desc, class JointPolicy>
using Sps = reid::SpsPipeline<Source, Desc, reid::default_distance_t<Desc>, JointPolicy, reid::Vote>;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// ---- command line ------------------------------------------------------------------------------
struct Options {
  bool demo = false;
  std::vector<std::string> datasets;  // KIND:PATH
  std::vector<std::string> methods;
  int shots = 0;  // gallery frames per identity; 0 = all
  int trials = 1;
  std::uint64_t seed = 42;
  int identities = 10;
  int frames = 20;
  int width = 640, height = 480;
  float radius_m = 0.f;  // R of SPS Eq. 1; 0 = the keypoint source's default
  bool flann = false;    // match through a FLANN index instead of brute force
  std::string json, csv, plot;
};

const std::vector<std::pair<std::string, std::string>>& method_list() {
  static const std::vector<std::pair<std::string, std::string>> m = {
      {"sps-sift", "SPS, SIFT at skeleton joints, tracked joints (TJ), Euclidean"},
      {"sps-sift-nhf", "SPS, SIFT, TJ without hands and feet (NHF)"},
      {"sps-sift-aj", "SPS, SIFT, all joints with symmetric substitution (AJ)"},
      {"sps-sift-aj-nhf", "SPS, SIFT, AJ without hands and feet"},
      {"sps-orb", "SPS, ORB at skeleton joints, TJ, Hamming"},
      {"sps-orb-nhf", "SPS, ORB, TJ without hands and feet"},
      {"sps-orb-aj", "SPS, ORB, AJ"},
      {"sps-orb-aj-nhf", "SPS, ORB, AJ without hands and feet"},
  };
  return m;
}

void usage(std::ostream& os) {
  os << "usage: reid_eval (--demo | --dataset KIND:PATH) [--method NAME]... [--shots M] [--trials T]\n"
        "                 [--seed S] [--json FILE] [--csv FILE] [--plot FILE.png]\n"
        "                 [--identities N] [--frames F] [--size WxH] [--radius R]\n"
        "                 [--matcher bruteforce|flann]\n\n"
        "  --demo              the built-in synthetic RGB-D people, easy (same illumination) and hard\n"
        "                      (illumination change, partial occlusion and back views in the probes)\n"
        "  --dataset KIND:PATH a dataset; kinds: synth:easy, synth:hard (the generated people)\n"
        "  --method NAME       a method to run (repeatable; default: sps-sift sps-sift-nhf sps-orb sps-orb-nhf)\n"
        "  --shots M           gallery frames per identity (default: all); --trials T repeats with other draws\n"
        "  --seed S            seed of the generator and of the draws (default 42)\n"
        "  --identities N, --frames F, --size WxH   size of the generated data (default 10, 20, 640x480)\n"
        "  --radius R          metric radius R of Eq. 1 around each joint, metres (default 0.10)\n"
        "  --matcher M         bruteforce (default, exact) or flann (KD-tree for real rows, hierarchical\n"
        "                      clustering for binary rows; approximate, as in the SPS paper's timings)\n"
        "  --json FILE, --csv FILE, --plot FILE.png write the results\n\n"
        "methods:\n";
  for (const auto& [name, what] : method_list())
    os << "  " << name << std::string(18 - std::min<std::size_t>(17, name.size()), ' ') << what << "\n";
}

[[noreturn]] void bad_args(const std::string& msg) {
  std::cerr << "reid_eval: " << msg << "\n(see reid_eval --help)\n";
  std::exit(2);
}

long parse_int(const std::string& flag, const std::string& v, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0 || x < lo || x > hi)
    bad_args(flag + " needs a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got '" + v +
             "'");
  return x;
}

Options parse(int argc, char** argv) {
  Options o;
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc) bad_args(std::string(argv[i]) + " needs a value");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      usage(std::cout);
      std::exit(0);
    } else if (a == "--demo") {
      o.demo = true;
    } else if (a == "--dataset") {
      o.datasets.push_back(value(i));
    } else if (a == "--method") {
      o.methods.push_back(value(i));
    } else if (a == "--shots") {
      o.shots = static_cast<int>(parse_int(a, value(i), 1, 100000));
    } else if (a == "--trials") {
      o.trials = static_cast<int>(parse_int(a, value(i), 1, 1000));
    } else if (a == "--seed") {
      o.seed = static_cast<std::uint64_t>(parse_int(a, value(i), 0, 2147483647L));
    } else if (a == "--identities") {
      o.identities = static_cast<int>(parse_int(a, value(i), 2, 1000));
    } else if (a == "--frames") {
      o.frames = static_cast<int>(parse_int(a, value(i), 1, 10000));
    } else if (a == "--size") {
      const std::string v = value(i);
      const auto x = v.find('x');
      if (x == std::string::npos) bad_args("--size needs WxH, e.g. 1280x960, got '" + v + "'");
      o.width = static_cast<int>(parse_int("--size width", v.substr(0, x), 64, 8192));
      o.height = static_cast<int>(parse_int("--size height", v.substr(x + 1), 64, 8192));
    } else if (a == "--radius") {
      const std::string v = value(i);
      char* end = nullptr;
      o.radius_m = std::strtof(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(o.radius_m > 0.f && o.radius_m < 2.f))
        bad_args("--radius needs a metric radius R of Eq. 1 in metres, 0 < R < 2, got '" + v + "'");
    } else if (a == "--matcher") {
      const std::string v = value(i);
      if (v != "bruteforce" && v != "flann") bad_args("--matcher is bruteforce or flann, got '" + v + "'");
      o.flann = v == "flann";
    } else if (a == "--json") {
      o.json = value(i);
    } else if (a == "--csv") {
      o.csv = value(i);
    } else if (a == "--plot") {
      o.plot = value(i);
    } else {
      bad_args("unknown argument '" + a + "'");
    }
  }
  if (o.demo == !o.datasets.empty()) bad_args("give exactly one of --demo or --dataset KIND:PATH");
  if (o.demo) o.datasets = {"synth:easy", "synth:hard"};
  if (o.methods.empty()) o.methods = {"sps-sift", "sps-sift-nhf", "sps-orb", "sps-orb-nhf"};
  for (const auto& m : o.methods) {
    const bool known =
        std::any_of(method_list().begin(), method_list().end(), [&](const auto& e) { return e.first == m; });
    if (!known) bad_args("unknown method '" + m + "'");
  }
  return o;
}

// ---- progress ----------------------------------------------------------------------------------
class Progress {
 public:
  Progress(std::string what, std::size_t total) : what_(std::move(what)), total_(total), tty_(isatty(2) != 0) {}
  ~Progress() {
    if (tty_) std::fprintf(stderr, "\r%*s\r", 72, "");
  }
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

// ---- datasets ----------------------------------------------------------------------------------
/// One frame as the methods see it.
struct FrameData {
  reid::Image rgb;
  reid::Skeleton<JS> skeleton;
  reid::PinholeCamera camera;
};

/// The generated people: one gallery and one probe sequence per identity.
class SynthDataset {
 public:
  SynthDataset(std::string name, reid::synth::Setting s) : name_(std::move(name)), gen_(s) {}
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] int identities() const { return gen_.setting().identities; }
  [[nodiscard]] int gallery_frames(int) const { return gen_.setting().frames; }
  [[nodiscard]] int probe_sequences() const { return identities(); }
  [[nodiscard]] int probe_frames(int) const { return gen_.setting().frames; }
  [[nodiscard]] reid::IdentityId gallery_identity(int id) const { return id; }
  [[nodiscard]] reid::IdentityId probe_identity(int seq) const { return seq; }
  [[nodiscard]] FrameData gallery_frame(int id, int i) const {
    return convert(gen_.frame(id, reid::synth::SequenceKind::kGallery, i));
  }
  [[nodiscard]] FrameData probe_frame(int seq, int i) const {
    return convert(gen_.frame(seq, reid::synth::SequenceKind::kProbe, i));
  }
  [[nodiscard]] std::string describe() const {
    const auto& s = gen_.setting();
    std::ostringstream os;
    os << s.identities << " synthetic identities, " << s.frames << " gallery + " << s.frames << " probe frames each, "
       << s.width << "x" << s.height << ", seed " << s.seed << (s.illumination_change ? ", illumination change" : "")
       << (s.occlusion ? ", occlusion" : "") << (s.back_views ? ", back views" : "");
    return os.str();
  }

 private:
  static FrameData convert(reid::synth::Frame f) { return {std::move(f.rgb), f.skeleton, f.camera}; }
  std::string name_;
  reid::synth::Generator gen_;
};

SynthDataset open_dataset(const std::string& spec, const Options& o) {
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon), path = colon == std::string::npos ? "" : spec.substr(colon + 1);
  if (kind != "synth")
    bad_args("unknown dataset kind '" + kind + "' in '" + spec + "'; available: synth:easy, synth:hard");
  if (path != "easy" && path != "hard") bad_args("synth datasets are synth:easy and synth:hard, got '" + spec + "'");
  reid::synth::Setting s;
  s.identities = o.identities;
  s.frames = o.frames;
  s.width = o.width;
  s.height = o.height;
  s.seed = o.seed;
  s.illumination_change = path == "hard";
  s.occlusion = path == "hard";
  s.back_views = path == "hard";
  return SynthDataset("synth-" + path, s);
}

// ---- methods -----------------------------------------------------------------------------------
/// A method's pipeline and what it extracted, frame by frame (empty optional = no signature).
template <class P>
struct Method {
  using Sig = typename P::signature_type;
  std::string name;
  P pipeline;
  std::vector<std::vector<std::optional<Sig>>> gallery, probe;  // [identity or sequence][frame]
  double extraction_ms = 0;
  std::size_t extracted = 0, failed = 0;
  std::map<reid::Status, std::size_t> rejected;  // why frames gave no signature

  void extract(const FrameData& f, std::vector<std::vector<std::optional<Sig>>>& into, std::size_t seq) {
    const auto t0 = Clock::now();
    auto ex = pipeline.extract(f.rgb.view(), f.skeleton, f.camera);
    extraction_ms += ms_since(t0);
    ++extracted;
    if (into.size() <= seq) into.resize(seq + 1);
    if (ex.ok()) {
      into[seq].push_back(std::move(ex.signature));
    } else {
      into[seq].push_back(std::nullopt);
      ++failed;
      ++rejected[ex.status];
    }
  }
};

using AnyMethod =
    std::variant<Method<Sps<reid::Sift, reid::TrackedJoints>>,
                 Method<Sps<reid::Sift, reid::NoHandsFeet<reid::TrackedJoints>>>,
                 Method<Sps<reid::Sift, reid::AllJoints>>, Method<Sps<reid::Sift, reid::NoHandsFeet<reid::AllJoints>>>,
                 Method<Sps<reid::opencv::Orb, reid::TrackedJoints>>,
                 Method<Sps<reid::opencv::Orb, reid::NoHandsFeet<reid::TrackedJoints>>>,
                 Method<Sps<reid::opencv::Orb, reid::AllJoints>>,
                 Method<Sps<reid::opencv::Orb, reid::NoHandsFeet<reid::AllJoints>>>>;

template <class M>
AnyMethod make_named(const std::string& name) {
  M m;
  m.name = name;
  return m;
}

/// The one place where a run-time name picks a compile-time pipeline.
AnyMethod make_method(const std::string& name) {
  using namespace reid;
  using reid::opencv::Orb;
  if (name == "sps-sift") return make_named<Method<Sps<Sift, TrackedJoints>>>(name);
  if (name == "sps-sift-nhf") return make_named<Method<Sps<Sift, NoHandsFeet<TrackedJoints>>>>(name);
  if (name == "sps-sift-aj") return make_named<Method<Sps<Sift, AllJoints>>>(name);
  if (name == "sps-sift-aj-nhf") return make_named<Method<Sps<Sift, NoHandsFeet<AllJoints>>>>(name);
  if (name == "sps-orb") return make_named<Method<Sps<Orb, TrackedJoints>>>(name);
  if (name == "sps-orb-nhf") return make_named<Method<Sps<Orb, NoHandsFeet<TrackedJoints>>>>(name);
  if (name == "sps-orb-aj") return make_named<Method<Sps<Orb, AllJoints>>>(name);
  return make_named<Method<Sps<Orb, NoHandsFeet<AllJoints>>>>(name);
}

/// Evaluates one method on what it extracted: single-frame CMC and voting over each sequence.
/// `make_gallery` gives an empty gallery (brute force or FLANN) for each trial.
template <class M, class MakeGallery>
reid::eval::MethodResult evaluate_with(const M& m, const SynthDataset& ds, const Options& o, MakeGallery make_gallery) {
  reid::eval::MethodResult r;
  r.method = m.name + (o.flann ? "+flann" : "");
  r.dataset = ds.name();
  std::vector<reid::eval::Query> frames, sequences;
  double matching_ms = 0;
  std::size_t matched = 0;
  std::mt19937_64 rng(o.seed);
  for (int t = 0; t < o.trials; ++t) {
    auto gallery = make_gallery();
    for (std::size_t id = 0; id < m.gallery.size(); ++id) {
      std::vector<std::size_t> idx(m.gallery[id].size());
      std::iota(idx.begin(), idx.end(), std::size_t{0});
      if (o.shots > 0 && static_cast<std::size_t>(o.shots) < idx.size()) {
        if (o.trials > 1 || t > 0)
          std::shuffle(idx.begin(), idx.end(), rng);
        else  // one trial: evenly spaced shots, so the result does not hinge on a draw
          for (std::size_t k = 0; k < static_cast<std::size_t>(o.shots); ++k)
            idx[k] = k * idx.size() / static_cast<std::size_t>(o.shots);
        idx.resize(static_cast<std::size_t>(o.shots));
      }
      for (std::size_t k : idx)
        if (m.gallery[id][k]) (void)gallery.enrol(ds.gallery_identity(static_cast<int>(id)), *m.gallery[id][k]);
    }
    for (std::size_t seq = 0; seq < m.probe.size(); ++seq) {
      const reid::IdentityId truth = ds.probe_identity(static_cast<int>(seq));
      auto acc = m.pipeline.aggregator.start();
      for (const auto& sig : m.probe[seq]) {
        if (!sig) continue;
        const auto t0 = Clock::now();
        auto scores = gallery.match(*sig);
        matching_ms += ms_since(t0);
        ++matched;
        acc.add(scores);
        frames.push_back({truth, std::move(scores)});
      }
      auto seq_scores = acc.result();
      if (seq_scores.ids.empty()) {  // no usable frame: the sequence is a miss, not dropped
        seq_scores.ids = gallery.identity_ids();
        seq_scores.scores.assign(seq_scores.ids.size(), std::numeric_limits<float>::infinity());
      }
      sequences.push_back({truth, std::move(seq_scores)});
    }
  }
  r.cmc = reid::eval::cmc(frames, reid::eval::Averaging::kPerSubject);
  r.cmc_per_query = reid::eval::cmc(frames, reid::eval::Averaging::kPerQuery);
  r.r1_multi = reid::eval::r1_multi(sequences);
  r.probes = frames.size();
  r.sequences = sequences.size();
  r.extraction_ms_per_frame = m.extracted ? m.extraction_ms / static_cast<double>(m.extracted) : 0.0;
  r.matching_ms_per_frame = matched ? matching_ms / static_cast<double>(matched) : 0.0;
  std::string decisions;  // truth->decision of every probe sequence (first trial), for reading confusions
  for (std::size_t q = 0; q < m.probe.size() && q < sequences.size(); ++q)
    decisions += (q ? " " : "") + std::to_string(sequences[q].truth) + "->" + decision_text(sequences[q].scores.best());
  r.notes.emplace_back("sequence_decisions", decisions);
  r.notes.emplace_back("frames_without_signature", std::to_string(m.failed));
  for (const auto& [status, count] : m.rejected)
    r.notes.emplace_back(std::string("rejected: ") + reid::to_string(status), std::to_string(count));
  r.notes.emplace_back("frames_extracted", std::to_string(m.extracted));
  r.notes.emplace_back("trials", std::to_string(o.trials));
  r.notes.emplace_back("shots", o.shots > 0 ? std::to_string(o.shots) : "all");
  return r;
}

template <class M>
reid::eval::MethodResult evaluate(const M& m, const SynthDataset& ds, const Options& o) {
  if (o.flann) {
    using G = reid::flann::FlannGallery<typename M::Sig::value_type, JS,
                                        reid::default_distance_t<decltype(m.pipeline.descriptor)>>;
    return evaluate_with(m, ds, o, [] { return G{}; });
  }
  return evaluate_with(m, ds, o, [&] { return m.pipeline.make_gallery(); });
}

std::vector<reid::eval::MethodResult> run_dataset(const SynthDataset& ds, const Options& o) {
  std::vector<AnyMethod> methods;
  for (const auto& name : o.methods) methods.push_back(make_method(name));
  if (o.radius_m > 0.f)
    for (auto& m : methods) std::visit([&](auto& mm) { mm.pipeline.keypoints.setting.radius_m = o.radius_m; }, m);
  std::size_t total = 0;
  for (int id = 0; id < ds.identities(); ++id) total += static_cast<std::size_t>(ds.gallery_frames(id));
  for (int s = 0; s < ds.probe_sequences(); ++s) total += static_cast<std::size_t>(ds.probe_frames(s));
  {
    Progress bar(ds.name(), total);
    // Each frame is rendered (or read) once and handed to every method.
    for (int id = 0; id < ds.identities(); ++id)
      for (int i = 0; i < ds.gallery_frames(id); ++i) {
        const FrameData f = ds.gallery_frame(id, i);
        for (auto& m : methods)
          std::visit([&](auto& mm) { mm.extract(f, mm.gallery, static_cast<std::size_t>(id)); }, m);
        bar.step();
      }
    for (int s = 0; s < ds.probe_sequences(); ++s)
      for (int i = 0; i < ds.probe_frames(s); ++i) {
        const FrameData f = ds.probe_frame(s, i);
        for (auto& m : methods) std::visit([&](auto& mm) { mm.extract(f, mm.probe, static_cast<std::size_t>(s)); }, m);
        bar.step();
      }
  }
  std::vector<reid::eval::MethodResult> results;
  for (const auto& m : methods) results.push_back(std::visit([&](const auto& mm) { return evaluate(mm, ds, o); }, m));
  return results;
}

void print_table(const SynthDataset& ds, const std::vector<reid::eval::MethodResult>& rs) {
  std::printf("\n%s: %s\n", ds.name().c_str(), ds.describe().c_str());
  std::printf("%-18s %14s %14s %8s %8s %9s %8s\n", "Approach", "Extraction ms", "Matching ms", "Rank-1", "nAUC",
              "R1-Multi", "Probes");
  for (const auto& r : rs)
    std::printf("%-18s %14.2f %14.5f %8.1f %8.2f %9.1f %8zu\n", r.method.c_str(), r.extraction_ms_per_frame,
                r.matching_ms_per_frame, 100.0 * r.cmc.rank1, 100.0 * r.cmc.nauc, 100.0 * r.r1_multi, r.probes);
  std::printf("(rank-1, nAUC and R1-Multi in %%, per subject then averaged; chance rank-1 = %.1f %%)\n",
              100.0 / std::max(1, ds.identities()));
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::vector<reid::eval::MethodResult> all;
  try {
    for (const auto& spec : o.datasets) {
      const SynthDataset ds = open_dataset(spec, o);
      auto rs = run_dataset(ds, o);
      print_table(ds, rs);
      all.insert(all.end(), rs.begin(), rs.end());
    }
    if (!o.json.empty()) reid::eval::write_json(o.json, all);
    if (!o.csv.empty()) reid::eval::write_csv(o.csv, all);
    if (!o.plot.empty()) {
      reid::opencv::PlotSetting ps;
      ps.title = "CMC, " + std::string(o.demo ? "built-in demo" : o.datasets.front());
      // One figure for all: label each curve with its dataset when there are several.
      auto labelled = all;
      if (o.datasets.size() > 1)
        for (auto& r : labelled) r.method += " (" + r.dataset + ")";
      reid::opencv::write_cmc_plot(o.plot, labelled, ps);
    }
  } catch (const std::exception& e) {
    std::cerr << "reid_eval: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
