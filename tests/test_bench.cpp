// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
//
// reid/bench/pipeline_bench.hpp: the fixture's counters on a hand-made configuration whose answer is
// known, and the skip-with-reason paths (3D descriptor without depth, colour descriptor on grey, empty
// data, gallery larger than the data). The benchmarks run through Google Benchmark with a reporter that
// keeps the runs.
#include <benchmark/benchmark.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "reid/aggregators/aggregators.hpp"
#include "reid/bench/pipeline_bench.hpp"
#include "reid/descriptors3d/fpfh.hpp"
#include "reid/pipeline/sps_pipeline.hpp"

namespace {

using JS = reid::KinectV1;

/// The mean colour of the 3x3 pixels at the joint (needs colour).
struct MeanColour {
  using value_type = float;
  static constexpr int dims = 3;
  struct Setting {};
  Setting setting;
  bool operator()(const reid::ImageView& img, const reid::Keypoint& kp, float* row) const {
    if (img.channels() < 3) return false;
    const int cx = static_cast<int>(kp.x), cy = static_cast<int>(kp.y);
    std::fill(row, row + dims, 0.f);
    float n = 0.f;
    for (int y = std::max(0, cy - 1); y <= std::min(img.height - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(img.width - 1, cx + 1); ++x) {
        const std::uint8_t* p = img.pixel(x, y);
        for (int c = 0; c < 3; ++c) row[c] += static_cast<float>(p[c]);
        n += 1.f;
      }
    if (n == 0.f) return false;
    for (int c = 0; c < 3; ++c) row[c] /= n;
    return true;
  }
};

using Colour =
    reid::SpsPipeline<reid::SkeletonJoints<JS>, MeanColour, reid::Euclidean, reid::TrackedJoints, reid::Vote>;
using Depth3D =
    reid::SpsPipeline<reid::SkeletonJoints<JS>, reid::Fpfh, reid::Euclidean, reid::TrackedJoints, reid::Vote>;

/// A person standing 2.5 m in front of the camera, every joint tracked (metres, y down).
reid::Skeleton<JS> standing() {
  reid::Skeleton<JS> s;
  const auto put = [&](int j, float x, float y) {
    s.position[static_cast<std::size_t>(j)] = Eigen::Vector3f(x, y, 2.5f);
    s.state[static_cast<std::size_t>(j)] = reid::JointState::kTracked;
  };
  put(JS::kHipCenter, 0.f, 0.f);
  put(JS::kSpine, 0.f, -0.22f);
  put(JS::kShoulderCenter, 0.f, -0.50f);
  put(JS::kHead, 0.f, -0.70f);
  for (const float sx : {-1.f, 1.f}) {
    const bool left = sx < 0;
    put(left ? JS::kShoulderLeft : JS::kShoulderRight, 0.19f * sx, -0.46f);
    put(left ? JS::kElbowLeft : JS::kElbowRight, 0.25f * sx, -0.20f);
    put(left ? JS::kWristLeft : JS::kWristRight, 0.28f * sx, 0.03f);
    put(left ? JS::kHandLeft : JS::kHandRight, 0.29f * sx, 0.11f);
    put(left ? JS::kHipLeft : JS::kHipRight, 0.10f * sx, 0.04f);
    put(left ? JS::kKneeLeft : JS::kKneeRight, 0.11f * sx, 0.44f);
    put(left ? JS::kAnkleLeft : JS::kAnkleRight, 0.12f * sx, 0.80f);
    put(left ? JS::kFootLeft : JS::kFootRight, 0.12f * sx, 0.85f);
  }
  return s;
}

/// A frame of one flat colour (or flat grey) with the standing person.
reid::bench::LabelledFrame<JS> flat(reid::IdentityId id, bool gallery, std::array<std::uint8_t, 3> rgb,
                                    bool grey = false) {
  reid::bench::LabelledFrame<JS> f;
  f.identity = id;
  f.gallery = gallery;
  f.sequence = static_cast<std::size_t>(id) * 2 + (gallery ? 0 : 1);
  reid::Image& im = f.data.colour;
  im.width = 640;
  im.height = 480;
  im.format = grey ? reid::PixelFormat::kGray8 : reid::PixelFormat::kRGB8;
  const std::size_t n = 640u * 480u;
  im.pixels.resize(grey ? n : 3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    if (grey) {
      im.pixels[i] = rgb[0];
    } else {
      for (std::size_t c = 0; c < 3; ++c) im.pixels[3 * i + c] = rgb[c];
    }
  }
  f.data.skeleton = standing();
  f.data.camera = reid::PinholeCamera{};
  return f;
}

/// Two identities of two flat colours; with `swap` each probe wears the other's colour.
std::shared_ptr<const reid::bench::Data<JS>> two_people(bool swap, bool grey = false) {
  auto d = std::make_shared<reid::bench::Data<JS>>();
  d->name = swap ? "swapped" : "known";
  const std::array<std::uint8_t, 3> red{200, 30, 30}, blue{30, 30, 200};
  for (int k = 0; k < 2; ++k) {  // two frames a sequence
    d->frames.push_back(flat(0, true, red, grey));
    d->frames.push_back(flat(1, true, blue, grey));
    d->frames.push_back(flat(0, false, swap ? blue : red, grey));
    d->frames.push_back(flat(1, false, swap ? red : blue, grey));
  }
  return d;
}

/// Keeps every run Google Benchmark reports.
struct Keep : benchmark::BenchmarkReporter {
  std::map<std::string, Run> runs;
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>& r) override {
    for (const Run& x : r) runs[x.benchmark_name()] = x;
  }
};

/// Runs the registered benchmarks whose names match `filter`.
std::map<std::string, benchmark::BenchmarkReporter::Run> run(const std::string& filter) {
  static bool init = [] {
    int argc = 2;
    char arg0[] = "test_bench", arg1[] = "--benchmark_min_time=0.001";
    char* argv[] = {arg0, arg1, nullptr};
    benchmark::Initialize(&argc, argv);
    return true;
  }();
  (void)init;
  Keep k;
  benchmark::RunSpecifiedBenchmarks(&k, filter);
  return k.runs;
}

template <class P>
reid::bench::Options<JS> with(std::shared_ptr<const reid::bench::Data<JS>> d, std::vector<std::size_t> sizes = {0}) {
  reid::bench::Options<JS> o;
  o.gallery_sizes = std::move(sizes);
  o.data = [d] { return d; };
  return o;
}

// The one-line registration compiles at namespace scope (never run here: it would render the demo).
REID_BENCH_PIPELINE("macro-registered", Colour);

TEST(BenchFixture, CountersGiveTheKnownRankOneAndSignatureSize) {
  reid::bench::register_pipeline<Colour>("known", with<Colour>(two_people(false)));
  const auto runs = run("^(extract|match|aggregate)/known(/|$)");
  ASSERT_EQ(runs.size(), 3u);
  for (const auto& [name, r] : runs) {
    SCOPED_TRACE(name);
    EXPECT_FALSE(r.error_occurred) << r.error_message;
    EXPECT_DOUBLE_EQ(r.counters.at("rank1"), 1.0);
    EXPECT_DOUBLE_EQ(r.counters.at("nauc"), 1.0);
    EXPECT_DOUBLE_EQ(r.counters.at("rank1_frame"), 1.0);
  }
  const auto& ex = runs.at("extract/known");
  EXPECT_DOUBLE_EQ(ex.counters.at("joints"), 20.0);  // every joint tracked, TJ describes all 20
  EXPECT_DOUBLE_EQ(ex.counters.at("bytes_per_signature"), 20.0 * 3 * sizeof(float) + sizeof(reid::JointMask));
  EXPECT_DOUBLE_EQ(ex.counters.at("ok_fraction"), 1.0);
  const auto& m = runs.at("match/known/all");
  EXPECT_DOUBLE_EQ(m.counters.at("gallery_signatures"), 4.0);
  EXPECT_DOUBLE_EQ(m.counters.at("identities"), 2.0);
  EXPECT_DOUBLE_EQ(runs.at("aggregate/known").counters.at("frames_per_sequence"), 2.0);
}

TEST(BenchFixture, SwappedProbesRankSecondOfTwo) {
  reid::bench::PipelineBench<Colour> b("swapped", with<Colour>(two_people(true)));
  const auto& pr = b.prepared();
  ASSERT_TRUE(pr.skip_reason.empty()) << pr.skip_reason;
  EXPECT_DOUBLE_EQ(pr.rank1, 0.0);  // every probe's nearest is the other identity
  EXPECT_DOUBLE_EQ(pr.nauc, 0.5);   // CMC (0, 1) over N = 2
  EXPECT_DOUBLE_EQ(pr.rank1_frame, 0.0);
  EXPECT_EQ(pr.probe_sequences, 2u);
  EXPECT_EQ(pr.probes.size(), 4u);
}

TEST(BenchFixture, ThreeDDescriptorOnColourOnlyDataIsSkippedWithTheReason) {
  reid::bench::register_pipeline<Depth3D>("nodepth", with<Depth3D>(two_people(false)));
  const auto runs = run("^(extract|match|aggregate)/nodepth(/|$)");
  ASSERT_EQ(runs.size(), 3u);
  for (const auto& [name, r] : runs) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(r.error_occurred);
    EXPECT_NE(r.error_message.find("needs depth"), std::string::npos) << r.error_message;
  }
}

TEST(BenchFixture, ColourDescriptorOnGreyDataIsSkippedWithTheReason) {
  reid::bench::register_pipeline<Colour>("grey", with<Colour>(two_people(false, /*grey=*/true)));
  const auto runs = run("^extract/grey$");
  ASSERT_EQ(runs.size(), 1u);
  const auto& r = runs.begin()->second;
  EXPECT_TRUE(r.error_occurred);
  EXPECT_NE(r.error_message.find("is grey"), std::string::npos) << r.error_message;
}

TEST(BenchFixture, EmptyDataAndOversizedGalleryGiveClearMessages) {
  auto empty = std::make_shared<reid::bench::Data<JS>>();
  empty->name = "nothing";
  reid::bench::register_pipeline<Colour>("empty", with<Colour>(empty));
  reid::bench::register_pipeline<Colour>("oversized", with<Colour>(two_people(false), {4, 1000}));
  const auto runs = run("^(extract/empty|match/oversized/.*)$");
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_TRUE(runs.at("extract/empty").error_occurred);
  EXPECT_NE(runs.at("extract/empty").error_message.find("'nothing' is empty"), std::string::npos);
  EXPECT_FALSE(runs.at("match/oversized/4").error_occurred);
  const auto& big = runs.at("match/oversized/1000");
  EXPECT_TRUE(big.error_occurred);
  EXPECT_NE(big.error_message.find("gallery size 1000 > the 4 gallery signatures"), std::string::npos)
      << big.error_message;
}

}  // namespace
