// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// A downstream program using the FLANN component; its CMake project never looks for FLANN itself
// (the include directory and lz4 come with reid::flann from reid's package config).
#include <cstdio>

#include "reid/flann/flann_gallery.hpp"
#include "reid/pipeline/sps_pipeline.hpp"

struct Brightness {
  using value_type = float;
  static constexpr int dims = 1;
  bool operator()(const reid::ImageView& img, const reid::Keypoint& kp, float* row) const {
    row[0] = img.gray(static_cast<int>(kp.x), static_cast<int>(kp.y));
    return true;
  }
};

int main() {
  reid::SpsPipeline<reid::SkeletonJoints<reid::KinectV1>, Brightness> pipeline;
  reid::Image image(640, 480, reid::PixelFormat::kGray8, 77);
  reid::Skeleton<reid::KinectV1> skeleton;
  for (int j = 0; j < 20; ++j) {
    skeleton.position[static_cast<std::size_t>(j)] = Eigen::Vector3f(0.f, 0.02f * static_cast<float>(j), 2.f);
    skeleton.state[static_cast<std::size_t>(j)] = reid::JointState::kTracked;
  }
  const auto ex = pipeline.extract(image.view(), skeleton, reid::PinholeCamera{});
  reid::flann::FlannGallery<float, reid::KinectV1> gallery;
  if (!ex.ok() || gallery.enrol(1, ex.signature) != reid::Status::kOk) return 1;
  const reid::IdentityScores scores = gallery.match(ex.signature);
  const bool ok = scores.status == reid::Status::kOk && scores.ids.size() == 1 && scores.ids[0] == 1 &&
                  scores.scores.size() == 1 && scores.scores[0] == 0.f;
  std::printf("consumer_flann: %s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
