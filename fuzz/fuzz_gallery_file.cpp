// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// libFuzzer target: gallery files of every core kind (reid::io::inspect_gallery, parse_gallery,
// parse_gallery_as<G> for reid::Gallery, RatioTestGallery, pcm::PcmGallery, pcm::SkeletonGallery,
// with their identity books; format versions 1 and 2). Each input is tried as it is and with its
// trailing checksum recomputed, so that the checks behind the checksum are reached too; a file that
// loads must serialise back to exactly the same bytes (version 1 with the kept version-1 writer),
// and the bounded stream reader must agree with the in-memory parser. Only reid::Error may escape;
// anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

#include "reid/io/gallery_file.hpp"

namespace {

void check_error(const reid::Error& e) {
  if (e.file() != "<memory>" || std::string_view(e.what()).size() > 4096) __builtin_trap();
}

/// The bytes a loaded gallery serialises to: the writer of the file's version.
template <class G>
std::string saved_again(const G& g, const std::string& bytes, std::string_view descriptor,
                        const reid::IdentityBook& book) {
  if constexpr (reid::io::detail::GalleryCodec<G>::kind == reid::io::GalleryKind::kSps) {
    if (bytes.size() >= 12 && bytes[8] == 1) return reid::io::detail::serialize_gallery_v1(g, descriptor);
  }
  const bool has_book = reid::io::inspect_gallery(bytes).identity_book;
  return reid::io::serialize_gallery(g, descriptor, std::string(reid::io::kMemorySource), has_book ? &book : nullptr);
}

template <class G>
void try_load(const std::string& bytes, std::string_view descriptor) {
  bool loaded = false;
  try {
    reid::IdentityBook book;
    const auto g = reid::io::parse_gallery_as<G>(bytes, descriptor, std::string(reid::io::kMemorySource), &book);
    if (saved_again(g, bytes, descriptor, book) != bytes) __builtin_trap();
    loaded = true;
  } catch (const reid::Error& e) {
    check_error(e);
  }
  try {
    std::istringstream in(bytes);
    reid::IdentityBook book;
    const auto g = reid::io::read_gallery_as<G>(in, descriptor, std::string(reid::io::kMemorySource), &book);
    if (!loaded || saved_again(g, bytes, descriptor, book) != bytes) __builtin_trap();
  } catch (const reid::Error& e) {
    if (loaded) __builtin_trap();
    check_error(e);
  }
}

template <class T, class JS>
void try_load_sps(const std::string& bytes, std::string_view descriptor) {
  try_load<reid::Gallery<T, JS>>(bytes, descriptor);
  try {  // the old entry point agrees with parse_gallery_as
    (void)reid::io::parse_gallery<T, JS>(bytes, descriptor);
  } catch (const reid::Error& e) {
    check_error(e);
  }
}

void try_all(const std::string& bytes) {
  try {
    (void)reid::io::inspect_gallery(bytes);
  } catch (const reid::Error& e) {
    check_error(e);
  }
  try_load_sps<float, reid::KinectV1>(bytes, "sift");
  try_load_sps<std::uint8_t, reid::Nite>(bytes, "orb");
  try_load<reid::RatioTestGallery<float>>(bytes, "sift");
  try_load<reid::pcm::PcmGallery>(bytes, "pcm");
  try_load<reid::pcm::SkeletonGallery<13>>(bytes, "skeleton_d13");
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
