// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Thread safety: the functions here keep no shared state; calls on different objects or files may
// run on several threads at once (saving a gallery only reads it: const members).

// Saving and loading every gallery of the core as a "REIDGAL1" file (format in
// io/gallery_format.hpp, included here): reid::Gallery (SPS), reid::RatioTestGallery (keypoint
// sets), reid::pcm::PcmGallery (body models: clouds) and reid::pcm::SkeletonGallery<D> (the
// skeleton descriptors of each sequence, from which it learns its projection again), each
// optionally with a reid::IdentityBook (names, enrolment times). FlannGallery is in
// io/flann_gallery_file.hpp (it needs FLANN).
//
//   serialize_gallery(g, descriptor[, source, &book])  -> bytes      parse_gallery_as<G>(bytes, descriptor[, source,
//   &book]) write_gallery(out, g, descriptor[, source, &book])               read_gallery_as<G>(in, descriptor[,
//   source, &book]) save_gallery(path, g, descriptor[, &book])                       load_gallery_as<G>(path,
//   descriptor[, &book]) parse_gallery / read_gallery / load_gallery<T, JS, Dist>(..., descriptor, dims, ..., dist):
//   reid::Gallery, as before
//
// `descriptor` names the configuration that made the content: pass the pipeline's config_name()
// (SpsPipeline::config_name(), pcm::Pipeline::config_name()), which holds the descriptor's
// setting values that change the rows, the keypoint source and the joint policy; the file also
// records the distance, the element type, the dims and the joint set. Loading with another
// configuration is refused with a reid::Error naming the field and both configurations.
//
// Loading gives the strong guarantee: the loaders return a new gallery (and fill `*book` only
// once everything was read), so a truncated, corrupted or wrong file throws reid::Error and
// leaves whatever the caller held untouched; `existing = load_gallery_as<G>(...)` keeps
// `existing` as it was when it throws. Enrolling the content again in file order rebuilds the
// same gallery, so match() returns identical scores. save_gallery is durable (see
// detail::replace_file): the data is flushed before the rename and the directory after it, so
// a power cut leaves the old file or the new one, never a mixture. Version-1 files (SPS
// galleries of reid before issue 11) still load.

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
#include <utility>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/core/identity_book.hpp"
#include "reid/core/joint_mask.hpp"
#include "reid/core/keypoint_set.hpp"
#include "reid/core/signature.hpp"
#include "reid/io/detail/binary.hpp"
#include "reid/io/detail/file.hpp"
#include "reid/io/gallery_format.hpp"
#include "reid/io/text.hpp"
#include "reid/matching/gallery.hpp"
#include "reid/matching/ratio_test_gallery.hpp"
#include "reid/pcm/pcm_gallery.hpp"
#include "reid/pcm/skeleton_gallery.hpp"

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
template <class G, class S>
void enrol_loaded(G& g, IdentityId id, S&& sig, std::uint64_t index, const std::string& source,
                  const char* what = "signature") {
  const auto st = g.enrol(id, std::forward<S>(sig));
  if (st != Status::kOk)
    throw Error(source, 0,
                std::string(what) + " " + std::to_string(index) + " (identity " + std::to_string(id) +
                    ") was refused by the gallery: " + reid::to_string(st));
}

/// The version-1 writer of reid before issue 11, kept so that tests (and a tool that must feed an
/// old reader) can make version-1 files: the layout of io/gallery_format.hpp, version 1.
template <class T, class JS, class Dist>
[[nodiscard]] std::string serialize_gallery_v1(const Gallery<T, JS, Dist>& g, std::string_view descriptor,
                                               const std::string& source = std::string(kMemorySource)) {
  static_assert(std::is_same_v<T, float> || std::is_same_v<T, std::uint8_t>,
                "reid: gallery files store float (f32) or std::uint8_t (u8) rows only");
  static_assert(has_joint_set_name<JS>::value,
                "reid: saving a gallery needs the joint set's name: add `static constexpr std::string_view kName`");
  using E = gallery_element<T>;
  constexpr std::string_view dist_name = distance_name<Dist>::value;
  if (g.dims() < 0 || static_cast<std::uint32_t>(g.dims()) > kMaxGalleryDims)
    throw Error(source, 0,
                "dims " + std::to_string(g.dims()) + " beyond the format's " + std::to_string(kMaxGalleryDims));
  if (!printable_name(descriptor, false))
    throw Error(source, 0, "descriptor name must be 1..255 printable ASCII characters, got " + quote(descriptor));
  static_assert(dist_name.size() <= 255 && JS::kName.size() <= 255, "reid: names longer than 255 characters");
  if (g.setting().min_common_joints < 1 || g.setting().min_common_joints > JS::kCount)
    throw Error(source, 0,
                "Setting::min_common_joints " + std::to_string(g.setting().min_common_joints) + " outside 1.." +
                    std::to_string(JS::kCount) + " (the joint count); refusing to save");
  ByteWriter w;
  w.bytes().append(kGalleryMagic);
  w.u32(kGalleryVersionV1);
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
  w.u64(fnv1a64(w.bytes()));
  return std::move(w.bytes());
}

}  // namespace detail

namespace detail {
template <class T, class JS, class Dist>
[[nodiscard]] Gallery<T, JS, Dist> parse_gallery_v1(std::string_view bytes, std::string_view descriptor, int dims,
                                                    const std::string& source, Dist dist) {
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

namespace detail {

/// The configuration a version-2 file records (section CONF).
/// Thread safety: a plain value type; const members may be used from several threads at once.
struct GalleryConfig {
  std::string descriptor;
  std::string distance;
  GalleryElement element = GalleryElement::kF32;
  int dims = 0;  ///< -1 in an expectation: any
  std::string joint_set;
  int joints = 0;
};

/// A configuration in words, for messages.
[[nodiscard]] inline std::string describe(const GalleryConfig& c) {
  std::string s = "descriptor " + quote(c.descriptor, kMaxConfigChars) + ", distance " + quote(c.distance, 255) + ", " +
                  std::string(to_string(c.element)) + " rows of " +
                  (c.dims < 0 ? std::string("any length") : std::to_string(c.dims));
  if (!c.joint_set.empty())
    s += ", joint set " + quote(c.joint_set, 255) + " (" + std::to_string(c.joints) + " joints)";
  return s;
}

/// Throws reid::Error(source, 0, "<field> differs: expected 'x', found 'y' (...both configurations)")
/// at the first field of `found` that is not `expected` (dims unchecked when expected.dims is -1
/// or the file holds nothing).
inline void check_config(const GalleryConfig& expected, const GalleryFileInfo& info, const std::string& source) {
  const GalleryConfig found{info.descriptor, info.distance, info.element, info.dims, info.joint_set, info.joints};
  const auto differs = [&](const char* field, std::string_view e, std::string_view f) {
    throw Error(source, 0,
                std::string(field) + " differs: expected " + quote(e, kMaxConfigChars) + ", found " +
                    quote(f, kMaxConfigChars) + " (this loader expects " + describe(expected) +
                    "; the file was written with " + describe(found) + ")");
  };
  if (found.element != expected.element) differs("element type", to_string(expected.element), to_string(found.element));
  if (found.joint_set != expected.joint_set) differs("joint set", expected.joint_set, found.joint_set);
  if (found.joints != expected.joints)
    differs("joint count", std::to_string(expected.joints), std::to_string(found.joints));
  if (found.descriptor != expected.descriptor) differs("descriptor", expected.descriptor, found.descriptor);
  if (found.distance != expected.distance) differs("distance", expected.distance, found.distance);
  const bool fixed_dims = info.kind == GalleryKind::kPcm || info.kind == GalleryKind::kSkeleton;
  if (expected.dims != -1 && (info.signatures > 0 || fixed_dims) && found.dims != expected.dims)
    differs("dims", std::to_string(expected.dims), std::to_string(found.dims));
}

/// Throws unless `descriptor` is 1..kMaxConfigChars printable ASCII characters.
inline void check_descriptor_name(std::string_view descriptor, const std::string& source) {
  if (!printable_name(descriptor, false, kMaxConfigChars))
    throw Error(source, 0,
                "descriptor name must be 1.." + std::to_string(kMaxConfigChars) + " printable ASCII characters, got " +
                    quote(descriptor));
}

/// A float written to a file: refused when not finite (it could not be loaded back).
inline void put_finite(ByteWriter& w, float v, const std::string& source, const std::string& what) {
  if (!std::isfinite(v)) throw Error(source, 0, what + " is not finite; refusing to save");
  w.f32(v);
}
/// A float read from a file: refused when not finite.
inline float get_finite(ByteReader& r, const char* what) {
  const float v = r.f32(what);
  if (!std::isfinite(v)) r.fail(std::string(what) + " is not finite");
  return v;
}

/// The IdentityBook as a BOOK payload. Throws for a name that is too long or holds a control character.
inline void write_book(ByteWriter& w, const IdentityBook& book, const std::string& source) {
  w.u64(book.size());
  for (const auto& [id, e] : book.entries()) {
    if (!printable_name(e.name, true, kMaxPersonNameBytes, true))
      throw Error(source, 0,
                  "identity " + std::to_string(id) + ": name " + quote(e.name) + " is longer than " +
                      std::to_string(kMaxPersonNameBytes) + " bytes or holds a control character; refusing to save");
    w.i64(id);
    w.str(e.name);
    w.i64(e.enrolled_ns);
  }
}
/// Reads the BOOK section of a checked file.
[[nodiscard]] inline IdentityBook read_book(std::string_view payload, const GallerySection& sec,
                                            const std::string& source) {
  ByteReader r = section_reader(payload, sec, source);
  const std::uint64_t n = r.u64("identity book entry count");
  if (n > r.left() / 18) r.fail("absurd identity book entry count " + std::to_string(n));
  IdentityBook book;
  bool first = true;
  IdentityId last = 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    const IdentityId id = r.i64("identity book id");
    if (!first && id <= last) r.fail("identity book ids not ascending at entry " + std::to_string(i));
    first = false;
    last = id;
    std::string name = r.str("identity name", true, kMaxPersonNameBytes, true);
    const std::int64_t t = r.i64("enrolment time");
    book.set(id, std::move(name), t);
  }
  if (r.left() != 0) r.fail(std::to_string(r.left()) + " bytes left at the end of section 'BOOK'");
  return book;
}

/// Writes one section: tag, length, payload.
inline void put_section(ByteWriter& w, std::string_view tag, const std::string& payload) {
  w.tag(tag);
  w.u64(payload.size());
  w.bytes().append(payload);
}

/// A whole version-2 file from its parts (CONF, SETG, ENTR and, with `book`, BOOK), checksummed.
[[nodiscard]] inline std::string assemble_gallery(GalleryKind kind, const GalleryConfig& c, const std::string& setg,
                                                  const std::string& entr, const IdentityBook* book,
                                                  const std::string& source) {
  check_descriptor_name(c.descriptor, source);
  ByteWriter conf;
  conf.str(c.descriptor);
  conf.str(c.distance);
  conf.u8(static_cast<std::uint8_t>(c.element));
  conf.u32(static_cast<std::uint32_t>(c.dims));
  conf.str(c.joint_set);
  conf.u32(static_cast<std::uint32_t>(c.joints));
  ByteWriter w;
  w.bytes().reserve(17 + 4 * 12 + conf.bytes().size() + setg.size() + entr.size() + 8 +
                    (book != nullptr ? 8 + book->size() * 24 : 0));
  w.bytes().append(kGalleryMagic);
  w.u32(kGalleryVersion);
  w.u8(static_cast<std::uint8_t>(kind));
  w.u32(book != nullptr ? 4u : 3u);
  put_section(w, "CONF", conf.bytes());
  put_section(w, "SETG", setg);
  put_section(w, "ENTR", entr);
  if (book != nullptr) {
    ByteWriter b;
    write_book(b, *book, source);
    put_section(w, "BOOK", b.bytes());
  }
  w.u64(fnv1a64(w.bytes()));
  return std::move(w.bytes());
}

/// Throws unless a checked file holds a gallery of `kind`.
inline void check_kind(const GalleryFileInfo& info, GalleryKind kind, const std::string& source) {
  if (info.kind != kind)
    throw Error(source, 0,
                "the file holds a " + std::string(to_string(info.kind)) + ", not a " + std::string(to_string(kind)) +
                    (info.version == kGalleryVersionV1 ? " (version-1 files hold SPS galleries only)" : ""));
}

/// How one gallery class is written and read (specialised per class; FlannGallery's in
/// io/flann_gallery_file.hpp). Members: kind; config(g, descriptor) (what a file of `g` records);
/// expected(descriptor) (what a loader checks); write_setting, write_entries; read(payload, info,
/// source) building the gallery from checked sections.
template <class G, class = void>
struct GalleryCodec {
  static_assert(sizeof(G) == 0,
                "reid: no gallery file support for this type; reid::Gallery, RatioTestGallery, pcm::PcmGallery and "
                "pcm::SkeletonGallery are in reid/io/gallery_file.hpp, reid::flann::FlannGallery in "
                "reid/io/flann_gallery_file.hpp");
};

/// The SPS signature list (ENTR of kinds 1 and 2): identities, signatures, then per signature
/// id, joint mask and the packed rows.
template <class G>
void write_signatures(ByteWriter& w, const G& g, const std::string& source) {
  using T = typename G::signature_type::value_type;
  std::size_t total = 16;
  for (const auto& sig : g.signatures()) total += 12 + sig.data().size() * sizeof(T);
  w.bytes().reserve(total);  // one allocation, not a doubling per few MB
  w.u64(g.identities());
  w.u64(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    const auto& sig = g.signatures()[i];
    w.i64(g.owner(i));
    w.u32(sig.mask().bits());
    for (const T v : sig.data()) {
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
}

/// Enrols the signatures of a checked ENTR section (kinds 1 and 2) into `g`.
template <class G>
void read_signatures(std::string_view payload, const GalleryFileInfo& info, const std::string& source, G& g) {
  using Sig = typename G::signature_type;
  using T = typename Sig::value_type;
  using JS = typename Sig::joint_set;
  using E = gallery_element<T>;
  ByteReader r = section_reader(payload, *info.section("ENTR"), source);
  r.skip(16, "counts");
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
    Sig sig(info.dims);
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
    enrol_loaded(g, id, std::move(sig), i, source);
  }
  if (seen.size() != info.identities)
    r.fail(std::to_string(seen.size()) + " distinct identities, the header says " + std::to_string(info.identities));
  if (r.left() != 0) r.fail(std::to_string(r.left()) + " bytes left at the end of section 'ENTR'");
}

/// The configuration of a gallery of signatures Signature<T, JS> compared by Dist.
template <class T, class JS, class Dist>
[[nodiscard]] GalleryConfig signature_config(std::string_view descriptor, int dims) {
  static_assert(std::is_same_v<T, float> || std::is_same_v<T, std::uint8_t>,
                "reid: gallery files store float (f32) or std::uint8_t (u8) rows only");
  static_assert(has_joint_set_name<JS>::value,
                "reid: a gallery file needs the joint set's name: add `static constexpr std::string_view kName`");
  static_assert(distance_name<Dist>::value.size() <= 255 && JS::kName.size() <= 255,
                "reid: names longer than 255 characters");
  return GalleryConfig{std::string(descriptor),   std::string(distance_name<Dist>::value),
                       gallery_element<T>::value, dims,
                       std::string(JS::kName),    JS::kCount};
}

template <class T, class JS, class Dist>
struct GalleryCodec<Gallery<T, JS, Dist>> {
  using G = Gallery<T, JS, Dist>;
  static constexpr GalleryKind kind = GalleryKind::kSps;
  static GalleryConfig config(const G& g, std::string_view descriptor) {
    return signature_config<T, JS, Dist>(descriptor, g.dims());
  }
  static GalleryConfig expected(std::string_view descriptor, int dims = -1) {
    return signature_config<T, JS, Dist>(descriptor, dims);
  }
  static void write_setting(ByteWriter& w, const G& g, const std::string& source) {
    if (g.setting().min_common_joints < 1 || g.setting().min_common_joints > JS::kCount)
      throw Error(source, 0,
                  "Setting::min_common_joints " + std::to_string(g.setting().min_common_joints) + " outside 1.." +
                      std::to_string(JS::kCount) + " (the joint count); refusing to save");
    w.i32(static_cast<std::int32_t>(g.setting().min_common_joints));
  }
  static void write_entries(ByteWriter& w, const G& g, const std::string& source) { write_signatures(w, g, source); }
  static G read_v1(std::string_view bytes, std::string_view descriptor, const std::string& source) {
    try {
      return parse_gallery_v1<T, JS, Dist>(bytes, descriptor, -1, source, Dist{});
    } catch (const std::bad_alloc&) {
      throw Error(source, 0, "out of memory while building the gallery of " + std::to_string(bytes.size()) + " bytes");
    }
  }
  static G read(std::string_view payload, const GalleryFileInfo& info, const std::string& source, Dist dist = Dist{}) {
    {
      ByteReader st = section_reader(payload, *info.section("SETG"), source);
      st.skip(4, "min_common_joints");
      if (st.left() != 0) st.fail(std::to_string(st.left()) + " bytes left at the end of section 'SETG'");
    }
    typename G::Setting setting;
    setting.min_common_joints = info.min_common_joints;
    G g(setting, dist);
    read_signatures(payload, info, source, g);
    return g;
  }
};

template <class T, class Dist>
struct GalleryCodec<RatioTestGallery<T, Dist>> {
  using G = RatioTestGallery<T, Dist>;
  static constexpr GalleryKind kind = GalleryKind::kRatioTest;
  static GalleryConfig config(const G& g, std::string_view descriptor) {
    GalleryConfig c = expected(descriptor);
    c.dims = g.dims();
    return c;
  }
  static GalleryConfig expected(std::string_view descriptor) {
    static_assert(std::is_same_v<T, float> || std::is_same_v<T, std::uint8_t>,
                  "reid: gallery files store float (f32) or std::uint8_t (u8) rows only");
    return GalleryConfig{
        std::string(descriptor), std::string(distance_name<Dist>::value), gallery_element<T>::value, -1, "", 0};
  }
  static void write_setting(ByteWriter& w, const G& g, const std::string& source) {
    put_finite(w, g.setting().ratio, source, "Setting::ratio");
    w.u8(static_cast<std::uint8_t>(g.setting().pooling));
  }
  // ENTR: identities, sets; per identity (identity_ids() order): id, set count, per set its row
  // count and rows.
  static void write_entries(ByteWriter& w, const G& g, const std::string& source) {
    std::uint64_t sets = 0;
    for (std::size_t k = 0; k < g.identities(); ++k) sets += g.set_ends_of(k).size();
    w.u64(g.identities());
    w.u64(sets);
    const auto n = static_cast<std::size_t>(g.dims());
    for (std::size_t k = 0; k < g.identities(); ++k) {
      const auto& rows = g.rows_of(k);
      w.i64(g.identity_ids()[k]);
      w.u64(g.set_ends_of(k).size());
      std::size_t begin = 0;
      for (const std::size_t end : g.set_ends_of(k)) {
        w.u64(end - begin);
        for (std::size_t i = begin * n; i < end * n; ++i) {
          if constexpr (std::is_same_v<T, float>) {
            put_finite(w, rows[i], source, "a descriptor element of identity " + std::to_string(g.identity_ids()[k]));
          } else {
            w.u8(rows[i]);
          }
        }
        begin = end;
      }
    }
  }
  static G read(std::string_view payload, const GalleryFileInfo& info, const std::string& source) {
    typename G::Setting setting;
    {
      ByteReader st = section_reader(payload, *info.section("SETG"), source);
      setting.ratio = get_finite(st, "Setting::ratio");
      const std::uint8_t pooling = st.u8("Setting::pooling");
      if (pooling > 1) st.fail("unknown pooling code " + std::to_string(pooling) + " (0 per identity, 1 per set)");
      setting.pooling = static_cast<RatioPooling>(pooling);
      if (st.left() != 0) st.fail(std::to_string(st.left()) + " bytes left at the end of section 'SETG'");
    }
    if (info.signatures > 0 && info.dims == 0) throw Error(source, 0, "dims 0 in a non-empty gallery");
    G g(setting);
    ByteReader r = section_reader(payload, *info.section("ENTR"), source);
    r.skip(16, "counts");
    std::unordered_set<IdentityId> seen;
    std::uint64_t item = 0;
    std::vector<T> row(static_cast<std::size_t>(info.dims));
    for (std::uint64_t k = 0; k < info.identities; ++k) {
      const IdentityId id = r.i64("identity id");
      if (!seen.insert(id).second) r.fail("identity " + std::to_string(id) + " appears twice");
      const std::uint64_t sets = r.u64("set count");
      if (sets == 0) r.fail("identity " + std::to_string(id) + " without a keypoint set");
      if (sets > info.signatures - item)
        r.fail("more keypoint sets than the header's " + std::to_string(info.signatures));
      for (std::uint64_t s = 0; s < sets; ++s, ++item) {
        const std::uint64_t count = r.u64("row count");
        if (count == 0) r.fail("keypoint set " + std::to_string(item) + " without a row");
        if (count > r.left() / (static_cast<std::uint64_t>(info.dims) * gallery_element<T>::size))
          r.fail("truncated: keypoint set " + std::to_string(item) + " of " + std::to_string(count) + " rows");
        KeypointSet<T> set(info.dims);
        set.reserve(static_cast<std::size_t>(count));
        for (std::uint64_t i = 0; i < count; ++i) {
          for (auto& v : row) {
            if constexpr (std::is_same_v<T, float>) {
              v = get_finite(r, "descriptor element");
            } else {
              v = r.u8("descriptor element");
            }
          }
          set.push(FeaturePoint{}, row.data());
        }
        enrol_loaded(g, id, set, item, source, "keypoint set");
      }
    }
    if (item != info.signatures)
      r.fail(std::to_string(item) + " keypoint sets, the header says " + std::to_string(info.signatures));
    if (r.left() != 0) r.fail(std::to_string(r.left()) + " bytes left at the end of section 'ENTR'");
    return g;
  }
};

template <>
struct GalleryCodec<pcm::PcmGallery> {
  using G = pcm::PcmGallery;
  static constexpr GalleryKind kind = GalleryKind::kPcm;
  static GalleryConfig config(const G&, std::string_view descriptor) { return expected(descriptor); }
  static GalleryConfig expected(std::string_view descriptor) {
    return GalleryConfig{std::string(descriptor), "", GalleryElement::kF32, 3, "", 0};
  }
  /// What the loader refuses in a Setting ("" when it is fine): voxels not positive (the ICP
  /// model voxel may be 0: no copy), ICP iterations outside 1..1000000, a negative distance or epsilon.
  static std::string setting_problem(const G::Setting& s) {
    if (!(s.probe_voxel > 0.f) || !(s.icp_voxel > 0.f) || !(s.icp_model_voxel >= 0.f))
      return "voxel sides must be positive (icp_model_voxel may be 0)";
    if (s.icp.max_iterations < 1 || s.icp.max_iterations > 1000000) return "icp.max_iterations outside 1..1000000";
    if (!(s.icp.max_correspondence_distance > 0.f) || !(s.icp.translation_epsilon >= 0.f) ||
        !(s.icp.rotation_epsilon >= 0.f) || !(s.icp.relative_mse_epsilon >= 0.f))
      return "icp distance not positive or an epsilon negative";
    return "";
  }
  static void write_setting(ByteWriter& w, const G& g, const std::string& source) {
    const auto& s = g.setting();
    if (const std::string why = setting_problem(s); !why.empty())
      throw Error(source, 0, "PcmGallery::Setting: " + why + "; refusing to save");
    put_finite(w, s.probe_voxel, source, "Setting::probe_voxel");
    put_finite(w, s.icp_voxel, source, "Setting::icp_voxel");
    put_finite(w, s.icp_model_voxel, source, "Setting::icp_model_voxel");
    w.u64(s.min_probe_points);
    w.u64(s.min_model_points);
    w.u8(s.early_abandonment ? 1 : 0);
    w.i32(s.icp.max_iterations);
    put_finite(w, s.icp.max_correspondence_distance, source, "Setting::icp.max_correspondence_distance");
    put_finite(w, s.icp.translation_epsilon, source, "Setting::icp.translation_epsilon");
    put_finite(w, s.icp.rotation_epsilon, source, "Setting::icp.rotation_epsilon");
    put_finite(w, s.icp.relative_mse_epsilon, source, "Setting::icp.relative_mse_epsilon");
    w.u64(s.icp.min_correspondences);
  }
  // ENTR: models, models; per model (enrolment order): id, point count, x y z per point.
  static void write_entries(ByteWriter& w, const G& g, const std::string& source) {
    w.u64(g.size());
    w.u64(g.size());
    for (std::size_t i = 0; i < g.size(); ++i) {
      const auto pts = g.model_points(i);
      w.i64(g.model_id(i));
      w.u64(pts.size());
      for (const auto& p : pts)
        for (int k = 0; k < 3; ++k) put_finite(w, p[k], source, "a model point");
    }
  }
  static G read(std::string_view payload, const GalleryFileInfo& info, const std::string& source) {
    G::Setting s;
    {
      ByteReader st = section_reader(payload, *info.section("SETG"), source);
      s.probe_voxel = get_finite(st, "Setting::probe_voxel");
      s.icp_voxel = get_finite(st, "Setting::icp_voxel");
      s.icp_model_voxel = get_finite(st, "Setting::icp_model_voxel");
      s.min_probe_points = static_cast<std::size_t>(st.u64("Setting::min_probe_points"));
      s.min_model_points = static_cast<std::size_t>(st.u64("Setting::min_model_points"));
      const std::uint8_t ea = st.u8("Setting::early_abandonment");
      if (ea > 1) st.fail("Setting::early_abandonment " + std::to_string(ea) + " (0 or 1)");
      s.early_abandonment = ea == 1;
      s.icp.max_iterations = st.i32("Setting::icp.max_iterations");
      s.icp.max_correspondence_distance = get_finite(st, "Setting::icp.max_correspondence_distance");
      s.icp.translation_epsilon = get_finite(st, "Setting::icp.translation_epsilon");
      s.icp.rotation_epsilon = get_finite(st, "Setting::icp.rotation_epsilon");
      s.icp.relative_mse_epsilon = get_finite(st, "Setting::icp.relative_mse_epsilon");
      s.icp.min_correspondences = static_cast<std::size_t>(st.u64("Setting::icp.min_correspondences"));
      if (const std::string why = setting_problem(s); !why.empty()) st.fail("PcmGallery::Setting: " + why);
      if (st.left() != 0) st.fail(std::to_string(st.left()) + " bytes left at the end of section 'SETG'");
    }
    if (info.identities != info.signatures)
      throw Error(source, 0,
                  std::to_string(info.identities) + " identities for " + std::to_string(info.signatures) +
                      " models (one model per identity)");
    G g(s);
    ByteReader r = section_reader(payload, *info.section("ENTR"), source);
    r.skip(16, "counts");
    std::unordered_set<IdentityId> seen;
    for (std::uint64_t i = 0; i < info.signatures; ++i) {
      const IdentityId id = r.i64("identity id");
      if (!seen.insert(id).second) r.fail("identity " + std::to_string(id) + " appears twice");
      const std::uint64_t n = r.u64("point count");
      if (n > r.left() / 12) r.fail("truncated: model " + std::to_string(i) + " of " + std::to_string(n) + " points");
      Cloud model;
      model.points.resize(static_cast<std::size_t>(n));
      for (auto& p : model.points)
        for (int k = 0; k < 3; ++k) p[k] = get_finite(r, "model point coordinate");
      enrol_loaded(g, id, std::move(model), i, source, "model");
    }
    if (r.left() != 0) r.fail(std::to_string(r.left()) + " bytes left at the end of section 'ENTR'");
    return g;
  }
};

template <int D>
struct GalleryCodec<pcm::SkeletonGallery<D>> {
  using G = pcm::SkeletonGallery<D>;
  static_assert(D > 0, "reid: gallery files hold skeleton descriptors of a fixed length");
  static constexpr GalleryKind kind = GalleryKind::kSkeleton;
  static GalleryConfig config(const G&, std::string_view descriptor) { return expected(descriptor); }
  static GalleryConfig expected(std::string_view descriptor) {
    return GalleryConfig{std::string(descriptor), "", GalleryElement::kF32, D, "", 0};
  }
  static void write_setting(ByteWriter& w, const G& g, const std::string& source) {
    w.u8(static_cast<std::uint8_t>(g.setting().metric));
    w.u8(static_cast<std::uint8_t>(g.setting().sequence_score));
    put_finite(w, g.setting().min_sigma, source, "Setting::min_sigma");
    if (!(g.setting().min_sigma >= 0.f)) throw Error(source, 0, "Setting::min_sigma is negative; refusing to save");
  }
  // ENTR: identities, sequences; per sequence (enrolment order): id, frame count, D floats per frame.
  static void write_entries(ByteWriter& w, const G& g, const std::string& source) {
    w.u64(g.identity_ids().size());
    w.u64(g.sequence_ends().size());
    std::size_t begin = 0;
    for (const std::size_t end : g.sequence_ends()) {
      w.i64(g.frame_identity(begin));
      w.u64(end - begin);
      for (std::size_t f = begin; f < end; ++f)
        for (int k = 0; k < D; ++k) put_finite(w, g.enrolled_frames()[f][k], source, "a skeleton descriptor element");
      begin = end;
    }
  }
  static G read(std::string_view payload, const GalleryFileInfo& info, const std::string& source) {
    typename G::Setting s;
    {
      ByteReader st = section_reader(payload, *info.section("SETG"), source);
      const std::uint8_t metric = st.u8("Setting::metric");
      if (metric > 1) st.fail("unknown metric code " + std::to_string(metric) + " (0 Euclidean, 1 discriminant)");
      const std::uint8_t score = st.u8("Setting::sequence_score");
      if (score > 1) st.fail("unknown sequence score code " + std::to_string(score) + " (0 mean, 1 median)");
      s.metric = static_cast<pcm::SkeletonMetric>(metric);
      s.sequence_score = static_cast<pcm::SequenceScore>(score);
      s.min_sigma = get_finite(st, "Setting::min_sigma");
      if (!(s.min_sigma >= 0.f)) st.fail("Setting::min_sigma is negative");
      if (st.left() != 0) st.fail(std::to_string(st.left()) + " bytes left at the end of section 'SETG'");
    }
    G g(s);
    ByteReader r = section_reader(payload, *info.section("ENTR"), source);
    r.skip(16, "counts");
    std::unordered_set<IdentityId> seen;
    for (std::uint64_t i = 0; i < info.signatures; ++i) {
      const IdentityId id = r.i64("identity id");
      const std::uint64_t n = r.u64("frame count");
      if (n == 0) r.fail("sequence " + std::to_string(i) + " without a frame");
      if (n > r.left() / (std::uint64_t{4} * static_cast<std::uint64_t>(D)))
        r.fail("truncated: sequence " + std::to_string(i) + " of " + std::to_string(n) + " frames");
      std::vector<typename G::Vector> frames(static_cast<std::size_t>(n));
      for (auto& f : frames)
        for (int k = 0; k < D; ++k) f[k] = get_finite(r, "skeleton descriptor element");
      if (seen.count(id) == 0) {
        if (seen.size() == info.identities)
          r.fail("more distinct identities than the header's " + std::to_string(info.identities));
        seen.insert(id);
      }
      enrol_loaded(g, id, frames, i, source, "sequence");
    }
    if (seen.size() != info.identities)
      r.fail(std::to_string(seen.size()) + " distinct identities, the header says " + std::to_string(info.identities));
    if (r.left() != 0) r.fail(std::to_string(r.left()) + " bytes left at the end of section 'ENTR'");
    return g;
  }
};

/// parse_gallery_as with the codec's extra arguments (Gallery: dims, dist); see there.
template <class G, class... Extra>
[[nodiscard]] G parse_with_codec(std::string_view bytes, const GalleryConfig& expected, const std::string& source,
                                 IdentityBook* book, Extra&&... extra) {
  using C = GalleryCodec<G>;
  try {
    const GalleryFileInfo info = inspect_gallery(bytes, source);
    check_kind(info, C::kind, source);
    check_config(expected, info, source);
    const std::string_view payload = bytes.substr(0, bytes.size() - 8);
    IdentityBook loaded;
    if (const GallerySection* b = info.section("BOOK")) loaded = read_book(payload, *b, source);
    G g = C::read(payload, info, source, std::forward<Extra>(extra)...);
    if (book != nullptr) *book = std::move(loaded);  // only once everything was read: the strong guarantee
    return g;
  } catch (const std::bad_alloc&) {
    throw Error(source, 0, "out of memory while building the gallery of " + std::to_string(bytes.size()) + " bytes");
  }
}

}  // namespace detail

/// Serialises any gallery of the core (and FlannGallery with io/flann_gallery_file.hpp) in the
/// version-2 format of io/gallery_format.hpp. `descriptor` names the configuration that made the
/// content (1..kMaxConfigChars printable ASCII; best a pipeline's config_name()); the loader checks
/// it with the distance, element type, dims and joint set. With `book`, its names and enrolment
/// times are saved too (a BOOK section). Throws reid::Error(source, 0, what) for a bad descriptor
/// name, a non-finite float, a Setting the loader would refuse (min_common_joints outside
/// 1..JS::kCount) or a name in `book` longer than kMaxPersonNameBytes or with a control character.
template <class G>
[[nodiscard]] std::string serialize_gallery(const G& g, std::string_view descriptor,
                                            const std::string& source = std::string(kMemorySource),
                                            const IdentityBook* book = nullptr) {
  using C = detail::GalleryCodec<G>;
  detail::check_descriptor_name(descriptor, source);
  const detail::GalleryConfig conf = C::config(g, descriptor);
  if (conf.dims < 0 || static_cast<std::uint32_t>(conf.dims) > kMaxGalleryDims)
    throw Error(source, 0,
                "dims " + std::to_string(conf.dims) + " beyond the format's " + std::to_string(kMaxGalleryDims));
  detail::ByteWriter setg, entr;
  C::write_setting(setg, g, source);
  C::write_entries(entr, g, source);
  return detail::assemble_gallery(C::kind, conf, setg.bytes(), entr.bytes(), book, source);
}

/// Writes serialize_gallery(g, descriptor, source, book) to a stream.
template <class G>
void write_gallery(std::ostream& out, const G& g, std::string_view descriptor,
                   const std::string& source = std::string(kMemorySource), const IdentityBook* book = nullptr) {
  const std::string bytes = serialize_gallery(g, descriptor, source, book);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw Error(source, 0, "write failed");
}

/// Saves a gallery (and `book`, when given) to `path`, durably: written to a new temporary file
/// in the same folder (created exclusively, never through a link), flushed to the disk (fsync),
/// renamed over `path`, and the folder flushed (see detail::replace_file: a power cut leaves the
/// old file or the new one). Throws reid::Error(path, 0, what) with the operating system's
/// reason when a step fails (the temporary is removed and `path` untouched, unless only the
/// folder's flush failed: the message says so), for a path with a NUL byte, and as
/// serialize_gallery.
template <class G>
void save_gallery(const std::filesystem::path& path, const G& g, std::string_view descriptor,
                  const IdentityBook* book = nullptr) {
  detail::refuse_nul(path);
  detail::replace_file(path, serialize_gallery(g, descriptor, path.string(), book));
}

/// Loads a gallery of class G from bytes written by serialize_gallery: the file must hold a G
/// (its kind) made with configuration `descriptor` (and G's distance, element type and joint
/// set); a difference is a reid::Error naming the field and both configurations. The Setting
/// comes from the file. With `book`, *book is replaced by the file's identity book (empty when
/// it has none) once everything was read. Strong guarantee: on any error nothing the caller
/// holds changed. Throws reid::Error(source, 0, what) for everything inspect_gallery refuses, a
/// file of another kind, another configuration, content the gallery refuses on enrolment, and
/// running out of memory.
template <class G>
[[nodiscard]] G parse_gallery_as(std::string_view bytes, std::string_view descriptor,
                                 const std::string& source = std::string(kMemorySource), IdentityBook* book = nullptr) {
  if constexpr (detail::GalleryCodec<G>::kind == GalleryKind::kSps) {
    if (bytes.size() >= 12 && bytes.substr(8, 4) == std::string_view("\x01\0\0\0", 4)) {  // version 1
      G g = detail::GalleryCodec<G>::read_v1(bytes, descriptor, source);
      if (book != nullptr) book->clear();
      return g;
    }
  }
  return detail::parse_with_codec<G>(bytes, detail::GalleryCodec<G>::expected(descriptor), source, book);
}

/// parse_gallery_as over a stream, read in bounded pieces (see detail::read_gallery_bytes).
template <class G>
[[nodiscard]] G read_gallery_as(std::istream& in, std::string_view descriptor,
                                const std::string& source = std::string(kMemorySource), IdentityBook* book = nullptr) {
  return parse_gallery_as<G>(detail::read_gallery_bytes(in, source), descriptor, source, book);
}

/// parse_gallery_as over a file: a regular file larger than kMaxGalleryBytes, or of a size its
/// header does not allow, is refused before it is read; devices and pipes are read in bounded
/// pieces. Throws reid::Error(path, 0, "cannot open ...") when the file cannot be opened.
template <class G>
[[nodiscard]] G load_gallery_as(const std::filesystem::path& path, std::string_view descriptor,
                                IdentityBook* book = nullptr) {
  auto in = open_input(path);
  return parse_gallery_as<G>(detail::read_gallery_bytes(in, path.string(), detail::regular_file_size(path)), descriptor,
                             path.string(), book);
}

/// Loads a reid::Gallery from bytes (version 1 or 2). The file must hold the configuration of the
/// requested type: element type T, joint set JS (name and count), the distance Dist (by kName),
/// the descriptor `descriptor` and, unless `dims` is -1, rows of `dims` elements. A difference is
/// a reid::Error naming the field, what was expected and what was found. The Gallery's Setting
/// (min_common_joints) comes from the file, the distance object is `dist`; an identity book in
/// the file is skipped (parse_gallery_as reads it). Strong guarantee, errors as parse_gallery_as,
/// plus a joint mask that is empty or beyond the joint set, a non-finite float element, an
/// identity count that disagrees with the signatures, or bytes left after the last signature.
template <class T, class JS, class Dist = typename reid::detail::default_distance<T>::type>
[[nodiscard]] Gallery<T, JS, Dist> parse_gallery(std::string_view bytes, std::string_view descriptor, int dims = -1,
                                                 const std::string& source = std::string(kMemorySource),
                                                 Dist dist = Dist{}) {
  using G = Gallery<T, JS, Dist>;
  if (bytes.size() >= 12 && bytes.substr(8, 4) == std::string_view("\x01\0\0\0", 4)) {
    try {
      return detail::parse_gallery_v1<T, JS, Dist>(bytes, descriptor, dims, source, dist);
    } catch (const std::bad_alloc&) {
      throw Error(source, 0, "out of memory while building the gallery of " + std::to_string(bytes.size()) + " bytes");
    }
  }
  return detail::parse_with_codec<G>(bytes, detail::GalleryCodec<G>::expected(descriptor, dims), source, nullptr, dist);
}

/// parse_gallery over a stream: the magic is checked on the first 8 bytes, the rest is read in
/// bounded pieces, at most kMaxGalleryBytes (see detail::read_gallery_bytes).
template <class T, class JS, class Dist = typename reid::detail::default_distance<T>::type>
[[nodiscard]] Gallery<T, JS, Dist> read_gallery(std::istream& in, std::string_view descriptor, int dims = -1,
                                                const std::string& source = std::string(kMemorySource),
                                                Dist dist = Dist{}) {
  return parse_gallery<T, JS, Dist>(detail::read_gallery_bytes(in, source), descriptor, dims, source, dist);
}

/// Loads a reid::Gallery saved by save_gallery (version 1 or 2); see parse_gallery for the
/// checks. A regular file larger than kMaxGalleryBytes or not starting with the magic is refused
/// before the rest is read; devices and pipes (/dev/zero) are read in bounded pieces. Throws
/// reid::Error(path, 0, "cannot open ...") when the file cannot be opened, and for a path with a
/// NUL byte.
template <class T, class JS, class Dist = typename reid::detail::default_distance<T>::type>
[[nodiscard]] Gallery<T, JS, Dist> load_gallery(const std::filesystem::path& path, std::string_view descriptor,
                                                int dims = -1, Dist dist = Dist{}) {
  auto in = open_input(path);
  return parse_gallery<T, JS, Dist>(detail::read_gallery_bytes(in, path.string(), detail::regular_file_size(path)),
                                    descriptor, dims, path.string(), dist);
}

}  // namespace reid::io
