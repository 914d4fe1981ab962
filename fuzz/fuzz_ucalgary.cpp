// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// libFuzzer target: UCalgary GeometricPositions CSV (reid::io::parse_ucalgary_positions).
// Only reid::Error may escape the parser; anything else is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_limits.hpp"
#include "reid/io/ucalgary.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto frames = reid::io::parse_ucalgary_positions(text);
    if (frames.empty()) __builtin_trap();
    for (const auto& f : frames) {
      for (int j = 0; j < reid::UCalgary18::kCount; ++j)
        if (!f.skeleton.tracked(j) || !f.skeleton.has_position(j)) __builtin_trap();
      for (float x : f.extras)
        if (!std::isfinite(x)) __builtin_trap();
    }
  } catch (const reid::Error& e) {
    if (e.line() == 0 || e.file() != "<memory>" || std::string_view(e.what()).size() > 1024) __builtin_trap();
  }
  // Second pass under tight limits: a success must be a success under the defaults too.
  try {
    const auto frames = reid::io::parse_ucalgary_positions(text, "<memory>", reid_fuzz::tight_text_limits());
    if (frames.size() > 3 || reid::io::parse_ucalgary_positions(text).size() != frames.size()) __builtin_trap();
  } catch (const reid::Error& e) {
    reid_fuzz::check_text_error(e);
  }
  return 0;
}
