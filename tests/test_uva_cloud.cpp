// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
//
// The depth -> cloud path (reid::person_cloud, core/person_cloud.hpp) on real 16-bit Kinect depth
// (uva-cv2-person-turn), against points computed here by hand from the PNG's raw values and the
// README's numbers: millimetres, intrinsics fx = fy = 525, cx = 320, cy = 240, depth registered to
// RGB, so a masked pixel (u, v) with raw value r > 0 is the point
//   z = r / 1000,  x = (u - cx) z / fx,  y = (v - cy) z / fy.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "reid/core/cloud.hpp"
#include "reid/core/frame.hpp"
#include "reid/core/joint_sets/kinect_v1.hpp"
#include "reid/core/person_cloud.hpp"
#include "reid/opencv/image_io.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using reid::Status;

fs::path uva() { return reid::test::data_dir() / "uva-cv2-person-turn"; }

// The README's numbers (not the camera file's: the test checks the library against them).
constexpr float kFx = 525.f, kFy = 525.f, kCx = 320.f, kCy = 240.f, kMetresPerUnit = 0.001f;

struct Uva {
  cv::Mat raw;       // CV_16UC1, millimetres as stored
  reid::Image mask;  // thresholded at 127 (the mask is a JPEG)
  reid::PinholeCamera camera;

  [[nodiscard]] reid::Frame<reid::KinectV1> frame() const {
    reid::Frame<reid::KinectV1> f;
    f.depth = reid::DepthView(raw.ptr<std::uint16_t>(0), raw.cols, raw.rows, static_cast<std::ptrdiff_t>(raw.step[0]),
                              kMetresPerUnit);
    f.mask = mask.view();
    f.camera = camera;
    return f;
  }
  [[nodiscard]] bool masked(int u, int v) const {
    return mask.pixels[static_cast<std::size_t>(v) * static_cast<std::size_t>(mask.width) +
                       static_cast<std::size_t>(u)] != 0;
  }
};

Uva read_uva(const char* stem) {
  Uva d;
  d.raw = cv::imread((uva() / (std::string(stem) + "_depth.png")).string(), cv::IMREAD_ANYDEPTH);
  d.mask = reid::opencv::read_mask(uva() / (std::string(stem) + "_mask.jpg"));
  d.camera.fx = kFx;
  d.camera.fy = kFy;
  d.camera.cx = kCx;
  d.camera.cy = kCy;
  d.camera.width = 640;
  d.camera.height = 480;
  return d;
}

/// The masked pixels with a reading, in the scan order person_cloud emits them (rows, then columns).
struct Pixel {
  int u, v;
  std::uint16_t raw;
};
std::vector<Pixel> valid_masked(const Uva& d, std::uint16_t max_raw = 65535) {
  std::vector<Pixel> out;
  for (int v = 0; v < d.raw.rows; ++v)
    for (int u = 0; u < d.raw.cols; ++u) {
      const std::uint16_t r = d.raw.at<std::uint16_t>(v, u);
      if (r > 0 && r <= max_raw && d.masked(u, v)) out.push_back({u, v, r});
    }
  return out;
}

Eigen::Vector3f by_hand(const Pixel& p) {
  const float z = static_cast<float>(p.raw) / 1000.f;
  return {(static_cast<float>(p.u) - kCx) * z / kFx, (static_cast<float>(p.v) - kCy) * z / kFy, z};
}

TEST(UvaDepthCloud, PointsEqualTheHandComputedBackProjectionOfRawMillimetres) {
  REID_REQUIRE_DATA(uva() / "0000000000_depth.png");
  const Uva d = read_uva("0000000000");
  ASSERT_EQ(d.raw.type(), CV_16UC1);
  ASSERT_EQ(d.raw.cols, 640);
  ASSERT_EQ(d.raw.rows, 480);
  const auto pixels = valid_masked(d);
  ASSERT_GT(pixels.size(), 20000u);  // the upper body at ~1 m covers tens of thousands of pixels
  reid::Cloud c;
  ASSERT_EQ(reid::person_cloud(d.frame(), c), Status::kOk);
  // One point per masked pixel with a reading, in scan order.
  ASSERT_EQ(c.size(), pixels.size());
  // A few pixels by hand: the first, a quarter, the middle, three quarters and the last of them.
  for (const std::size_t i :
       {std::size_t{0}, pixels.size() / 4, pixels.size() / 2, 3 * pixels.size() / 4, pixels.size() - 1}) {
    const Eigen::Vector3f e = by_hand(pixels[i]);
    SCOPED_TRACE(testing::Message() << "pixel (" << pixels[i].u << ", " << pixels[i].v << ") raw " << pixels[i].raw);
    EXPECT_NEAR(c.points[i].x(), e.x(), 1e-6f);
    EXPECT_NEAR(c.points[i].y(), e.y(), 1e-6f);
    EXPECT_FLOAT_EQ(c.points[i].z(), e.z());
  }
  // And every point, within float rounding (the library multiplies by 1 / fx, the hand by / fx).
  std::size_t off = 0;
  for (std::size_t i = 0; i < pixels.size(); ++i)
    if ((c.points[i] - by_hand(pixels[i])).norm() > 1e-5f) ++off;
  EXPECT_EQ(off, 0u);
}

TEST(UvaDepthCloud, ZeroDepthUnderTheMaskGivesNoPoint) {
  REID_REQUIRE_DATA(uva() / "0000000000_depth.png");
  Uva d = read_uva("0000000000");
  const auto pixels = valid_masked(d);
  ASSERT_FALSE(pixels.empty());
  // This recording's masks cover only pixels with a reading (they were cut from the depth), so the
  // holes real Kinect depth has on a person (edges, hair) are made here.
  // Knock out the first and the middle valid pixel: exactly their points disappear.
  const std::size_t mid = pixels.size() / 2;
  d.raw.at<std::uint16_t>(pixels[0].v, pixels[0].u) = 0;
  d.raw.at<std::uint16_t>(pixels[mid].v, pixels[mid].u) = 0;
  reid::Cloud c;
  ASSERT_EQ(reid::person_cloud(d.frame(), c), Status::kOk);
  ASSERT_EQ(c.size(), pixels.size() - 2);
  EXPECT_TRUE(c.points[0].isApprox(by_hand(pixels[1])));
  EXPECT_TRUE(c.points[mid - 1].isApprox(by_hand(pixels[mid + 1])));
  EXPECT_EQ(valid_masked(d).size(), c.size());
}

TEST(UvaDepthCloud, ReadingsBeyondMaxDepthOrAtMinDepthGiveNoPoint) {
  REID_REQUIRE_DATA(uva() / "0000000000_depth.png");
  Uva d = read_uva("0000000000");
  auto pixels = valid_masked(d);
  ASSERT_FALSE(pixels.empty());
  // An out-of-range reading on the person (65535 mm: what the PCD files hold for invalid depth).
  d.raw.at<std::uint16_t>(pixels[0].v, pixels[0].u) = 65535;
  reid::PersonCloudSetting s;
  s.max_depth = 4.f;  // Kinect v1's working range
  reid::Cloud c;
  ASSERT_EQ(reid::person_cloud(d.frame(), c, s), Status::kOk);
  const auto in_range = valid_masked(d, 4000);
  EXPECT_EQ(in_range.size(), pixels.size() - 1);
  ASSERT_EQ(c.size(), in_range.size());
  EXPECT_TRUE(c.points[0].isApprox(by_hand(in_range[0])));
  // min_depth: readings at or below it are skipped.
  s.min_depth = static_cast<float>(in_range[0].raw) / 1000.f;
  std::size_t above = 0;
  for (const auto& p : in_range)
    if (static_cast<float>(p.raw) / 1000.f > s.min_depth) ++above;
  ASSERT_EQ(reid::person_cloud(d.frame(), c, s), Status::kOk);
  EXPECT_EQ(c.size(), above);
}

TEST(UvaDepthCloud, Uint16ViewAndTheFloatMetresReaderGiveTheSameCloud) {
  REID_REQUIRE_DATA(uva() / "0000000000_depth.png");
  const Uva d = read_uva("0000000000");
  const reid::DepthImage metres = reid::opencv::read_depth_image(uva() / "0000000000_depth.png");
  auto f = d.frame();
  reid::Cloud a, b;
  ASSERT_EQ(reid::person_cloud(f, a), Status::kOk);
  f.depth = reid::DepthView(metres);
  ASSERT_EQ(reid::person_cloud(f, b), Status::kOk);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_TRUE(a.points[i].isApprox(b.points[i], 1e-6f)) << i;
}

}  // namespace
