// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// A small XML subset parser (used by the OpenCV FileStorage reader, io/opencv_storage.hpp):
// elements, attributes, text, comments, processing instructions, CDATA and the five predefined
// entities plus ASCII character references. No DTDs, no namespaces. Bounded by XmlLimits: at
// most max_bytes of input, max_depth levels of nesting and max_nodes elements.

#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/io/detail/quote.hpp"
#include "reid/io/text.hpp"

namespace reid::io {

inline constexpr std::size_t kMaxXmlBytes = std::size_t{16} << 20;  ///< default XmlLimits::max_bytes
inline constexpr int kMaxXmlDepth = 64;                             ///< default XmlLimits::max_depth
inline constexpr std::size_t kMaxXmlNodes = std::size_t{1} << 16;   ///< default XmlLimits::max_nodes

/// The limits of the XML reader: input beyond them is a reid::Error naming the limit, never an
/// allocation or a recursion without bound. A plain value.
struct XmlLimits {
  std::size_t max_bytes = kMaxXmlBytes;  ///< most bytes of a document (also read from a stream)
  int max_depth = kMaxXmlDepth;          ///< deepest nesting of elements (the root is depth 1)
  std::size_t max_nodes = kMaxXmlNodes;  ///< most elements in a document
};

/// One element of a parsed XML document. A plain value: const access is safe
/// from several threads; mutation needs exclusive access.
struct XmlNode {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::string text;  ///< character data directly inside the element, entities decoded
  std::vector<XmlNode> children;
  std::size_t line = 0;       ///< 1-based line of the start tag
  std::size_t text_line = 0;  ///< 1-based line where the element's first character data starts

  /// The first child called `n`, or nullptr.
  [[nodiscard]] const XmlNode* child(std::string_view n) const noexcept {
    for (const auto& c : children)
      if (c.name == n) return &c;
    return nullptr;
  }
  /// The value of attribute `n`, or empty.
  [[nodiscard]] std::optional<std::string_view> attribute(std::string_view n) const noexcept {
    for (const auto& a : attributes)
      if (a.first == n) return std::string_view(a.second);
    return std::nullopt;
  }
};

namespace detail {

/// The recursive-descent parser behind parse_xml; one document per object, not thread-safe
/// (parse_xml makes one per call, so parse_xml itself may be called concurrently).
class XmlParser {
 public:
  XmlParser(std::string_view s, const std::string& source, const XmlLimits& limits = {})
      : s_(s), source_(source), limits_(limits) {}

  XmlNode parse_document() {
    if (s_.size() > limits_.max_bytes)
      fail(0, "file larger than " + std::to_string(limits_.max_bytes) +
                  " bytes (XmlLimits::max_bytes; pass a larger limit to read it)");
    if (s_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
    skip_misc();
    if (at_end()) fail(pos_, s_.empty() ? "empty file" : "no root element");
    if (s_[pos_] != '<') fail(pos_, "expected '<' of the root element, found " + quote(s_.substr(pos_, 20)));
    XmlNode root = element(1);
    skip_misc();
    if (!at_end()) fail(pos_, "content after the root element: " + quote(s_.substr(pos_, 20)));
    return root;
  }

  [[noreturn]] void fail(std::size_t at, const std::string& what) { throw Error(source_, line_of(at), what); }

 private:
  [[nodiscard]] bool at_end() const noexcept { return pos_ >= s_.size(); }
  [[nodiscard]] bool starts(std::string_view lit) const noexcept { return s_.substr(pos_, lit.size()) == lit; }

  // 1-based line of offset `at`, counted incrementally (offsets asked for never go back much).
  std::size_t line_of(std::size_t at) {
    if (at > s_.size()) at = s_.size();
    if (at < counted_) {
      counted_ = 0;
      line_ = 1;
    }
    for (; counted_ < at; ++counted_)
      if (s_[counted_] == '\n') ++line_;
    return line_;
  }

  static bool is_ws(char c) noexcept { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
  static bool name_start(char c) noexcept {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':' ||
           static_cast<unsigned char>(c) >= 0x80;
  }
  static bool name_char(char c) noexcept { return name_start(c) || (c >= '0' && c <= '9') || c == '-' || c == '.'; }

  void skip_ws() noexcept {
    while (!at_end() && is_ws(s_[pos_])) ++pos_;
  }

  // Skips up to and including `end`; error when it never comes.
  void skip_past(std::string_view end, const char* what) {
    const std::size_t e = s_.find(end, pos_);
    if (e == std::string_view::npos) fail(pos_, std::string("unterminated ") + what);
    pos_ = e + end.size();
  }

  // Whitespace, comments, processing instructions (the <?xml ...?> declaration among them).
  void skip_misc() {
    for (;;) {
      skip_ws();
      if (starts("<?"))
        skip_past("?>", "processing instruction");
      else if (starts("<!--"))
        skip_past("-->", "comment");
      else if (starts("<!DOCTYPE") || starts("<!doctype"))
        fail(pos_, "DOCTYPE declarations are not supported");
      else
        return;
    }
  }

  std::string name() {
    const std::size_t b = pos_;
    if (at_end() || !name_start(s_[pos_])) fail(pos_, "expected a name, found " + quote(s_.substr(pos_, 20)));
    while (!at_end() && name_char(s_[pos_])) ++pos_;
    return std::string(s_.substr(b, pos_ - b));
  }

  // Appends s_[b, e) to `out` with the entities decoded.
  void decode(std::size_t b, std::size_t e, std::string& out) {
    for (std::size_t i = b; i < e; ++i) {
      if (s_[i] != '&') {
        out += s_[i];
        continue;
      }
      const std::size_t semi = s_.find(';', i);
      if (semi == std::string_view::npos || semi >= e || semi - i > 10) fail(i, "unterminated entity reference");
      const std::string_view ent = s_.substr(i + 1, semi - i - 1);
      if (ent == "lt")
        out += '<';
      else if (ent == "gt")
        out += '>';
      else if (ent == "amp")
        out += '&';
      else if (ent == "quot")
        out += '"';
      else if (ent == "apos")
        out += '\'';
      else if (ent.size() >= 2 && ent[0] == '#') {
        long v = 0;
        const bool hex = ent[1] == 'x' || ent[1] == 'X';
        const std::string_view digits = ent.substr(hex ? 2 : 1);
        if (digits.empty() || digits.size() > 6) fail(i, "bad character reference " + quote(ent));
        for (char c : digits) {
          int d = -1;
          if (c >= '0' && c <= '9')
            d = c - '0';
          else if (hex && c >= 'a' && c <= 'f')
            d = c - 'a' + 10;
          else if (hex && c >= 'A' && c <= 'F')
            d = c - 'A' + 10;
          if (d < 0) fail(i, "bad character reference " + quote(ent));
          v = v * (hex ? 16 : 10) + d;
        }
        if (v <= 0 || v >= 0x80) fail(i, "only ASCII character references are supported: " + quote(ent));
        out += static_cast<char>(v);
      } else {
        fail(i, "unsupported entity " + quote(ent));
      }
      i = semi;
    }
  }

  // An element starting at '<'; `depth` counts from 1 for the root.
  XmlNode element(int depth) {
    if (depth > limits_.max_depth)
      fail(pos_, "elements nested deeper than " + std::to_string(limits_.max_depth) +
                     " (XmlLimits::max_depth; pass a larger limit to read it)");
    if (++nodes_ > limits_.max_nodes)
      fail(pos_, "more than " + std::to_string(limits_.max_nodes) +
                     " elements (XmlLimits::max_nodes; pass a larger limit to read it)");
    XmlNode n;
    n.line = line_of(pos_);
    ++pos_;  // '<'
    n.name = name();
    for (;;) {
      const bool had_ws = !at_end() && is_ws(s_[pos_]);
      skip_ws();
      if (at_end()) fail(pos_, "unterminated start tag <" + n.name);
      if (starts("/>")) {
        pos_ += 2;
        return n;
      }
      if (s_[pos_] == '>') {
        ++pos_;
        break;
      }
      if (!had_ws) fail(pos_, "expected whitespace, '>' or '/>' in start tag <" + n.name);
      if (n.attributes.size() >= 64) fail(pos_, "more than 64 attributes in <" + n.name);
      std::string an = name();
      skip_ws();
      if (at_end() || s_[pos_] != '=') fail(pos_, "expected '=' after attribute " + quote(an));
      ++pos_;
      skip_ws();
      if (at_end() || (s_[pos_] != '"' && s_[pos_] != '\''))
        fail(pos_, "expected a quoted value for attribute " + quote(an));
      const char q = s_[pos_++];
      const std::size_t e = s_.find(q, pos_);
      if (e == std::string_view::npos) fail(pos_, "unterminated value of attribute " + quote(an));
      if (s_.substr(pos_, e - pos_).find('<') != std::string_view::npos) fail(pos_, "'<' in attribute value");
      for (const auto& a : n.attributes)
        if (a.first == an) fail(pos_, "duplicated attribute " + quote(an));
      std::string v;
      decode(pos_, e, v);
      pos_ = e + 1;
      n.attributes.emplace_back(std::move(an), std::move(v));
    }
    // Content.
    for (;;) {
      if (at_end()) fail(pos_, "element <" + n.name + "> (line " + std::to_string(n.line) + ") is not closed");
      if (starts("</")) {
        pos_ += 2;
        const std::size_t at = pos_;
        const std::string closing = name();
        if (closing != n.name)
          fail(at, "closing tag </" + closing + "> does not match <" + n.name + "> of line " + std::to_string(n.line));
        skip_ws();
        if (at_end() || s_[pos_] != '>') fail(pos_, "expected '>' after </" + closing);
        ++pos_;
        return n;
      }
      if (starts("<!--")) {
        skip_past("-->", "comment");
        continue;
      }
      if (starts("<?")) {
        skip_past("?>", "processing instruction");
        continue;
      }
      if (starts("<![CDATA[")) {
        const std::size_t b = pos_ + 9;
        skip_past("]]>", "CDATA section");
        if (n.text_line == 0) n.text_line = line_of(b);
        n.text.append(s_.substr(b, pos_ - 3 - b));
        continue;
      }
      if (starts("<!")) fail(pos_, "unsupported markup " + quote(s_.substr(pos_, 12)));
      if (s_[pos_] == '<') {
        n.children.push_back(element(depth + 1));
        continue;
      }
      const std::size_t b = pos_;
      const std::size_t e = std::min(s_.find('<', pos_), s_.size());
      if (n.text_line == 0) n.text_line = line_of(b);
      decode(b, e, n.text);
      pos_ = e;
    }
  }

  std::string_view s_;
  const std::string& source_;
  XmlLimits limits_;
  std::size_t pos_ = 0;
  std::size_t counted_ = 0;
  std::size_t line_ = 1;
  std::size_t nodes_ = 0;
};

}  // namespace detail

/// Parses an XML document (the subset described at the top of this header) into its root element.
/// Throws reid::Error(source, line, what) for malformed or unsupported markup and for input
/// beyond `limits`.
[[nodiscard]] inline XmlNode parse_xml(std::string_view text, const std::string& source = std::string(kMemorySource),
                                       const XmlLimits& limits = {}) {
  return detail::XmlParser(text, source, limits).parse_document();
}

}  // namespace reid::io
