// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// libFuzzer target: gallery files (reid::io::inspect_gallery / parse_gallery). Each input is tried
// as it is and with its trailing checksum recomputed, so that the checks behind the checksum are
// reached too; a file that loads must serialise back to exactly the same bytes. Only reid::Error
// may escape; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

#include "reid/io/gallery_file.hpp"

namespace {

template <class T, class JS>
void try_load(const std::string& bytes, std::string_view descriptor) {
  bool loaded = false;
  try {
    const auto g = reid::io::parse_gallery<T, JS>(bytes, descriptor);
    if (reid::io::serialize_gallery(g, descriptor) != bytes) __builtin_trap();
    loaded = true;
  } catch (const reid::Error& e) {
    if (e.file() != "<memory>" || std::string_view(e.what()).size() > 1024) __builtin_trap();
  }
  // The bounded stream reader (magic first, then pieces) must agree with the in-memory parser.
  try {
    std::istringstream in(bytes);
    const auto g = reid::io::read_gallery<T, JS>(in, descriptor);
    if (!loaded || reid::io::serialize_gallery(g, descriptor) != bytes) __builtin_trap();
  } catch (const reid::Error& e) {
    if (loaded || e.file() != "<memory>" || std::string_view(e.what()).size() > 1024) __builtin_trap();
  }
}

void try_all(const std::string& bytes) {
  try {
    (void)reid::io::inspect_gallery(bytes);
  } catch (const reid::Error&) {
  }
  try_load<float, reid::KinectV1>(bytes, "sift");
  try_load<std::uint8_t, reid::Nite>(bytes, "orb");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  try_all(bytes);
  if (bytes.size() >= 8) {
    const std::uint64_t h = reid::io::detail::fnv1a64(std::string_view(bytes).substr(0, bytes.size() - 8));
    for (std::size_t i = 0; i < 8; ++i)
      bytes[bytes.size() - 8 + i] = static_cast<char>(static_cast<std::uint8_t>(h >> (8 * i)));
    try_all(bytes);
  }
  return 0;
}
