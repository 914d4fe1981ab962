// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// reid::opencv::Orb (local patches) against OpenCV's whole-image ORB (OpenCvOrb).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <set>
#include <string_view>
#include <thread>
#include <type_traits>
#include <vector>

#include "reid/core/concepts.hpp"
#include "reid/distances/distance.hpp"
#include "reid/opencv/convert.hpp"
#include "reid/opencv/orb.hpp"
#include "reid/pipeline/sps_pipeline.hpp"
#include "support/splitmix.hpp"
#include "test_support.hpp"

namespace {

using reid::Keypoint;
using reid::opencv::Orb;
using reid::opencv::reference::OpenCvOrb;

static_assert(reid::is_descriptor_v<Orb>);
static_assert(reid::check_descriptor_and_distance<Orb, reid::Hamming>());
static_assert(std::is_same_v<reid::default_distance_t<Orb>, reid::Hamming>);

using Rng = reid::test::SplitMix64;

/// A deterministic BGR texture with structure at 4, 16 and 64 pixels (value noise), so
/// every pyramid level up to ~9 has contrast for ORB's tests.
cv::Mat procedural_image(int w, int h, std::uint64_t seed) {
  cv::Mat img(h, w, CV_8UC3);
  Rng rng{seed};
  const int cells[3] = {4, 16, 64};
  const double amp[3] = {50.0, 45.0, 40.0};
  std::vector<std::vector<double>> grids;
  for (int s = 0; s < 3; ++s) {
    const int gw = w / cells[s] + 2, gh = h / cells[s] + 2;
    std::vector<double> g(static_cast<std::size_t>(gw * gh * 3));
    for (double& v : g) v = rng.uniform() * 2.0 - 1.0;
    grids.push_back(std::move(g));
  }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        double v = 128.0;
        for (int s = 0; s < 3; ++s) {
          const int gw = w / cells[s] + 2;
          const double fx = static_cast<double>(x) / cells[s], fy = static_cast<double>(y) / cells[s];
          const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
          const double ax = fx - ix, ay = fy - iy;
          auto at = [&](int gx, int gy) {
            return grids[static_cast<std::size_t>(s)][static_cast<std::size_t>((gy * gw + gx) * 3 + c)];
          };
          v += amp[s] * ((1 - ax) * (1 - ay) * at(ix, iy) + ax * (1 - ay) * at(ix + 1, iy) +
                         (1 - ax) * ay * at(ix, iy + 1) + ax * ay * at(ix + 1, iy + 1));
        }
        img.at<cv::Vec3b>(y, x)[c] = cv::saturate_cast<std::uint8_t>(v);
      }
  return img;
}

/// ~20 keypoints with radii 5..80 px (geometric), random angles, each far enough from the
/// border for both policies (its level-L window and OpenCV's 31-pixel edge threshold).
std::vector<Keypoint> spread_keypoints(int w, int h, int count, std::uint64_t seed) {
  const Orb orb;
  Rng rng{seed};
  std::vector<Keypoint> kps;
  for (int i = 0; i < count; ++i) {
    Keypoint k;
    k.joint = i;
    k.radius = 5.f * std::pow(16.f, static_cast<float>(i) / static_cast<float>(count - 1));
    const float s = orb.layer_scale(orb.level_for(k.radius));
    const float margin = std::max(32.f, (reid::opencv::detail::kOrbHalf + 2) * s + 2.f);
    k.x = margin + static_cast<float>(rng.uniform()) * (static_cast<float>(w) - 2.f * margin);
    k.y = margin + static_cast<float>(rng.uniform()) * (static_cast<float>(h) - 2.f * margin);
    k.angle = static_cast<float>(rng.uniform() * 360.0 - 180.0);
    kps.push_back(k);
  }
  return kps;
}

struct Rows {
  std::vector<std::uint8_t> data, ok;
  const std::uint8_t* row(std::size_t i) const { return data.data() + i * 32; }
};

template <class D>
Rows run(const D& d, const reid::ImageView& v, const std::vector<Keypoint>& kps) {
  Rows r;
  r.data.assign(kps.size() * 32, 0xAB);
  r.ok.assign(kps.size(), 7);
  d.compute(v, kps, r.data.data(), r.ok.data());
  return r;
}

struct HammingStats {
  int min = std::numeric_limits<int>::max(), max = 0, n = 0;
  double mean = 0;
};

/// Compares our rows with OpenCV's, keypoint by keypoint; both must describe every keypoint.
HammingStats compare_with_opencv(const cv::Mat& img, const std::vector<Keypoint>& kps) {
  const auto v = reid::opencv::view_of(img);
  EXPECT_TRUE(v.has_value());
  const Rows ours = run(Orb{}, *v, kps), ref = run(OpenCvOrb{}, *v, kps);
  HammingStats st;
  double sum = 0;
  for (std::size_t i = 0; i < kps.size(); ++i) {
    EXPECT_EQ(ours.ok[i], 1) << "keypoint " << i << " r=" << kps[i].radius;
    EXPECT_EQ(ref.ok[i], 1) << "keypoint " << i << " r=" << kps[i].radius;
    if (!ours.ok[i] || !ref.ok[i]) continue;
    const int d = static_cast<int>(reid::Hamming{}.row(ours.row(i), ref.row(i), 32));
    st.min = std::min(st.min, d);
    st.max = std::max(st.max, d);
    sum += d;
    ++st.n;
  }
  st.mean = st.n ? sum / st.n : 0.0;
  // The rows are informative, not degenerate: distinct per keypoint, about half the bits set.
  std::set<std::vector<std::uint8_t>> distinct;
  double bits = 0;
  for (std::size_t i = 0; i < kps.size(); ++i) {
    distinct.insert(std::vector<std::uint8_t>(ours.row(i), ours.row(i) + 32));
    const std::uint8_t zero[32] = {};
    bits += reid::Hamming{}.row(ours.row(i), zero, 32);
  }
  EXPECT_EQ(distinct.size(), kps.size());
  EXPECT_GT(bits / static_cast<double>(kps.size()), 64.0);
  EXPECT_LT(bits / static_cast<double>(kps.size()), 192.0);
  return st;
}

void record(const HammingStats& st) {
  ::testing::Test::RecordProperty("hamming_min", st.min);
  ::testing::Test::RecordProperty("hamming_mean_x1000", static_cast<int>(std::lround(st.mean * 1000)));
  ::testing::Test::RecordProperty("hamming_max", st.max);
  ::testing::Test::RecordProperty("rows", st.n);
}

TEST(OrbWindowResize, MatchesOpenCvInterLinearExactBitForBit) {
  // The window pyramid relies on INTER_LINEAR_EXACT's documented rule; this fails first if a
  // future OpenCV changes it.
  Rng rng{42};
  for (int t = 0; t < 60; ++t) {
    const int w = 8 + static_cast<int>(rng.next() % 700), h = 8 + static_cast<int>(rng.next() % 500);
    cv::Mat src(h, w, CV_8UC1);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) src.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(rng.next() & 255);
    const float s = t % 2 ? 1.2f : 1.5f;
    const int dw = static_cast<int>(std::lrintf(static_cast<float>(w) / s));
    const int dh = static_cast<int>(std::lrintf(static_cast<float>(h) / s));
    cv::Mat ref;
    cv::resize(src, ref, cv::Size(dw, dh), 0, 0, cv::INTER_LINEAR_EXACT);
    // A sub-window of the output, computed from the source span it needs only.
    const int x0 = static_cast<int>(rng.next() % static_cast<std::uint64_t>(dw));
    const int y0 = static_cast<int>(rng.next() % static_cast<std::uint64_t>(dh));
    const int x1 = x0 + static_cast<int>(rng.next() % static_cast<std::uint64_t>(dw - x0));
    const int y1 = y0 + static_cast<int>(rng.next() % static_cast<std::uint64_t>(dh - y0));
    int sx0, sx1, sy0, sy1;
    reid::opencv::detail::source_span(x0, x1, w, dw, sx0, sx1);
    reid::opencv::detail::source_span(y0, y1, h, dh, sy0, sy1);
    reid::opencv::detail::LevelWindow in, out;
    in.x0 = sx0;
    in.y0 = sy0;
    in.w = sx1 - sx0 + 1;
    in.h = sy1 - sy0 + 1;
    for (int y = sy0; y <= sy1; ++y)
      for (int x = sx0; x <= sx1; ++x) in.px.push_back(src.at<std::uint8_t>(y, x));
    reid::opencv::detail::resize_window(in, w, h, dw, dh, x0, y0, x1 - x0 + 1, y1 - y0 + 1, out);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        ASSERT_EQ(out.px[static_cast<std::size_t>((y - y0) * out.w + (x - x0))], ref.at<std::uint8_t>(y, x))
            << w << "x" << h << " -> " << dw << "x" << dh << " at " << x << "," << y;
  }
}

TEST(OrbWindowResize, EdgeAndOneColumnWindowsMatchOpenCvBitForBit) {
  // The horizontal pass reads adjacent pairs: a clamped tap at the last column borrows its left
  // neighbour (weight 0), and a one-column source window has no pair at all.
  Rng rng{7};
  for (int t = 0; t < 40; ++t) {
    const int w = 3 + static_cast<int>(rng.next() % 60), h = 3 + static_cast<int>(rng.next() % 60);
    cv::Mat src(h, w, CV_8UC1);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) src.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(rng.next() & 255);
    const float s = t % 2 ? 1.2f : 1.5f;
    const int dw = std::max(1, static_cast<int>(std::lrintf(static_cast<float>(w) / s)));
    const int dh = std::max(1, static_cast<int>(std::lrintf(static_cast<float>(h) / s)));
    cv::Mat ref;
    cv::resize(src, ref, cv::Size(dw, dh), 0, 0, cv::INTER_LINEAR_EXACT);
    // last column / last row / first column, one or a few pixels wide
    const int x0 =
        t % 3 == 0 ? dw - 1 : (t % 3 == 1 ? 0 : dw - 1 - static_cast<int>(rng.next() % static_cast<std::uint64_t>(dw)));
    const int x1 = t % 3 == 1 ? 0 : dw - 1;
    const int y0 = t % 4 < 2 ? dh - 1 : 0, y1 = dh - 1;
    int sx0, sx1, sy0, sy1;
    reid::opencv::detail::source_span(x0, x1, w, dw, sx0, sx1);
    reid::opencv::detail::source_span(y0, y1, h, dh, sy0, sy1);
    reid::opencv::detail::LevelWindow in, out;
    in.x0 = sx0;
    in.y0 = sy0;
    in.w = sx1 - sx0 + 1;
    in.h = sy1 - sy0 + 1;
    for (int y = sy0; y <= sy1; ++y)
      for (int x = sx0; x <= sx1; ++x) in.px.push_back(src.at<std::uint8_t>(y, x));
    reid::opencv::detail::resize_window(in, w, h, dw, dh, x0, y0, x1 - x0 + 1, y1 - y0 + 1, out);
    ASSERT_EQ(out.w, x1 - x0 + 1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        ASSERT_EQ(out.px[static_cast<std::size_t>((y - y0) * out.w + (x - x0))], ref.at<std::uint8_t>(y, x))
            << w << "x" << h << " -> " << dw << "x" << dh << " at " << x << "," << y << " source " << in.w << " wide";
  }
}

TEST(OrbWindowResize, Avx2CopyGivesThePortableCopysPixelsUpToTheBuffersLastByte) {
  // The run-time dispatch may pick the AVX2 passes (16-byte loads and a byte shuffle per eight
  // output columns); they must give the portable pixels for every scale the Setting allows, any
  // window, and a source buffer that ends exactly at its last pixel (no slack to read into).
#if REID_DISPATCH
  if (!reid::detail::cpu_has_avx2()) GTEST_SKIP() << "CPU without AVX2";
  Rng rng{19};
  for (int t = 0; t < 300; ++t) {
    const int w = 2 + static_cast<int>(rng.next() % 300), h = 2 + static_cast<int>(rng.next() % 120);
    const float s = 1.05f + 0.85f * static_cast<float>(rng.next() % 1000) / 1000.f;  // (1, 1.9]
    const int dw = std::max(1, static_cast<int>(std::lrintf(static_cast<float>(w) / s)));
    const int dh = std::max(1, static_cast<int>(std::lrintf(static_cast<float>(h) / s)));
    const int x0 = static_cast<int>(rng.next() % static_cast<std::uint64_t>(dw));
    const int y0 = static_cast<int>(rng.next() % static_cast<std::uint64_t>(dh));
    const int x1 = x0 + static_cast<int>(rng.next() % static_cast<std::uint64_t>(dw - x0));
    const int y1 = y0 + static_cast<int>(rng.next() % static_cast<std::uint64_t>(dh - y0));
    int sx0, sx1, sy0, sy1;
    reid::detail::source_span(x0, x1, w, dw, sx0, sx1);
    reid::detail::source_span(y0, y1, h, dh, sy0, sy1);
    reid::detail::LevelWindow in, a, b;
    in.x0 = sx0;
    in.y0 = sy0;
    in.w = sx1 - sx0 + 1;
    in.h = sy1 - sy0 + 1;
    in.px.resize(static_cast<std::size_t>(in.w) * static_cast<std::size_t>(in.h));  // no slack
    for (auto& v : in.px) v = static_cast<std::uint8_t>(t % 5 == 0 ? 255 : rng.next() & 255);
    reid::detail::resize_window(in, w, h, dw, dh, x0, y0, x1 - x0 + 1, y1 - y0 + 1, a, false);
    reid::detail::resize_window(in, w, h, dw, dh, x0, y0, x1 - x0 + 1, y1 - y0 + 1, b, true);
    ASSERT_EQ(a.w, b.w);
    ASSERT_EQ(a.h, b.h);
    const std::size_t n = static_cast<std::size_t>(a.w) * static_cast<std::size_t>(a.h);
    ASSERT_TRUE(std::equal(a.px.begin(), a.px.begin() + static_cast<std::ptrdiff_t>(n), b.px.begin()))
        << w << "x" << h << " / " << s << " window " << x0 << "," << y0 << " .. " << x1 << "," << y1;
  }
#else
  GTEST_SKIP() << "no run-time dispatch on this compiler/target";
#endif
}

TEST(Orb, RowsEqualOpenCvWholeImageOrbOnAProceduralImage) {
  const cv::Mat img = procedural_image(640, 480, 2026);
  const auto kps = spread_keypoints(img.cols, img.rows, 20, 7);
  const HammingStats st = compare_with_opencv(img, kps);
  record(st);
  EXPECT_EQ(st.n, 20);
  // The window pyramid reproduces OpenCV's pyramid pixel for pixel, so the rows are equal.
  // Bound: 0 bits, for every row.
  EXPECT_EQ(st.max, 0) << "mean " << st.mean;
}

TEST(Orb, RowsEqualOpenCvWholeImageOrbAt1280x960) {
  const cv::Mat img = procedural_image(1280, 960, 99);
  const auto kps = spread_keypoints(img.cols, img.rows, 20, 8);
  const HammingStats st = compare_with_opencv(img, kps);
  record(st);
  EXPECT_EQ(st.max, 0) << "mean " << st.mean;
}

TEST(Orb, RowsEqualOpenCvWholeImageOrbOnTheRealUvaFrame) {
  const auto path = reid::test::data_dir() / "uva-cv2-person-turn" / "0000000000.jpg";
  REID_REQUIRE_DATA(path);
  const cv::Mat img = cv::imread(path.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << path;
  const auto kps = spread_keypoints(img.cols, img.rows, 20, 11);
  const HammingStats st = compare_with_opencv(img, kps);
  record(st);
  EXPECT_EQ(st.n, 20);
  EXPECT_EQ(st.max, 0) << "mean " << st.mean;
}

TEST(Orb, EveryPixelFormatGivesTheRowsOfItsGreyImage) {
  const cv::Mat bgr = procedural_image(320, 240, 5);
  cv::Mat rgb, bgra, rgba, gray;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  cv::cvtColor(bgr, rgba, cv::COLOR_BGR2RGBA);
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  auto kps = spread_keypoints(bgr.cols, bgr.rows, 12, 3);
  for (auto& k : kps) k.radius = std::min(k.radius, 25.f);  // stay inside a 320x240 image
  const auto expect = run(Orb{}, *reid::opencv::view_of(gray), kps);
  const reid::ImageView views[] = {
      *reid::opencv::view_of(bgr), reid::ImageView(rgb.data, rgb.cols, rgb.rows, reid::PixelFormat::kRGB8),
      *reid::opencv::view_of(bgra), reid::ImageView(rgba.data, rgba.cols, rgba.rows, reid::PixelFormat::kRGBA8)};
  for (const auto& v : views) {
    const auto got = run(Orb{}, v, kps);
    EXPECT_EQ(got.ok, expect.ok);
    EXPECT_EQ(got.data, expect.data);
    const auto ref = run(OpenCvOrb{}, v, kps);
    EXPECT_EQ(ref.data, expect.data);
  }
}

TEST(Orb, AngleIsCounterClockwiseAndHandedToOpenCvAsClockwise) {
  EXPECT_EQ(Orb::opencv_angle(0.f), 0.f);
  EXPECT_EQ(Orb::opencv_angle(90.f), 270.f);
  EXPECT_EQ(Orb::opencv_angle(-90.f), 90.f);
  EXPECT_EQ(Orb::opencv_angle(720.f), 0.f);
  Keypoint k;
  k.x = 100.f;
  k.y = 50.f;
  k.radius = 15.5f * 1.2f * 1.2f;
  k.angle = 30.f;
  const std::optional<cv::KeyPoint> c = reid::opencv::to_cv_keypoint(k, Orb{});
  ASSERT_TRUE(c);
  EXPECT_EQ(c->octave, 2);
  EXPECT_FLOAT_EQ(c->angle, 330.f);
  EXPECT_FLOAT_EQ(c->size, 31.f * 1.44f);
  EXPECT_EQ(c->pt, cv::Point2f(100.f, 50.f));
  // A turned keypoint is a different row than the upright one.
  const cv::Mat img = procedural_image(320, 240, 1);
  std::vector<Keypoint> two(2, Keypoint{});
  for (auto& t : two) {
    t.x = 160.f;
    t.y = 120.f;
    t.radius = 10.f;
  }
  two[1].angle = 45.f;
  const auto r = run(Orb{}, *reid::opencv::view_of(img), two);
  EXPECT_GT(reid::Hamming{}.row(r.row(0), r.row(1), 32), 0.f);
}

TEST(Orb, LevelFollowsTheRadiusInLogScale) {
  const Orb orb;
  EXPECT_EQ(orb.level_for(1.f), 0);
  EXPECT_EQ(orb.level_for(15.5f), 0);
  EXPECT_EQ(orb.level_for(15.5f * 1.2f), 1);
  EXPECT_EQ(orb.level_for(15.5f * std::pow(1.2f, 5.f)), 5);
  EXPECT_EQ(orb.level_for(15.5f * std::pow(1.2f, 5.4f)), 5);
  EXPECT_EQ(orb.level_for(15.5f * std::pow(1.2f, 5.6f)), 6);
  EXPECT_EQ(orb.level_for(1e6f), orb.setting.max_level);
  EXPECT_EQ(orb.level_for(std::nanf("")), 0);
  Orb coarse;
  coarse.setting.patch_radius_px = 31.f;
  EXPECT_EQ(coarse.level_for(31.f * 1.2f * 1.2f), 2);
}

TEST(Orb, ToCvKeypointIsEmptyExactlyWhenTheKeypointCannotBeDescribed) {
  // One convention for both adapters (the SIFT overload too): std::optional, empty when the
  // keypoint cannot be described in any image.
  Keypoint good;
  good.x = 10.f;
  good.y = 20.f;
  good.radius = 12.f;
  ASSERT_TRUE(reid::opencv::to_cv_keypoint(good, Orb{}));
  const float nan = std::nanf("");
  std::vector<Keypoint> bad(6, good);
  bad[0].x = nan;
  bad[1].y = std::numeric_limits<float>::infinity();
  bad[2].radius = 0.f;
  bad[3].radius = nan;
  bad[4].angle = nan;
  bad[5].issue = reid::KeypointIssue::kMissing;
  for (std::size_t i = 0; i < bad.size(); ++i) EXPECT_FALSE(reid::opencv::to_cv_keypoint(bad[i], Orb{})) << i;
  Orb invalid;
  invalid.setting.scale_factor = 2.5f;
  EXPECT_FALSE(reid::opencv::to_cv_keypoint(good, invalid));
}

TEST(OpenCvAdapterNamespace, TheOldCvAdapterNameStillNamesTheSameTypes) {
  // reid::cv_adapter is a deprecated alias of reid::opencv; the oracle lives in
  // reid::opencv::reference and keeps its old name.
  static_assert(std::is_same_v<reid::cv_adapter::Orb, reid::opencv::Orb>);
  static_assert(std::is_same_v<reid::cv_adapter::OpenCvOrb, reid::opencv::reference::OpenCvOrb>);
  static_assert(std::is_same_v<decltype(Orb::kName), const std::string_view>);
  static_assert(std::is_same_v<decltype(OpenCvOrb::kName), const std::string_view>);
  EXPECT_EQ(Orb::kName, "orb");
  EXPECT_EQ(OpenCvOrb::kName, "opencv_orb");
  const cv::Mat img(4, 5, CV_8UC3, cv::Scalar(1, 2, 3));
  EXPECT_TRUE(reid::cv_adapter::view_of(img));
}

TEST(Orb, BadInputsAreFlaggedAndNeverCrash) {
  const cv::Mat img = procedural_image(320, 240, 9);
  const auto v = *reid::opencv::view_of(img);
  const float nan = std::nanf(""), inf = std::numeric_limits<float>::infinity();
  std::vector<Keypoint> kps(13);
  for (auto& k : kps) {
    k.x = 160.f;
    k.y = 120.f;
    k.radius = 10.f;
  }
  kps[1].x = nan;
  kps[2].y = inf;
  kps[3].radius = nan;
  kps[4].radius = 0.f;
  kps[5].radius = -3.f;
  kps[6].angle = nan;
  kps[7].issue = reid::KeypointIssue::kOutsideImage;
  kps[8].x = 3.f;         // window crosses the left border
  kps[9].y = 239.f;       // and the bottom one
  kps[10].x = -500.f;     // outside the image
  kps[11].x = 3e30f;      // absurdly far
  kps[12].radius = 1e4f;  // max level: its window does not fit a 320x240 image
  const Rows ours = run(Orb{}, v, kps), ref = run(OpenCvOrb{}, v, kps);
  for (const Rows* r : {&ours, &ref}) {
    EXPECT_EQ(r->ok[0], 1);
    for (std::size_t i = 1; i + 1 < kps.size(); ++i) {
      EXPECT_EQ(r->ok[i], 0) << "keypoint " << i;
      EXPECT_TRUE(std::all_of(r->row(i), r->row(i) + 32, [](std::uint8_t b) { return b == 0; })) << i;
    }
  }
  // The rules differ at coarse levels: OpenCV samples level 12 (36x27 pixels) through its
  // reflected border; Orb describes only windows inside the level.
  EXPECT_EQ(ours.ok[12], 0);
  EXPECT_EQ(ref.ok[12], 1);
  // Empty image, empty keypoint list, bad setting.
  const auto none = run(Orb{}, reid::ImageView{}, kps);
  EXPECT_TRUE(std::all_of(none.ok.begin(), none.ok.end(), [](std::uint8_t b) { return b == 0; }));
  std::vector<Keypoint> empty;
  Orb{}.compute(v, empty, nullptr, nullptr);
  Orb bad;
  bad.setting.scale_factor = 2.5f;
  EXPECT_FALSE(bad.valid_setting());
  const auto r = run(bad, v, kps);
  EXPECT_EQ(r.ok[0], 0);
  // A tiny image describes nothing.
  const cv::Mat tiny(10, 10, CV_8UC1, cv::Scalar(7));
  std::vector<Keypoint> one(1);
  one[0].x = 5.f;
  one[0].y = 5.f;
  one[0].radius = 5.f;
  EXPECT_EQ(run(Orb{}, *reid::opencv::view_of(tiny), one).ok[0], 0);
  EXPECT_EQ(run(OpenCvOrb{}, *reid::opencv::view_of(tiny), one).ok[0], 0);
}

TEST(Orb, ConcurrentCallsGiveTheSameRows) {
  const cv::Mat img = procedural_image(640, 480, 4);
  const auto v = *reid::opencv::view_of(img);
  const auto kps = spread_keypoints(img.cols, img.rows, 20, 5);
  const Orb orb;
  const Rows expect = run(orb, v, kps);
  std::vector<Rows> got(4);
  std::vector<std::thread> threads;
  for (auto& g : got)
    threads.emplace_back([&] {
      for (int k = 0; k < 5; ++k) g = run(orb, v, kps);
    });
  for (auto& t : threads) t.join();
  for (const auto& g : got) EXPECT_EQ(g.data, expect.data);
}

TEST(Orb, DescribesEveryJointOfAStandingPersonInTheSpsPipeline) {
  using J = reid::KinectV1;
  reid::Skeleton<J> s;
  const float xy[J::kCount][2] = {{0.f, 0.f},      {0.f, -0.22f},   {0.f, -0.5f},    {0.f, -0.7f},    {-0.19f, -0.46f},
                                  {-0.25f, -0.2f}, {-0.28f, 0.03f}, {-0.29f, 0.11f}, {0.19f, -0.46f}, {0.25f, -0.2f},
                                  {0.28f, 0.03f},  {0.29f, 0.11f},  {-0.1f, 0.04f},  {-0.11f, 0.44f}, {-0.12f, 0.8f},
                                  {-0.12f, 0.85f}, {0.1f, 0.04f},   {0.11f, 0.44f},  {0.12f, 0.8f},   {0.12f, 0.85f}};
  for (int j = 0; j < J::kCount; ++j) {
    s.position[static_cast<std::size_t>(j)] = Eigen::Vector3f(xy[j][0], xy[j][1], 2.5f);
    s.state[static_cast<std::size_t>(j)] = reid::JointState::kTracked;
  }
  const cv::Mat img = procedural_image(640, 480, 21);
  reid::SpsPipeline<reid::SkeletonJoints<J>, Orb> sps;
  const auto ex = sps.extract(*reid::opencv::view_of(img), s, reid::PinholeCamera{});
  ASSERT_TRUE(ex.ok()) << reid::to_string(ex.status);
  EXPECT_EQ(ex.signature.joints(), J::kCount);
  EXPECT_EQ(ex.signature.dims(), 32);
  // Same rows as OpenCV's whole-image ORB on the pipeline's keypoints.
  const Rows ref = run(OpenCvOrb{}, *reid::opencv::view_of(img), ex.keypoints.points.to_vector());
  for (int j = 0; j < J::kCount; ++j)
    EXPECT_EQ(
        std::vector<std::uint8_t>(ex.signature.row(j), ex.signature.row(j) + 32),
        std::vector<std::uint8_t>(ref.row(static_cast<std::size_t>(j)), ref.row(static_cast<std::size_t>(j)) + 32))
        << "joint " << j;
}

}  // namespace
