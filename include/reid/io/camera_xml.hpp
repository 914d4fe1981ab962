// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Camera files of uva-cv2-person-turn (NNNNNNNNNN_camera.xml): OpenCV FileStorage XML with
// `intrinsic` 3x3, `R` 3x3, `t` 3x1, each an opencv-matrix. The reading is in layers: the XML
// subset parser (io/xml.hpp: XmlNode, parse_xml, XmlLimits), OpenCV FileStorage matrices
// (io/opencv_storage.hpp: OpenCvMatrix, OpenCvStorage, parse_opencv_storage), and the camera
// (this header, which includes both, so every name it held before is still here).

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <istream>
#include <limits>
#include <string>
#include <string_view>

#include "reid/core/camera.hpp"
#include "reid/core/error.hpp"
#include "reid/io/detail/file.hpp"
#include "reid/io/opencv_storage.hpp"
#include "reid/io/text.hpp"
#include "reid/io/xml.hpp"

namespace reid::io {

/// A camera file: the pinhole camera of `intrinsic` and the frame's `R`, `t`. A plain value: const access is safe
/// from several threads; mutation needs exclusive access.
struct CameraXml {
  /// fx, fy, cx, cy from `intrinsic`; width x height are not in the file and keep the
  /// PinholeCamera defaults (640 x 480, right for these Kinect v1 frames); T_rgb_depth stays the
  /// identity (the depth images are registered to RGB).
  PinholeCamera camera;
  /// R and t as stored. Their meaning (camera or person motion relative to frame 0) is not
  /// documented by the data set; frame 0 has R = I.
  Eigen::Matrix3f R = Eigen::Matrix3f::Identity();
  Eigen::Vector3f t = Eigen::Vector3f::Zero();
};

/// Parses a camera file (see the top of this header). `intrinsic` must be 3x3 with zero skew and
/// last row (0 0 1) and fx, fy > 0; `R` 3x3 and a rotation (|R^T R - I| < 1e-3, det R > 0); `t`
/// 3x1 or 1x3. Values beyond float range are refused. Throws reid::Error(source, line, what),
/// also for a document beyond `limits`.
[[nodiscard]] inline CameraXml parse_camera_xml(std::string_view text,
                                                const std::string& source = std::string(kMemorySource),
                                                const XmlLimits& limits = {}) {
  const OpenCvStorage fs = parse_opencv_storage(text, source, limits);
  const auto get = [&](std::string_view name, int rows, int cols, bool either_way = false) -> const OpenCvMatrix& {
    if (const OpenCvMatrix* p = fs.find(name)) {
      const OpenCvMatrix& m = *p;
      if (!((m.rows == rows && m.cols == cols) || (either_way && m.rows == cols && m.cols == rows)))
        throw Error(source, m.line,
                    "matrix <" + m.name + "> is " + std::to_string(m.rows) + "x" + std::to_string(m.cols) +
                        ", expected " + std::to_string(rows) + "x" + std::to_string(cols));
      for (double v : m.data)
        if (std::fabs(v) > static_cast<double>(std::numeric_limits<float>::max()))
          throw Error(source, m.line, "matrix <" + m.name + ">: value out of float range");
      return m;
    }
    throw Error(source, fs.line, "<opencv_storage> has no opencv-matrix <" + std::string(name) + ">");
  };
  const OpenCvMatrix& K = get("intrinsic", 3, 3);
  const OpenCvMatrix& R = get("R", 3, 3);
  const OpenCvMatrix& t = get("t", 3, 1, true);
  if (K(0, 1) != 0.0) throw Error(source, K.line, "intrinsic has a non-zero skew K(0,1); PinholeCamera has none");
  if (K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0)
    throw Error(source, K.line, "intrinsic is not of the form [fx 0 cx; 0 fy cy; 0 0 1]");
  if (!(K(0, 0) > 0.0) || !(K(1, 1) > 0.0)) throw Error(source, K.line, "intrinsic focal lengths must be positive");
  CameraXml out;
  out.camera.fx = static_cast<float>(K(0, 0));
  out.camera.fy = static_cast<float>(K(1, 1));
  out.camera.cx = static_cast<float>(K(0, 2));
  out.camera.cy = static_cast<float>(K(1, 2));
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.R(r, c) = static_cast<float>(R(r, c));
  for (int i = 0; i < 3; ++i) out.t(i) = static_cast<float>(t.data[static_cast<std::size_t>(i)]);
  const float orth = (out.R.transpose() * out.R - Eigen::Matrix3f::Identity()).cwiseAbs().maxCoeff();
  if (!(orth < 1e-3f) || !(out.R.determinant() > 0.f))
    throw Error(source, R.line,
                "R is not a rotation matrix (max |R^T R - I| = " + std::to_string(orth) +
                    ", det = " + std::to_string(out.R.determinant()) + ")");
  return out;
}

/// parse_camera_xml over a stream (at most limits.max_bytes are read, in bounded pieces).
[[nodiscard]] inline CameraXml read_camera_xml(std::istream& in, const std::string& source = std::string(kMemorySource),
                                               const XmlLimits& limits = {}) {
  std::string text;
  detail::read_bounded_or_throw(in, text, source, limits.max_bytes, "XmlLimits::max_bytes");
  return parse_camera_xml(text, source, limits);
}

/// parse_camera_xml over a file. Throws reid::Error(path, 0, "cannot open ...") when it cannot.
[[nodiscard]] inline CameraXml read_camera_xml(const std::filesystem::path& path, const XmlLimits& limits = {}) {
  auto in = open_input(path);
  return read_camera_xml(in, path.string(), limits);
}

}  // namespace reid::io
