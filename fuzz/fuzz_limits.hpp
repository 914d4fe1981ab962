// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Tight reader limits for the fuzz targets' second pass: small enough that the fuzzer reaches
// every limit check, and the invariant "a limit only turns successes into reid::Error": input
// that loads under the tight limits loads under the defaults too, with the same result.

#include <cstddef>
#include <string_view>

#include "reid/core/error.hpp"
#include "reid/io/text.hpp"
#include "reid/io/xml.hpp"

namespace reid_fuzz {

/// At most 3 records, 8 lines, 2 KiB, lines of 700 bytes (a UTKinect row is 642).
inline reid::io::TextLimits tight_text_limits() {
  reid::io::TextLimits l;
  l.max_rows = 3;
  l.max_lines = 8;
  l.max_bytes = 2048;
  l.max_line_bytes = 700;
  return l;
}

/// At most 12 elements, 3 levels, 4 KiB.
inline reid::io::XmlLimits tight_xml_limits() {
  reid::io::XmlLimits l;
  l.max_nodes = 12;
  l.max_depth = 3;
  l.max_bytes = 4096;
  return l;
}

/// Text readers' errors name "<memory>" and a 1-based line and never echo unbounded input.
inline void check_text_error(const reid::Error& e) {
  if (e.line() == 0 || e.file() != "<memory>" || std::string_view(e.what()).size() > 1024) __builtin_trap();
}

}  // namespace reid_fuzz
