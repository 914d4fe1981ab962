// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// reid::Orb (core, ours) against OpenCV's ORB bit for bit, and reid::Freak's building blocks; bad
// input and a fuzz-style test for both.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "reid/core/concepts.hpp"
#include "reid/descriptors/freak.hpp"
#include "reid/descriptors/orb.hpp"
#include "reid/distances/distance.hpp"
#include "reid/opencv/convert.hpp"
#include "reid/opencv/orb.hpp"
#define REID_TEST_ALLOCATION_COUNTER_DECLARE_ONLY  // operator new is replaced once, in test_alloc_descriptors.cpp
#include "support/allocation_counter.hpp"
#include "support/splitmix.hpp"
#include "test_support.hpp"

namespace {

using reid::Keypoint;
using Rng = reid::test::SplitMix64;

static_assert(reid::is_descriptor_v<reid::Orb>);
static_assert(std::is_same_v<reid::default_distance_t<reid::Orb>, reid::Hamming>);
static_assert(reid::is_descriptor_v<reid::Freak>);
static_assert(std::is_same_v<reid::default_distance_t<reid::Freak>, reid::Hamming>);

struct Rows {
  std::vector<std::uint8_t> data, ok;
  int dims = 0;
  [[nodiscard]] const std::uint8_t* row(std::size_t i) const {
    return data.data() + i * static_cast<std::size_t>(dims);
  }
  [[nodiscard]] int described() const {
    int n = 0;
    for (auto o : ok) n += o;
    return n;
  }
};

template <class D>
Rows run(const D& d, const reid::ImageView& v, const std::vector<Keypoint>& kps) {
  Rows r;
  r.dims = D::dims;
  r.data.assign(kps.size() * static_cast<std::size_t>(D::dims), 0xAB);
  r.ok.assign(kps.size(), 7);
  d.compute(v, kps, r.data.data(), r.ok.data());
  return r;
}

/// Keypoints anywhere (some near or past the border), radii 3..150 px (log-uniform), any angle.
std::vector<Keypoint> random_keypoints(int w, int h, int count, std::uint64_t seed) {
  Rng rng{seed};
  std::vector<Keypoint> kps;
  for (int i = 0; i < count; ++i) {
    Keypoint k;
    k.joint = i % 20;
    k.x = static_cast<float>(rng.uniform() * (w + 20) - 10);
    k.y = static_cast<float>(rng.uniform() * (h + 20) - 10);
    k.radius = static_cast<float>(3.0 * std::pow(50.0, rng.uniform()));
    k.angle = static_cast<float>(rng.uniform() * 720.0 - 360.0);
    kps.push_back(k);
  }
  return kps;
}

cv::Mat real_frame(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "%010d.jpg", index);
  return cv::imread((reid::test::data_dir() / "uva-cv2-person-turn" / name).string(), cv::IMREAD_COLOR);
}

// ---------------------------------------------------------------------------------------------
// ORB building blocks

TEST(OrbPattern, Has256PairsInsideThe31x31Patch) {
  std::set<std::vector<int>> distinct;
  for (const auto& p : reid::detail::orb::kPattern) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_GE(p[c], -13);
      EXPECT_LE(p[c], 12);
    }
    EXPECT_FALSE(p[0] == p[2] && p[1] == p[3]) << "a test compares a point with itself";
    distinct.insert({p[0], p[1], p[2], p[3]});
  }
  EXPECT_EQ(distinct.size(), 256u);
}

TEST(OrbBlur, TapsAreOpenCvsFloatGaussianOf7AndSigma2) {
  const cv::Mat k = cv::getGaussianKernel(7, 2.0, CV_32F);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(reid::detail::orb::kBlurTaps[i < 4 ? i : 6 - i], k.at<float>(i)) << i;
}

TEST(OrbBlur, RoundsTiesToEvenAndSaturates) {
  EXPECT_EQ(reid::detail::orb::round_blur(0.5f), 0);
  EXPECT_EQ(reid::detail::orb::round_blur(1.5f), 2);
  EXPECT_EQ(reid::detail::orb::round_blur(2.5f), 2);
  EXPECT_EQ(reid::detail::orb::round_blur(254.7f), 255);
  EXPECT_EQ(reid::detail::orb::round_blur(300.f), 255);
}

TEST(OrbBlur, SmoothedWindowEqualsOpenCvGaussianBlurOnASubMatrix) {
  // ORB blurs each level as a sub-matrix of its pyramid image (not BORDER_ISOLATED): the path
  // reid::Orb reproduces. Compare on random 8-bit images, away from the border.
  Rng rng{11};
  for (int t = 0; t < 20; ++t) {
    const int w = 80 + static_cast<int>(rng.next() % 200), h = 80 + static_cast<int>(rng.next() % 200);
    cv::Mat big(h + 20, w + 20, CV_8UC1);
    for (int y = 0; y < big.rows; ++y)
      for (int x = 0; x < big.cols; ++x)
        big.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(t % 2 ? rng.next() & 255 : 100 + (rng.next() % 40));
    cv::Mat roi = big(cv::Rect(10, 10, w, h));
    reid::detail::LevelWindow win;
    win.x0 = 0;
    win.y0 = 0;
    win.w = w;
    win.h = h;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) win.px.push_back(roi.at<std::uint8_t>(y, x));
    cv::Mat ref = roi.clone();
    cv::Mat work = big.clone();
    cv::Mat wroi = work(cv::Rect(10, 10, w, h));
    cv::GaussianBlur(wroi, wroi, cv::Size(7, 7), 2, 2, cv::BORDER_REFLECT_101);
    const int cx = 25 + static_cast<int>(rng.next() % static_cast<std::uint64_t>(w - 50 - 4));
    const int cy = 25 + static_cast<int>(rng.next() % static_cast<std::uint64_t>(h - 50));
    std::vector<float> tmp(51 * 45);
    std::vector<std::uint8_t> out(45 * 45);
    reid::detail::orb::smooth_window(win, cx, cy, 22, tmp.data(), out.data());
    for (int y = 0; y < 45; ++y)
      for (int x = 0; x < 45; ++x)
        ASSERT_EQ(out[static_cast<std::size_t>(y * 45 + x)], wroi.at<std::uint8_t>(cy - 22 + y, cx - 22 + x))
            << "t=" << t << " at " << cx - 22 + x << "," << cy - 22 + y;
  }
}

TEST(OrbBlur, HardwareFmaCopyGivesThePortableCopysPixels) {
  // The run-time dispatch may pick the FMA copy of the blur; both must give the same bytes (each
  // multiply-add is one rounding of the exact value), or rows would depend on the CPU.
#if REID_DISPATCH
  if (!reid::detail::cpu_has_fma()) GTEST_SKIP() << "CPU without AVX2/FMA";
  Rng rng{5};
  for (int t = 0; t < 40; ++t) {
    reid::detail::LevelWindow win;
    win.w = win.h = 51;
    win.px.resize(51 * 51);
    for (auto& v : win.px) v = static_cast<std::uint8_t>(t % 3 == 0 ? rng.next() & 255 : 90 + rng.next() % 60);
    const int reach = 10 + static_cast<int>(rng.next() % 13);  // 10..22
    std::vector<float> tmp(51 * 45);
    std::vector<std::uint8_t> a(45 * 45, 7), b(45 * 45, 7);
    reid::detail::orb::smooth_window_portable(win, 25, 25, reach, tmp.data(), a.data());
    reid::detail::orb::smooth_window_fma(win, 25, 25, reach, tmp.data(), b.data());
    ASSERT_EQ(a, b) << "t=" << t << " reach " << reach;
  }
#else
  GTEST_SKIP() << "no run-time dispatch on this compiler/target";
#endif
}

TEST(OrbCentroid, AngleOfARampFollowsItsBrightSide) {
  // A patch brighter towards +x has its centroid to the right: angle 0; towards +y (down): 90.
  std::vector<std::uint8_t> img(41 * 41);
  for (int y = 0; y < 41; ++y)
    for (int x = 0; x < 41; ++x) img[static_cast<std::size_t>(y * 41 + x)] = static_cast<std::uint8_t>(50 + 4 * x);
  EXPECT_NEAR(reid::detail::orb::centroid_angle(img.data() + 20 * 41 + 20, 41), 0.f, 1e-3f);
  for (int y = 0; y < 41; ++y)
    for (int x = 0; x < 41; ++x) img[static_cast<std::size_t>(y * 41 + x)] = static_cast<std::uint8_t>(50 + 4 * y);
  EXPECT_NEAR(reid::detail::orb::centroid_angle(img.data() + 20 * 41 + 20, 41), 90.f, 1e-3f);
}

TEST(OrbCentroid, EstimatedAngleTurnsWithTheImage) {
  // Intensity-centroid orientation: the row of a keypoint in an image turned by 90 degrees
  // (exact pixel permutation) equals the row in the original, without a given angle.
  const cv::Mat img = real_frame(0);
  REID_REQUIRE_DATA(reid::test::data_dir() / "uva-cv2-person-turn" / "0000000000.jpg");
  cv::Mat grey, turned;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  cv::rotate(grey, turned, cv::ROTATE_90_CLOCKWISE);  // (x, y) -> (h - 1 - y, x)
  reid::Orb::Setting st;
  st.orientation = reid::OrbOrientation::kIntensityCentroid;
  const reid::Orb orb(st);
  Rng rng{5};
  int equal = 0, n = 0;
  for (int i = 0; i < 40; ++i) {
    Keypoint k;
    k.joint = 0;
    k.radius = 10.f;  // level 0: the rotation is an exact permutation of pixels
    k.x = static_cast<float>(40 + static_cast<int>(rng.next() % 560));
    k.y = static_cast<float>(40 + static_cast<int>(rng.next() % 400));
    k.angle = 123.f;  // ignored
    Keypoint t = k;
    t.x = static_cast<float>(grey.rows - 1) - k.y;
    t.y = k.x;
    std::uint8_t a[32], b[32];
    ASSERT_TRUE(orb(*reid::opencv::view_of(grey), k, a));
    ASSERT_TRUE(orb(*reid::opencv::view_of(turned), t, b));
    ++n;
    equal += reid::Hamming{}.row(a, b, 32) <= 16 ? 1 : 0;  // the sampling grid is rounded after turning
  }
  EXPECT_GE(equal, n * 9 / 10) << equal << " of " << n;
}

// ---------------------------------------------------------------------------------------------
// ORB bit-identity with OpenCV on real frames

/// Checks every row against the adapter and OpenCV; returns the number of rows compared with OpenCV's.
int expect_bit_identical(const cv::Mat& img, const std::vector<Keypoint>& kps, int min_described) {
  const reid::ImageView v = *reid::opencv::view_of(img);
  const Rows ours = run(reid::Orb{}, v, kps);
  const Rows adapter = run(reid::opencv::Orb{}, v, kps);
  const Rows ref = run(reid::opencv::OpenCvOrb{}, v, kps);
  int compared = 0;
  for (std::size_t i = 0; i < kps.size(); ++i) {
    // Same refusal rule as the adapter (kRefuse), rows equal wherever OpenCV describes too.
    EXPECT_EQ(ours.ok[i], adapter.ok[i]) << "keypoint " << i;
    if (ours.ok[i] != adapter.ok[i]) return 0;
    if (!ours.ok[i]) {
      for (int b = 0; b < 32; ++b) EXPECT_EQ(ours.row(i)[b], 0);
      continue;
    }
    EXPECT_TRUE(std::equal(ours.row(i), ours.row(i) + 32, adapter.row(i))) << "keypoint " << i;
    if (!ref.ok[i]) continue;
    EXPECT_TRUE(std::equal(ours.row(i), ours.row(i) + 32, ref.row(i)))
        << "keypoint " << i << " at " << kps[i].x << "," << kps[i].y << " r=" << kps[i].radius
        << " angle=" << kps[i].angle << " hamming " << reid::Hamming{}.row(ours.row(i), ref.row(i), 32);
    ++compared;
  }
  EXPECT_GE(compared, min_described);
  return compared;
}

TEST(Orb, EveryRowEqualsOpenCvOrbOnRealFramesAt640x480) {
  REID_REQUIRE_DATA(reid::test::data_dir() / "uva-cv2-person-turn" / "0000000000.jpg");
  int rows = 0;
  for (int f : {0, 20, 40, 60, 80, 99}) {
    const cv::Mat img = real_frame(f);
    ASSERT_FALSE(img.empty());
    rows +=
        expect_bit_identical(img, random_keypoints(img.cols, img.rows, 300, 1000 + static_cast<std::uint64_t>(f)), 60);
  }
  ::testing::Test::RecordProperty("rows_compared", rows);
}

TEST(Orb, EveryRowEqualsOpenCvOrbOnRealFramesUpscaledTo1280x960) {
  REID_REQUIRE_DATA(reid::test::data_dir() / "uva-cv2-person-turn" / "0000000000.jpg");
  int rows = 0;
  for (int f : {0, 50}) {
    cv::Mat img;
    cv::resize(real_frame(f), img, cv::Size(1280, 960), 0, 0, cv::INTER_LINEAR);
    rows +=
        expect_bit_identical(img, random_keypoints(img.cols, img.rows, 300, 77 + static_cast<std::uint64_t>(f)), 100);
  }
  ::testing::Test::RecordProperty("rows_compared", rows);
}

TEST(Orb, BorderKeypointsUnderReflect101StayCloseToOpenCvsRows) {
  // OpenCV describes keypoints 31 px from the border from its reflected pyramid levels; kRefuse
  // refuses those whose level window leaves the level. kReflect101 describes them from the
  // reflected full-resolution image: not bit-identical, but close (random rows: 128 of 256 bits).
  REID_REQUIRE_DATA(reid::test::data_dir() / "uva-cv2-person-turn" / "0000000000.jpg");
  const cv::Mat img = real_frame(0);
  const reid::ImageView v = *reid::opencv::view_of(img);
  std::vector<Keypoint> kps = random_keypoints(img.cols, img.rows, 1500, 8);
  reid::Orb::Setting st;
  st.border = reid::WindowBorder::kReflect101;
  const Rows refuse = run(reid::Orb{}, v, kps), reflect = run(reid::Orb(st), v, kps);
  const Rows ref = run(reid::opencv::OpenCvOrb{}, v, kps);
  double sum = 0;
  int n = 0, worst = 0;
  for (std::size_t i = 0; i < kps.size(); ++i) {
    if (refuse.ok[i]) {  // the window fits: the border model changes nothing
      ASSERT_TRUE(std::equal(reflect.row(i), reflect.row(i) + 32, refuse.row(i)));
      continue;
    }
    if (!ref.ok[i] || !reflect.ok[i]) continue;
    const int d = static_cast<int>(reid::Hamming{}.row(reflect.row(i), ref.row(i), 32));
    sum += d;
    worst = std::max(worst, d);
    ++n;
  }
  ASSERT_GT(n, 20);
  ::testing::Test::RecordProperty("border_rows", n);
  ::testing::Test::RecordProperty("hamming_mean_x10", static_cast<int>(10 * sum / n));
  ::testing::Test::RecordProperty("hamming_max", worst);
  EXPECT_LT(sum / n, 40.0);
}

TEST(Orb, GreyInputGivesTheSameRowsAsItsColourSource) {
  REID_REQUIRE_DATA(reid::test::data_dir() / "uva-cv2-person-turn" / "0000000000.jpg");
  const cv::Mat img = real_frame(0);
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  const auto kps = random_keypoints(img.cols, img.rows, 100, 3);
  const Rows a = run(reid::Orb{}, *reid::opencv::view_of(img), kps);
  const Rows b = run(reid::Orb{}, *reid::opencv::view_of(grey), kps);
  EXPECT_EQ(a.data, b.data);
  EXPECT_EQ(a.ok, b.ok);
  EXPECT_GT(a.described(), 20);
}

// ---------------------------------------------------------------------------------------------
// FREAK building blocks

TEST(FreakPattern, Has43FieldsOn7RingsOf6AroundTheCentre) {
  const auto& f = reid::detail::freak::unit_pattern();
  ASSERT_EQ(f.size(), 43u);
  const auto radius = reid::detail::freak::ring_radii();
  for (int ring = 0; ring < 7; ++ring) {
    if (ring > 0) {
      EXPECT_LT(radius[static_cast<std::size_t>(ring)], radius[static_cast<std::size_t>(ring) - 1]);
    }
    for (int k = 0; k < 6; ++k) {
      const auto& p = f[static_cast<std::size_t>(6 * ring + k)];
      EXPECT_NEAR(std::hypot(p.x, p.y), radius[static_cast<std::size_t>(ring)], 1e-12);
      EXPECT_NEAR(p.sigma, radius[static_cast<std::size_t>(ring)] / 2, 1e-12);
      // odd rings are staggered by half a step (30 degrees)
      const double a = std::atan2(p.y, p.x) * 180.0 / 3.14159265358979323846;
      const double want = 60.0 * k + (ring % 2 ? 30.0 : 0.0);
      EXPECT_NEAR(std::remainder(a - want, 360.0), 0.0, 1e-9) << ring << " " << k;
    }
  }
  EXPECT_DOUBLE_EQ(f[42].x, 0.0);
  EXPECT_DOUBLE_EQ(f[42].y, 0.0);
  // The outer fields reach the pattern radius exactly: radius + sigma = 1.
  EXPECT_NEAR(radius[0] + f[0].sigma, 1.0, 1e-12);
}

TEST(FreakPattern, NeighbouringFieldsMeetWithinOneSigmaSoTheirGaussiansOverlap) {
  const auto& f = reid::detail::freak::unit_pattern();
  for (int ring = 0; ring < 7; ++ring)
    for (int k = 0; k < 6; ++k) {
      const auto& a = f[static_cast<std::size_t>(6 * ring + k)];
      const auto& b = f[static_cast<std::size_t>(6 * ring + (k + 1) % 6)];
      // on a ring of 6 the chord equals the radius = 2 sigma: the one-sigma discs touch
      EXPECT_LE(std::hypot(a.x - b.x, a.y - b.y), a.sigma + b.sigma + 1e-12) << "ring " << ring;
      if (ring < 6) {  // and each field overlaps the nearest field of the next ring inwards
        double nearest = 1e9, sg = 0;
        for (int m = 0; m < 6; ++m) {
          const auto& c = f[static_cast<std::size_t>(6 * (ring + 1) + m)];
          const double d = std::hypot(a.x - c.x, a.y - c.y);
          if (d < nearest) nearest = d, sg = c.sigma;
        }
        EXPECT_LT(nearest, a.sigma + sg) << "ring " << ring;
      }
    }
}

TEST(FreakPairs, Are512DistinctPairsOfThe903InRange) {
  std::set<std::pair<int, int>> distinct;
  for (std::uint16_t idx : reid::detail::freak::kSelectedPairs) {
    ASSERT_LT(idx, 903);
    const auto p = reid::detail::freak::pair_of(idx);
    EXPECT_GT(p.i, p.j);
    EXPECT_GE(p.j, 0);
    EXPECT_LT(p.i, 43);
    EXPECT_EQ(p.i * (p.i - 1) / 2 + p.j, idx);
    distinct.insert({p.i, p.j});
  }
  EXPECT_EQ(distinct.size(), 512u);
  EXPECT_EQ(std::size(reid::detail::freak::kSelectedPairs), 512u);
  // the numbering covers all 903 pairs once
  std::set<std::pair<int, int>> all;
  for (int n = 0; n < 903; ++n) all.insert({reid::detail::freak::pair_of(n).i, reid::detail::freak::pair_of(n).j});
  EXPECT_EQ(all.size(), 903u);
}

TEST(FreakPairs, OrientationPairsAre45SymmetricPairsWithinARing) {
  const auto& pairs = reid::detail::freak::orientation_pairs();
  const auto& f = reid::detail::freak::unit_pattern();
  std::set<std::pair<int, int>> distinct;
  double sx = 0, sy = 0;
  for (const auto& p : pairs) {
    EXPECT_EQ(p.i / 6, p.j / 6) << "same ring";
    EXPECT_LT(p.i, 42);
    distinct.insert({std::min(p.i, p.j), std::max(p.i, p.j)});
    const auto& a = f[static_cast<std::size_t>(p.i)];
    const auto& b = f[static_cast<std::size_t>(p.j)];
    EXPECT_GT(std::hypot(a.x - b.x, a.y - b.y), std::hypot(a.x, a.y)) << "long-distance pair";
    sx += std::abs(a.x - b.x);
    sy += std::abs(a.y - b.y);
  }
  EXPECT_EQ(distinct.size(), 45u);
  EXPECT_GT(sx, 0);
  EXPECT_GT(sy, 0);
}

TEST(FreakIntegral, BoxSumsEqualBruteForceWithBorderReads) {
  Rng rng{3};
  std::vector<std::uint8_t> px(37 * 23);
  for (auto& v : px) v = static_cast<std::uint8_t>(rng.next() & 255);
  const reid::ImageView im(px.data(), 37, 23, reid::PixelFormat::kGray8);
  reid::detail::freak::LocalIntegral ii;
  ii.build(im, -5, -4, 50, 33, reid::detail::Border::kReflect101);
  for (int t = 0; t < 500; ++t) {
    const int xa = -5 + static_cast<int>(rng.below(50)), ya = -4 + static_cast<int>(rng.below(33));
    const int xb = xa + static_cast<int>(rng.below(static_cast<std::size_t>(45 - xa))),
              yb = ya + static_cast<int>(rng.below(static_cast<std::size_t>(29 - ya)));
    std::uint32_t want = 0;
    for (int y = ya; y <= yb; ++y)
      for (int x = xa; x <= xb; ++x) want += im.gray(reid::detail::reflect101(x, 37), reid::detail::reflect101(y, 23));
    ASSERT_EQ(ii.box(xa, ya, xb, yb), want);
  }
}

reid::ImageView grey_view(const cv::Mat& m) { return *reid::opencv::view_of(m); }

TEST(Freak, RowBitNIsTheComparisonOfTheNthPublishedPair) {
  REID_REQUIRE_DATA(reid::test::data_dir() / "uva-cv2-person-turn" / "0000000000.jpg");
  cv::Mat grey;
  cv::cvtColor(real_frame(0), grey, cv::COLOR_BGR2GRAY);
  reid::Freak::Setting st;
  st.orientation = reid::FreakOrientation::kUpright;
  const reid::Freak freak(st);
  Keypoint k;
  k.joint = 0;
  k.x = 300.4f;
  k.y = 222.7f;
  k.radius = 30.f;
  std::uint8_t row[64];
  ASSERT_TRUE(freak(grey_view(grey), k, row));
  reid::detail::freak::LocalIntegral ii;
  ii.build(grey_view(grey), 0, 0, grey.cols, grey.rows, reid::detail::Border::kReflect101);
  float I[43];
  const auto& f = reid::detail::freak::unit_pattern();
  for (int i = 0; i < 43; ++i)
    I[i] = reid::Freak::field_intensity(ii, k.x + 30.0 * f[static_cast<std::size_t>(i)].x,
                                        k.y + 30.0 * f[static_cast<std::size_t>(i)].y,
                                        30.0 * f[static_cast<std::size_t>(i)].sigma);
  int ones = 0;
  for (int n = 0; n < 512; ++n) {
    const auto p = reid::detail::freak::pair_of(reid::detail::freak::kSelectedPairs[n]);
    const int bit = (row[n / 8] >> (n % 8)) & 1;
    ASSERT_EQ(bit, I[p.i] >= I[p.j] ? 1 : 0) << "bit " << n;
    ones += bit;
  }
  EXPECT_GT(ones, 100);
  EXPECT_LT(ones, 412);
}

TEST(Freak, EstimatedOrientationPointsTowardsTheBrightSide) {
  // A ramp brighter towards +x (image right): Eq. 9's O points right (angle 0); towards +y: 90 deg.
  for (int axis = 0; axis < 2; ++axis) {
    std::vector<std::uint8_t> px(200 * 200);
    for (int y = 0; y < 200; ++y)
      for (int x = 0; x < 200; ++x) px[static_cast<std::size_t>(y * 200 + x)] = static_cast<std::uint8_t>(axis ? y : x);
    const reid::ImageView im(px.data(), 200, 200, reid::PixelFormat::kGray8);
    reid::detail::freak::LocalIntegral ii;
    ii.build(im, 0, 0, 200, 200, reid::detail::Border::kReflect101);
    float I[43];
    const auto& f = reid::detail::freak::unit_pattern();
    for (int i = 0; i < 43; ++i)
      I[i] = reid::Freak::field_intensity(ii, 100 + 40 * f[static_cast<std::size_t>(i)].x,
                                          100 + 40 * f[static_cast<std::size_t>(i)].y,
                                          40 * f[static_cast<std::size_t>(i)].sigma);
    const double a = reid::Freak::estimated_angle(I, f.data()) * 180.0 / 3.14159265358979323846;
    EXPECT_NEAR(a, axis ? 90.0 : 0.0, 2.0);
  }
}

/// Hamming distances between rows of keypoints in a frame and the same points in the frame turned
/// by 90 degrees (an exact pixel permutation).
std::vector<int> turned_distances(const reid::Freak& freak, int count) {
  cv::Mat grey, turned;
  cv::cvtColor(real_frame(0), grey, cv::COLOR_BGR2GRAY);
  cv::rotate(grey, turned, cv::ROTATE_90_CLOCKWISE);  // (x, y) -> (h - 1 - y, x)
  Rng rng{9};
  std::vector<int> d;
  for (int i = 0; i < count; ++i) {
    Keypoint k;
    k.joint = 0;
    k.radius = 25.f;
    k.x = static_cast<float>(40 + static_cast<int>(rng.below(560)));
    k.y = static_cast<float>(40 + static_cast<int>(rng.below(400)));
    k.angle = 0.f;
    Keypoint t = k;
    t.x = static_cast<float>(grey.rows - 1) - k.y;
    t.y = k.x;
    t.angle = -90.f;  // the keypoint's own angle turns with the image (counter-clockwise positive)
    std::uint8_t a[64], b[64];
    if (!freak(grey_view(grey), k, a) || !freak(grey_view(turned), t, b)) continue;
    d.push_back(static_cast<int>(reid::Hamming{}.row(a, b, 64)));
  }
  return d;
}

double mean_of(const std::vector<int>& v) {
  double s = 0;
  for (int x : v) s += x;
  return v.empty() ? 1e9 : s / static_cast<double>(v.size());
}

TEST(Freak, EstimatedAndKeypointOrientationsMakeRowsRotationInvariantUprightDoesNot) {
  REID_REQUIRE_DATA(reid::test::data_dir() / "uva-cv2-person-turn" / "0000000000.jpg");
  reid::Freak::Setting st;
  const auto estimated = turned_distances(reid::Freak(st), 60);
  st.orientation = reid::FreakOrientation::kKeypoint;
  const auto keypoint = turned_distances(reid::Freak(st), 60);
  st.orientation = reid::FreakOrientation::kUpright;
  const auto upright = turned_distances(reid::Freak(st), 60);
  ASSERT_EQ(estimated.size(), 60u);
  ::testing::Test::RecordProperty("estimated_mean_x10", static_cast<int>(mean_of(estimated) * 10));
  ::testing::Test::RecordProperty("keypoint_mean_x10", static_cast<int>(mean_of(keypoint) * 10));
  ::testing::Test::RecordProperty("upright_mean_x10", static_cast<int>(mean_of(upright) * 10));
  EXPECT_LT(mean_of(keypoint), 40.0);  // of 512 bits
  EXPECT_LT(mean_of(estimated), 80.0);
  EXPECT_GT(mean_of(upright), 150.0);  // unrelated rows differ in about half their bits
}

// ---------------------------------------------------------------------------------------------
// Bad input, both descriptors

template <class D>
class BadInput : public ::testing::Test {};
using Both = ::testing::Types<reid::Orb, reid::Freak>;
/// Test names by descriptor (gtest's third argument; clang warns on an empty variadic one).
struct DescriptorName {
  template <class T>
  static std::string GetName(int) {
    return std::string(T::kName);
  }
};
TYPED_TEST_SUITE(BadInput, Both, DescriptorName);

Keypoint centre_of(int w, int h, float radius) {
  Keypoint k;
  k.joint = 3;
  k.x = static_cast<float>(w) / 2;
  k.y = static_cast<float>(h) / 2;
  k.radius = radius;
  k.angle = 10.f;
  return k;
}

TYPED_TEST(BadInput, InvalidKeypointsGiveOkZeroAndAZeroRow) {
  std::vector<std::uint8_t> px(400 * 300 * 3, 0);
  Rng rng{1};
  for (auto& v : px) v = static_cast<std::uint8_t>(rng.next() & 255);
  const reid::ImageView im(px.data(), 400, 300, reid::PixelFormat::kBGR8);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  std::vector<Keypoint> kps;
  const Keypoint good = centre_of(400, 300, 12.f);
  kps.push_back(good);
  for (float r : {0.f, -5.f, nan, inf, 1e30f, 1e6f}) {
    Keypoint k = good;
    k.radius = r;
    kps.push_back(k);
  }
  for (float a : {nan, inf}) {
    Keypoint k = good;
    k.angle = a;
    kps.push_back(k);
  }
  for (float x : {nan, -inf, 1e20f, -3.f, 399.5f}) {
    Keypoint k = good;
    k.x = x;
    kps.push_back(k);
  }
  Keypoint unusable = good;
  unusable.issue = reid::KeypointIssue::kMissing;
  kps.push_back(unusable);
  Keypoint edge = good;  // window leaves the image: refused by default
  edge.x = 4.f;
  kps.push_back(edge);
  const Rows r = run(TypeParam{}, im, kps);
  EXPECT_EQ(r.ok[0], 1);
  for (std::size_t i = 1; i < kps.size(); ++i) {
    EXPECT_EQ(r.ok[i], 0) << "keypoint " << i;
    for (int b = 0; b < TypeParam::dims; ++b) ASSERT_EQ(r.row(i)[b], 0) << "keypoint " << i;
  }
}

TYPED_TEST(BadInput, EmptyAndOnePixelImagesDescribeNothingByDefault) {
  const std::vector<Keypoint> kps = {centre_of(1, 1, 5.f), centre_of(1, 1, 0.5f)};
  const Rows empty = run(TypeParam{}, reid::ImageView{}, kps);
  EXPECT_EQ(empty.described(), 0);
  std::uint8_t one[3] = {200, 100, 50};
  const Rows tiny = run(TypeParam{}, reid::ImageView(one, 1, 1, reid::PixelFormat::kRGB8), kps);
  EXPECT_EQ(tiny.described(), 0);
  for (auto v : tiny.data) EXPECT_EQ(v, 0);
  // nothing to write to: no crash, nothing written
  TypeParam{}.compute(reid::ImageView(one, 1, 1, reid::PixelFormat::kRGB8), kps, nullptr, nullptr);
}

TYPED_TEST(BadInput, BorderModelsDescribeKeypointsWhoseCentreIsInTheImage) {
  std::vector<std::uint8_t> px(64 * 128);
  Rng rng{2};
  for (auto& v : px) v = static_cast<std::uint8_t>(rng.next() & 255);
  const reid::ImageView crop(px.data(), 64, 128, reid::PixelFormat::kGray8);  // a person crop
  std::vector<Keypoint> kps = {centre_of(64, 128, 10.f), centre_of(64, 128, 10.f), centre_of(64, 128, 10.f)};
  kps[1].x = 1.f;   // near the border
  kps[2].x = -1.f;  // centre outside
  for (reid::WindowBorder b : {reid::WindowBorder::kReflect101, reid::WindowBorder::kReplicate}) {
    typename TypeParam::Setting st;
    st.border = b;
    const Rows r = run(TypeParam(st), crop, kps);
    EXPECT_EQ(r.ok[0], 1);
    EXPECT_EQ(r.ok[1], 1);
    EXPECT_EQ(r.ok[2], 0);
  }
  EXPECT_EQ(run(TypeParam{}, crop, kps).ok[1], 0);  // kRefuse: the window leaves the crop
  // a 1x1 image under a border model: the centre is the image, described from replicated pixels
  typename TypeParam::Setting st;
  st.border = reid::WindowBorder::kReplicate;
  std::uint8_t one = 77;
  Keypoint k = centre_of(1, 1, 8.f);
  k.x = k.y = 0.f;
  const Rows r = run(TypeParam(st), reid::ImageView(&one, 1, 1, reid::PixelFormat::kGray8), {k});
  EXPECT_EQ(r.ok[0], 1);
}

TYPED_TEST(BadInput, RandomKeypointsOnImagesDownTo1x1NeverReadOutsideAndZeroRefusedRows) {
  // Fuzz-style (also run under ASan/UBSan): random sizes, formats, settings and keypoints,
  // including extreme and non-finite values. Every refused row must be zero.
  Rng rng{20260};
  const reid::PixelFormat formats[] = {reid::PixelFormat::kGray8, reid::PixelFormat::kRGB8, reid::PixelFormat::kBGR8,
                                       reid::PixelFormat::kRGBA8, reid::PixelFormat::kBGRA8};
  const float specials[] = {0.f,
                            -1.f,
                            1e-30f,
                            1e30f,
                            std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity()};
  int described = 0;
  for (int t = 0; t < 150; ++t) {
    const int w = t < 10 ? 1 + t : 1 + static_cast<int>(rng.below(t % 7 == 0 ? 700 : 90));
    const int h = t < 10 ? 1 + (t * 3) % 7 : 1 + static_cast<int>(rng.below(t % 5 == 0 ? 500 : 90));
    const reid::PixelFormat f = formats[rng.below(5)];
    std::vector<std::uint8_t> px(static_cast<std::size_t>(w * h * reid::channels(f)));
    for (auto& v : px) v = static_cast<std::uint8_t>(rng.next() & 255);
    const reid::ImageView im(px.data(), w, h, f);
    typename TypeParam::Setting st;
    st.border = static_cast<reid::WindowBorder>(rng.below(3));
    const TypeParam d(st);
    std::vector<Keypoint> kps;
    for (int i = 0; i < 12; ++i) {
      Keypoint k;
      k.joint = i;
      k.x = static_cast<float>(rng.uniform() * (w + 60) - 30);
      k.y = static_cast<float>(rng.uniform() * (h + 60) - 30);
      k.radius = static_cast<float>(0.5 * std::pow(400.0, rng.uniform()));
      k.angle = static_cast<float>(rng.uniform() * 1000 - 500);
      if (rng.below(6) == 0) k.radius = specials[rng.below(7)];
      if (rng.below(10) == 0) k.x = specials[rng.below(7)];
      if (rng.below(10) == 0) k.angle = specials[rng.below(7)];
      kps.push_back(k);
    }
    const Rows r = run(d, im, kps);
    for (std::size_t i = 0; i < kps.size(); ++i) {
      ASSERT_LE(r.ok[i], 1);
      described += r.ok[i];
      if (!r.ok[i]) {
        for (int b = 0; b < TypeParam::dims; ++b) ASSERT_EQ(r.row(i)[b], 0);
      }
    }
  }
  EXPECT_GT(described, 50);  // the test reaches the describing code, not only the refusals
}

// ---------------------------------------------------------------------------------------------
// Steady state

template <class D>
class SteadyState : public ::testing::Test {};
TYPED_TEST_SUITE(SteadyState, Both, DescriptorName);

TYPED_TEST(SteadyState, ComputeAllocatesNothingAfterWarmUp) {
  std::vector<std::uint8_t> px(1280 * 960 * 3);
  Rng rng{4};
  for (auto& v : px) v = static_cast<std::uint8_t>(rng.next() & 255);
  const reid::ImageView im(px.data(), 1280, 960, reid::PixelFormat::kBGR8);
  std::vector<Keypoint> kps;
  for (int i = 0; i < 20; ++i) {
    Keypoint k = centre_of(1280, 960, 10.f + 5.f * static_cast<float>(i));
    k.x = 200.f + 40.f * static_cast<float>(i);
    k.y = 300.f + 17.f * static_cast<float>(i);
    k.angle = 18.f * static_cast<float>(i);
    kps.push_back(k);
  }
  kps[3].x = 2.f;  // one border keypoint, described through the border model
  typename TypeParam::Setting st;
  st.border = reid::WindowBorder::kReflect101;
  const TypeParam d(st);
  std::vector<std::uint8_t> rows(kps.size() * static_cast<std::size_t>(TypeParam::dims)), ok(kps.size());
  for (int warm = 0; warm < 2; ++warm) d.compute(im, kps, rows.data(), ok.data());
  const std::size_t n = reid::test::allocations_of([&] { d.compute(im, kps, rows.data(), ok.data()); });
  int described = 0;
  for (auto o : ok) described += o;
  EXPECT_EQ(described, 20);
  EXPECT_EQ(n, 0u);
}

}  // namespace
