// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// A downstream program using the OpenCV component.
#include <cstdio>

#include "reid/opencv/convert.hpp"

int main() {
  cv::Mat m(48, 64, CV_8UC3, cv::Scalar(10, 20, 30));
  const auto v = reid::opencv::view_of(m);
  const bool ok = v && v->width == 64 && v->format == reid::PixelFormat::kBGR8 && v->pixel(3, 4)[2] == 30;
  std::printf("consumer_opencv: %s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
