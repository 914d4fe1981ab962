// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Making untrusted bytes safe to show in an error message (shared by the text, XML and binary
// readers of reid::io).

#include <cstddef>
#include <string>
#include <string_view>

namespace reid::io::detail {

/// `s` with printable ASCII kept and every other byte (and '\\', '\'') as \xNN, at most `max`
/// bytes of it ("..." marks the cut).
[[nodiscard]] inline std::string escape(std::string_view s, std::size_t max) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < s.size() && i < max; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\' && c != '\'') {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15u];
    }
  }
  if (s.size() > max) out += "...";
  return out;
}

/// `s` made safe to quote in an error: escape(s, max) between single quotes.
[[nodiscard]] inline std::string quote(std::string_view s, std::size_t max = 40) { return "'" + escape(s, max) + "'"; }

}  // namespace reid::io::detail
