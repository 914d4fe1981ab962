// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
//
// reid::opencv::SiftDetector (opencv/sift_detector.hpp) and the KeypointPipeline of the SIFT-keypoint
// baseline: its bad-input outcomes, its keypoints against OpenCV's own detector on the whole image,
// and re-identification of a real person (uva-cv2-person-turn) from the frame next to the probe.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <opencv2/features2d.hpp>
#include <string>
#include <vector>

#include "reid/core/frame.hpp"
#include "reid/core/joint_sets/kinect_v1.hpp"
#include "reid/opencv/convert.hpp"
#include "reid/opencv/image_io.hpp"
#include "reid/opencv/sift_detector.hpp"
#include "reid/pipeline/keypoint_pipeline.hpp"
#include "test_support.hpp"

namespace {

using reid::Status;
using reid::opencv::SiftDetector;
namespace fs = std::filesystem;

fs::path uva() { return reid::test::data_dir() / "uva-cv2-person-turn"; }
std::string frame_name(int i) {
  std::string s = std::to_string(i);
  return std::string(10 - s.size(), '0') + s;
}

/// A textured grey image (random blocks) that SIFT finds keypoints in.
reid::Image textured(int w, int h) {
  reid::Image im(w, h, reid::PixelFormat::kGray8);
  cv::Mat m(h, w, CV_8UC1, im.pixels.data());
  cv::RNG rng(7);
  for (int k = 0; k < 60; ++k) {
    const cv::Point c(rng.uniform(0, w), rng.uniform(0, h));
    cv::circle(m, c, rng.uniform(3, 12), cv::Scalar(rng.uniform(0, 255)), -1);
  }
  return im;
}

TEST(SiftDetector, EmptyColourImageIsEmptyImage) {
  reid::KeypointSet<float> out;
  EXPECT_EQ(SiftDetector{}.detect(reid::ImageView{}, reid::ImageView{}, out), Status::kEmptyImage);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(out.dims(), 128);
}

TEST(SiftDetector, MaskWithoutPersonPixelsGivesNoKeypoints) {
  const auto im = textured(160, 120);
  const reid::Image mask(160, 120, reid::PixelFormat::kGray8, 0);
  reid::KeypointSet<float> out;
  EXPECT_EQ(SiftDetector{}.detect(im.view(), mask.view(), out), Status::kNoKeypoints);
  EXPECT_TRUE(out.empty());
}

TEST(SiftDetector, MaskOfAnotherSizeIsImageSizeMismatch) {
  const auto im = textured(160, 120);
  const reid::Image mask(80, 60, reid::PixelFormat::kGray8, 255);
  reid::KeypointSet<float> out;
  EXPECT_EQ(SiftDetector{}.detect(im.view(), mask.view(), out), Status::kImageSizeMismatch);
}

TEST(SiftDetector, FeaturelessRegionGivesNoKeypoints) {
  const reid::Image flat(160, 120, reid::PixelFormat::kGray8, 90);
  reid::KeypointSet<float> out;
  EXPECT_EQ(SiftDetector{}.detect(flat.view(), reid::ImageView{}, out), Status::kNoKeypoints);
  EXPECT_TRUE(out.empty());
}

TEST(SiftDetector, WithoutMaskTheWholeImageIsThePersonAndKeypointsAreOpenCvs) {
  const auto im = textured(160, 120);
  reid::KeypointSet<float> out;
  ASSERT_EQ(SiftDetector{}.detect(im.view(), reid::ImageView{}, out), Status::kOk);
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  cv::SIFT::create()->detectAndCompute(reid::opencv::mat_of(im.view()), cv::noArray(), kps, desc);
  ASSERT_EQ(out.size(), kps.size());
  for (std::size_t i = 0; i < kps.size(); ++i) {
    EXPECT_FLOAT_EQ(out.point(i).x, kps[i].pt.x);
    EXPECT_FLOAT_EQ(out.point(i).radius, 0.5f * kps[i].size);
    EXPECT_EQ(out.row(i)[5], desc.at<float>(static_cast<int>(i), 5));
  }
}

// OpenCV keeps every keypoint whose response ties the cut (orientations of one extremum share it),
// so the count may exceed the limit a little; what is dropped is never stronger than what is kept.
TEST(SiftDetector, MaxKeypointsKeepsTheStrongest) {
  const auto im = textured(160, 120);
  reid::KeypointSet<float> all, some;
  ASSERT_EQ(SiftDetector{}.detect(im.view(), reid::ImageView{}, all), Status::kOk);
  SiftDetector d;
  d.setting.max_keypoints = 10;
  ASSERT_EQ(d.detect(im.view(), reid::ImageView{}, some), Status::kOk);
  ASSERT_GT(all.size(), 20u);
  EXPECT_GE(some.size(), 10u);
  EXPECT_LT(some.size(), all.size() / 2);
  std::vector<float> r;
  for (const auto& p : all.points()) r.push_back(p.response);
  std::sort(r.begin(), r.end(), std::greater<float>());
  for (const auto& p : some.points()) EXPECT_GE(p.response, r[9] * (1.f - 1e-6f));
}

/// Frame i of uva-cv2-person-turn with its (thresholded) mask.
struct UvaFrame {
  reid::Image colour, mask;
  [[nodiscard]] reid::Frame<reid::KinectV1> view() const {
    reid::Frame<reid::KinectV1> f;
    f.colour = colour.view();
    f.mask = mask.view();
    return f;
  }
};
UvaFrame uva_frame(int i) {
  return {reid::opencv::read_colour_image(uva() / (frame_name(i) + ".jpg")),
          reid::opencv::read_mask(uva() / (frame_name(i) + "_mask.jpg"))};
}

// The region crop (mask's box + margin) changes the pyramid only near the crop's border: most of
// OpenCV's keypoints of the whole masked image are found at the same place.
TEST(SiftDetector, UvaKeypointsLieOnThePersonAndAgreeWithWholeImageDetection) {
  REID_REQUIRE_DATA(uva() / "0000000000.jpg");
  const auto f = uva_frame(0);
  reid::KeypointSet<float> out;
  ASSERT_EQ(SiftDetector{}(f.view(), out), Status::kOk);
  ASSERT_GT(out.size(), 50u);
  for (const auto& p : out.points()) {
    const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
    ASSERT_TRUE(x >= 0 && y >= 0 && x < f.mask.width && y < f.mask.height);
    // OpenCV tests the mask at the rounded keypoint position too (its KeyPointsFilter::runByPixelsMask).
    EXPECT_NE(f.mask.pixels[static_cast<std::size_t>(y * f.mask.width + x)], 0) << p.x << "," << p.y;
  }
  std::vector<cv::KeyPoint> whole;
  cv::Mat grey;
  cv::cvtColor(reid::opencv::mat_of(f.colour.view()), grey, cv::COLOR_BGR2GRAY);
  cv::SIFT::create()->detect(grey, whole, reid::opencv::mat_of(f.mask.view()));
  std::size_t found = 0;
  for (const auto& k : whole)
    for (const auto& p : out.points())
      if (std::hypot(p.x - k.pt.x, p.y - k.pt.y) < 0.5f) {
        ++found;
        break;
      }
  EXPECT_GT(found, whole.size() * 8 / 10) << found << " of " << whole.size();
}

// One real person in two poses as two gallery "identities": the front (frame 2) and the back
// (frame 50). The probe is frame 0 (front): the front view must win by good matches.
TEST(KeypointPipeline, UvaFrontProbeMatchesTheFrontViewOverTheBackView) {
  REID_REQUIRE_DATA(uva() / "0000000050.jpg");
  reid::KeypointPipeline<SiftDetector> p;
  auto gallery = p.make_gallery();
  for (const auto& [id, frame] : {std::pair<reid::IdentityId, int>{1, 2}, {2, 50}}) {
    const auto f = uva_frame(frame);
    const auto ex = p.extract(f.view());
    ASSERT_EQ(ex.status, Status::kOk);
    ASSERT_EQ(gallery.enrol(id, ex.signature), Status::kOk);
  }
  const auto probe = uva_frame(0);
  const auto ex = p.extract(probe.view());
  ASSERT_EQ(ex.status, Status::kOk);
  const std::size_t front = gallery.good_matches(ex.signature, 1), back = gallery.good_matches(ex.signature, 2);
  EXPECT_GT(front, 3 * back + 10) << front << " front, " << back << " back";
  EXPECT_EQ(gallery.match(ex.signature).best(), 1);
}

TEST(KeypointPipeline, FrameWithEmptyMaskGivesNoKeypointsAndNoSignature) {
  const auto im = textured(160, 120);
  const reid::Image mask(160, 120, reid::PixelFormat::kGray8, 0);
  reid::Frame<reid::KinectV1> f;
  f.colour = im.view();
  f.mask = mask.view();
  reid::KeypointPipeline<SiftDetector> p;
  const auto ex = p.extract(f);
  EXPECT_EQ(ex.status, Status::kNoKeypoints);
  EXPECT_TRUE(ex.signature.empty());
  auto g = p.make_gallery();
  EXPECT_EQ(g.enrol(1, ex.signature), Status::kNoKeypoints);
}

}  // namespace
