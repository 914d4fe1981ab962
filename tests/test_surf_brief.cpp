// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// reid::Surf and reid::Brief: their building blocks (integral image, box sums, Haar responses,
// SURF's orientation, BRIEF's pattern and bit packing) against brute force and closed forms,
// their refusal rules for bad input, and a fuzz-style test of random keypoints and images.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>
#include <type_traits>
#include <vector>

#include "reid/core/concepts.hpp"
#include "reid/descriptors/brief.hpp"
#include "reid/descriptors/detail/integral_image.hpp"
#include "reid/descriptors/surf.hpp"
#include "reid/distances/distance.hpp"
#include "reid/opencv/convert.hpp"
#include "reid/pipeline/sps_pipeline.hpp"
#include "reid/synth/people.hpp"
#define REID_TEST_ALLOCATION_COUNTER_DECLARE_ONLY
#include "support/allocation_counter.hpp"
#include "support/splitmix.hpp"

namespace {

using reid::Brief;
using reid::ImageView;
using reid::Keypoint;
using reid::PixelFormat;
using reid::Surf;
using reid::WindowBorder;
using SplitMix = reid::test::SplitMix64;

static_assert(reid::is_descriptor_v<Surf>);
static_assert(reid::is_descriptor_v<Brief<128>>);
static_assert(reid::is_descriptor_v<Brief<256>>);
static_assert(reid::is_descriptor_v<Brief<512>>);
static_assert(std::is_same_v<reid::default_distance_t<Surf>, reid::Euclidean>);
static_assert(std::is_same_v<reid::default_distance_t<Brief<256>>, reid::Hamming>);
static_assert(Brief<128>::dims == 16 && Brief<256>::dims == 32 && Brief<512>::dims == 64);
static_assert(Brief<256>::kName == "brief256" && Surf::kName == "surf");

/// A deterministic grey texture: smooth value noise at 24, 8 and 3 px cells (BGR, equal channels
/// unless colour is asked for).
cv::Mat texture(int w, int h, std::uint64_t seed, bool colour = false) {
  SplitMix rng{seed};
  cv::Mat acc(h, w, CV_32FC3, cv::Scalar::all(128.0));
  float amp = 50.f;
  for (const int cell : {24, 8, 3}) {
    cv::Mat g(h / cell + 2, w / cell + 2, CV_32FC3);
    for (int y = 0; y < g.rows; ++y)
      for (int x = 0; x < g.cols; ++x) {
        const float v = rng.uniformf() - 0.5f;
        for (int c = 0; c < 3; ++c) g.at<cv::Vec3f>(y, x)[c] = colour ? rng.uniformf() - 0.5f : v;
      }
    cv::Mat up;
    cv::resize(g, up, cv::Size(g.cols * cell, g.rows * cell), 0, 0, cv::INTER_CUBIC);
    acc += amp * up(cv::Rect(0, 0, w, h));
    amp *= 0.7f;
  }
  cv::Mat out;
  acc.convertTo(out, CV_8UC3);
  return out;
}

Keypoint kp_at(float x, float y, float r, float angle = 0.f) {
  Keypoint k;
  k.joint = 0;
  k.x = x;
  k.y = y;
  k.radius = r;
  k.angle = angle;
  return k;
}

std::vector<float> surf_row(const Surf& s, const ImageView& v, const Keypoint& k, bool* ok = nullptr) {
  std::vector<float> row(static_cast<std::size_t>(s.runtime_dims()));
  const bool described = s(v, k, row.data());
  if (ok) *ok = described;
  return row;
}

template <int B>
std::vector<std::uint8_t> brief_row(const Brief<B>& b, const ImageView& v, const Keypoint& k, bool* ok = nullptr) {
  std::vector<std::uint8_t> row(Brief<B>::dims);
  const bool described = b(v, k, row.data());
  if (ok) *ok = described;
  return row;
}

// ---------------------------------------------------------------------------------------------
// Integral image, box sums, Haar responses

TEST(IntegralImage, BoxSumsEqualBruteForceOnRandomGrey) {
  SplitMix rng{1};
  const int w = 37, h = 23;
  std::vector<std::uint8_t> g(static_cast<std::size_t>(w * h));
  for (auto& v : g) v = static_cast<std::uint8_t>(rng.below(256));
  std::vector<std::int32_t> t(static_cast<std::size_t>((w + 1) * (h + 1)));
  reid::detail::integral_of(g.data(), w, h, w, t.data());
  const reid::detail::IntegralImage ii{t.data(), 0, 0, w, h};
  for (int n = 0; n < 500; ++n) {
    int xa = static_cast<int>(rng.below(static_cast<std::size_t>(w + 1)));
    int xb = static_cast<int>(rng.below(static_cast<std::size_t>(w + 1)));
    int ya = static_cast<int>(rng.below(static_cast<std::size_t>(h + 1)));
    int yb = static_cast<int>(rng.below(static_cast<std::size_t>(h + 1)));
    if (xa > xb) std::swap(xa, xb);
    if (ya > yb) std::swap(ya, yb);
    std::int32_t brute = 0;
    for (int y = ya; y < yb; ++y)
      for (int x = xa; x < xb; ++x) brute += g[static_cast<std::size_t>(y * w + x)];
    ASSERT_TRUE(ii.contains(xa, ya, xb, yb));
    ASSERT_EQ(ii.box(xa, ya, xb, yb), brute) << xa << "," << ya << " " << xb << "," << yb;
  }
}

TEST(IntegralImage, OfAWindowAcrossTheBorderSumsTheBorderModelsPixels) {
  const cv::Mat img = texture(20, 15, 2, true);
  const ImageView v = *reid::opencv::view_of(img);
  for (const auto border : {reid::detail::Border::kReflect101, reid::detail::Border::kReplicate}) {
    reid::detail::IntegralScratch s;
    const reid::detail::PixelRect r{-6, -4, 26, 18};  // past every side; 33 wide (SIMD steps of 4 + a tail)
    const reid::detail::IntegralImage ii = reid::detail::integral_window(v, r, s, border);
    EXPECT_EQ(ii.x0, -6);
    EXPECT_EQ(ii.width, 33);
    for (int ya = -4; ya <= 19; ya += 3)
      for (int xa = -6; xa <= 27; xa += 3) {
        const int xb = std::min(xa + 7, 27), yb = std::min(ya + 5, 19);
        std::int32_t brute = 0;
        for (int y = ya; y < yb; ++y)
          for (int x = xa; x < xb; ++x)
            brute +=
                v.gray(reid::detail::border_index(x, v.width, border), reid::detail::border_index(y, v.height, border));
        ASSERT_EQ(ii.box(xa, ya, xb, yb), brute);
      }
  }
}

TEST(IntegralImage, OfAWindowEqualsTheScalarTableForEveryWidth) {
  const cv::Mat img = texture(40, 12, 13, true);
  const ImageView v = *reid::opencv::view_of(img);
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  reid::detail::IntegralScratch s;
  for (int w = 1; w <= 17; ++w) {
    const auto ii = reid::detail::integral_window(v, {3, 2, 3 + w - 1, 9}, s);
    std::vector<std::int32_t> ref(static_cast<std::size_t>((w + 1) * 9));
    reid::detail::integral_of(grey.ptr<std::uint8_t>(2) + 3, w, 8, static_cast<std::ptrdiff_t>(grey.step), ref.data());
    for (std::size_t i = 0; i < ref.size(); ++i) ASSERT_EQ(ii.table[i], ref[i]) << "width " << w << " entry " << i;
  }
}

TEST(IntegralImage, OfAWhiteWindowIsExactAtEveryWidth) {
  // The row prefix runs eight pixels at a time in 16-bit lanes: all-255 rows are its largest sums.
  cv::Mat img(6, 70, CV_8UC1, cv::Scalar(255));
  const ImageView v = *reid::opencv::view_of(img);
  reid::detail::IntegralScratch s;
  for (int w = 1; w <= 70; ++w) {
    const auto ii = reid::detail::integral_window(v, {0, 0, w - 1, 5}, s);
    for (int y = 0; y <= 6; ++y)
      for (int x = 0; x <= w; ++x)
        ASSERT_EQ(ii.table[static_cast<std::size_t>(y * (w + 1) + x)], 255 * x * y) << "width " << w << " at " << x;
  }
}

TEST(IntegralImage, Avx2RowCopyGivesThePortableSumsForEveryWidth) {
  // The run-time dispatch may pick the AVX2 row prefix (sixteen pixels per step, 16-bit lanes):
  // the same sums as the portable copy at every width around its step, white rows included.
#if REID_DISPATCH
  if (!reid::detail::cpu_has_avx2()) GTEST_SKIP() << "CPU without AVX2";
  SplitMix rng{23};
  for (int w = 0; w <= 80; ++w)
    for (int t = 0; t < 3; ++t) {
      std::vector<std::uint8_t> grey(static_cast<std::size_t>(w) + 1);
      for (auto& g : grey) g = t == 0 ? 255 : static_cast<std::uint8_t>(rng.next() & 255);
      std::vector<std::int32_t> up(static_cast<std::size_t>(w) + 1);
      for (auto& u : up) u = static_cast<std::int32_t>(rng.next() % 1000000);
      std::vector<std::int32_t> a(up.size() + 4, -1), b(a);
      reid::detail::integral_row_portable(grey.data(), w, up.data(), a.data());
      reid::detail::integral_row_avx2(grey.data(), w, up.data(), b.data());
      ASSERT_EQ(a, b) << "width " << w << " pass " << t;
    }
#else
  GTEST_SKIP() << "no run-time dispatch on this compiler/target";
#endif
}

TEST(BriefBits, Avx2BoxIndicesEqualThePortableOnesAtEveryScale) {
  // The test points' table offsets may come from the AVX2 copy; BRIEF's rows must not depend on
  // the CPU. Patch scales from the smallest (k = 1/24) to large, table strides small and large.
#if REID_DISPATCH
  if (!reid::detail::cpu_has_avx2()) GTEST_SKIP() << "CPU without AVX2";
  const auto& c = reid::detail::brief::pattern_columns();
  for (const float k : {1.f / 24.f, 0.37f, 1.f, 1.75f, 3.3f, 17.f, 150.f})
    for (const std::int32_t stride : {3, 101, 2049}) {
      std::vector<std::int32_t> a1(512), b1(512), a2(512), b2(512);
      reid::detail::brief::box_indices_portable(c, 512, k / 16.f, stride, a1.data(), b1.data());
      reid::detail::brief::box_indices_avx2(c, 512, k / 16.f, stride, a2.data(), b2.data());
      ASSERT_EQ(a1, a2) << "k " << k << " stride " << stride;
      ASSERT_EQ(b1, b2) << "k " << k << " stride " << stride;
    }
#else
  GTEST_SKIP() << "no run-time dispatch on this compiler/target";
#endif
}

TEST(GreySpan, Avx2CopyGivesThePortableGreyForEveryLayoutLengthAndOffset) {
  // The run-time dispatch may pick the AVX2 grey conversion; it must give gray_from_rgb's bytes
  // for every colour layout, for lengths around its 16-pixel step (the scalar tail) and for any
  // start, and never write past out[n - 1].
#if REID_DISPATCH
  if (!reid::detail::cpu_has_avx2()) GTEST_SKIP() << "CPU without AVX2";
  SplitMix rng{11};
  std::vector<std::uint8_t> src(4 * 200);
  for (auto& v : src) v = static_cast<std::uint8_t>(rng.next() & 255);
  src[0] = src[1] = src[2] = 255;  // extremes: the 16-bit pairs and 32-bit sums must not overflow
  src[3] = src[4] = src[5] = 0;
  const auto check = [&](auto portable, auto avx2, int ch) {
    for (int n = 0; n <= 70; ++n)
      for (int off = 0; off < 5; ++off) {
        std::vector<std::uint8_t> a(static_cast<std::size_t>(n) + 8, 7), b(a);
        portable(src.data() + off * ch, n, a.data());
        avx2(src.data() + off * ch, n, b.data());
        ASSERT_EQ(a, b) << "channels " << ch << " n " << n << " offset " << off;
      }
  };
  check(reid::detail::grey_span_portable<3, 0, 1, 2>, reid::detail::grey_span_avx2<3, 0, 1, 2>, 3);
  check(reid::detail::grey_span_portable<3, 2, 1, 0>, reid::detail::grey_span_avx2<3, 2, 1, 0>, 3);
  check(reid::detail::grey_span_portable<4, 0, 1, 2>, reid::detail::grey_span_avx2<4, 0, 1, 2>, 4);
  check(reid::detail::grey_span_portable<4, 2, 1, 0>, reid::detail::grey_span_avx2<4, 2, 1, 0>, 4);
  std::vector<std::uint8_t> one(1);
  reid::detail::grey_span_avx2<3, 2, 1, 0>(src.data(), 1, one.data());
  EXPECT_EQ(one[0], reid::gray_from_rgb(src[2], src[1], src[0]));
#else
  GTEST_SKIP() << "no run-time dispatch on this compiler/target";
#endif
}

TEST(HaarResponse, OfARampIsItsSlopeAlongAndZeroAcrossAtEverySize) {
  // grey = 3x + 2y + 10: dx = 3 and dy = 2 grey levels per pixel, exactly, at every side
  cv::Mat img(40, 40, CV_8UC1);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) img.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(10 + 3 * x + 2 * y);
  const ImageView v = *reid::opencv::view_of(img);
  reid::detail::IntegralScratch s;
  const reid::detail::IntegralImage ii = reid::detail::integral_window(v, {0, 0, 39, 39}, s);
  for (const int size : {2, 4, 8, 12}) {
    const auto r = reid::detail::haar(ii, 20, 20, size);
    EXPECT_FLOAT_EQ(r.dx, 3.f) << size;
    EXPECT_FLOAT_EQ(r.dy, 2.f) << size;
  }
}

TEST(HaarResponse, OfAStepAtTheCornerIsTheStepOverHalfTheSideAndSignedByDirection) {
  cv::Mat img(32, 32, CV_8UC1, cv::Scalar(20));
  img(cv::Rect(16, 0, 16, 32)).setTo(120);  // vertical edge between columns 15 and 16
  const ImageView v = *reid::opencv::view_of(img);
  reid::detail::IntegralScratch s;
  const auto ii = reid::detail::integral_window(v, {0, 0, 31, 31}, s);
  for (const int size : {2, 4, 8}) {
    const auto r = reid::detail::haar(ii, 16, 16, size);
    EXPECT_FLOAT_EQ(r.dx, 100.f / static_cast<float>(size / 2)) << size;
    EXPECT_FLOAT_EQ(r.dy, 0.f);
  }
  const auto off = reid::detail::haar(ii, 8, 16, 4);  // away from the edge: flat
  EXPECT_FLOAT_EQ(off.dx, 0.f);
  cv::Mat t = img.t();  // horizontal edge: light below
  const ImageView vt = *reid::opencv::view_of(t);
  const auto iit = reid::detail::integral_window(vt, {0, 0, 31, 31}, s);
  EXPECT_FLOAT_EQ(reid::detail::haar(iit, 16, 16, 4).dy, 50.f);
  EXPECT_FLOAT_EQ(reid::detail::haar(iit, 16, 16, 4).dx, 0.f);
  EXPECT_EQ(reid::detail::nearest_corner(15.6f), 16);  // corner 16 sits at 15.5
  EXPECT_EQ(reid::detail::nearest_corner(15.4f), 16);
  EXPECT_EQ(reid::detail::nearest_corner(14.9f), 15);
}

// ---------------------------------------------------------------------------------------------
// SURF

TEST(SurfOrientation, OfARampIsTheRampsDirectionCounterClockwise) {
  for (const float deg : {0.f, 30.f, 100.f, 200.f, 290.f}) {
    const float a = deg * 3.14159265f / 180.f;
    cv::Mat img(120, 120, CV_8UC1);
    // brighter along (cos a, sin a) on screen, i.e. (cos a, -sin a) in image coordinates
    for (int y = 0; y < 120; ++y)
      for (int x = 0; x < 120; ++x)
        img.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(
            128.0 + 1.5 * ((x - 60) * std::cos(static_cast<double>(a)) - (y - 60) * std::sin(static_cast<double>(a))));
    const ImageView v = *reid::opencv::view_of(img);
    const auto o = Surf{}.orientation(v, kp_at(60.f, 60.f, 30.f));
    ASSERT_TRUE(o.has_value());
    float err = std::fabs(*o - deg);
    err = std::min(err, 360.f - err);
    EXPECT_LT(err, 1.f) << deg << " -> " << *o;
  }
}

TEST(SurfOrientation, TurnsWithARotatedTexture) {
  const cv::Mat img = texture(200, 200, 3);
  const ImageView v = *reid::opencv::view_of(img);
  const Surf surf;
  int close = 0, total = 0;
  for (const float deg : {15.f, 45.f, 90.f, 160.f}) {
    cv::Mat rot;
    cv::warpAffine(img, rot, cv::getRotationMatrix2D(cv::Point2f(100.f, 100.f), deg, 1.0), img.size(),
                   cv::INTER_LINEAR);
    const ImageView vr = *reid::opencv::view_of(rot);
    for (const float r : {15.f, 25.f, 35.f}) {
      const auto a = surf.orientation(v, kp_at(100.f, 100.f, r));
      const auto b = surf.orientation(vr, kp_at(100.f, 100.f, r));
      ASSERT_TRUE(a && b);
      float d = std::fmod(*b - *a - deg + 720.f, 360.f);
      d = std::min(d, 360.f - d);
      ++total;
      close += d < 10.f;
    }
  }
  EXPECT_GE(close, total - 1) << close << " of " << total << " within 10 degrees";
}

TEST(SurfRows, AreUnitLengthAndTheExtendedRowFoldsBackToTheSixtyFourRow) {
  const cv::Mat img = texture(160, 160, 4);
  const ImageView v = *reid::opencv::view_of(img);
  for (const bool upright : {false, true}) {
    Surf s64, s128;
    s64.setting.upright = s128.setting.upright = upright;
    s128.setting.extended = true;
    const Keypoint k = kp_at(80.f, 80.f, 30.f, 20.f);
    bool ok64 = false, ok128 = false;
    const auto a = surf_row(s64, v, k, &ok64);
    const auto b = surf_row(s128, v, k, &ok128);
    ASSERT_TRUE(ok64 && ok128);
    ASSERT_EQ(a.size(), 64u);
    ASSERT_EQ(b.size(), 128u);
    double na = 0, nb = 0;
    for (float x : a) na += x * x;
    for (float x : b) nb += x * x;
    EXPECT_NEAR(na, 1.0, 1e-5);
    EXPECT_NEAR(nb, 1.0, 1e-5);
    // (sum dx, sum dy, sum |dx|, sum |dy|) of cell c from the split sums, up to one scale
    std::vector<double> folded(64);
    for (int c = 0; c < 16; ++c) {
      const float* e = b.data() + 8 * c;
      folded[static_cast<std::size_t>(4 * c + 0)] = e[0] + e[2];
      folded[static_cast<std::size_t>(4 * c + 1)] = e[4] + e[6];
      folded[static_cast<std::size_t>(4 * c + 2)] = e[1] + e[3];
      folded[static_cast<std::size_t>(4 * c + 3)] = e[5] + e[7];
    }
    double nf = 0;
    for (double x : folded) nf += x * x;
    for (std::size_t i = 0; i < 64; ++i) EXPECT_NEAR(folded[i] / std::sqrt(nf), a[i], 1e-5) << i;
    // the sums of |.| are non-negative
    for (int c = 0; c < 16; ++c) {
      EXPECT_GE(a[static_cast<std::size_t>(4 * c + 2)], 0.f);
      EXPECT_GE(a[static_cast<std::size_t>(4 * c + 3)], 0.f);
    }
  }
}

TEST(SurfRows, UprightFollowsTheKeypointAngleAndOrientedIgnoresIt) {
  const cv::Mat img = texture(200, 200, 5);
  const ImageView v = *reid::opencv::view_of(img);
  cv::Mat rot;  // the image turned 40 degrees counter-clockwise about (100, 100)
  cv::warpAffine(img, rot, cv::getRotationMatrix2D(cv::Point2f(100.f, 100.f), 40.0, 1.0), img.size(), cv::INTER_LINEAR);
  const ImageView vr = *reid::opencv::view_of(rot);
  Surf up;
  up.setting.upright = true;
  const auto a = surf_row(up, v, kp_at(100.f, 100.f, 30.f, 0.f));
  const auto b = surf_row(up, vr, kp_at(100.f, 100.f, 30.f, 40.f));
  const auto c = surf_row(up, vr, kp_at(100.f, 100.f, 30.f, 0.f));
  double ab = 0, ac = 0;
  for (std::size_t i = 0; i < 64; ++i) {
    ab += a[i] * b[i];
    ac += a[i] * c[i];
  }
  EXPECT_GT(ab, 0.9) << "the window turned with the keypoint's angle";
  EXPECT_LT(ac, ab - 0.1) << "without the angle the rotated patch looks different";
  const Surf oriented;
  const auto o0 = surf_row(oriented, v, kp_at(100.f, 100.f, 30.f, 0.f));
  const auto o1 = surf_row(oriented, v, kp_at(100.f, 100.f, 30.f, 123.f));
  EXPECT_EQ(o0, o1);
}

// ---------------------------------------------------------------------------------------------
// BRIEF

/// FNV-1a over the pattern's coordinates.
std::uint64_t pattern_hash(const std::vector<reid::detail::brief::Pair>& p) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& t : p)
    for (const std::int16_t c : {t.x1, t.y1, t.x2, t.y2}) {
      const auto u = static_cast<std::uint16_t>(c);
      for (const std::uint8_t byte : {static_cast<std::uint8_t>(u & 0xff), static_cast<std::uint8_t>(u >> 8)}) {
        h ^= byte;
        h *= 1099511628211ull;
      }
    }
  return h;
}

TEST(BriefPattern, IsFiveHundredTwelveGaussianPairsInsideThePatchPinnedByAHash) {
  const auto& p = reid::detail::brief::pattern();
  ASSERT_EQ(p.size(), 512u);
  double sum = 0, sq = 0;
  int n = 0, same = 0;
  for (const auto& t : p) {
    for (const std::int16_t c : {t.x1, t.y1, t.x2, t.y2}) {
      ASSERT_LE(std::abs(c), 24 * 16);
      sum += c / 16.0;
      sq += (c / 16.0) * (c / 16.0);
      ++n;
    }
    same += t.x1 == t.x2 && t.y1 == t.y2;
  }
  const double mean = sum / n, sd = std::sqrt(sq / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.6);
  // G II: sigma = 48 / 5 = 9.6, truncated at 2.5 sigma (which removes about 5% of the variance)
  EXPECT_GT(sd, 8.6);
  EXPECT_LT(sd, 9.8);
  EXPECT_EQ(same, 0);
  EXPECT_EQ(pattern_hash(p), 14625768262493555802ull) << "the pattern changed: every stored BRIEF row changes with it";
}

TEST(BriefPattern, IsTheSameEveryTimeAndShorterPatternsArePrefixes) {
  const auto a = reid::detail::brief::generate_pattern(512);
  const auto b = reid::detail::brief::generate_pattern(128);
  EXPECT_EQ(pattern_hash(a), pattern_hash(reid::detail::brief::pattern()));
  const std::vector<reid::detail::brief::Pair> head(a.begin(), a.begin() + 128);
  EXPECT_EQ(pattern_hash(head), pattern_hash(b));
  EXPECT_NE(pattern_hash(reid::detail::brief::generate_pattern(512, 7)), pattern_hash(a)) << "the seed matters";
}

TEST(BriefBits, OnARampAreTheTestsOfThePatternPackedLeastSignificantBitFirst) {
  // grey = x: a box mean is the grey of its centre, so test i is "x1 < x2" after rounding
  cv::Mat img(100, 200, CV_8UC1);
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 200; ++x) img.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(x);
  const ImageView v = *reid::opencv::view_of(img);
  const Brief<512> brief;
  const float r = 36.f;  // k = 1.5
  const Keypoint k = kp_at(100.f, 50.f, r);
  bool ok = false;
  const auto row = brief_row(brief, v, k, &ok);
  ASSERT_TRUE(ok);
  const float step = brief.patch_scale(r) / 16.f;
  ASSERT_FLOAT_EQ(brief.patch_scale(r), 1.5f);
  const auto& p = reid::detail::brief::pattern();
  int ones = 0;
  for (int i = 0; i < 512; ++i) {
    const int x1 = reid::detail::round_to_int(static_cast<float>(p[static_cast<std::size_t>(i)].x1) * step);
    const int x2 = reid::detail::round_to_int(static_cast<float>(p[static_cast<std::size_t>(i)].x2) * step);
    const int bit = (row[static_cast<std::size_t>(i / 8)] >> (i % 8)) & 1;
    ASSERT_EQ(bit, x1 < x2 ? 1 : 0) << "test " << i;
    ones += bit;
  }
  EXPECT_GT(ones, 200);
  EXPECT_LT(ones, 312);
  // the shorter variants are the first bytes of the longer one
  const auto r128 = brief_row(Brief<128>{}, v, k);
  const auto r256 = brief_row(Brief<256>{}, v, k);
  EXPECT_TRUE(std::equal(r128.begin(), r128.end(), row.begin()));
  EXPECT_TRUE(std::equal(r256.begin(), r256.end(), row.begin()));
}

TEST(BriefBits, GaussianAndBoxSmoothingMostlyAgreeOnATexture) {
  const cv::Mat img = texture(160, 160, 6);
  const ImageView v = *reid::opencv::view_of(img);
  Brief<256> box, gauss;
  gauss.setting.smoothing = reid::BriefSmoothing::kGaussian;
  bool ok1 = false, ok2 = false;
  const auto a = brief_row(box, v, kp_at(80.f, 80.f, 30.f), &ok1);
  const auto b = brief_row(gauss, v, kp_at(80.f, 80.f, 30.f), &ok2);
  ASSERT_TRUE(ok1 && ok2);
  int diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff += __builtin_popcount(static_cast<unsigned>(a[i] ^ b[i]));
  EXPECT_LT(diff, 256 / 5) << "the two smoothings are two estimates of the same intensities";
  EXPECT_GT(diff, 0);
}

TEST(BriefRows, IgnoreTheKeypointAngle) {
  const cv::Mat img = texture(120, 120, 7);
  const ImageView v = *reid::opencv::view_of(img);
  EXPECT_EQ(brief_row(Brief<256>{}, v, kp_at(60.f, 60.f, 20.f, 0.f)),
            brief_row(Brief<256>{}, v, kp_at(60.f, 60.f, 20.f, 77.f)));
}

// ---------------------------------------------------------------------------------------------
// Bad input, for both

/// Runs `check(ok, row)` for every descriptor setting under test on (image, keypoint).
template <class F>
void for_each_descriptor(const ImageView& v, const Keypoint& k, WindowBorder border, F&& check) {
  for (const bool upright : {false, true})
    for (const bool extended : {false, true}) {
      Surf s;
      s.setting.upright = upright;
      s.setting.extended = extended;
      s.setting.border = border;
      std::vector<float> row(static_cast<std::size_t>(s.runtime_dims()), 7.f);
      const bool ok = s(v, k, row.data());
      bool zero = true;
      for (float x : row) zero = zero && x == 0.f;
      check(ok, zero, "surf");
    }
  for (const auto sm : {reid::BriefSmoothing::kBox, reid::BriefSmoothing::kGaussian}) {
    Brief<512> b;
    b.setting.smoothing = sm;
    b.setting.border = border;
    std::vector<std::uint8_t> row(64, 0xAB);
    const bool ok = b(v, k, row.data());
    bool zero = true;
    for (auto x : row) zero = zero && x == 0;
    check(ok, zero, "brief");
  }
}

TEST(SurfBriefOk, IsZeroWithAZeroRowForNonFiniteOrBadRadiiAnglesAndPositions) {
  const cv::Mat img = texture(200, 200, 8);
  const ImageView v = *reid::opencv::view_of(img);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  std::vector<Keypoint> bad = {kp_at(nan, 100.f, 20.f),    kp_at(100.f, inf, 20.f),        kp_at(100.f, 100.f, nan),
                               kp_at(100.f, 100.f, 0.f),   kp_at(100.f, 100.f, -5.f),      kp_at(100.f, 100.f, inf),
                               kp_at(100.f, 100.f, 1e30f), kp_at(100.f, 100.f, 20.f, nan), kp_at(-1.f, 100.f, 20.f),
                               kp_at(100.f, 200.5f, 20.f), kp_at(100.f, 100.f, 1e-3f)};
  Keypoint unusable = kp_at(100.f, 100.f, 20.f);
  unusable.issue = reid::KeypointIssue::kMissing;
  bad.push_back(unusable);
  for (const auto border : {WindowBorder::kRefuse, WindowBorder::kReflect101, WindowBorder::kReplicate})
    for (std::size_t i = 0; i < bad.size(); ++i)
      for_each_descriptor(v, bad[i], border, [&](bool ok, bool zero, const char* name) {
        EXPECT_FALSE(ok) << name << " keypoint " << i;
        EXPECT_TRUE(zero) << name << " keypoint " << i;
      });
  // and the good one beside them is described
  for_each_descriptor(v, kp_at(100.f, 100.f, 20.f), WindowBorder::kRefuse,
                      [&](bool ok, bool zero, const char* name) { EXPECT_TRUE(ok && !zero) << name; });
}

TEST(SurfBriefOk, AWindowPastTheBorderIsRefusedByDefaultAndDescribedThroughABorderModel) {
  const cv::Mat img = texture(120, 120, 9);
  const ImageView v = *reid::opencv::view_of(img);
  const Keypoint edge = kp_at(4.f, 60.f, 20.f);
  for_each_descriptor(v, edge, WindowBorder::kRefuse, [&](bool ok, bool zero, const char* name) {
    EXPECT_FALSE(ok) << name;
    EXPECT_TRUE(zero) << name;
  });
  for (const auto border : {WindowBorder::kReflect101, WindowBorder::kReplicate})
    for_each_descriptor(v, edge, border,
                        [&](bool ok, bool zero, const char* name) { EXPECT_TRUE(ok && !zero) << name; });
  EXPECT_FALSE(Surf{}.describable(edge, 120, 120));
  EXPECT_FALSE(Brief<256>{}.describable(edge, 120, 120));
  // inside: the border model changes nothing
  const Keypoint mid = kp_at(60.f, 60.f, 15.f);
  Surf reflect;
  reflect.setting.border = WindowBorder::kReflect101;
  EXPECT_EQ(surf_row(Surf{}, v, mid), surf_row(reflect, v, mid));
  Brief<256> breflect;
  breflect.setting.border = WindowBorder::kReplicate;
  EXPECT_EQ(brief_row(Brief<256>{}, v, mid), brief_row(breflect, v, mid));
}

TEST(SurfBriefOk, IsZeroForEmptyOneByOneAndFlatImages) {
  const ImageView empty;
  const std::uint8_t one[3] = {10, 200, 30};
  const ImageView tiny(one, 1, 1, PixelFormat::kBGR8);
  const cv::Mat flat(100, 100, CV_8UC3, cv::Scalar(90, 140, 10));
  const ImageView vflat = *reid::opencv::view_of(flat);
  for (const auto border : {WindowBorder::kRefuse, WindowBorder::kReflect101, WindowBorder::kReplicate}) {
    for_each_descriptor(empty, kp_at(0.f, 0.f, 10.f), border, [&](bool ok, bool zero, const char* name) {
      EXPECT_FALSE(ok) << name;
      EXPECT_TRUE(zero) << name;
    });
    for_each_descriptor(tiny, kp_at(0.f, 0.f, 10.f), border, [&](bool ok, bool zero, const char* name) {
      EXPECT_FALSE(ok) << name << " (a 1x1 image is flat)";
      EXPECT_TRUE(zero) << name;
    });
    for_each_descriptor(vflat, kp_at(50.f, 50.f, 20.f), border, [&](bool ok, bool zero, const char* name) {
      EXPECT_FALSE(ok) << name << " (featureless)";
      EXPECT_TRUE(zero) << name;
    });
  }
  std::vector<std::uint8_t> rows(32, 1), ok(1, 1);
  Brief<256>{}.compute(empty, {kp_at(0.f, 0.f, 10.f)}, rows.data(), ok.data());
  EXPECT_EQ(ok[0], 0);
  Brief<256>{}.compute(vflat, {}, nullptr, nullptr);  // no keypoints: nothing to write
}

TEST(SurfBriefRows, AreTheSameForGreyAndEveryColourFormatOfTheSameGrey) {
  const cv::Mat bgr = texture(120, 120, 10, true);
  cv::Mat grey, rgb, bgra;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  const ImageView vb = *reid::opencv::view_of(bgr), vg = *reid::opencv::view_of(grey);
  const ImageView vr(rgb.data, rgb.cols, rgb.rows, PixelFormat::kRGB8, static_cast<std::ptrdiff_t>(rgb.step));
  const ImageView va = *reid::opencv::view_of(bgra);
  const Keypoint k = kp_at(60.f, 60.f, 20.f);
  const auto s = surf_row(Surf{}, vb, k);
  EXPECT_EQ(s, surf_row(Surf{}, vg, k));
  EXPECT_EQ(s, surf_row(Surf{}, vr, k));
  EXPECT_EQ(s, surf_row(Surf{}, va, k));
  const auto b = brief_row(Brief<256>{}, vb, k);
  EXPECT_EQ(b, brief_row(Brief<256>{}, vg, k));
  EXPECT_EQ(b, brief_row(Brief<256>{}, vr, k));
  EXPECT_EQ(b, brief_row(Brief<256>{}, va, k));
}

TEST(SurfBriefRows, SingleCallsEqualTheBatchAndBadKeypointsDoNotDisturbTheOthers) {
  const cv::Mat img = texture(200, 200, 11);
  const ImageView v = *reid::opencv::view_of(img);
  const std::vector<Keypoint> kps = {kp_at(60.f, 60.f, 20.f), kp_at(std::nanf(""), 3.f, 20.f),
                                     kp_at(140.f, 120.f, 30.f), kp_at(2.f, 2.f, 30.f)};
  Surf s;
  s.setting.extended = true;
  std::vector<float> rows(kps.size() * 128, 5.f);
  std::vector<std::uint8_t> ok(kps.size(), 9);
  s.compute(v, kps, rows.data(), ok.data());
  EXPECT_EQ(ok, (std::vector<std::uint8_t>{1, 0, 1, 0}));
  for (std::size_t i = 0; i < kps.size(); ++i)
    EXPECT_EQ(
        std::vector<float>(rows.begin() + static_cast<long>(128 * i), rows.begin() + static_cast<long>(128 * (i + 1))),
        surf_row(s, v, kps[i]));
  const Brief<512> b;
  std::vector<std::uint8_t> brows(kps.size() * 64, 5), bok(kps.size(), 9);
  b.compute(v, kps, brows.data(), bok.data());
  EXPECT_EQ(bok, (std::vector<std::uint8_t>{1, 0, 1, 0}));
  for (std::size_t i = 0; i < kps.size(); ++i)
    EXPECT_EQ(std::vector<std::uint8_t>(brows.begin() + static_cast<long>(64 * i),
                                        brows.begin() + static_cast<long>(64 * (i + 1))),
              brief_row(b, v, kps[i]));
}

TEST(SurfBriefRows, OverlappingKeypointsSharingAnIntegralImageGetTheRowsOfSingleCalls) {
  const cv::Mat img = texture(240, 200, 14);
  const ImageView v = *reid::opencv::view_of(img);
  std::vector<Keypoint> kps;  // a cluster, a pair, and two near the border
  for (int i = 0; i < 6; ++i)
    kps.push_back(kp_at(90.f + 7.f * static_cast<float>(i), 100.f + 3.f * static_cast<float>(i % 3),
                        14.f + 3.f * static_cast<float>(i)));
  kps.push_back(kp_at(190.f, 60.f, 12.f));
  kps.push_back(kp_at(196.f, 70.f, 12.f));
  kps.push_back(kp_at(4.f, 10.f, 15.f));
  kps.push_back(kp_at(8.f, 14.f, 15.f));
  for (const auto border : {WindowBorder::kRefuse, WindowBorder::kReflect101})
    for (const bool upright : {false, true}) {
      Surf s;
      s.setting.upright = upright;
      s.setting.border = border;
      std::vector<float> rows(kps.size() * 64);
      std::vector<std::uint8_t> ok(kps.size());
      s.compute(v, kps, rows.data(), ok.data());
      for (std::size_t i = 0; i < kps.size(); ++i) {
        bool single_ok = false;
        const auto row = surf_row(s, v, kps[i], &single_ok);
        EXPECT_EQ(ok[i] != 0, single_ok) << i;
        EXPECT_EQ(std::vector<float>(rows.begin() + static_cast<long>(64 * i),
                                     rows.begin() + static_cast<long>(64 * (i + 1))),
                  row)
            << i;
      }
      Brief<256> b;
      b.setting.border = border;
      std::vector<std::uint8_t> brows(kps.size() * 32), bok(kps.size());
      b.compute(v, kps, brows.data(), bok.data());
      for (std::size_t i = 0; i < kps.size(); ++i) {
        bool single_ok = false;
        const auto row = brief_row(b, v, kps[i], &single_ok);
        EXPECT_EQ(bok[i] != 0, single_ok) << i;
        EXPECT_EQ(std::vector<std::uint8_t>(brows.begin() + static_cast<long>(32 * i),
                                            brows.begin() + static_cast<long>(32 * (i + 1))),
                  row)
            << i;
      }
    }
  // the cluster does share: one merged window covers the first six
  std::vector<reid::detail::PixelRect> regions;
  for (int i = 0; i < 3; ++i) regions.push_back({10 * i, 0, 10 * i + 30, 30});
  regions.push_back({200, 200, 230, 230});
  const std::vector<std::uint8_t> outside(4, 0);
  std::vector<int> group;
  std::vector<reid::detail::PixelRect> boxes;
  reid::detail::share_windows(regions.data(), outside.data(), 4, group, boxes);
  EXPECT_EQ(group, (std::vector<int>{0, 0, 0, 3}));
  EXPECT_EQ(boxes[0].x1, 50);
}

TEST(SurfBriefRows, ConcurrentCallsGiveTheSameRowsAndSteadyStateCallsDoNotAllocate) {
  const cv::Mat img = texture(300, 300, 12);
  const ImageView v = *reid::opencv::view_of(img);
  std::vector<Keypoint> kps;
  for (int i = 0; i < 20; ++i)
    kps.push_back(kp_at(60.f + 9.f * static_cast<float>(i), 150.f, 10.f + 2.f * static_cast<float>(i)));
  const Surf s;
  const Brief<256> b;
  const auto run = [&](std::vector<float>& rows, std::vector<std::uint8_t>& brows, std::vector<std::uint8_t>& ok) {
    s.compute(v, kps, rows.data(), ok.data());
    b.compute(v, kps, brows.data(), ok.data());
  };
  std::vector<float> r1(20 * 64), r2(20 * 64);
  std::vector<std::uint8_t> b1(20 * 32), b2(20 * 32), ok1(20), ok2(20);
  std::thread t([&] { run(r2, b2, ok2); });
  run(r1, b1, ok1);
  t.join();
  EXPECT_EQ(r1, r2);
  EXPECT_EQ(b1, b2);
  run(r1, b1, ok1);  // warm
  EXPECT_EQ(reid::test::allocations_of([&] { run(r1, b1, ok1); }), 0u);
}

// ---------------------------------------------------------------------------------------------
// Fuzz-style: random keypoints and images down to 1x1, every setting and border model (also run
// under ASan/UBSan: no read out of bounds, no undefined conversion).

TEST(SurfBriefFuzz, RandomKeypointsOnRandomImagesGiveZeroRowsOrValidRowsAndNeverReadOutside) {
  SplitMix rng{2026};
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const PixelFormat formats[] = {PixelFormat::kGray8, PixelFormat::kRGB8, PixelFormat::kBGR8, PixelFormat::kRGBA8,
                                 PixelFormat::kBGRA8};
  const auto pick = [&](float lo, float hi) { return lo + (hi - lo) * rng.uniformf(); };
  const auto wild = [&](float typical_lo, float typical_hi) {
    switch (rng.below(24)) {
      case 0:
        return nan;
      case 1:
        return inf;
      case 2:
        return -inf;
      case 3:
        return 1e30f;
      case 4:
        return -1e30f;
      case 5:
        return 0.f;
      case 6:
        return -pick(0.f, 50.f);
      default:
        return pick(typical_lo, typical_hi);
    }
  };
  int described = 0, total = 0;
  for (int round = 0; round < 150; ++round) {
    const int w = rng.below(4) == 0 ? 1 + static_cast<int>(rng.below(4)) : 1 + static_cast<int>(rng.below(150));
    const int h = rng.below(4) == 0 ? 1 + static_cast<int>(rng.below(4)) : 1 + static_cast<int>(rng.below(150));
    const PixelFormat f = formats[rng.below(5)];
    const int ch = reid::channels(f);
    const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(w * ch) + static_cast<std::ptrdiff_t>(rng.below(3));
    // exactly the bytes the view spans, so ASan sees any read past them
    std::vector<std::uint8_t> px(static_cast<std::size_t>(stride * (h - 1) + w * ch));
    for (auto& p : px) p = static_cast<std::uint8_t>(rng.below(256));
    const ImageView v(px.data(), w, h, f, stride);
    std::vector<Keypoint> kps;
    for (int i = 0; i < 12; ++i) {
      Keypoint k = kp_at(wild(-5.f, static_cast<float>(w) + 5.f), wild(-5.f, static_cast<float>(h) + 5.f),
                         wild(1.f, 40.f), rng.below(8) == 0 ? nan : pick(-720.f, 720.f));
      if (rng.below(10) == 0) k.issue = reid::KeypointIssue::kOutsideImage;
      kps.push_back(k);
    }
    const auto border = static_cast<WindowBorder>(rng.below(3));
    Surf s;
    s.setting.upright = rng.below(2) == 0;
    s.setting.extended = rng.below(2) == 0;
    s.setting.border = border;
    const auto d = static_cast<std::size_t>(s.runtime_dims());
    std::vector<float> rows(kps.size() * d);
    std::vector<std::uint8_t> ok(kps.size());
    s.compute(v, kps, rows.data(), ok.data());
    for (std::size_t i = 0; i < kps.size(); ++i) {
      ++total;
      double n2 = 0;
      for (std::size_t e = 0; e < d; ++e) {
        ASSERT_TRUE(std::isfinite(rows[i * d + e]));
        n2 += rows[i * d + e] * rows[i * d + e];
      }
      if (ok[i]) {
        ++described;
        EXPECT_NEAR(n2, 1.0, 1e-4);
      } else {
        EXPECT_EQ(n2, 0.0);
      }
    }
    Brief<128> b;
    b.setting.border = border;
    b.setting.smoothing = rng.below(2) == 0 ? reid::BriefSmoothing::kBox : reid::BriefSmoothing::kGaussian;
    std::vector<std::uint8_t> brows(kps.size() * 16, 0xCD), bok(kps.size(), 7);
    b.compute(v, kps, brows.data(), bok.data());
    for (std::size_t i = 0; i < kps.size(); ++i) {
      ASSERT_LE(bok[i], 1);
      ++total;
      described += bok[i];
      if (bok[i]) continue;
      for (std::size_t e = 0; e < 16; ++e) ASSERT_EQ(brows[i * 16 + e], 0);
    }
  }
  EXPECT_GT(described, total / 20) << "the fuzz also reaches the describing paths";
}

// ---------------------------------------------------------------------------------------------
// In the SPS pipeline, like SIFT

/// The generated people's gallery and probe frames (rendered once for every descriptor).
struct People {
  int identities = 6, frames = 6;
  std::vector<reid::synth::Frame> gallery, probe;  // identity-major
  People() {
    reid::synth::Setting s;
    s.identities = identities;
    s.frames = frames;
    const reid::synth::Generator gen(s);
    gallery.reserve(static_cast<std::size_t>(identities * frames));
    probe.reserve(static_cast<std::size_t>(identities * frames));
    for (int id = 0; id < identities; ++id)
      for (int i = 0; i < frames; ++i) {
        gallery.push_back(gen.frame(id, reid::synth::SequenceKind::kGallery, i));
        probe.push_back(gen.frame(id, reid::synth::SequenceKind::kProbe, i));
      }
  }
};

/// Sequences re-identified by SPS with descriptor D (TJ, voting); frames enrolled in `extracted`.
template <class D>
int reidentified(const D& d, const People& people, int* extracted) {
  reid::SpsPipeline<reid::SkeletonJoints<reid::KinectV1>, D> p;
  p.descriptor = d;
  auto gallery = p.make_gallery();
  *extracted = 0;
  for (std::size_t k = 0; k < people.gallery.size(); ++k) {
    const auto& f = people.gallery[k];
    const auto ex = p.extract(f.rgb.view(), f.skeleton, f.camera);
    if (ex.ok() && gallery.enrol(static_cast<int>(k) / people.frames, ex.signature) == reid::Status::kOk) ++*extracted;
  }
  int correct = 0;
  for (int id = 0; id < people.identities; ++id) {
    auto votes = p.aggregator.start();
    for (int i = 0; i < people.frames; ++i) {
      const auto& f = people.probe[static_cast<std::size_t>(id * people.frames + i)];
      const auto ex = p.extract(f.rgb.view(), f.skeleton, f.camera);
      if (ex.ok()) votes.add(gallery.match(ex.signature));
    }
    const auto best = votes.result().best();
    correct += best && *best == id;
  }
  return correct;
}

TEST(SurfBriefPipeline, PlugIntoSpsLikeSiftAndReidentifyTheGeneratedPeople) {
  const People people;
  int extracted = 0;
  Surf ext;
  ext.setting.extended = true;
  const int surf = reidentified(Surf{}, people, &extracted);
  EXPECT_GT(extracted, 30) << "surf";
  const int surf128 = reidentified(ext, people, &extracted);
  EXPECT_GT(extracted, 30) << "surf128";
  const int brief = reidentified(Brief<256>{}, people, &extracted);
  EXPECT_GT(extracted, 30) << "brief";
  std::printf("SPS on 6 generated people, 6 frames each: surf64 %d, surf128 %d, brief256 %d of 6 sequences\n", surf,
              surf128, brief);
  EXPECT_GE(surf, 3);  // chance: 1
  EXPECT_GE(surf128, 3);
  EXPECT_GE(brief, 3);
}

}  // namespace
