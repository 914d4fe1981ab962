// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// OpenCV FileStorage XML (the <opencv_storage> root and its opencv-matrix nodes: rows, cols, dt,
// data), read with reid's own XML subset parser (io/xml.hpp): no OpenCV needed.

#include <cmath>
#include <cstddef>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/io/text.hpp"
#include "reid/io/xml.hpp"

namespace reid::io {

/// An OpenCV FileStorage matrix (<name type_id="opencv-matrix"> rows, cols, dt, data), row-major.
/// A plain value: const access is safe
/// from several threads; mutation needs exclusive access.
struct OpenCvMatrix {
  std::string name;
  int rows = 0, cols = 0;
  char dt = 'f';             ///< element type letter: u c w s i f d
  std::vector<double> data;  ///< rows * cols values, row-major
  std::size_t line = 0;      ///< line of the start tag
  [[nodiscard]] double operator()(int r, int c) const noexcept {
    return data[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)];
  }
};

/// The matrices directly under <opencv_storage>, in file order. A plain value: const access is safe
/// from several threads; mutation needs exclusive access.
struct OpenCvStorage {
  std::size_t line = 0;  ///< line of <opencv_storage>
  std::vector<OpenCvMatrix> matrices;
  /// The matrix called `name`, or nullptr.
  [[nodiscard]] const OpenCvMatrix* find(std::string_view name) const noexcept {
    for (const auto& m : matrices)
      if (m.name == name) return &m;
    return nullptr;
  }
};

/// Parses the matrices directly under <opencv_storage> (other top-level nodes are skipped).
/// Values must be finite. Throws reid::Error(source, line, what) for malformed XML, another root,
/// a matrix without rows/cols/dt/data, bad sizes (1..65536 each), an unsupported or multi-channel
/// dt, a data count other than rows * cols, a non-numeric or non-finite value, a name used twice,
/// or a document beyond `limits`.
[[nodiscard]] inline OpenCvStorage parse_opencv_storage(std::string_view text,
                                                        const std::string& source = std::string(kMemorySource),
                                                        const XmlLimits& limits = {}) {
  const XmlNode root = parse_xml(text, source, limits);
  if (root.name != "opencv_storage")
    throw Error(source, root.line, "root element is <" + root.name + ">, expected <opencv_storage>");
  OpenCvStorage out;
  out.line = root.line;
  std::set<std::string_view> names;  // a set, not out.find: thousands of matrices must not be quadratic
  for (const XmlNode& n : root.children) {
    const auto type = n.attribute("type_id");
    if (!type || *type != "opencv-matrix") continue;
    if (!names.insert(n.name).second) throw Error(source, n.line, "matrix <" + n.name + "> appears twice");
    const auto field = [&](const char* f) -> const XmlNode& {
      const XmlNode* c = n.child(f);
      if (!c) throw Error(source, n.line, "matrix <" + n.name + "> has no <" + f + ">");
      return *c;
    };
    const auto size = [&](const char* f) {
      const XmlNode& c = field(f);
      const auto v = detail::to_int(detail::trim(c.text), 1, 65536);
      if (!v)
        throw Error(source, c.line,
                    "matrix <" + n.name + ">: <" + f + "> must be an integer in 1..65536, found " +
                        detail::quote(detail::trim(c.text)));
      return static_cast<int>(*v);
    };
    OpenCvMatrix m;
    m.name = n.name;
    m.line = n.line;
    m.rows = size("rows");
    m.cols = size("cols");
    {
      const XmlNode& c = field("dt");
      std::string_view dt = detail::trim(c.text);
      if (dt.size() == 2 && dt[0] == '1') dt.remove_prefix(1);
      if (dt.size() != 1 || std::string_view("ucwsifd").find(dt[0]) == std::string_view::npos)
        throw Error(
            source, c.line,
            "matrix <" + n.name + ">: unsupported dt " + detail::quote(dt) + " (single-channel u, c, w, s, i, f or d)");
      m.dt = dt[0];
    }
    const XmlNode& d = field("data");
    const std::size_t want = static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.cols);
    // Values are parsed as they are met and never more than rows * cols of them are kept, so
    // the allocation is bounded by the input, whatever rows and cols claim.
    std::size_t line = d.text_line ? d.text_line : d.line;
    const std::string_view s = d.text;
    std::size_t i = 0;
    while (i < s.size()) {
      const char c = s[i];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
        if (c == '\n') ++line;
        ++i;
        continue;
      }
      const std::size_t b = i;
      while (i < s.size() && s[i] != ' ' && s[i] != '\t' && s[i] != '\r' && s[i] != '\n') ++i;
      const std::string_view tok = s.substr(b, i - b);
      if (m.data.size() == want)
        throw Error(source, line,
                    "matrix <" + n.name + ">: more than rows * cols = " + std::to_string(want) + " values");
      const auto v = detail::to_double(tok);
      if (!v) throw Error(source, line, "matrix <" + n.name + ">: not a number: " + detail::quote(tok));
      if (!std::isfinite(*v))
        throw Error(source, line, "matrix <" + n.name + ">: non-finite value " + detail::quote(tok));
      m.data.push_back(*v);
    }
    if (m.data.size() < want)
      throw Error(source, d.line,
                  "matrix <" + n.name + ">: " + std::to_string(m.data.size()) +
                      " values, expected rows * cols = " + std::to_string(want));
    out.matrices.push_back(std::move(m));
  }
  return out;
}

}  // namespace reid::io
