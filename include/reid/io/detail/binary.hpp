// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The binary encoding under reid's file formats (io/gallery_file.hpp): little-endian integers and
// IEEE-754 binary32 floats, length-prefixed printable names, the FNV-1a 64 checksum. Reading never
// goes past the bytes it was given: every overrun is a reid::Error naming the field.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>

#include "reid/core/assert.hpp"
#include "reid/core/error.hpp"
#include "reid/io/detail/quote.hpp"

namespace reid::io::detail {

inline constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;
inline constexpr std::uint64_t kFnvPrime = 1099511628211ull;

/// FNV-1a 64 of `bytes`, continuing from `h`.
[[nodiscard]] constexpr std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = kFnvOffset) noexcept {
  for (char c : bytes) {
    h ^= static_cast<std::uint8_t>(c);
    h *= kFnvPrime;
  }
  return h;
}

/// Appends little-endian integers and floats to a byte string. Not thread-safe (one writer per thread).
class ByteWriter {
 public:
  void u8(std::uint8_t v) { out_ += static_cast<char>(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void i32(std::int32_t v) { le(static_cast<std::uint32_t>(v), 4); }
  void i64(std::int64_t v) { le(static_cast<std::uint64_t>(v), 8); }
  void f32(float v) {
    static_assert(std::numeric_limits<float>::is_iec559 && sizeof(float) == 4,
                  "reid: gallery files need IEEE-754 floats");
    std::uint32_t b = 0;
    std::memcpy(&b, &v, 4);
    u32(b);
  }
  /// A u16 length and the bytes (the caller keeps the length within what the reader allows).
  void str(std::string_view s) {
    u16(static_cast<std::uint16_t>(s.size()));
    out_.append(s);
  }
  /// Four ASCII characters as they are (a section tag).
  void tag(std::string_view t) { out_.append(t.substr(0, 4)); }
  [[nodiscard]] std::string& bytes() noexcept { return out_; }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_ += static_cast<char>(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::string out_;
};

/// Reads little-endian values from bytes; every overrun is a reid::Error naming the field and the
/// byte offset. Holds views of the bytes and of the source name, which must outlive it; not
/// thread-safe (one reader per thread).
class ByteReader {
 public:
  ByteReader(std::string_view b, const std::string& source) : b_(b), source_(source) {}
  [[nodiscard]] std::size_t pos() const noexcept { return pos_; }
  [[nodiscard]] std::size_t left() const noexcept { return b_.size() - pos_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(source_, 0, "at byte " + std::to_string(pos_) + ": " + what);
  }
  /// An n-byte little-endian unsigned integer, 1 <= n <= 8.
  std::uint64_t le(int n, const char* what) {
    REID_CHECK(n >= 1 && n <= 8, "ByteReader::le reads 1 to 8 bytes");
    need(static_cast<std::size_t>(n), what);
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i)
      v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(b_[pos_ + static_cast<std::size_t>(i)])) << (8 * i);
    pos_ += static_cast<std::size_t>(n);
    return v;
  }
  void skip(std::size_t n, const char* what) {
    need(n, what);
    pos_ += n;
  }
  std::uint8_t u8(const char* what) { return static_cast<std::uint8_t>(le(1, what)); }
  std::uint32_t u32(const char* what) { return static_cast<std::uint32_t>(le(4, what)); }
  std::uint64_t u64(const char* what) { return le(8, what); }
  std::int32_t i32(const char* what) {
    const std::uint32_t u = u32(what);
    std::int32_t v = 0;
    std::memcpy(&v, &u, 4);  // two's complement, without implementation-defined conversions
    return v;
  }
  std::int64_t i64(const char* what) {
    const std::uint64_t u = u64(what);
    std::int64_t v = 0;
    std::memcpy(&v, &u, 8);
    return v;
  }
  float f32(const char* what) {
    const std::uint32_t u = u32(what);
    float v = 0.f;
    std::memcpy(&v, &u, 4);
    return v;
  }
  /// A u16 length (at most `max_len`, 0 only when `allow_empty`) and that many bytes: printable
  /// ASCII, or with `utf8` any byte but the C0 controls and DEL (names of people).
  std::string str(const char* what, bool allow_empty, std::size_t max_len = 255, bool utf8 = false) {
    const auto n = static_cast<std::size_t>(le(2, what));
    if (n > max_len || (n == 0 && !allow_empty))
      fail(std::string(what) + ": length " + std::to_string(n) + " (expected " + (allow_empty ? "0" : "1") + ".." +
           std::to_string(max_len) + ")");
    need(n, what);
    std::string s(b_.substr(pos_, n));
    for (char c : s) {
      const auto u = static_cast<unsigned char>(c);
      if (u < 0x20 || u == 0x7f || (!utf8 && u > 0x7e))
        fail(std::string(what) + ": " + (utf8 ? "a control character in " : "not printable ASCII: ") + quote(s));
    }
    pos_ += n;
    return s;
  }
  /// The next `n` bytes as a view (bounds-checked).
  std::string_view view(std::size_t n, const char* what) {
    need(n, what);
    const std::string_view v = b_.substr(pos_, n);
    pos_ += n;
    return v;
  }

 private:
  void need(std::size_t n, const char* what) const {
    if (left() < n)
      fail(std::string("truncated: ") + what + " needs " + std::to_string(n) + " bytes, " + std::to_string(left()) +
           " left");
  }
  std::string_view b_;
  const std::string& source_;
  std::size_t pos_ = 0;
};

/// Whether ByteReader::str(what, allow_empty, max_len, utf8) would read `s` back.
[[nodiscard]] inline bool printable_name(std::string_view s, bool allow_empty, std::size_t max_len = 255,
                                         bool utf8 = false) noexcept {
  if (s.size() > max_len || (s.empty() && !allow_empty)) return false;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f || (!utf8 && u > 0x7e)) return false;
  }
  return true;
}

}  // namespace reid::io::detail
