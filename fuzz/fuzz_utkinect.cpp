// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// libFuzzer target: UTKinect joint files (reid::io::parse_utkinect_joints) and their names.
// Only reid::Error may escape the parser; anything else (another exception, a sanitizer report,
// a broken invariant below) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_limits.hpp"
#include "reid/io/utkinect.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto frames = reid::io::parse_utkinect_joints(text);
    if (frames.empty()) __builtin_trap();
    for (const auto& f : frames) {
      if (f.frame < 0) __builtin_trap();
      for (int j = 0; j < reid::KinectV1::kCount; ++j)
        if (!f.skeleton.tracked(j) || !f.skeleton.has_position(j)) __builtin_trap();
    }
  } catch (const reid::Error& e) {
    // Text readers always name the source and a 1-based line, and never echo unbounded input.
    if (e.line() == 0 || e.file() != "<memory>" || std::string_view(e.what()).size() > 1024) __builtin_trap();
  }
  // Second pass under tight limits: a success must be a success under the defaults too.
  try {
    const auto frames = reid::io::parse_utkinect_joints(text, "<memory>", reid_fuzz::tight_text_limits());
    if (frames.size() > 3 || reid::io::parse_utkinect_joints(text).size() != frames.size()) __builtin_trap();
  } catch (const reid::Error& e) {
    reid_fuzz::check_text_error(e);
  }
  if (const auto s = reid::io::parse_utkinect_joints_name(text)) {
    if (s->subject < 0 || s->session < 0) __builtin_trap();
  }
  return 0;
}
