// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "reid/core/assert.hpp"

namespace reid {

/// Pixel layout of an 8-bit image.
enum class PixelFormat : std::uint8_t { kGray8, kRGB8, kBGR8, kRGBA8, kBGRA8 };

// Everything that depends on the pixel format is in this block: channels(), rgb_offsets(),
// gray_from_rgb(), gray_of() and gray_row(). A new format is added here and nowhere else.

/// Channels of a pixel format.
[[nodiscard]] constexpr int channels(PixelFormat f) noexcept {
  switch (f) {
    case PixelFormat::kGray8:
      return 1;
    case PixelFormat::kRGB8:
    case PixelFormat::kBGR8:
      return 3;
    case PixelFormat::kRGBA8:
    case PixelFormat::kBGRA8:
      return 4;
  }
  return 0;
}

/// Byte offsets of the red, green and blue samples within one pixel (all 0 for grey).
struct RgbOffsets {
  int r = 0, g = 0, b = 0;
};

/// Where red, green and blue sit in a pixel of format f.
[[nodiscard]] constexpr RgbOffsets rgb_offsets(PixelFormat f) noexcept {
  switch (f) {
    case PixelFormat::kGray8:
      return {0, 0, 0};
    case PixelFormat::kRGB8:
    case PixelFormat::kRGBA8:
      return {0, 1, 2};
    case PixelFormat::kBGR8:
    case PixelFormat::kBGRA8:
      return {2, 1, 0};
  }
  return {};
}

/// Grey value with OpenCV 4.6's fixed-point BGR2GRAY / RGB2GRAY weights (0.299 R + 0.587 G +
/// 0.114 B in 15-bit fixed point; checked equal to cv::cvtColor on all 2^24 colours), so our
/// descriptors see the grey image OpenCV's see.
[[nodiscard]] constexpr std::uint8_t gray_from_rgb(unsigned r, unsigned g, unsigned b) noexcept {
  return static_cast<std::uint8_t>((r * 9798u + g * 19235u + b * 3735u + (1u << 14)) >> 15);
}

/// Grey value of the pixel of format f whose first byte is at p.
[[nodiscard]] constexpr std::uint8_t gray_of(const std::uint8_t* p, PixelFormat f) noexcept {
  if (f == PixelFormat::kGray8) return p[0];
  const RgbOffsets o = rgb_offsets(f);
  return gray_from_rgb(p[o.r], p[o.g], p[o.b]);
}

namespace detail {
/// gray_row for one colour layout known at compile time (so the loop vectorises).
template <int Ch, int R, int G, int B, class T>
inline void gray_row_of(const std::uint8_t* p, int n, T* out) noexcept {
  for (int k = 0; k < n; ++k, p += Ch) out[k] = static_cast<T>(gray_from_rgb(p[R], p[G], p[B]));
}
}  // namespace detail

/// Grey values (gray_from_rgb) of n consecutive pixels of format f, the first at p, into
/// out[0..n) (T: std::uint8_t or float). No bounds or border handling: p .. p + n pixels
/// must be readable.
template <class T>
inline void gray_row(const std::uint8_t* p, PixelFormat f, int n, T* out) noexcept {
  constexpr auto kRgb = rgb_offsets(PixelFormat::kRGB8);
  constexpr auto kBgr = rgb_offsets(PixelFormat::kBGR8);
  switch (f) {
    case PixelFormat::kGray8:
      for (int k = 0; k < n; ++k) out[k] = static_cast<T>(p[k]);
      return;
    case PixelFormat::kRGB8:
      return detail::gray_row_of<3, kRgb.r, kRgb.g, kRgb.b>(p, n, out);
    case PixelFormat::kBGR8:
      return detail::gray_row_of<3, kBgr.r, kBgr.g, kBgr.b>(p, n, out);
    case PixelFormat::kRGBA8:
      return detail::gray_row_of<4, kRgb.r, kRgb.g, kRgb.b>(p, n, out);
    case PixelFormat::kBGRA8:
      return detail::gray_row_of<4, kBgr.r, kBgr.g, kBgr.b>(p, n, out);
  }
}

/// A non-owning view of an 8-bit image (grey or colour), row-major with a byte stride.
/// This is all a descriptor policy sees: it needs no OpenCV unless it wraps OpenCV.
/// Thread safety: a view only reads, so any number of threads may read through it at once,
/// as long as nobody writes the pixels meanwhile (the pixels must outlive the view).
struct ImageView {
  const std::uint8_t* data = nullptr;
  int width = 0, height = 0;
  std::ptrdiff_t stride = 0;  ///< bytes from one row to the next
  PixelFormat format = PixelFormat::kGray8;

  ImageView() = default;
  ImageView(const std::uint8_t* d, int w, int h, PixelFormat f, std::ptrdiff_t s = 0) noexcept
      : data(d), width(w), height(h), stride(s ? s : static_cast<std::ptrdiff_t>(w) * reid::channels(f)), format(f) {}

  [[nodiscard]] bool empty() const noexcept { return data == nullptr || width <= 0 || height <= 0; }
  [[nodiscard]] int channels() const noexcept { return reid::channels(format); }
  [[nodiscard]] bool is_colour() const noexcept { return channels() >= 3; }
  [[nodiscard]] const std::uint8_t* row(int y) const noexcept { return data + static_cast<std::ptrdiff_t>(y) * stride; }
  [[nodiscard]] const std::uint8_t* pixel(int x, int y) const noexcept {
    return row(y) + static_cast<std::ptrdiff_t>(x) * channels();
  }

  /// Grey value of pixel (x, y) (reid::gray_from_rgb: OpenCV's BGR2GRAY / RGB2GRAY weights).
  [[nodiscard]] std::uint8_t gray(int x, int y) const noexcept { return gray_of(pixel(x, y), format); }

  /// Grey values of pixels x0 .. x0 + n - 1 of row y (all inside the image) into out.
  template <class T>
  void gray_row(int y, int x0, int n, T* out) const noexcept {
    reid::gray_row(pixel(x0, y), format, n, out);
  }

  /// Same as reid::gray_from_rgb (kept for existing callers).
  [[nodiscard]] static constexpr std::uint8_t gray_from_rgb(unsigned r, unsigned g, unsigned b) noexcept {
    return reid::gray_from_rgb(r, g, b);
  }
};

/// An owning 8-bit image, e.g. what the synthetic generator renders.
/// Thread safety: a plain value; const access is safe concurrently, writing the pixels needs
/// exclusive access; a view() stays valid while `pixels` is not resized.
struct Image {
  std::vector<std::uint8_t> pixels;
  int width = 0, height = 0;
  PixelFormat format = PixelFormat::kRGB8;

  Image() = default;
  Image(int w, int h, PixelFormat f, std::uint8_t fill = 0)
      : pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * static_cast<std::size_t>(reid::channels(f)),
               fill),
        width(w),
        height(h),
        format(f) {}

  [[nodiscard]] ImageView view() const noexcept { return {pixels.data(), width, height, format}; }
  [[nodiscard]] std::uint8_t* pixel(int x, int y) noexcept {
    return pixels.data() +
           (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) *
               static_cast<std::size_t>(reid::channels(format));
  }
  [[nodiscard]] bool empty() const noexcept { return pixels.empty(); }
};

/// An owning single-channel float image (depth in metres, 0 or NaN = no measurement).
/// Thread safety: a plain value; const access is safe concurrently, mutation needs exclusive
/// access.
struct DepthImage {
  std::vector<float> metres;
  int width = 0, height = 0;

  DepthImage() = default;
  DepthImage(int w, int h, float fill = 0.f)
      : metres(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), fill), width(w), height(h) {}
  [[nodiscard]] float at(int x, int y) const noexcept {
    return metres[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
  }
  [[nodiscard]] float& at(int x, int y) noexcept {
    return metres[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
  }
};

}  // namespace reid
