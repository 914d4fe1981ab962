// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// What the extraction benchmarks share: the person whose joints are described, and the image.

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "reid/core/joint_set.hpp"
#include "reid/core/skeleton.hpp"

namespace reid::bench {

/// A standing person facing the camera at depth z (KinectV1 joints, depth frame, metres).
inline reid::Skeleton<reid::KinectV1> standing_person(float z) {
  using J = reid::KinectV1;
  reid::Skeleton<J> s;
  auto put = [&](int j, float x, float y, float dz = 0.f) {
    s.position[static_cast<std::size_t>(j)] = Eigen::Vector3f(x, y, z + dz);
    s.state[static_cast<std::size_t>(j)] = reid::JointState::kTracked;
  };
  put(J::kHipCenter, 0.f, 0.f);
  put(J::kSpine, 0.f, -0.22f);
  put(J::kShoulderCenter, 0.f, -0.50f);
  put(J::kHead, 0.f, -0.70f);
  for (int side = -1; side <= 1; side += 2) {
    const bool left = side < 0;
    const float sx = static_cast<float>(side);
    put(left ? J::kShoulderLeft : J::kShoulderRight, 0.19f * sx, -0.46f, 0.02f);
    put(left ? J::kElbowLeft : J::kElbowRight, 0.25f * sx, -0.20f, 0.03f);
    put(left ? J::kWristLeft : J::kWristRight, 0.28f * sx, 0.03f, 0.f);
    put(left ? J::kHandLeft : J::kHandRight, 0.29f * sx, 0.11f, -0.02f);
    put(left ? J::kHipLeft : J::kHipRight, 0.10f * sx, 0.04f);
    put(left ? J::kKneeLeft : J::kKneeRight, 0.11f * sx, 0.44f, -0.03f);
    put(left ? J::kAnkleLeft : J::kAnkleRight, 0.12f * sx, 0.80f, 0.f);
    put(left ? J::kFootLeft : J::kFootRight, 0.12f * sx, 0.85f, -0.08f);
  }
  return s;
}

/// A deterministic BGR texture: value noise at 4, 16 and 64 px plus coarse gradients.
inline cv::Mat procedural_bgr(int w, int h) {
  cv::Mat img(h, w, CV_8UC3);
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  auto next = [&] {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
  };
  const int cells[3] = {4, 16, 64};
  std::vector<std::vector<double>> grids;
  for (const int c : cells) {
    std::vector<double> g(static_cast<std::size_t>((w / c + 2) * (h / c + 2) * 3));
    for (double& v : g) v = next() * 2.0 - 1.0;
    grids.push_back(std::move(g));
  }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int ch = 0; ch < 3; ++ch) {
        double v = 60.0 + 120.0 * (x + y) / (w + h);
        for (int s = 0; s < 3; ++s) {
          const int c = cells[s], gw = w / c + 2;
          const double fx = static_cast<double>(x) / c, fy = static_cast<double>(y) / c;
          const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
          const double tx = fx - x0, ty = fy - y0;
          auto at = [&](int gx, int gy) {
            return grids[static_cast<std::size_t>(s)]
                        [static_cast<std::size_t>(gy * gw + gx) * 3 + static_cast<std::size_t>(ch)];
          };
          v += 40.0 * ((at(x0, y0) * (1 - tx) + at(x0 + 1, y0) * tx) * (1 - ty) +
                       (at(x0, y0 + 1) * (1 - tx) + at(x0 + 1, y0 + 1) * tx) * ty);
        }
        img.at<cv::Vec3b>(y, x)[ch] = cv::saturate_cast<std::uint8_t>(v);
      }
  return img;
}

/// The real frame (resized to w x h) when present, else the procedural texture.
inline cv::Mat bench_image(int w, int h) {
  const std::filesystem::path p = std::filesystem::path(REID_DATA_DIR) / "uva-cv2-person-turn" / "0000000000.jpg";
  cv::Mat img = std::filesystem::exists(p) ? cv::imread(p.string(), cv::IMREAD_COLOR) : cv::Mat();
  if (img.empty()) return procedural_bgr(w, h);
  if (img.cols != w || img.rows != h) cv::resize(img, img, cv::Size(w, h), 0, 0, cv::INTER_LINEAR);
  return img;
}

}  // namespace reid::bench
