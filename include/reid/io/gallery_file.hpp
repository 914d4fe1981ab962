// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Thread safety: the functions here keep no shared state; calls on different objects or files may
// run on several threads at once.

// Saving and loading an enrolled Gallery as a "REIDGAL1" file: the format, its header and the
// bounded reading are in io/gallery_format.hpp (included here); this header adds the Gallery
// types: serialize_gallery / write_gallery / save_gallery and parse_gallery / read_gallery /
// load_gallery.
//
// Enrolling the signatures again in file order rebuilds the same identity order, so match()
// returns identical scores. save_gallery writes a new, exclusively created temporary file in the
// same folder and renames it (detail::replace_file), so an interrupted save never leaves a
// truncated gallery under the real name. load_gallery checks the size and the magic before it
// reads anything else, and reads in bounded pieces: a huge or endless input (a 10 GB file of
// zeros, /dev/zero) is refused at once, and running out of memory is a reid::Error.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <istream>
#include <limits>
#include <new>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_set>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/core/joint_mask.hpp"
#include "reid/core/signature.hpp"
#include "reid/io/detail/binary.hpp"
#include "reid/io/detail/file.hpp"
#include "reid/io/gallery_format.hpp"
#include "reid/io/text.hpp"
#include "reid/matching/gallery.hpp"

namespace reid::io {

namespace detail {

template <class T>
struct gallery_element;
template <>
struct gallery_element<float> {
  static constexpr GalleryElement value = GalleryElement::kF32;
  static constexpr std::size_t size = 4;
};
template <>
struct gallery_element<std::uint8_t> {
  static constexpr GalleryElement value = GalleryElement::kU8;
  static constexpr std::size_t size = 1;
};

template <class JS, class = void>
struct has_joint_set_name : std::false_type {};
template <class JS>
struct has_joint_set_name<JS, std::void_t<decltype(JS::kName)>> : std::true_type {};

template <class D, class = void>
struct distance_name {
  static constexpr std::string_view value = "";
};
template <class D>
struct distance_name<D, std::void_t<decltype(D::kName)>> {
  static constexpr std::string_view value = D::kName;
};

/// Enrols a signature read from a file; a refusal (Status other than kOk, e.g. kLengthMismatch
/// or kNonFiniteDescriptor) is a reid::Error(source, 0, what) naming the signature's index, its
/// identity and the reason, never a signature dropped in silence.
template <class G>
void enrol_loaded(G& g, IdentityId id, typename G::signature_type sig, std::uint64_t index, const std::string& source) {
  const Status st = g.enrol(id, std::move(sig));
  if (st != Status::kOk)
    throw Error(source, 0,
                "signature " + std::to_string(index) + " (identity " + std::to_string(id) +
                    ") was refused by the gallery: " + reid::to_string(st));
}
}  // namespace detail

/// Serialises a gallery (see the format in io/gallery_format.hpp). `descriptor` names the
/// descriptor that made the rows (1..255 printable ASCII, e.g. "sift"); load_gallery checks it.
/// Throws reid::Error(source, 0, what) for a bad descriptor name, a non-finite float row element
/// or a Setting::min_common_joints outside 1..JS::kCount (such a file could not be loaded back).
template <class T, class JS, class Dist>
[[nodiscard]] std::string serialize_gallery(const Gallery<T, JS, Dist>& g, std::string_view descriptor,
                                            const std::string& source = std::string(kMemorySource)) {
  static_assert(std::is_same_v<T, float> || std::is_same_v<T, std::uint8_t>,
                "reid: gallery files store float (f32) or std::uint8_t (u8) rows only");
  static_assert(detail::has_joint_set_name<JS>::value,
                "reid: saving a gallery needs the joint set's name: add `static constexpr std::string_view kName`");
  using E = detail::gallery_element<T>;
  constexpr std::string_view dist_name = detail::distance_name<Dist>::value;
  if (g.dims() < 0 || static_cast<std::uint32_t>(g.dims()) > kMaxGalleryDims)
    throw Error(source, 0,
                "dims " + std::to_string(g.dims()) + " beyond the format's " + std::to_string(kMaxGalleryDims));
  if (!detail::printable_name(descriptor, false))
    throw Error(source, 0,
                "descriptor name must be 1..255 printable ASCII characters, got " + detail::quote(descriptor));
  static_assert(dist_name.size() <= 255 && JS::kName.size() <= 255, "reid: names longer than 255 characters");
  if (g.setting().min_common_joints < 1 || g.setting().min_common_joints > JS::kCount)
    throw Error(source, 0,
                "Setting::min_common_joints " + std::to_string(g.setting().min_common_joints) + " outside 1.." +
                    std::to_string(JS::kCount) + " (the joint count); refusing to save");
  detail::ByteWriter w;
  w.bytes().append(kGalleryMagic);
  w.u32(kGalleryVersion);
  w.str(descriptor);
  w.str(dist_name);
  w.u8(static_cast<std::uint8_t>(E::value));
  w.u32(static_cast<std::uint32_t>(g.dims()));
  w.str(JS::kName);
  w.u32(static_cast<std::uint32_t>(JS::kCount));
  w.i32(static_cast<std::int32_t>(g.setting().min_common_joints));
  w.u64(g.identities());
  w.u64(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    const auto& s = g.signatures()[i];
    w.i64(g.owner(i));
    w.u32(s.mask().bits());
    for (const T v : s.data()) {
      if constexpr (std::is_same_v<T, float>) {
        if (!std::isfinite(v))
          throw Error(source, 0,
                      "signature " + std::to_string(i) + " (identity " + std::to_string(g.owner(i)) +
                          ") has a non-finite element; refusing to save");
        w.f32(v);
      } else {
        w.u8(v);
      }
    }
  }
  w.u64(detail::fnv1a64(w.bytes()));
  return std::move(w.bytes());
}

/// Writes serialize_gallery(g, descriptor) to a stream.
template <class T, class JS, class Dist>
void write_gallery(std::ostream& out, const Gallery<T, JS, Dist>& g, std::string_view descriptor,
                   const std::string& source = std::string(kMemorySource)) {
  const std::string bytes = serialize_gallery(g, descriptor, source);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw Error(source, 0, "write failed");
}

/// Saves a gallery to `path`: written to a new temporary file in the same folder, created
/// exclusively and never through a link, then renamed over `path` (see detail::replace_file; not
/// fsync'ed yet). Throws reid::Error(path, 0, what) with the operating system's reason when the
/// temporary cannot be created, written or closed or the rename fails (the temporary is removed
/// then), for a path with a NUL byte, and as serialize_gallery.
template <class T, class JS, class Dist>
void save_gallery(const std::filesystem::path& path, const Gallery<T, JS, Dist>& g, std::string_view descriptor) {
  detail::refuse_nul(path);
  detail::replace_file(path, serialize_gallery(g, descriptor, path.string()));
}

/// Loads a gallery from bytes. The file must hold the configuration of the requested type:
/// element type T, joint set JS (name and count), the distance Dist (by kName), the descriptor
/// `descriptor` and, unless `dims` is -1, rows of `dims` elements. A difference is a reid::Error
/// naming the field, what was expected and what was found. The Gallery's Setting
/// (min_common_joints) comes from the file, the distance object is `dist`.
/// Throws reid::Error(source, 0, what) for everything inspect_gallery refuses, a configuration
/// mismatch, a joint mask that is empty or beyond the joint set, a non-finite float element, an
/// identity count that disagrees with the signatures, or bytes left after the last signature.
/// Running out of memory while the gallery is built is a reid::Error(source, 0, "out of memory ...").
template <class T, class JS, class Dist = typename reid::detail::default_distance<T>::type>
[[nodiscard]] Gallery<T, JS, Dist> parse_gallery(std::string_view bytes, std::string_view descriptor, int dims = -1,
                                                 const std::string& source = std::string(kMemorySource),
                                                 Dist dist = Dist{});

namespace detail {
template <class T, class JS, class Dist>
[[nodiscard]] Gallery<T, JS, Dist> parse_gallery_unguarded(std::string_view bytes, std::string_view descriptor,
                                                           int dims, const std::string& source, Dist dist) {
  static_assert(std::is_same_v<T, float> || std::is_same_v<T, std::uint8_t>,
                "reid: gallery files store float (f32) or std::uint8_t (u8) rows only");
  static_assert(detail::has_joint_set_name<JS>::value,
                "reid: loading a gallery needs the joint set's name: add `static constexpr std::string_view kName`");
  using E = detail::gallery_element<T>;
  constexpr std::string_view dist_name = detail::distance_name<Dist>::value;
  const GalleryFileInfo info = inspect_gallery(bytes, source);
  const auto differs = [&](const char* field, std::string_view expected, std::string_view found) {
    throw Error(source, 0,
                std::string(field) + " differs: expected " + detail::quote(expected, 255) + ", found " +
                    detail::quote(found, 255));
  };
  if (info.element != E::value) differs("element type", to_string(E::value), to_string(info.element));
  if (info.joint_set != JS::kName) differs("joint set", JS::kName, info.joint_set);
  if (info.joints != JS::kCount) differs("joint count", std::to_string(JS::kCount), std::to_string(info.joints));
  if (info.descriptor != descriptor) differs("descriptor", descriptor, info.descriptor);
  if (info.distance != dist_name) differs("distance", dist_name, info.distance);
  if (dims != -1 && info.signatures > 0 && info.dims != dims)
    differs("dims", std::to_string(dims), std::to_string(info.dims));

  typename Gallery<T, JS, Dist>::Setting setting;
  setting.min_common_joints = info.min_common_joints;
  Gallery<T, JS, Dist> g(setting, dist);
  detail::ByteReader r(bytes.substr(0, bytes.size() - 8), source);
  r.skip(info.body_offset, "header");
  const JointMask valid = JointMask::first(JS::kCount);
  std::vector<T> row(static_cast<std::size_t>(info.dims));
  std::unordered_set<IdentityId> seen;
  for (std::uint64_t i = 0; i < info.signatures; ++i) {
    const IdentityId id = r.i64("identity id");
    const JointMask mask(r.u32("joint mask"));
    if (mask.empty()) r.fail("signature " + std::to_string(i) + " has an empty joint mask");
    if ((mask & ~valid) != JointMask())
      r.fail("signature " + std::to_string(i) + ": joint mask " + std::to_string(mask.bits()) +
             " has joints beyond the " + std::to_string(JS::kCount) + " of " + std::string(JS::kName));
    const std::uint64_t need =
        static_cast<std::uint64_t>(mask.count()) * static_cast<std::uint64_t>(info.dims) * E::size;
    if (need > r.left())
      r.fail("truncated: signature " + std::to_string(i) + " needs " + std::to_string(need) + " bytes of rows, " +
             std::to_string(r.left()) + " left");
    Signature<T, JS> sig(info.dims);
    for (int j = 0; j < JS::kCount; ++j) {
      if (!mask.test(j)) continue;
      for (auto& v : row) {
        if constexpr (std::is_same_v<T, float>) {
          v = r.f32("row element");
          if (!std::isfinite(v)) r.fail("signature " + std::to_string(i) + ": non-finite row element");
        } else {
          v = r.u8("row element");
        }
      }
      sig.push_row(j, row.data());
    }
    if (seen.count(id) == 0) {
      if (seen.size() == info.identities)
        r.fail("more distinct identities than the header's " + std::to_string(info.identities));
      seen.insert(id);
    }
    detail::enrol_loaded(g, id, std::move(sig), i, source);
  }
  if (seen.size() != info.identities)
    r.fail(std::to_string(seen.size()) + " distinct identities, the header says " + std::to_string(info.identities));
  if (r.left() != 0) r.fail(std::to_string(r.left()) + " bytes after the last signature");
  return g;
}
}  // namespace detail

template <class T, class JS, class Dist>
[[nodiscard]] Gallery<T, JS, Dist> parse_gallery(std::string_view bytes, std::string_view descriptor, int dims,
                                                 const std::string& source, Dist dist) {
  try {
    return detail::parse_gallery_unguarded<T, JS, Dist>(bytes, descriptor, dims, source, dist);
  } catch (const std::bad_alloc&) {
    throw Error(source, 0, "out of memory while building the gallery of " + std::to_string(bytes.size()) + " bytes");
  }
}

/// parse_gallery over a stream: the magic is checked on the first 8 bytes, the rest is read in
/// bounded pieces, at most kMaxGalleryBytes (see detail::read_gallery_bytes).
template <class T, class JS, class Dist = typename reid::detail::default_distance<T>::type>
[[nodiscard]] Gallery<T, JS, Dist> read_gallery(std::istream& in, std::string_view descriptor, int dims = -1,
                                                const std::string& source = std::string(kMemorySource),
                                                Dist dist = Dist{}) {
  return parse_gallery<T, JS, Dist>(detail::read_gallery_bytes(in, source), descriptor, dims, source, dist);
}

/// Loads a gallery saved by save_gallery; see parse_gallery for the checks. A regular file larger
/// than kMaxGalleryBytes or not starting with the magic is refused before the rest is read;
/// devices and pipes (/dev/zero) are read in bounded pieces. Throws reid::Error(path, 0,
/// "cannot open ...") when the file cannot be opened, and for a path with a NUL byte.
template <class T, class JS, class Dist = typename reid::detail::default_distance<T>::type>
[[nodiscard]] Gallery<T, JS, Dist> load_gallery(const std::filesystem::path& path, std::string_view descriptor,
                                                int dims = -1, Dist dist = Dist{}) {
  auto in = open_input(path);
  return parse_gallery<T, JS, Dist>(detail::read_gallery_bytes(in, path.string(), detail::regular_file_size(path)),
                                    descriptor, dims, path.string(), dist);
}

}  // namespace reid::io
