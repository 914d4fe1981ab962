// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// PCM Sec. VIII's optional front-facing filter (reid/opencv/face_filter.hpp) on the real person of
// uva-cv2-person-turn (a full turn: frames 0-12 and 88-99 face the camera, about 32-60 show the
// back, the rest the side; checked by eye on the images) and its bad-input outcomes. The recording
// has no skeleton, so the head is placed from the person mask: the mask's top rows give the depth
// (median of the depth pixels there), a head is 0.25 m, so its centre is half a head below the
// mask's top, at the mean column of the mask's first head-height rows.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "reid/core/joint_sets/kinect_v1.hpp"
#include "reid/opencv/face_filter.hpp"
#include "reid/pcm/model_builder.hpp"
#include "reid/pcm/pcm_gallery.hpp"
#include "reid/pcm/pipeline.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using reid::Status;
using reid::opencv::FaceDetector;
using reid::opencv::FaceFilter;
using reid::opencv::FaceVerdict;

fs::path turn_dir() { return reid::test::data_dir() / "uva-cv2-person-turn"; }

/// Fails under CI=true, skips otherwise, when the cascade of opencv-data is not installed.
#define REQUIRE_CASCADE() REID_REQUIRE_DATA(fs::path(reid::opencv::kFrontalFaceCascade))

/// One frame of the turning person: colour, depth (mm) and mask.
struct TurnFrame {
  cv::Mat colour, depth, mask;
};

TurnFrame read_turn(int i) {
  char name[32];
  std::snprintf(name, sizeof name, "%010d", i);
  const fs::path d = turn_dir();
  TurnFrame f;
  f.colour = cv::imread((d / (std::string(name) + ".jpg")).string(), cv::IMREAD_COLOR);
  f.depth = cv::imread((d / (std::string(name) + "_depth.png")).string(), cv::IMREAD_ANYDEPTH);
  f.mask = cv::imread((d / (std::string(name) + "_mask.jpg")).string(), cv::IMREAD_GRAYSCALE);
  return f;
}

/// The camera of the recording (its README: fx = fy = 525, principal point (320, 240), 640 x 480).
reid::PinholeCamera turn_camera() {
  reid::PinholeCamera c;
  c.fx = c.fy = 525.f;
  c.cx = 320.f;
  c.cy = 240.f;
  c.width = 640;
  c.height = 480;
  return c;
}

/// The head's centre placed from the mask (see the top of this file), in the camera frame.
std::optional<Eigen::Vector3f> head_from_mask(const TurnFrame& f, const reid::PinholeCamera& cam) {
  const auto in_mask = [&](int x, int y) { return f.mask.at<std::uint8_t>(y, x) >= 128; };
  int top = -1;
  for (int y = 0; y < f.mask.rows && top < 0; ++y) {
    int n = 0;
    for (int x = 0; x < f.mask.cols; ++x) n += in_mask(x, y) ? 1 : 0;
    if (n >= 5) top = y;
  }
  if (top < 0) return std::nullopt;
  const auto band = [&](int y0, int y1, std::vector<float>& z, double& sum_x, int& n) {
    for (int y = y0; y < std::min(y1, f.mask.rows); ++y)
      for (int x = 0; x < f.mask.cols; ++x)
        if (in_mask(x, y)) {
          const std::uint16_t mm = f.depth.at<std::uint16_t>(y, x);
          if (mm > 0) z.push_back(0.001f * static_cast<float>(mm));
          sum_x += x;
          ++n;
        }
  };
  std::vector<float> z;
  double sum_x = 0;
  int n = 0;
  band(top, top + 20, z, sum_x, n);
  if (z.empty()) return std::nullopt;
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
  const float depth = z[z.size() / 2];
  const int head_px = static_cast<int>(cam.fx * 0.25f / depth);
  z.clear();
  sum_x = 0;
  n = 0;
  band(top, top + head_px, z, sum_x, n);
  const float u = static_cast<float>(sum_x / n), v = static_cast<float>(top) + 0.5f * static_cast<float>(head_px);
  return cam.back_project(u, v, depth);
}

FaceVerdict check_turn(const FaceDetector& d, int i) {
  const TurnFrame f = read_turn(i);
  EXPECT_FALSE(f.colour.empty() || f.depth.empty() || f.mask.empty()) << "frame " << i;
  const reid::PinholeCamera cam = turn_camera();
  const auto head = head_from_mask(f, cam);
  EXPECT_TRUE(head) << "frame " << i;
  if (!head) return FaceVerdict{Status::kTooFewJoints, {}, {}, 0, 0.f};
  return d.check(*reid::opencv::view_of(f.colour), cam, *head);
}

/// A skeleton with only the head joint (the face check needs no other).
reid::Skeleton<reid::KinectV1> head_only(const Eigen::Vector3f& head) {
  reid::Skeleton<reid::KinectV1> s;
  const int h = FaceFilter<reid::KinectV1>::kHead;
  s.position[static_cast<std::size_t>(h)] = head;
  s.state[static_cast<std::size_t>(h)] = reid::JointState::kTracked;
  return s;
}

/// A pose policy that accepts every frame (the test skeletons have a head only).
struct AnyPose {
  [[nodiscard]] reid::pcm::PoseVerdict operator()(const reid::Frame<reid::KinectV1>&) const noexcept { return {}; }
};

}  // namespace

TEST(FaceFilter, FrontalFramesOfTheRealTurningPersonPassAndBackFramesAreRefused) {
  REQUIRE_CASCADE();
  REID_REQUIRE_DATA(turn_dir());
  const FaceDetector d;
  int front = 0, front_pass = 0, back = 0, back_refused = 0;
  for (int i = 0; i <= 99; ++i) {
    const bool is_front = i <= 10 || i >= 90;
    const bool is_back = i >= 34 && i <= 58;
    if (!is_front && !is_back) continue;
    const FaceVerdict v = check_turn(d, i);
    if (is_front) {
      ++front;
      front_pass += v.front_facing() ? 1 : 0;
      EXPECT_TRUE(v.front_facing()) << "frame " << i << ": " << reid::to_string(v.status);
    } else {
      ++back;
      back_refused += v.status == Status::kNotFrontFacing ? 1 : 0;
      EXPECT_EQ(v.status, Status::kNotFrontFacing) << "frame " << i;
    }
    if (v.front_facing()) {  // the face lies in the window, of the expected size
      EXPECT_TRUE((v.face & v.window) == v.face) << "frame " << i;
      EXPECT_GT(static_cast<float>(v.face.width), 0.3f * v.head_px) << "frame " << i;
    }
  }
  EXPECT_EQ(front, 21);
  EXPECT_EQ(back, 25);
  RecordProperty("front_passed", std::to_string(front_pass) + "/" + std::to_string(front));
  RecordProperty("back_refused", std::to_string(back_refused) + "/" + std::to_string(back));
}

TEST(FaceFilter, AsAPipelineFilterItPassesAFrontalFrameAndRefusesABackFrameWithItsOwnCheck) {
  REQUIRE_CASCADE();
  REID_REQUIRE_DATA(turn_dir());
  const FaceFilter<reid::KinectV1, AnyPose> filter;
  const reid::PinholeCamera cam = turn_camera();
  for (const int i : {0, 46}) {
    const TurnFrame t = read_turn(i);
    const auto head = head_from_mask(t, cam);
    ASSERT_TRUE(head);
    const auto s = head_only(*head);
    reid::Frame<reid::KinectV1> f;
    f.colour = *reid::opencv::view_of(t.colour);
    f.camera = cam;
    f.skeleton = &s;
    const reid::pcm::PoseVerdict v = filter(f);
    if (i == 0) {
      EXPECT_TRUE(v.ok()) << reid::to_string(v.status);
    } else {
      EXPECT_EQ(v.status, Status::kNotFrontFacing);
      EXPECT_EQ(v.failed, reid::pcm::PoseCheck::kFrontFacing);
    }
  }
}

TEST(FaceFilter, ThePoseFilterRunsFirstAndItsRefusalIsKept) {
  REQUIRE_CASCADE();
  REID_REQUIRE_DATA(turn_dir());
  const FaceFilter<reid::KinectV1> filter;  // the default pose policy: needs hips and shoulders
  const TurnFrame t = read_turn(0);
  const auto head = head_from_mask(t, turn_camera());
  ASSERT_TRUE(head);
  const auto s = head_only(*head);
  reid::Frame<reid::KinectV1> f;
  f.colour = *reid::opencv::view_of(t.colour);
  f.camera = turn_camera();
  f.skeleton = &s;
  const reid::pcm::PoseVerdict v = filter(f);
  EXPECT_EQ(v.status, Status::kTooFewJoints);
  EXPECT_EQ(v.failed, reid::pcm::PoseCheck::kMissingJoint);
  EXPECT_TRUE(filter.face(f).front_facing());  // the face check alone passes it
}

TEST(FaceFilter, BadInputGivesAStatusNeverACrashOrAPrint) {
  REQUIRE_CASCADE();
  REID_REQUIRE_DATA(turn_dir());
  const FaceFilter<reid::KinectV1, AnyPose> filter;
  const TurnFrame t = read_turn(0);
  const reid::PinholeCamera cam = turn_camera();
  const Eigen::Vector3f head = *head_from_mask(t, cam);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const reid::ImageView colour = *reid::opencv::view_of(t.colour);
  testing::internal::CaptureStderr();
  reid::Frame<reid::KinectV1> f;
  f.colour = colour;
  f.camera = cam;
  // No skeleton.
  EXPECT_EQ(filter(f).status, Status::kNoSkeleton);
  // Missing head joint (NaN) and the tracker's all-zero "no joint".
  const reid::Skeleton<reid::KinectV1> none;
  f.skeleton = &none;
  EXPECT_EQ(filter(f).status, Status::kTooFewJoints);
  const auto zero = head_only(Eigen::Vector3f::Zero());
  f.skeleton = &zero;
  EXPECT_EQ(filter(f).status, Status::kTooFewJoints);
  // NaN depth, a head behind the camera.
  const auto nan_depth = head_only(Eigen::Vector3f(head.x(), head.y(), nan));
  f.skeleton = &nan_depth;
  EXPECT_EQ(filter(f).status, Status::kTooFewJoints);
  const auto behind = head_only(Eigen::Vector3f(head.x(), head.y(), -1.f));
  f.skeleton = &behind;
  EXPECT_EQ(filter(f).status, Status::kTooFewJoints);
  // The window outside the image (head 2 m to the side), or mostly outside.
  const auto outside = head_only(head + Eigen::Vector3f(2.f, 0.f, 0.f));
  f.skeleton = &outside;
  EXPECT_EQ(filter(f).status, Status::kPersonOutOfImage);
  const FaceDetector& d = filter.detector;
  const float edge_x = (0.f - cam.cx) * head.z() / cam.fx;  // the head's centre on the left border
  EXPECT_EQ(d.check(colour, cam, Eigen::Vector3f(edge_x - 0.1f, head.y(), head.z())).status, Status::kPersonOutOfImage);
  // A head so far away that the cascade cannot see its face, and one almost at the lens.
  EXPECT_EQ(d.check(colour, cam, head * 20.f).status, Status::kPersonTooFar);
  EXPECT_NE(d.check(colour, cam, head * 0.01f).status, Status::kOk);
  // Empty image, an image of another size than the camera's.
  f.skeleton = nullptr;
  EXPECT_EQ(d.check(reid::ImageView{}, cam, head).status, Status::kEmptyImage);
  cv::Mat half;
  cv::resize(t.colour, half, cv::Size(320, 240));
  EXPECT_EQ(d.check(*reid::opencv::view_of(half), cam, head).status, Status::kImageSizeMismatch);
  // Grey is accepted (the cascade runs on grey): the same verdict as colour.
  cv::Mat grey;
  cv::cvtColor(t.colour, grey, cv::COLOR_BGR2GRAY);
  const FaceVerdict g = d.check(*reid::opencv::view_of(grey), cam, head);
  const FaceVerdict c = d.check(colour, cam, head);
  EXPECT_TRUE(g.front_facing());
  EXPECT_EQ(g.face, c.face);
  // A black image: no face.
  const cv::Mat black = cv::Mat::zeros(480, 640, CV_8UC3);
  EXPECT_EQ(d.check(*reid::opencv::view_of(black), cam, head).status, Status::kNotFrontFacing);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(FaceFilter, AMissingOrBrokenCascadeIsAnErrorNamingThePath) {
  reid::opencv::FaceFilterSetting s;
  s.cascade = (reid::test::tmp_dir() / "reid_no_such_cascade.xml").string();
  fs::remove(s.cascade);
  try {
    const FaceDetector d(s);
    ADD_FAILURE() << "no reid::Error for a missing cascade";
  } catch (const reid::Error& e) {
    EXPECT_NE(std::string(e.what()).find(s.cascade), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), s.cascade);
  }
  s.cascade = (reid::test::tmp_dir() / "reid_broken_cascade.xml").string();
  std::ofstream(s.cascade) << "<?xml version=\"1.0\"?>\n<opencv_storage>\n<cascade>garbage</cascade>\n";
  testing::internal::CaptureStderr();
  EXPECT_THROW(FaceDetector{s}, reid::Error);
  std::ofstream(s.cascade) << "not xml at all \x01\x02";
  EXPECT_THROW(FaceDetector{s}, reid::Error);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  fs::remove(s.cascade);
  s.cascade = reid::test::tmp_dir().string();  // a folder
  EXPECT_THROW(FaceDetector{s}, reid::Error);
}

TEST(FaceFilter, ConcurrentChecksThroughOneDetectorGiveTheSerialVerdicts) {
  REQUIRE_CASCADE();
  REID_REQUIRE_DATA(turn_dir());
  const FaceDetector d;
  const std::vector<int> frames = {0, 4, 46, 50, 94, 98};
  std::vector<Status> serial;
  for (const int i : frames) serial.push_back(check_turn(d, i).status);
  std::vector<Status> parallel(frames.size());
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < frames.size(); ++k)
    threads.emplace_back([&, k] { parallel[k] = check_turn(d, frames[k]).status; });
  for (auto& th : threads) th.join();
  EXPECT_EQ(parallel, serial);
}

TEST(FaceFilter, SlotsIntoThePcmPipelineAsItsFilterPolicyAndStopsTheWarpOfABackFrame) {
  REQUIRE_CASCADE();
  REID_REQUIRE_DATA(turn_dir());
  using Pipeline =
      reid::pcm::PcmPipeline<reid::KinectV1, reid::pcm::ModelBuilder, reid::pcm::PcmGallery,
                             reid::pcm::NearestLinkSegmentation<reid::KinectV1>,
                             reid::pcm::StandardPoseWarp<reid::KinectV1>, reid::pcm::SkeletonD13<reid::KinectV1>,
                             reid::ProductFusion, reid::Vote, FaceFilter<reid::KinectV1, AnyPose>>;
  const Pipeline pipeline;
  const TurnFrame t = read_turn(46);
  const auto head = head_from_mask(t, turn_camera());
  ASSERT_TRUE(head);
  const auto s = head_only(*head);
  reid::Frame<reid::KinectV1> f;
  f.colour = *reid::opencv::view_of(t.colour);
  f.camera = turn_camera();
  f.skeleton = &s;
  Pipeline::Workspace ws;
  Pipeline::pose_state pose{};
  EXPECT_EQ(pipeline.warp(f, pose, ws), Status::kNotFrontFacing);
  EXPECT_EQ(ws.frame.verdict.failed, reid::pcm::PoseCheck::kFrontFacing);
  EXPECT_TRUE(ws.warped.empty());
}
