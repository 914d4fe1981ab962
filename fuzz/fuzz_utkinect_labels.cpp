// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// libFuzzer target: UTKinect action labels (reid::io::parse_utkinect_labels).
// Only reid::Error may escape the parser; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_limits.hpp"
#include "reid/io/utkinect.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto labels = reid::io::parse_utkinect_labels(text);
    if (labels.empty()) __builtin_trap();
    for (const auto& b : labels) {
      if (b.actions.empty()) __builtin_trap();
      for (const auto& a : b.actions) {
        if (a.name.empty()) __builtin_trap();
        if (a.start && a.end && *a.start > *a.end) __builtin_trap();
      }
    }
  } catch (const reid::Error& e) {
    if (e.line() == 0 || e.file() != "<memory>" || std::string_view(e.what()).size() > 1024) __builtin_trap();
  }
  // Second pass under tight limits: a success must be a success under the defaults too.
  try {
    const auto labels = reid::io::parse_utkinect_labels(text, "<memory>", reid_fuzz::tight_text_limits());
    std::size_t rows = 0;
    for (const auto& b : labels) rows += 1 + b.actions.size();
    if (rows > 3 || reid::io::parse_utkinect_labels(text).size() != labels.size()) __builtin_trap();
  } catch (const reid::Error& e) {
    reid_fuzz::check_text_error(e);
  }
  return 0;
}
