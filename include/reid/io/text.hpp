// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The pieces every text reader of reid::io shares: a bounded line reader that counts lines and
// turns every problem into a reid::Error naming the source and the line, locale-independent
// number parsing, and opening a file with a readable error. Hostile input never makes these
// allocate more than one line of at most TextLimits::max_line_bytes, crash or print, and an
// endless input (a pipe, /dev/zero, endless blank lines) ends in a reid::Error naming the limit.

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/io/detail/file.hpp"
#include "reid/io/detail/quote.hpp"

namespace reid::io {

/// Source name used in errors when parsing from memory (a string or a stream without a file).
inline constexpr std::string_view kMemorySource = "<memory>";
/// Default longest accepted line, in bytes (the longest real line, UTKinect, is 642 bytes).
inline constexpr std::size_t kMaxLineLength = std::size_t{1} << 16;
/// Default most lines read from one input, blank ones included (the longest real file,
/// UTKinect joints_s09_e01.txt, has 1389).
inline constexpr std::size_t kMaxTextLines = std::size_t{1} << 22;
/// Default most bytes read from one input (the largest real text file is under 1 MiB).
inline constexpr std::uint64_t kMaxTextBytes = std::uint64_t{1} << 30;
/// Default most records (skeleton rows, manifest entries, action labels) one reader returns:
/// 262144 skeleton rows are 2.4 hours at 30 Hz.
inline constexpr std::size_t kMaxTextRows = std::size_t{1} << 18;

/// The limits every text reader of reid::io enforces, so that no input (an endless stream of
/// valid rows or of blank lines, a binary file, /dev/zero) grows memory or time without bound.
/// Exceeding one is a reid::Error naming the source, the line, the limit and this setting.
/// A plain value.
struct TextLimits {
  std::size_t max_line_bytes = kMaxLineLength;  ///< longest line, in bytes without its line end
  std::size_t max_lines = kMaxTextLines;        ///< most lines read, blank ones included (bounds the time)
  std::uint64_t max_bytes = kMaxTextBytes;      ///< most bytes read (bounds the time of long lines)
  std::size_t max_rows = kMaxTextRows;          ///< most records returned (bounds the memory)
};

namespace detail {

[[nodiscard]] constexpr bool is_space(char c) noexcept { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }

/// `s` without leading and trailing blanks (space, tab, \v, \f).
[[nodiscard]] constexpr std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// Whitespace-separated tokens of a line (at most `limit`; one more than `limit` tells that
/// the line has too many, without storing an unbounded number of views).
[[nodiscard]] inline std::vector<std::string_view> split_ws(std::string_view s, std::size_t limit) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size() && out.size() <= limit) {
    while (i < s.size() && is_space(s[i])) ++i;
    if (i == s.size()) break;
    const std::size_t b = i;
    while (i < s.size() && !is_space(s[i])) ++i;
    out.push_back(s.substr(b, i - b));
  }
  return out;
}

/// Fields of a line separated by `sep`, each trimmed (at most `limit` + 1, as split_ws).
[[nodiscard]] inline std::vector<std::string_view> split_fields(std::string_view s, char sep, std::size_t limit) {
  std::vector<std::string_view> out;
  std::size_t b = 0;
  while (out.size() <= limit) {
    const std::size_t e = s.find(sep, b);
    out.push_back(trim(s.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b)));
    if (e == std::string_view::npos) break;
    b = e + 1;
  }
  return out;
}

/// A decimal number in the C locale ("1", "-0.5", "525.", "6.2e-001", "nan", "inf"); one leading
/// '+' is accepted. Empty when the token is not entirely a number or is out of double range.
[[nodiscard]] inline std::optional<double> to_double(std::string_view t) noexcept {
  if (t.size() >= 2 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
  if (t.empty()) return std::nullopt;
  double v = 0.0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v, std::chars_format::general);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

/// A decimal integer in [lo, hi] (no sign other than a leading '-' or '+', no fraction).
[[nodiscard]] inline std::optional<std::int64_t> to_int(std::string_view t, std::int64_t lo, std::int64_t hi) noexcept {
  if (t.size() >= 2 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
  if (t.empty()) return std::nullopt;
  std::int64_t v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v, 10);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size() || v < lo || v > hi) return std::nullopt;
  return v;
}

/// True when `s` is exactly `n` decimal digits (n == 0: one or more).
[[nodiscard]] constexpr bool all_digits(std::string_view s, std::size_t n = 0) noexcept {
  if (s.empty() || (n != 0 && s.size() != n)) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

/// The value of a string of at most 9 decimal digits (precondition: all_digits).
[[nodiscard]] constexpr int digits_value(std::string_view s) noexcept {
  int v = 0;
  for (char c : s) v = v * 10 + (c - '0');
  return v;
}

/// ASCII case-insensitive equality.
[[nodiscard]] constexpr bool iequals(std::string_view a, std::string_view b) noexcept {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

/// The last component of a path given as text ("a/b/c.csv" -> "c.csv"; '/' and '\\' separate).
[[nodiscard]] constexpr std::string_view file_name_of(std::string_view p) noexcept {
  const std::size_t s = p.find_last_of("/\\");
  return s == std::string_view::npos ? p : p.substr(s + 1);
}

}  // namespace detail

/// Opens `path` for reading (binary mode, so CR bytes reach the parsers, which accept CRLF).
/// Throws reid::Error(path, 0, "cannot open ...") when it is absent, a directory or unreadable,
/// and reid::Error(path with \x00, 0, "the path holds a NUL byte ...") for an embedded NUL.
[[nodiscard]] inline std::ifstream open_input(const std::filesystem::path& path) {
  detail::refuse_nul(path);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(path.string(), 0, "cannot open: is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const bool exists = std::filesystem::exists(path, ec);
    throw Error(path.string(), 0, exists ? "cannot open for reading (permission?)" : "cannot open: no such file");
  }
  return in;
}

/// Reads a text stream line by line, bounded by TextLimits: a line longer than max_line_bytes is
/// an error, not an allocation; more than max_lines lines or max_bytes bytes is an error, not an
/// endless loop; count_row() refuses more than max_rows records. Accepts LF and CRLF line ends
/// and a UTF-8 byte-order mark on line 1. Every error it raises names the source and the 1-based
/// number of the current line. Not thread-safe: one reader per stream and thread.
class LineReader {
 public:
  /// Reads `in` under `limits`; `source` names it in errors.
  LineReader(std::istream& in, std::string source, const TextLimits& limits)
      : in_(in), source_(std::move(source)), limits_(limits) {}
  /// Reads `in` under the default limits, with lines of at most `max_line` bytes.
  explicit LineReader(std::istream& in, std::string source = std::string(kMemorySource),
                      std::size_t max_line = kMaxLineLength)
      : LineReader(in, std::move(source), TextLimits{max_line}) {}

  /// Reads the next line; false at the end of the input (number() is then the line that would
  /// have come next, so "empty file" is reported at line 1).
  bool next() {
    line_.clear();
    ++number_;
    std::streambuf* buf = in_.rdbuf();
    if (buf == nullptr) return false;
    using Traits = std::char_traits<char>;
    bool any = false;
    for (;;) {
      const Traits::int_type c = buf->sbumpc();
      if (Traits::eq_int_type(c, Traits::eof())) {
        missing_newline_ = any;
        if (!any) return false;
        break;
      }
      if (!any && number_ > limits_.max_lines)
        fail("more than " + std::to_string(limits_.max_lines) +
             " lines (TextLimits::max_lines; pass a larger limit to read longer input)");
      any = true;
      if (++bytes_ > limits_.max_bytes)
        fail("more than " + std::to_string(limits_.max_bytes) +
             " bytes (TextLimits::max_bytes; pass a larger limit to read longer input)");
      const char ch = Traits::to_char_type(c);
      if (ch == '\n') break;
      if (line_.size() >= limits_.max_line_bytes)
        fail("line longer than " + std::to_string(limits_.max_line_bytes) +
             " bytes (not a text file of this kind? TextLimits::max_line_bytes raises the limit)");
      line_ += ch;
    }
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    if (number_ == 1 && line_.compare(0, 3, "\xEF\xBB\xBF") == 0) line_.erase(0, 3);
    return true;
  }

  /// The current line, without its line end.
  [[nodiscard]] std::string_view line() const noexcept { return line_; }
  /// 1-based number of the current line.
  [[nodiscard]] std::size_t number() const noexcept { return number_; }
  /// True when the current line is the last one and the input ended without a newline after it
  /// (a truncated file, when the line is also short).
  [[nodiscard]] bool missing_newline() const noexcept { return missing_newline_; }
  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  /// The limits this reader enforces.
  [[nodiscard]] const TextLimits& limits() const noexcept { return limits_; }

  /// Counts one more record of the reader's result; throws reid::Error(source, current line,
  /// what) when that makes more than TextLimits::max_rows. `what` names the records ("skeleton rows").
  void count_row(const char* what = "rows") {
    if (++rows_ > limits_.max_rows)
      fail("more than " + std::to_string(limits_.max_rows) + " " + what +
           " (TextLimits::max_rows; pass a larger limit to read more)");
  }

  /// Throws reid::Error(source, current line, what).
  [[noreturn]] void fail(const std::string& what) const { throw Error(source_, number_, what); }

  /// The current line's tokens (whitespace separated, or `sep`-separated and trimmed), checked
  /// to be exactly `n`; a short last line without a newline is reported as truncated.
  [[nodiscard]] std::vector<std::string_view> columns(std::size_t n, char sep = 0, const char* layout = "") const {
    auto t = sep == 0 ? detail::split_ws(line_, n) : detail::split_fields(line_, sep, n);
    if (t.size() != n) {
      std::string what =
          t.size() > n ? "too many columns: expected " + std::to_string(n) + ", found more"
                       : "wrong column count: expected " + std::to_string(n) + ", found " + std::to_string(t.size());
      if (*layout) what += std::string(" (") + layout + ")";
      if (t.size() < n && missing_newline_) what = "truncated line (file ends without a newline): " + what;
      fail(what);
    }
    return t;
  }

  /// A finite float in column `col` (1-based, for the message).
  [[nodiscard]] float finite_float(std::string_view token, std::size_t col) const {
    const auto v = detail::to_double(token);
    if (!v) fail("column " + std::to_string(col) + ": not a number: " + detail::quote(token));
    if (!std::isfinite(*v)) fail("column " + std::to_string(col) + ": non-finite value " + detail::quote(token));
    if (std::fabs(*v) > static_cast<double>(std::numeric_limits<float>::max()))
      fail("column " + std::to_string(col) + ": value out of float range: " + detail::quote(token));
    return static_cast<float>(*v);
  }

  /// An integer in [lo, hi] in column `col` (1-based, for the message).
  [[nodiscard]] std::int64_t integer(std::string_view token, std::size_t col, std::int64_t lo, std::int64_t hi) const {
    const auto v = detail::to_int(token, lo, hi);
    if (!v)
      fail("column " + std::to_string(col) + ": expected an integer in [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "], found " + detail::quote(token));
    return *v;
  }

 private:
  std::istream& in_;
  std::string source_;
  TextLimits limits_;
  std::string line_;
  std::size_t number_ = 0;
  std::uint64_t bytes_ = 0;
  std::size_t rows_ = 0;
  bool missing_newline_ = false;
};

}  // namespace reid::io
