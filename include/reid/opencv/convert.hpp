// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// OpenCV adapter: zero-copy conversions between cv::Mat and reid::ImageView, and OpenCV's own
// colour conversions of a view (the pixel-format switch of the OpenCV side, in one place).
//
// Namespace: the OpenCV adapters live in reid::opencv (their folder). reid::cv_adapter is the
// old name, kept as an alias (see below). OpenCV's own namespace is ::cv.

#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "reid/core/image_view.hpp"

namespace reid {
namespace opencv {}
/// Deprecated: the old name of reid::opencv, kept so that existing code compiles. New code
/// writes reid::opencv. (No [[deprecated]] attribute: C++17 allows none on a namespace alias.)
namespace cv_adapter = opencv;
}  // namespace reid

namespace reid::opencv {

/// A view of an 8-bit cv::Mat (1, 3 or 4 channels; colour is taken as BGR/BGRA, OpenCV's
/// convention). Empty when the Mat is empty or not 8-bit with 1, 3 or 4 channels.
[[nodiscard]] inline std::optional<ImageView> view_of(const cv::Mat& m) noexcept {
  if (m.empty() || m.depth() != CV_8U) return std::nullopt;
  PixelFormat f;
  switch (m.channels()) {
    case 1:
      f = PixelFormat::kGray8;
      break;
    case 3:
      f = PixelFormat::kBGR8;
      break;
    case 4:
      f = PixelFormat::kBGRA8;
      break;
    default:
      return std::nullopt;
  }
  return ImageView(m.data, m.cols, m.rows, f, static_cast<std::ptrdiff_t>(m.step[0]));
}

/// A cv::Mat header over the view's pixels (no copy; the channel order stays the view's).
[[nodiscard]] inline cv::Mat mat_of(const ImageView& v) {
  if (v.empty()) return {};
  return cv::Mat(v.height, v.width, CV_8UC(v.channels()), const_cast<std::uint8_t*>(v.data),
                 static_cast<std::size_t>(v.stride));
}

/// The cv::cvtColor codes that turn a pixel format into grey and into the BGR order OpenCV
/// expects (-1: no conversion; grey stays grey for to_bgr).
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
struct CvColourCodes {
  int to_gray = -1, to_bgr = -1;
};
[[nodiscard]] constexpr CvColourCodes cv_colour_codes(PixelFormat f) noexcept {
  switch (f) {
    case PixelFormat::kGray8:
      return {-1, -1};
    case PixelFormat::kRGB8:
      return {cv::COLOR_RGB2GRAY, cv::COLOR_RGB2BGR};
    case PixelFormat::kBGR8:
      return {cv::COLOR_BGR2GRAY, -1};
    case PixelFormat::kRGBA8:
      return {cv::COLOR_RGBA2GRAY, cv::COLOR_RGBA2BGR};
    case PixelFormat::kBGRA8:
      return {cv::COLOR_BGRA2GRAY, cv::COLOR_BGRA2BGR};
  }
  return {};
}

/// OpenCV's grey image of `m`, whose pixels have format `f` (cv::cvtColor's fixed-point
/// weights, which reid::gray_from_rgb reproduces): a header of `m` itself for grey input,
/// else written to `out` (reused when it has the size already) and returned.
inline cv::Mat cv_gray(const cv::Mat& m, PixelFormat f, cv::Mat& out) {
  const int code = cv_colour_codes(f).to_gray;
  if (code < 0) return m;
  cv::cvtColor(m, out, code);
  return out;
}

/// An owned BGR (or grey) copy of a view, in the channel order OpenCV functions expect.
[[nodiscard]] inline cv::Mat bgr_copy(const ImageView& v) {
  if (v.empty()) return {};
  const cv::Mat m = mat_of(v);
  const int code = cv_colour_codes(v.format).to_bgr;
  if (code < 0) return m.clone();
  cv::Mat out;
  cv::cvtColor(m, out, code);
  return out;
}

}  // namespace reid::opencv
