// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// reid::Sift (local patches) against OpenCV's whole-image SIFT (reid::opencv::reference::OpenCvSift),
// and the grey patch the 2D descriptors share.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <string_view>
#include <thread>
#include <type_traits>
#include <vector>

#include "reid/core/concepts.hpp"
#include "reid/descriptors/detail/grey_patch.hpp"
#include "reid/descriptors/sift.hpp"
#include "reid/distances/distance.hpp"
#include "reid/opencv/convert.hpp"
#include "reid/opencv/sift.hpp"
#include "support/splitmix.hpp"
#include "test_support.hpp"

namespace {

using reid::ImageView;
using reid::Keypoint;
using reid::PixelFormat;
using reid::Sift;
using reid::opencv::reference::OpenCvSift;

static_assert(reid::is_descriptor_v<Sift>);
static_assert(reid::is_descriptor_v<OpenCvSift>);
static_assert(reid::check_descriptor_and_distance<Sift, reid::Euclidean>());
static_assert(std::is_same_v<reid::default_distance_t<Sift>, reid::Euclidean>);

constexpr int kDims = Sift::dims;

using SplitMix = reid::test::SplitMix64;

/// A deterministic BGR texture: smooth value noise from 96 px down to 3 px cells (each
/// channel its own), plus 40 flat-coloured rectangles and discs with sharp edges.
cv::Mat procedural_image(int w, int h, std::uint64_t seed) {
  SplitMix rng{seed};
  std::vector<float> acc(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, 0.f);
  float amp = 1.f;
  for (const int cell : {96, 48, 24, 12, 6, 3}) {
    const int gw = w / cell + 2, gh = h / cell + 2;
    std::vector<float> g(static_cast<std::size_t>(gw) * static_cast<std::size_t>(gh) * 3);
    for (float& v : g) v = rng.uniformf() - 0.5f;
    const auto at = [&](int gx, int gy, int c) {
      return g[(static_cast<std::size_t>(gy) * static_cast<std::size_t>(gw) + static_cast<std::size_t>(gx)) * 3 +
               static_cast<std::size_t>(c)];
    };
    for (int y = 0; y < h; ++y) {
      const int y0 = y / cell;
      float ty = static_cast<float>(y - y0 * cell) / static_cast<float>(cell);
      ty = ty * ty * (3.f - 2.f * ty);
      for (int x = 0; x < w; ++x) {
        const int x0 = x / cell;
        float tx = static_cast<float>(x - x0 * cell) / static_cast<float>(cell);
        tx = tx * tx * (3.f - 2.f * tx);
        for (int c = 0; c < 3; ++c) {
          const float v = (at(x0, y0, c) * (1.f - tx) + at(x0 + 1, y0, c) * tx) * (1.f - ty) +
                          (at(x0, y0 + 1, c) * (1.f - tx) + at(x0 + 1, y0 + 1, c) * tx) * ty;
          acc[(static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) * 3 +
              static_cast<std::size_t>(c)] += amp * v;
        }
      }
    }
    amp *= 0.75f;
  }
  cv::Mat img(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        const float v =
            128.f +
            150.f * acc[(static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) * 3 +
                        static_cast<std::size_t>(c)];
        img.at<cv::Vec3b>(y, x)[c] = static_cast<std::uint8_t>(std::clamp(v, 0.f, 255.f));
      }
  for (int s = 0; s < 40; ++s) {
    const int cx = static_cast<int>(rng.uniformf() * static_cast<float>(w));
    const int cy = static_cast<int>(rng.uniformf() * static_cast<float>(h));
    const int rx = 8 + static_cast<int>(rng.uniformf() * static_cast<float>(w) / 8.f);
    const int ry = 8 + static_cast<int>(rng.uniformf() * static_cast<float>(h) / 8.f);
    const bool disc = (rng.next() & 1u) != 0;
    const float col[3] = {rng.uniformf() * 255.f, rng.uniformf() * 255.f, rng.uniformf() * 255.f};
    for (int y = std::max(0, cy - ry); y < std::min(h, cy + ry); ++y)
      for (int x = std::max(0, cx - rx); x < std::min(w, cx + rx); ++x) {
        if (disc) {
          const float dx = static_cast<float>(x - cx) / static_cast<float>(rx);
          const float dy = static_cast<float>(y - cy) / static_cast<float>(ry);
          if (dx * dx + dy * dy > 1.f) continue;
        }
        cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
        for (int c = 0; c < 3; ++c) p[c] = static_cast<std::uint8_t>(0.4f * static_cast<float>(p[c]) + 0.6f * col[c]);
      }
  }
  return img;
}

/// Full-resolution half-width of the descriptor's sample window for radius r: the grid of
/// half-width r (size = r / 3, cells of 3 * size / 2) plus its interpolation cell, rotated,
/// rounded up to the octave grid. Keypoints farther than this from the border are inside.
float window_half_width(float r) { return 2.5f * 0.5f * r * std::sqrt(2.f) + 8.f; }

/// ~20 keypoints at radii from 5 to 80 px spread evenly, each away from the border by its
/// window, at pseudo-random positions and angles.
std::vector<Keypoint> keypoints_inside(int w, int h, std::uint64_t seed, int n = 20) {
  SplitMix rng{seed};
  std::vector<Keypoint> kps;
  for (int i = 0; i < n; ++i) {
    Keypoint k;
    k.joint = i;
    k.radius = 5.f + 75.f * static_cast<float>(i) / static_cast<float>(n - 1);
    const float m = window_half_width(k.radius);
    k.x = m + (static_cast<float>(w) - 1.f - 2.f * m) * rng.uniformf();
    k.y = m + (static_cast<float>(h) - 1.f - 2.f * m) * rng.uniformf();
    k.angle = 360.f * rng.uniformf() - 90.f;  // some negative angles too
    kps.push_back(k);
  }
  return kps;
}

struct Rows {
  std::vector<float> data;
  std::vector<std::uint8_t> ok;
  [[nodiscard]] const float* row(std::size_t i) const { return data.data() + i * kDims; }
};

template <class Policy>
Rows describe(const Policy& p, const ImageView& v, const std::vector<Keypoint>& kps) {
  Rows r;
  r.data.assign(kps.size() * kDims, -1.f);
  r.ok.assign(kps.size(), 7);
  p.compute(v, kps, r.data.data(), r.ok.data());
  return r;
}

double cosine(const float* a, const float* b) {
  double ab = 0, aa = 0, bb = 0;
  for (int k = 0; k < kDims; ++k) {
    ab += static_cast<double>(a[k]) * b[k];
    aa += static_cast<double>(a[k]) * a[k];
    bb += static_cast<double>(b[k]) * b[k];
  }
  return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0.0;
}

double norm(const float* a) {
  double s = 0;
  for (int k = 0; k < kDims; ++k) s += static_cast<double>(a[k]) * a[k];
  return std::sqrt(s);
}

/// Every keypoint described by both, each row close to OpenCV's, the mean closer still;
/// prints the statistics (the report quotes them).
void expect_rows_match_opencv(const cv::Mat& bgr, const std::vector<Keypoint>& kps, const std::string& what) {
  const ImageView v = *reid::opencv::view_of(bgr);
  const Rows ours = describe(Sift{}, v, kps);
  const Rows ref = describe(OpenCvSift{}, v, kps);
  double lo = 1.0, sum = 0.0;
  for (std::size_t i = 0; i < kps.size(); ++i) {
    ASSERT_EQ(ours.ok[i], 1) << what << " keypoint " << i << " r=" << kps[i].radius;
    ASSERT_EQ(ref.ok[i], 1) << what << " keypoint " << i;
    const double c = cosine(ours.row(i), ref.row(i));
    EXPECT_GE(c, 0.95) << what << " keypoint " << i << " r=" << kps[i].radius << " angle=" << kps[i].angle;
    EXPECT_NEAR(norm(ours.row(i)), norm(ref.row(i)), 6.0) << what << " keypoint " << i;
    lo = std::min(lo, c);
    sum += c;
  }
  const double mean = sum / static_cast<double>(kps.size());
  EXPECT_GE(mean, 0.99) << what;
  std::printf("[ sift     ] %s: %zu rows, cosine to OpenCV min %.5f mean %.5f\n", what.c_str(), kps.size(), lo, mean);
  ::testing::Test::RecordProperty("min_cosine_" + what, std::to_string(lo));
  ::testing::Test::RecordProperty("mean_cosine_" + what, std::to_string(mean));
}

/// The same picture in another pixel format (and with a padded stride).
struct Converted {
  std::vector<std::uint8_t> pixels;
  ImageView view;
};
Converted convert(const cv::Mat& bgr, PixelFormat f, int pad = 0) {
  const int ch = reid::channels(f);
  const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(bgr.cols) * ch + pad;
  Converted c;
  c.pixels.assign(static_cast<std::size_t>(stride) * static_cast<std::size_t>(bgr.rows), 0xAB);
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b& p = bgr.at<cv::Vec3b>(y, x);
      std::uint8_t* q = c.pixels.data() + y * stride + static_cast<std::ptrdiff_t>(x) * ch;
      switch (f) {
        case PixelFormat::kGray8:
          q[0] = reid::ImageView::gray_from_rgb(p[2], p[1], p[0]);
          break;
        case PixelFormat::kRGB8:
          q[0] = p[2];
          q[1] = p[1];
          q[2] = p[0];
          break;
        case PixelFormat::kBGR8:
          q[0] = p[0];
          q[1] = p[1];
          q[2] = p[2];
          break;
        case PixelFormat::kRGBA8:
          q[0] = p[2];
          q[1] = p[1];
          q[2] = p[0];
          q[3] = 200;
          break;
        case PixelFormat::kBGRA8:
          q[0] = p[0];
          q[1] = p[1];
          q[2] = p[2];
          q[3] = 17;
          break;
      }
    }
  c.view = ImageView(c.pixels.data(), bgr.cols, bgr.rows, f, stride);
  return c;
}

// ---- agreement with OpenCV ----------------------------------------------------------------

TEST(GaussianBlur, Avx2CopyGivesThePortableCopysValuesBitForBit) {
  // blur_separable may run its AVX2 copy; SIFT's rows must not depend on the CPU.
#if REID_DISPATCH
  if (!reid::detail::cpu_has_avx2()) GTEST_SKIP() << "CPU without AVX2";
  reid::test::SplitMix64 rng{21};
  std::vector<float> kernel;
  std::vector<double> work;
  for (int t = 0; t < 30; ++t) {
    const double sigma = 0.6 + 0.2 * static_cast<double>(t);
    const int m = reid::detail::gaussian_kernel(sigma, kernel, work);
    const int w_in = 2 * m + 1 + static_cast<int>(rng.next() % 40),
              h_in = 2 * m + 1 + static_cast<int>(rng.next() % 40);
    std::vector<float> in(static_cast<std::size_t>(w_in * h_in));
    for (float& v : in) v = static_cast<float>(rng.next() % 256);
    const auto out_n = static_cast<std::size_t>((w_in - 2 * m) * (h_in - 2 * m));
    std::vector<float> tmp(static_cast<std::size_t>(h_in * (w_in - 2 * m))), a(out_n), b(out_n);
    reid::detail::blur_separable_body(in.data(), w_in, h_in, kernel.data(), m, tmp.data(), a.data());
    reid::detail::blur_separable_avx2(in.data(), w_in, h_in, kernel.data(), m, tmp.data(), b.data());
    for (std::size_t i = 0; i < out_n; ++i) ASSERT_EQ(a[i], b[i]) << "sigma " << sigma << " at " << i;
  }
#else
  GTEST_SKIP() << "no run-time dispatch on this compiler/target";
#endif
}

TEST(SiftHistogram, Avx2TrilinearWeightsGiveThePortableBinsAndWeightsBitForBit) {
  // The histogram's bins and weights may come from the AVX2 copy; SIFT's rows must not depend on
  // the CPU. Bins span the grid with its interpolation margin, orientations the whole circle
  // (360 included) against orientations of the keypoint on both sides of 0.
#if REID_DISPATCH
  if (!reid::detail::cpu_has_avx2()) GTEST_SKIP() << "CPU without AVX2";
  using reid::detail::sift::kChunk;
  reid::test::SplitMix64 rng{29};
  const auto uniform = [&](float lo, float hi) {
    return lo + (hi - lo) * static_cast<float>(rng.next() % 1000001) / 1000000.f;
  };
  for (int t = 0; t < 40; ++t) {
    const std::size_t count = 1 + rng.next() % kChunk;
    std::vector<float> sr(count), sc(count), so(count), sm(count);
    for (std::size_t k = 0; k < count; ++k) {
      sr[k] = uniform(-0.999f, 3.999f);
      sc[k] = uniform(-0.999f, 3.999f);
      so[k] = k % 7 == 0 ? 360.f : uniform(0.f, 360.f);
      sm[k] = uniform(0.f, 50.f);
    }
    const float ori = t % 3 == 0 ? 0.f : uniform(0.f, 359.9f);
    std::vector<std::int32_t> base_a(kChunk, -1), base_b(kChunk, -1);
    std::vector<float> w_a(8 * kChunk, -1.f), w_b(8 * kChunk, -1.f);
    reid::detail::sift::trilinear_weights_portable(sr.data(), sc.data(), so.data(), sm.data(), count, ori, 1.f / 45.f,
                                                   base_a.data(), w_a.data());
    reid::detail::sift::trilinear_weights_avx2(sr.data(), sc.data(), so.data(), sm.data(), count, ori, 1.f / 45.f,
                                               base_b.data(), w_b.data());
    ASSERT_EQ(base_a, base_b) << "t=" << t;
    for (std::size_t i = 0; i < w_a.size(); ++i) ASSERT_EQ(w_a[i], w_b[i]) << "t=" << t << " weight " << i;
    for (std::size_t k = 0; k < count; ++k) ASSERT_TRUE(base_a[k] >= 0 && base_a[k] < 6 * 6 * 10) << k;
  }
#else
  GTEST_SKIP() << "no run-time dispatch on this compiler/target";
#endif
}

TEST(SiftHistogram, Avx2Atan2GivesThePortableAnglesBitForBit) {
  // The samples' orientations may come from the AVX2 copy of the polynomial atan2; rows must not
  // depend on the CPU. Every octant, the axes and signed zeros.
#if REID_DISPATCH
  if (!reid::detail::cpu_has_avx2()) GTEST_SKIP() << "CPU without AVX2";
  reid::test::SplitMix64 rng{31};
  std::vector<float> y(1000), x(1000), a(1000), b(1000);
  for (std::size_t k = 0; k < y.size(); ++k) {
    y[k] = static_cast<float>(static_cast<int>(rng.next() % 1021) - 510) * 0.5f;
    x[k] = static_cast<float>(static_cast<int>(rng.next() % 1021) - 510) * 0.5f;
  }
  y[0] = x[0] = 0.f;
  y[1] = -0.f;
  x[1] = -0.f;
  y[2] = 0.f;
  x[2] = -3.f;
  for (const std::size_t n : {std::size_t{1}, std::size_t{7}, std::size_t{13}, y.size()}) {
    reid::detail::sift::atan2_deg_portable(y.data(), x.data(), a.data(), n);
    reid::detail::sift::atan2_deg_avx2(y.data(), x.data(), b.data(), n);
    for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(a[k], b[k]) << "n " << n << " at " << k;
  }
#else
  GTEST_SKIP() << "no run-time dispatch on this compiler/target";
#endif
}

TEST(SiftMatchesOpenCv, OnAProceduralTextureAt640x480) {
  expect_rows_match_opencv(procedural_image(640, 480, 11), keypoints_inside(640, 480, 1), "procedural_640x480");
}

TEST(SiftMatchesOpenCv, OnAProceduralTextureAt1280x960) {
  expect_rows_match_opencv(procedural_image(1280, 960, 12), keypoints_inside(1280, 960, 2), "procedural_1280x960");
}

TEST(SiftMatchesOpenCv, OnTheRealUvaPersonFrame) {
  const auto path = reid::test::data_dir() / "uva-cv2-person-turn" / "0000000000.jpg";
  REID_REQUIRE_DATA(path);
  const cv::Mat img = cv::imread(path.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << path;
  expect_rows_match_opencv(img, keypoints_inside(img.cols, img.rows, 3), "uva_640x480");
  cv::Mat big;
  cv::resize(img, big, cv::Size(1280, 960), 0, 0, cv::INTER_LINEAR);
  expect_rows_match_opencv(big, keypoints_inside(big.cols, big.rows, 4), "uva_1280x960");
}

TEST(SiftMatchesOpenCv, WithoutSharingPatchesBetweenOverlappingKeypoints) {
  const cv::Mat img = procedural_image(640, 480, 13);
  const ImageView v = *reid::opencv::view_of(img);
  // a tight cluster of equal keypoints: shared patches by default
  std::vector<Keypoint> kps;
  for (int i = 0; i < 9; ++i) {
    Keypoint k;
    k.x = 300.f + 9.f * static_cast<float>(i % 3);
    k.y = 220.f + 7.f * static_cast<float>(i / 3);  // NOLINT(bugprone-integer-division): rows of 3
    k.radius = 21.f;
    k.angle = 40.f * static_cast<float>(i);
    kps.push_back(k);
  }
  Sift separate;
  separate.setting.share_patches = false;
  const Rows shared = describe(Sift{}, v, kps), alone = describe(separate, v, kps),
             ref = describe(OpenCvSift{}, v, kps);
  for (std::size_t i = 0; i < kps.size(); ++i) {
    ASSERT_TRUE(shared.ok[i] && alone.ok[i] && ref.ok[i]);
    EXPECT_GE(cosine(shared.row(i), alone.row(i)), 0.999) << i;
    EXPECT_GE(cosine(alone.row(i), ref.row(i)), 0.95) << i;
  }
}

TEST(SiftMatchesOpenCv, WithOpenCvsSizeEqualsDiameterConvention) {
  const cv::Mat img = procedural_image(640, 480, 14);
  Sift sift;
  sift.setting.grid_radius_factor = 6.f;  // size = 2 r
  OpenCvSift ref;
  ref.setting.sift = sift.setting;
  std::vector<Keypoint> kps;
  for (int i = 0; i < 6; ++i) {
    Keypoint k;
    k.x = 320.f + 3.f * static_cast<float>(i);
    k.y = 240.f - 2.f * static_cast<float>(i);
    k.radius = 3.f + 1.5f * static_cast<float>(i);
    k.angle = 60.f * static_cast<float>(i);
    kps.push_back(k);
  }
  const ImageView v = *reid::opencv::view_of(img);
  const Rows a = describe(sift, v, kps), b = describe(ref, v, kps);
  for (std::size_t i = 0; i < kps.size(); ++i) {
    ASSERT_TRUE(a.ok[i] && b.ok[i]) << i;
    EXPECT_NEAR(sift.level(kps[i].radius)->size, 2.f * kps[i].radius, 1e-4f);
    EXPECT_GE(cosine(a.row(i), b.row(i)), 0.95) << i;
  }
}

TEST(SiftMatchesOpenCv, ForPartialWindowsAtTheBorderWhenAskedTo) {
  const cv::Mat img = procedural_image(640, 480, 15);
  const ImageView v = *reid::opencv::view_of(img);
  Sift sift;
  sift.setting.describe_partial = true;
  OpenCvSift ref;
  ref.setting.sift = sift.setting;
  std::vector<Keypoint> kps;
  const float xs[] = {0.f, 3.f, 12.f, 639.f, 620.f, 320.f, 320.f, 1.f};
  const float ys[] = {240.f, 5.f, 470.f, 479.f, 240.f, 0.f, 478.f, 1.f};
  for (int i = 0; i < 8; ++i)
    for (const float r : {6.f, 20.f, 45.f}) {
      Keypoint k;
      k.x = xs[i];
      k.y = ys[i];
      k.radius = r;
      k.angle = 25.f * static_cast<float>(i);
      kps.push_back(k);
    }
  const Rows a = describe(sift, v, kps), b = describe(ref, v, kps);
  double sum = 0;
  for (std::size_t i = 0; i < kps.size(); ++i) {
    ASSERT_EQ(a.ok[i], 1) << i;
    ASSERT_EQ(b.ok[i], 1) << i;
    const double c = cosine(a.row(i), b.row(i));
    EXPECT_GE(c, 0.95) << "x=" << kps[i].x << " y=" << kps[i].y << " r=" << kps[i].radius;
    sum += c;
  }
  std::printf("[ sift     ] partial windows at the border: mean cosine %.5f\n", sum / static_cast<double>(kps.size()));
}

// ---- the rows themselves ------------------------------------------------------------------

TEST(SiftRows, AreRoundedNonNegativeAndScaledTo512LikeOpenCvs) {
  const cv::Mat img = procedural_image(640, 480, 21);
  const auto kps = keypoints_inside(640, 480, 5);
  const Rows r = describe(Sift{}, *reid::opencv::view_of(img), kps);
  for (std::size_t i = 0; i < kps.size(); ++i) {
    ASSERT_EQ(r.ok[i], 1);
    for (int k = 0; k < kDims; ++k) {
      const float x = r.row(i)[k];
      EXPECT_GE(x, 0.f);
      EXPECT_LE(x, 255.f);
      EXPECT_EQ(x, std::round(x));
    }
    // 512 / |clipped| scaling, then rounding of 128 values: within a few units of 512
    EXPECT_NEAR(norm(r.row(i)), 512.0, 8.0) << i;
  }
}

TEST(SiftRows, FollowTheImageWhenItAndTheKeypointTurnCounterClockwise) {
  // Our angle is counter-clockwise in the image: the content turned by 90 degrees
  // counter-clockwise, described at angle 90, gives the upright row.
  const cv::Mat img = procedural_image(480, 480, 22);
  cv::Mat turned;
  cv::rotate(img, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  Keypoint k;
  k.x = 200.f;
  k.y = 260.f;
  k.radius = 12.f;  // octave 0: the pixel grid maps onto itself
  Keypoint kt = k;
  kt.x = k.y;
  kt.y = static_cast<float>(img.cols - 1) - k.x;
  kt.angle = 90.f;
  const Rows a = describe(Sift{}, *reid::opencv::view_of(img), {k});
  const Rows b = describe(Sift{}, *reid::opencv::view_of(turned), {kt});
  ASSERT_TRUE(a.ok[0] && b.ok[0]);
  EXPECT_GE(cosine(a.row(0), b.row(0)), 0.99);
  // and a clockwise angle would not match
  kt.angle = -90.f;
  const Rows c = describe(Sift{}, *reid::opencv::view_of(turned), {kt});
  EXPECT_LT(cosine(a.row(0), c.row(0)), 0.9);
}

TEST(SiftRows, AreTheSameForEveryPixelFormatAndStride) {
  const cv::Mat bgr = procedural_image(320, 240, 23);
  std::vector<Keypoint> kps;
  for (int i = 0; i < 6; ++i) {
    Keypoint k;
    k.x = 100.f + 23.f * static_cast<float>(i);
    k.y = 120.f + 3.f * static_cast<float>(i);
    k.radius = 4.f + 4.f * static_cast<float>(i);
    k.angle = 33.f * static_cast<float>(i);
    kps.push_back(k);
  }
  const Converted base = convert(bgr, PixelFormat::kBGR8);
  const Rows want = describe(Sift{}, base.view, kps);
  // our grey image is OpenCV's, pixel for pixel (ImageView::gray_from_rgb is not: 14 bits)
  cv::Mat cv_gray;
  cv::cvtColor(bgr, cv_gray, cv::COLOR_BGR2GRAY);
  const Converted gray = convert(bgr, PixelFormat::kGray8);
  ASSERT_EQ(cv::countNonZero(cv_gray != reid::opencv::mat_of(gray.view)), 0);
  for (const PixelFormat f :
       {PixelFormat::kGray8, PixelFormat::kRGB8, PixelFormat::kBGR8, PixelFormat::kRGBA8, PixelFormat::kBGRA8}) {
    for (const int pad : {0, 13}) {
      const Converted c = convert(bgr, f, pad);
      const Rows got = describe(Sift{}, c.view, kps);
      EXPECT_EQ(got.ok, want.ok) << static_cast<int>(f) << " pad " << pad;
      EXPECT_EQ(got.data, want.data) << static_cast<int>(f) << " pad " << pad;
      // and OpenCV sees the same grey image through the adapter
      const Rows ref = describe(OpenCvSift{}, c.view, kps);
      for (std::size_t i = 0; i < kps.size(); ++i)
        if (want.ok[i]) {
          EXPECT_GE(cosine(got.row(i), ref.row(i)), 0.95) << static_cast<int>(f) << " kp " << i;
        }
    }
  }
}

// ---- what cannot be described -------------------------------------------------------------

TEST(SiftOk, IsZeroForWindowsAtOrOverTheBorderAndAgreesWithTheReference) {
  const cv::Mat img = procedural_image(640, 480, 31);
  const ImageView v = *reid::opencv::view_of(img);
  std::vector<Keypoint> kps;
  const float pos[][2] = {{0.f, 240.f},   {639.f, 240.f}, {320.f, 0.f},  {320.f, 479.f}, {-5.f, 240.f},
                          {700.f, 240.f}, {320.f, -1.f},  {320.f, 1e9f}, {20.f, 240.f},  {320.f, 240.f}};
  for (const auto& p : pos) {
    Keypoint k;
    k.x = p[0];
    k.y = p[1];
    k.radius = 20.f;
    kps.push_back(k);
  }
  const Rows a = describe(Sift{}, v, kps), b = describe(OpenCvSift{}, v, kps);
  for (std::size_t i = 0; i + 1 < kps.size(); ++i) {
    EXPECT_EQ(a.ok[i], 0) << "x=" << kps[i].x << " y=" << kps[i].y;
    EXPECT_TRUE(std::all_of(a.row(i), a.row(i) + kDims, [](float x) { return x == 0.f; }));
  }
  EXPECT_EQ(a.ok.back(), 1);  // the centre is fine
  EXPECT_EQ(a.ok, b.ok);
  // a window that just fits is described, one pixel further out is not
  const Sift sift;
  Keypoint edge;
  edge.y = 240.f;
  edge.radius = 20.f;
  int first = -1;
  for (int x = 0; x < 200 && first < 0; ++x) {
    edge.x = static_cast<float>(x);
    if (sift.describable(edge, 640, 480)) first = x;
  }
  ASSERT_GT(first, 0);
  edge.x = static_cast<float>(first);
  EXPECT_EQ(describe(sift, v, {edge}).ok[0], 1);
  EXPECT_LT(first, 40);  // the window of r = 20 is about 36 px: no needless rejections
}

TEST(SiftOk, IsZeroForNonFiniteCoordinatesAndBadRadiiWithoutDisturbingTheOthers) {
  const cv::Mat img = procedural_image(640, 480, 32);
  const ImageView v = *reid::opencv::view_of(img);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  Keypoint good;
  good.x = 300.f;
  good.y = 200.f;
  good.radius = 15.f;
  std::vector<Keypoint> kps;
  const auto add = [&](auto&& change) {
    Keypoint k = good;
    change(k);
    kps.push_back(k);
  };
  add([&](Keypoint& k) { k.x = nan; });
  add([&](Keypoint& k) { k.y = inf; });
  add([&](Keypoint& k) { k.angle = nan; });
  add([&](Keypoint& k) { k.angle = -inf; });
  add([&](Keypoint& k) { k.radius = 0.f; });
  add([&](Keypoint& k) { k.radius = -3.f; });
  add([&](Keypoint& k) { k.radius = nan; });
  add([&](Keypoint& k) { k.radius = inf; });
  add([&](Keypoint& k) { k.radius = 1e30f; });
  add([&](Keypoint& k) { k.radius = 1e-30f; });  // a window below one pixel
  add([&](Keypoint& k) { k.issue = reid::KeypointIssue::kOutsideImage; });
  const std::size_t bad = kps.size();
  add([&](Keypoint& k) { k.radius = 1.f; });  // tiny but describable: a 2-pixel window
  add([](Keypoint&) {});
  const Rows a = describe(Sift{}, v, kps);
  for (std::size_t i = 0; i < bad; ++i) {
    EXPECT_EQ(a.ok[i], 0) << i;
    EXPECT_TRUE(std::all_of(a.row(i), a.row(i) + kDims, [](float x) { return x == 0.f; })) << i;
  }
  EXPECT_EQ(a.ok[bad], 1);
  EXPECT_GT(norm(a.row(bad)), 400.0);
  ASSERT_EQ(a.ok.back(), 1);
  const Rows alone = describe(Sift{}, v, {good});
  EXPECT_TRUE(std::equal(alone.data.begin(), alone.data.end(), a.row(kps.size() - 1)));
  // the reference policy copes with the same batch: it is never handed the bad ones, nor
  // the tiny one, which OpenCV 4.6 cannot describe without overrunning its buffer
  const Rows b = describe(OpenCvSift{}, v, kps);
  std::vector<std::uint8_t> want = a.ok;
  want[bad] = 0;
  EXPECT_EQ(b.ok, want);
  // and the adapter gives no cv::KeyPoint for them
  EXPECT_FALSE(reid::opencv::to_cv_keypoint(kps[0], Sift{}));
  EXPECT_FALSE(reid::opencv::to_cv_keypoint(kps[6], Sift{}));
}

TEST(SiftOk, IsZeroForAnEmptyOrTinyImageAndNoKeypointsIsFine) {
  Keypoint k;
  k.x = 1.f;
  k.y = 1.f;
  k.radius = 2.f;
  const Rows a = describe(Sift{}, ImageView{}, {k});
  EXPECT_EQ(a.ok[0], 0);
  EXPECT_TRUE(std::all_of(a.data.begin(), a.data.end(), [](float x) { return x == 0.f; }));
  EXPECT_EQ(describe(OpenCvSift{}, ImageView{}, {k}).ok[0], 0);
  const std::uint8_t px[4] = {1, 2, 3, 4};
  const ImageView two(px, 2, 2, PixelFormat::kGray8);
  EXPECT_EQ(describe(Sift{}, two, {k}).ok[0], 0);
  Sift partial;
  partial.setting.describe_partial = true;
  k.x = 0.5f;
  k.y = 0.5f;
  EXPECT_EQ(describe(partial, two, {k}).ok[0], 0);  // a 2x2 image has no interior sample
  Sift{}.compute(two, {}, nullptr, nullptr);        // nothing to do, nothing touched
  float row[kDims];
  EXPECT_FALSE(Sift{}(two, k, row));
}

TEST(SiftOk, SingleKeypointCallEqualsTheBatchRow) {
  const cv::Mat img = procedural_image(640, 480, 33);
  const ImageView v = *reid::opencv::view_of(img);
  const auto kps = keypoints_inside(640, 480, 6, 8);
  const Rows batch = describe(Sift{}, v, kps);
  for (std::size_t i = 0; i < kps.size(); ++i) {
    float row[kDims];
    ASSERT_TRUE(Sift{}(v, kps[i], row));
    // shared patches differ from separate ones only by float rounding
    EXPECT_GE(cosine(row, batch.row(i)), 0.9999) << i;
  }
}

TEST(SiftOk, ConcurrentCallsFromTwoThreadsGiveTheSameRows) {
  const cv::Mat img = procedural_image(640, 480, 34);
  const ImageView v = *reid::opencv::view_of(img);
  const auto kps = keypoints_inside(640, 480, 7);
  const Sift sift;
  const Rows want = describe(sift, v, kps);
  Rows got[2];
  std::thread t0([&] {
    for (int r = 0; r < 20; ++r) got[0] = describe(sift, v, kps);
  });
  std::thread t1([&] {
    for (int r = 0; r < 20; ++r) got[1] = describe(sift, v, kps);
  });
  t0.join();
  t1.join();
  for (const Rows& g : got) {
    EXPECT_EQ(g.ok, want.ok);
    EXPECT_EQ(g.data, want.data);
  }
}

// ---- featureless patches ------------------------------------------------------------------

/// A keypoint of radius r at (x, y), angle 0.
Keypoint at(float x, float y, float r) {
  Keypoint k;
  k.x = x;
  k.y = y;
  k.radius = r;
  return k;
}

TEST(SiftFeatureless, AFlatPatchIsNotDescribableWhateverItsGreyLevelColourOrScale) {
  for (const cv::Scalar& colour :
       {cv::Scalar(0, 0, 0), cv::Scalar(77, 77, 77), cv::Scalar(255, 255, 255), cv::Scalar(10, 200, 90)}) {
    const cv::Mat img(480, 640, CV_8UC3, colour);
    const ImageView v = *reid::opencv::view_of(img);
    std::vector<Keypoint> kps;
    for (const float r : {2.f, 10.f, 21.f, 42.f, 80.f}) kps.push_back(at(320.f, 240.f, r));
    const Sift sift;
    const Rows a = describe(sift, v, kps);
    for (std::size_t i = 0; i < kps.size(); ++i) {
      ASSERT_TRUE(sift.describable(kps[i], 640, 480)) << i;  // geometrically fine ...
      EXPECT_EQ(a.ok[i], 0) << "r=" << kps[i].radius;        // ... but there is nothing to describe
      EXPECT_TRUE(std::all_of(a.row(i), a.row(i) + kDims, [](float x) { return x == 0.f; })) << i;
      float row[kDims];
      EXPECT_FALSE(sift(v, kps[i], row)) << i;
    }
    // a threshold of 0 still refuses exactly flat patches (no orientation at all)
    Sift zero;
    zero.setting.min_gradient = 0.f;
    EXPECT_EQ(describe(zero, v, kps).ok, std::vector<std::uint8_t>(kps.size(), 0));
  }
}

TEST(SiftFeatureless, ATexturedPatchBesideAFlatOneIsStillDescribedAndUnchanged) {
  cv::Mat img = procedural_image(640, 480, 41);
  img(cv::Rect(320, 0, 320, 480)).setTo(cv::Scalar(90, 120, 150));  // right half flat
  const ImageView v = *reid::opencv::view_of(img);
  const std::vector<Keypoint> kps = {at(150.f, 240.f, 21.f), at(500.f, 240.f, 21.f), at(150.f, 120.f, 8.f),
                                     at(480.f, 360.f, 8.f)};
  const Rows a = describe(Sift{}, v, kps);
  EXPECT_EQ(a.ok, (std::vector<std::uint8_t>{1, 0, 1, 0}));
  // the textured rows are what they are alone, and still OpenCV's
  const Rows ref = describe(OpenCvSift{}, v, kps);
  for (const std::size_t i : {std::size_t{0}, std::size_t{2}}) {
    const Rows alone = describe(Sift{}, v, {kps[i]});
    EXPECT_TRUE(std::equal(alone.data.begin(), alone.data.end(), a.row(i))) << i;
    EXPECT_GE(cosine(a.row(i), ref.row(i)), 0.9999) << i;
  }
  // OpenCV describes the flat one as an all-zero row (documented on OpenCvSift)
  EXPECT_EQ(ref.ok[1], 1);
  EXPECT_TRUE(std::all_of(ref.row(1), ref.row(1) + kDims, [](float x) { return x == 0.f; }));
}

TEST(SiftFeatureless, TheThresholdIsASettingAndANegativeOneDescribesFlatPatchesAsZeroRows) {
  // A faint vertical sinusoid, 3 grey levels of amplitude over a 20 px period: about 0.6
  // grey levels per pixel of mean gradient before the octave's blur, ~0.35 after.
  cv::Mat faint(480, 640, CV_8UC1);
  for (int y = 0; y < faint.rows; ++y)
    for (int x = 0; x < faint.cols; ++x)
      faint.at<std::uint8_t>(y, x) =
          static_cast<std::uint8_t>(std::lrint(128.0 + 3.0 * std::sin(2.0 * 3.14159265358979 * x / 20.0)));
  const ImageView v = *reid::opencv::view_of(faint);
  const Keypoint k = at(320.f, 240.f, 21.f);
  float row[kDims];
  EXPECT_TRUE(Sift{}(v, k, row));  // faint, but a direction: described by default
  Sift strict;
  strict.setting.min_gradient = 1.f;
  EXPECT_FALSE(strict(v, k, row));
  // a negative threshold turns the test off: a flat patch gives OpenCV's all-zero row
  const cv::Mat flat(480, 640, CV_8UC1, cv::Scalar(128));
  Sift off;
  off.setting.min_gradient = -1.f;
  ASSERT_TRUE(off(*reid::opencv::view_of(flat), k, row));
  EXPECT_TRUE(std::all_of(row, row + kDims, [](float x) { return x == 0.f; }));
}

// ---- the shared grey patch ----------------------------------------------------------------

TEST(GreyPatch, EqualsTheWholeImageGreyAcrossTheBorderForEveryPixelFormat) {
  const cv::Mat bgr = procedural_image(64, 48, 51);
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  cv::Mat reflect, replicate;
  const int pad = 10;
  cv::copyMakeBorder(gray, reflect, pad, pad, pad, pad, cv::BORDER_REFLECT_101);
  cv::copyMakeBorder(gray, replicate, pad, pad, pad, pad, cv::BORDER_REPLICATE);
  const reid::detail::PixelRect region{-7, -5, 70, 52};  // reaches past every side
  for (const PixelFormat f :
       {PixelFormat::kGray8, PixelFormat::kRGB8, PixelFormat::kBGR8, PixelFormat::kRGBA8, PixelFormat::kBGRA8}) {
    const Converted c = convert(bgr, f, 5);
    // the one pixel-format switch (reid::gray_row) is OpenCV's cvtColor
    std::vector<std::uint8_t> line(64);
    for (int y = 0; y < 48; ++y) {
      c.view.gray_row(y, 0, 64, line.data());
      ASSERT_TRUE(std::equal(line.begin(), line.end(), gray.ptr<std::uint8_t>(y))) << static_cast<int>(f) << " y " << y;
    }
    reid::detail::GreyPatchScratch s;
    const reid::detail::GreyPatch p = reid::detail::grey_patch(c.view, 0, region, 0.0, s);
    std::vector<std::uint8_t> rep(static_cast<std::size_t>(region.width()));
    for (int y = region.y0; y <= region.y1; ++y) {
      reid::detail::load_grey_row(c.view, y, region.x0, region.width(), rep.data(), reid::detail::Border::kReplicate);
      for (int x = region.x0; x <= region.x1; ++x) {
        ASSERT_EQ(p.at(x, y), static_cast<float>(reflect.at<std::uint8_t>(y + pad, x + pad))) << x << "," << y;
        ASSERT_EQ(rep[static_cast<std::size_t>(x - region.x0)], replicate.at<std::uint8_t>(y + pad, x + pad))
            << x << "," << y;
      }
    }
  }
}

TEST(GreyPatch, AtAnOctaveAndBlurIsTheSameWindowOfTheWholeImageFilteredByOpenCv) {
  const cv::Mat bgr = procedural_image(160, 120, 52);
  const ImageView v = *reid::opencv::view_of(bgr);
  cv::Mat gray, g32;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  gray.convertTo(g32, CV_32F);
  // octave 1: the [1 2 1] / 4 binomial (reflect-101 border) sampled at the even pixels
  const cv::Mat binomial = (cv::Mat_<float>(1, 3) << 0.25f, 0.5f, 0.25f);
  cv::Mat reduced;
  cv::sepFilter2D(g32, reduced, CV_32F, binomial, binomial, cv::Point(-1, -1), 0, cv::BORDER_REFLECT_101);
  // then a Gaussian of sigma 1.3 octave pixels, with the kernel grey_patch uses
  std::vector<float> k;
  std::vector<double> work;
  const int m = reid::detail::gaussian_kernel(1.3, k, work);
  ASSERT_EQ(m, 4);
  double var = 0.0;
  for (int i = -m; i <= m; ++i) var += static_cast<double>(i) * i * k[static_cast<std::size_t>(i + m)];
  EXPECT_NEAR(var, 1.3 * 1.3, 1e-5);  // the variance is exact despite the truncation
  cv::Mat half(60, 80, CV_32F);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x) half.at<float>(y, x) = reduced.at<float>(2 * y, 2 * x);
  const cv::Mat kernel(1, 2 * m + 1, CV_32F, k.data());
  cv::Mat want;
  cv::sepFilter2D(half, want, CV_32F, kernel, kernel, cv::Point(-1, -1), 0, cv::BORDER_REFLECT_101);
  // an interior window (the blur's margins read real pixels, as in the whole image)
  const reid::detail::PixelRect region{20, 15, 50, 40};
  reid::detail::GreyPatchScratch s;
  const reid::detail::GreyPatch p = reid::detail::grey_patch(v, 1, region, 1.3, s);
  for (int y = region.y0; y <= region.y1; ++y)
    for (int x = region.x0; x <= region.x1; ++x) ASSERT_NEAR(p.at(x, y), want.at<float>(y, x), 1e-3f) << x << "," << y;
}

// ---- scale assignment and the OpenCV keypoint ---------------------------------------------

TEST(SiftScale, SizeCoversTheRadiusAndLevelIsTheNearestThirdOfAnOctave) {
  const Sift sift;
  for (const float r : {1.f, 5.f, 9.6f, 21.f, 42.f, 80.f, 300.f}) {
    const auto lv = sift.level(r);
    ASSERT_TRUE(lv);
    EXPECT_FLOAT_EQ(lv->size, r / 3.f);  // grid half-width 3 * size = r
    EXPECT_GE(lv->octave, 0);
    EXPECT_GE(lv->layer, 0);
    EXPECT_LE(lv->layer, 3);
    const double natural = 2.0 * 1.6 * std::pow(2.0, lv->octave + lv->layer / 3.0);
    if (lv->octave > 0 || lv->layer > 0) {
      EXPECT_GE(lv->layer, 1);  // layers 1..3, like OpenCV's detector
      EXPECT_LE(std::fabs(std::log2(lv->size / natural)), 1.0 / 6.0 + 1e-6) << r;
    } else {
      EXPECT_LE(lv->size, natural * std::pow(2.0, 1.0 / 6.0)) << r;
    }
  }
  EXPECT_EQ(sift.level(21.f)->octave, 0);  // 640x480, R = 0.1 m at 2.5 m
  EXPECT_EQ(sift.level(21.f)->layer, 3);
  EXPECT_EQ(sift.level(42.f)->octave, 1);  // 1280x960
  EXPECT_EQ(sift.level(42.f)->layer, 3);
  EXPECT_FALSE(sift.level(0.f));
  EXPECT_FALSE(sift.level(-1.f));
  EXPECT_FALSE(sift.level(std::numeric_limits<float>::quiet_NaN()));
}

TEST(SiftScale, NameIsAStringViewAndUnusableKeypointsHaveNoCvKeypoint) {
  static_assert(std::is_same_v<decltype(Sift::kName), const std::string_view>);
  static_assert(std::is_same_v<decltype(OpenCvSift::kName), const std::string_view>);
  EXPECT_EQ(Sift::kName, "sift");
  Keypoint k = at(10.f, 10.f, 12.f);
  EXPECT_TRUE(reid::opencv::to_cv_keypoint(k, Sift{}));
  k.issue = reid::KeypointIssue::kBehindCamera;
  EXPECT_FALSE(reid::opencv::to_cv_keypoint(k, Sift{}));
}

TEST(SiftScale, CvKeypointCarriesSizeAngleAndPackedOctave) {
  const Sift sift;
  Keypoint k;
  k.joint = 7;
  k.x = 100.5f;
  k.y = 50.25f;
  k.radius = 42.f;
  k.angle = 30.f;
  const auto c = reid::opencv::to_cv_keypoint(k, sift);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->pt.x, 100.5f);
  EXPECT_EQ(c->pt.y, 50.25f);
  EXPECT_FLOAT_EQ(c->size, 14.f);
  EXPECT_FLOAT_EQ(c->angle, 330.f);  // OpenCV measures clockwise
  EXPECT_EQ(c->octave, 1 | (3 << 8));
  EXPECT_EQ(c->class_id, 7);
  k.angle = 0.f;
  EXPECT_EQ(reid::opencv::to_cv_keypoint(k, sift)->angle, 0.f);
  k.angle = -90.f;
  EXPECT_FLOAT_EQ(reid::opencv::to_cv_keypoint(k, sift)->angle, 90.f);
  k.angle = 720.f + 45.f;
  EXPECT_FLOAT_EQ(reid::opencv::to_cv_keypoint(k, sift)->angle, 315.f);
}

}  // namespace
