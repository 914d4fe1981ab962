// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// libFuzzer target: the manifest.csv readers of caviar4reid/ and viper/ (the same bytes go to both).
// Only reid::Error may escape the parsers; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_limits.hpp"
#include "reid/io/crops.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto check = [](const reid::Error& e) {
    if (e.line() == 0 || e.file() != "<memory>" || std::string_view(e.what()).size() > 1024) __builtin_trap();
  };
  try {
    for (const auto& e : reid::io::parse_caviar_manifest(text))
      if (e.file.empty() || e.crop.view < 1 || e.crop.view > e.views_of_person) __builtin_trap();
  } catch (const reid::Error& e) {
    check(e);
  }
  try {
    for (const auto& e : reid::io::parse_viper_manifest(text))
      if (e.file.empty() || e.crop.camera < 1 || e.crop.camera > 2) __builtin_trap();
  } catch (const reid::Error& e) {
    check(e);
  }
  // Second pass under tight limits: a success must be a success under the defaults too.
  const auto tight = reid_fuzz::tight_text_limits();
  try {
    const auto rows = reid::io::parse_caviar_manifest(text, "<memory>", tight);
    if (rows.size() > 3 || reid::io::parse_caviar_manifest(text).size() != rows.size()) __builtin_trap();
  } catch (const reid::Error& e) {
    check(e);
  }
  try {
    const auto rows = reid::io::parse_viper_manifest(text, "<memory>", tight);
    if (rows.size() > 3 || reid::io::parse_viper_manifest(text).size() != rows.size()) __builtin_trap();
  } catch (const reid::Error& e) {
    check(e);
  }
  return 0;
}
