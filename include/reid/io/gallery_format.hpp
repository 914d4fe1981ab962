// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The gallery file format "REIDGAL1" without the gallery types: its constants, its header
// (GalleryFileInfo), inspect_gallery, and the bounded reading of a file or stream. A tool that
// only looks at gallery files needs this header alone (no matching/); io/gallery_file.hpp adds
// saving and loading the galleries and includes this one.
//
// Format "REIDGAL1", version 2 (written since issue 11; all integers little-endian, floats as
// IEEE-754 binary32 bits). Sections with lengths, so that a reader refuses a kind or a section it
// does not know by name, with a clear message, instead of misreading it:
//   offset 0   8 bytes   magic "REIDGAL1"
//              u32       format version (2)
//              u8        gallery kind: 1 gallery (reid::Gallery, SPS), 2 flann_gallery,
//                        3 ratio_test_gallery, 4 pcm_gallery, 5 skeleton_gallery
//              u32       section count (3..kMaxGallerySections)
//   per section:
//              4 bytes   tag (ASCII): CONF, SETG, ENTR (each exactly once), BOOK (optional)
//              u64       payload length
//              payload
//   trailer    u64       FNV-1a 64 of every byte before it
// CONF, the configuration that made the rows (a file of another one is refused naming both):
//              str1k     descriptor: the pipeline's config_name() or the caller's name  str1k = u16
//              str       distance name (Dist::kName, "" when none)         length 1..1024 + ASCII
//              u8        element type: 1 = f32, 2 = u8
//              u32       dims: elements per row (0 exactly when a gallery of rows is empty)
//              str       joint-set name ("" for kinds without joints)
//              u32       joint count (0 exactly when the joint-set name is "")
// SETG: the gallery's Setting, per kind (io/gallery_file.hpp); kinds 1 and 2 start with
//              i32       min_common_joints
// ENTR: the enrolled content, per kind (io/gallery_file.hpp), starting with
//              u64       identity count
//              u64       item count (signatures, keypoint sets, models, sequences)
// BOOK: names and enrolment times (reid::IdentityBook):
//              u64       entry count, then per entry ascending id: i64 id, strU name (u16 length
//                        0..1024, UTF-8 without control characters), i64 enrolled (ns since the epoch)
//
// Version 1 (still read; written by reid before issue 11, SPS galleries only):
//   offset 0   8 bytes   magic "REIDGAL1"
//              u32       format version (1)
//              str       descriptor name (the caller's, e.g. "sift")          str = u16 length + bytes,
//              str       distance name (Dist::kName, "" when it has none)         1..255 printable ASCII
//              u8        element type: 1 = f32, 2 = u8                            ("" allowed for distance)
//              u32       dims: elements per row (0 exactly when the gallery is empty)
//              str       joint-set name (JS::kName)
//              u32       joint count (JS::kCount)
//              i32       Gallery::Setting::min_common_joints
//              u64       identity count
//              u64       signature count
//   per signature, in enrolment order:
//              i64       identity id
//              u32       joint mask (bit j = joint j present)
//              popcount(mask) * dims elements: the packed rows, ascending joint order
//   trailer    u64       FNV-1a 64 of every byte before it
// Reading never trusts the input: a regular file's size is checked against kMaxGalleryBytes and
// against what its header allows, and the magic on the first 8 bytes, before the body is read;
// a stream is read in bounded pieces, no further than its header allows; running out of memory
// is a reid::Error.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <istream>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/io/detail/binary.hpp"
#include "reid/io/detail/file.hpp"
#include "reid/io/detail/quote.hpp"
#include "reid/io/text.hpp"

namespace reid::io {

inline constexpr std::string_view kGalleryMagic = "REIDGAL1";
inline constexpr std::uint32_t kGalleryVersion = 2;         ///< the version save_gallery writes
inline constexpr std::uint32_t kGalleryVersionV1 = 1;       ///< the first version, still read (SPS galleries)
inline constexpr std::uint32_t kMaxGallerySections = 16;    ///< more sections are refused
inline constexpr std::size_t kMaxConfigChars = 1024;        ///< longest descriptor configuration name
inline constexpr std::size_t kMaxPersonNameBytes = 1024;    ///< longest name in an IdentityBook section
inline constexpr std::uint32_t kMaxGalleryDims = 1u << 16;  ///< larger dims are refused
/// Larger files and streams are refused (before reading, when the size is known).
inline constexpr std::size_t kMaxGalleryBytes = std::size_t{1} << 32;

/// Element type of the stored rows.
enum class GalleryElement : std::uint8_t { kF32 = 1, kU8 = 2 };

[[nodiscard]] constexpr std::string_view to_string(GalleryElement e) noexcept {
  return e == GalleryElement::kF32 ? "f32" : e == GalleryElement::kU8 ? "u8" : "unknown";
}

/// What a gallery file holds: which gallery class wrote it.
enum class GalleryKind : std::uint8_t { kSps = 1, kFlann = 2, kRatioTest = 3, kPcm = 4, kSkeleton = 5 };

[[nodiscard]] constexpr std::string_view to_string(GalleryKind k) noexcept {
  switch (k) {
    case GalleryKind::kSps:
      return "gallery";
    case GalleryKind::kFlann:
      return "flann_gallery";
    case GalleryKind::kRatioTest:
      return "ratio_test_gallery";
    case GalleryKind::kPcm:
      return "pcm_gallery";
    case GalleryKind::kSkeleton:
      return "skeleton_gallery";
  }
  return "unknown";
}

/// One section of a version-2 file: its tag and where its payload is.
/// Thread safety: a plain value type; const members may be used from several threads at once.
struct GallerySection {
  std::string tag;
  std::size_t offset = 0;  ///< first payload byte
  std::size_t length = 0;  ///< payload bytes
};

/// What a gallery file's header says (inspect_gallery reads it without knowing the types).
/// Version 1 files are SPS galleries (kind kSps) without sections. For kinds without joints,
/// joint_set is "" and joints 0; min_common_joints is 1 for kinds without it; `signatures` is
/// the ENTR item count (keypoint sets, models, sequences for the other kinds).
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
struct GalleryFileInfo {
  std::uint32_t version = 0;
  std::string descriptor;
  std::string distance;
  GalleryElement element = GalleryElement::kF32;
  int dims = 0;
  std::string joint_set;
  int joints = 0;
  int min_common_joints = 1;
  std::uint64_t identities = 0;
  std::uint64_t signatures = 0;
  std::size_t body_offset = 0;  ///< version 1: first byte of the signatures
  GalleryKind kind = GalleryKind::kSps;
  std::vector<GallerySection> sections;  ///< version 2: in file order
  bool identity_book = false;            ///< version 2: a BOOK section is present
  /// The section of `tag`, or nullptr.
  [[nodiscard]] const GallerySection* section(std::string_view tag) const noexcept {
    for (const auto& sec : sections)
      if (sec.tag == tag) return &sec;
    return nullptr;
  }
};
namespace detail {

/// Throws reid::Error(source, 0, what) unless `bytes` starts with the gallery magic (an empty
/// input, another file, a truncated magic, another format generation each have their message).
inline void check_gallery_magic(std::string_view bytes, const std::string& source) {
  if (bytes.empty()) throw Error(source, 0, "empty file (expected a reid gallery, magic REIDGAL1)");
  if (bytes.substr(0, 7) != kGalleryMagic.substr(0, 7))
    throw Error(source, 0, "not a reid gallery file (the magic is not " + std::string(kGalleryMagic) + ")");
  if (bytes.size() < kGalleryMagic.size()) throw Error(source, 0, "truncated: the file ends inside the magic");
  if (bytes.substr(0, 8) != kGalleryMagic)
    throw Error(source, 0,
                "unsupported gallery format " + quote(bytes.substr(0, 8)) + ", this reader knows " +
                    std::string(kGalleryMagic));
}

/// The message for a version this reader does not know.
[[nodiscard]] inline std::string unsupported_version(std::uint32_t v) {
  return "unsupported format version " + std::to_string(v) + ", this reader knows versions " +
         std::to_string(kGalleryVersionV1) + " and " + std::to_string(kGalleryVersion) +
         (v > kGalleryVersion ? " (a file of a newer reid?)" : "");
}

/// The known section tags of version 2.
[[nodiscard]] inline bool known_gallery_section(std::string_view tag) noexcept {
  return tag == "CONF" || tag == "SETG" || tag == "ENTR" || tag == "BOOK";
}

/// Reads the header fields after the magic and the version (descriptor name .. signature count)
/// into `info` and checks each on its own; `h` must stand after the version.
inline void read_gallery_header(ByteReader& h, GalleryFileInfo& info) {
  info.descriptor = h.str("descriptor name", false);
  info.distance = h.str("distance name", true);
  const std::uint8_t e = h.u8("element type");
  if (e != static_cast<std::uint8_t>(GalleryElement::kF32) && e != static_cast<std::uint8_t>(GalleryElement::kU8))
    h.fail("unknown element type code " + std::to_string(e) + " (1 = f32, 2 = u8)");
  info.element = static_cast<GalleryElement>(e);
  const std::uint32_t dims = h.u32("dims");
  if (dims > kMaxGalleryDims)
    h.fail("absurd dims " + std::to_string(dims) + " (at most " + std::to_string(kMaxGalleryDims) + ")");
  info.dims = static_cast<int>(dims);
  info.joint_set = h.str("joint-set name", false);
  const std::uint32_t joints = h.u32("joint count");
  if (joints < 1 || joints > 32) h.fail("joint count " + std::to_string(joints) + " outside 1..32");
  info.joints = static_cast<int>(joints);
  info.min_common_joints = h.i32("min_common_joints");
  if (info.min_common_joints < 1 || info.min_common_joints > info.joints)
    h.fail("min_common_joints " + std::to_string(info.min_common_joints) + " outside 1.." +
           std::to_string(info.joints) + " (the joint count)");
  info.identities = h.u64("identity count");
  info.signatures = h.u64("signature count");
  info.body_offset = h.pos();
}

/// The header's counts checked against each other (not against the bytes that follow).
inline void check_gallery_counts(const ByteReader& h, const GalleryFileInfo& info) {
  if (info.identities > info.signatures)
    h.fail("identity count " + std::to_string(info.identities) + " exceeds the signature count " +
           std::to_string(info.signatures));
  if (info.signatures > 0 && info.dims == 0) h.fail("dims 0 in a non-empty gallery");
  // An empty Gallery has no row length, and save_gallery writes 0: anything else is not a file
  // we wrote (found by fuzz_gallery_file: such a file loaded, but did not save back identically).
  if (info.signatures == 0 && info.dims != 0)
    h.fail("dims " + std::to_string(info.dims) + " in an empty gallery (expected 0)");
  if (info.signatures > 0 && info.identities == 0) h.fail("signatures without identities");
}

/// Most bytes a header can take: magic, version, three names of 255 bytes, the fixed fields.
inline constexpr std::size_t kMaxGalleryHeaderBytes = 8 + 4 + 3 * (2 + 255) + 1 + 4 + 4 + 4 + 8 + 8;

/// Smallest and largest file a header allows: every signature has its id, its mask and one to
/// JS::kCount rows (saturated at the largest std::uint64_t).
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
struct GallerySizeBounds {
  std::uint64_t min = 0, max = 0;
};
[[nodiscard]] inline GallerySizeBounds gallery_size_bounds(const GalleryFileInfo& info) noexcept {
  const std::uint64_t row = static_cast<std::uint64_t>(info.dims) * (info.element == GalleryElement::kF32 ? 4u : 1u);
  const std::uint64_t fixed = static_cast<std::uint64_t>(info.body_offset) + 8;
  const auto total = [&](std::uint64_t per) {
    return info.signatures > (std::numeric_limits<std::uint64_t>::max() - fixed) / per
               ? std::numeric_limits<std::uint64_t>::max()
               : fixed + info.signatures * per;
  };
  return {total(12 + row), total(12 + static_cast<std::uint64_t>(info.joints) * row)};
}

/// Makes `bytes` hold at least `n` bytes of `in` (read in bounded pieces), or throws
/// reid::Error(source, 0, "truncated: ... inside `what`") naming where the input ended.
inline void ensure_gallery_bytes(std::istream& in, std::string& bytes, const std::string& source, std::uint64_t n,
                                 const std::string& what, std::optional<std::uintmax_t> known_size) {
  if (n > kMaxGalleryBytes)
    throw Error(source, 0,
                what + " would end at byte " + std::to_string(n) + ", beyond kMaxGalleryBytes (" +
                    std::to_string(kMaxGalleryBytes) + "): not a gallery this reader loads");
  if (known_size && n > *known_size)
    throw Error(source, 0,
                "truncated: the file of " + std::to_string(*known_size) + " bytes ends inside " + what +
                    " (which needs " + std::to_string(n) + " bytes)");
  if (bytes.size() < n) (void)read_bounded(in, bytes, source, static_cast<std::size_t>(n));
  if (bytes.size() < n)
    throw Error(source, 0,
                "truncated: the input ends after " + std::to_string(bytes.size()) + " bytes, inside " + what +
                    " (which needs " + std::to_string(n) + ")");
}

/// The rest of a version-2 stream whose first bytes (magic, version and more) are in `bytes`:
/// section by section, each no longer than the bytes its header says, the whole at most
/// kMaxGalleryBytes (and, for a regular file, its size), then the checksum and nothing after it.
inline void read_gallery_v2_rest(std::istream& in, std::string& bytes, const std::string& source,
                                 std::optional<std::uintmax_t> known_size) {
  ensure_gallery_bytes(in, bytes, source, 17, "the header (kind and section count)", known_size);
  ByteReader h(bytes, source);
  h.skip(12, "magic and version");
  (void)h.u8("gallery kind");
  const std::uint32_t count = h.u32("section count");
  if (count > kMaxGallerySections)
    h.fail("section count " + std::to_string(count) + " (at most " + std::to_string(kMaxGallerySections) + ")");
  std::uint64_t pos = 17;
  for (std::uint32_t i = 0; i < count; ++i) {
    ensure_gallery_bytes(in, bytes, source, pos + 12, "the header of section " + std::to_string(i), known_size);
    ByteReader sr(bytes, source);
    sr.skip(static_cast<std::size_t>(pos) + 4, "section tag");
    const std::uint64_t len = sr.u64("section length");
    if (len > kMaxGalleryBytes) sr.fail("absurd section length " + std::to_string(len));
    pos += 12 + len;
    ensure_gallery_bytes(
        in, bytes, source, pos,
        "section " + quote(std::string_view(bytes).substr(static_cast<std::size_t>(pos - len - 12), 4)), known_size);
  }
  pos += 8;
  ensure_gallery_bytes(in, bytes, source, pos, "the checksum", known_size);
  if (bytes.size() > pos || (known_size && *known_size > pos) ||
      !read_bounded(in, bytes, source, static_cast<std::size_t>(pos)))
    throw Error(source, 0, "bytes after the checksum at byte " + std::to_string(pos) + ": not what save_gallery wrote");
}

/// The bytes of a gallery stream, read without trusting it: when `known_size` (a regular file's
/// size) is given it is checked against kMaxGalleryBytes before anything is read; the magic is
/// checked on the first 8 bytes, then the header (at most kMaxGalleryHeaderBytes) is read and
/// checked, and the size it allows (gallery_size_bounds) is compared with `known_size`; only then
/// is the rest read, in pieces of at most kReadPiece bytes, never more than the header allows nor
/// kMaxGalleryBytes. Running out of memory is a reid::Error(source, 0, "out of memory ...").
[[nodiscard]] inline std::string read_gallery_bytes(std::istream& in, const std::string& source,
                                                    std::optional<std::uintmax_t> known_size = std::nullopt) {
  if (known_size && *known_size > kMaxGalleryBytes)
    throw Error(source, 0,
                "file of " + std::to_string(*known_size) + " bytes is larger than kMaxGalleryBytes (" +
                    std::to_string(kMaxGalleryBytes) + "): not a gallery this reader loads");
  std::string bytes;
  char magic[8];
  std::size_t got = 0;
  if (std::streambuf* buf = in.rdbuf()) {
    while (got < sizeof magic) {
      const std::streamsize n = buf->sgetn(magic + got, static_cast<std::streamsize>(sizeof magic - got));
      if (n <= 0) break;
      got += static_cast<std::size_t>(n);
    }
  }
  check_gallery_magic(std::string_view(magic, got), source);
  bytes.append(magic, got);
  // The header next, and from it the sizes a file with this header can have: a file of another
  // size is refused before its body is read; a stream is read no further than the largest.
  (void)read_bounded(in, bytes, source, kMaxGalleryHeaderBytes);
  ByteReader h(bytes, source);
  h.skip(8, "magic");
  GalleryFileInfo info;
  info.version = h.u32("format version");
  if (info.version == kGalleryVersion) {
    read_gallery_v2_rest(in, bytes, source, known_size);
    return bytes;
  }
  if (info.version != kGalleryVersionV1) h.fail(unsupported_version(info.version));
  read_gallery_header(h, info);
  check_gallery_counts(h, info);
  const GallerySizeBounds allowed = gallery_size_bounds(info);
  const auto header_says = [&] {
    return "its header (" + std::to_string(info.signatures) + " signatures of " + std::to_string(info.dims) +
           " elements, " + std::to_string(info.joints) + " joints) allows " + std::to_string(allowed.min) + ".." +
           std::to_string(allowed.max) + " bytes: truncated, or not what save_gallery wrote";
  };
  if (known_size && (*known_size < allowed.min || *known_size > allowed.max))
    throw Error(source, 0, "file of " + std::to_string(*known_size) + " bytes, but " + header_says());
  if (known_size) {
    try {
      bytes.reserve(static_cast<std::size_t>(*known_size));
    } catch (const std::exception&) {  // std::bad_alloc, std::length_error
      throw Error(source, 0, "out of memory: cannot hold the " + std::to_string(*known_size) + " bytes of the file");
    }
  }
  const std::size_t cap = static_cast<std::size_t>(std::min<std::uint64_t>(kMaxGalleryBytes, allowed.max));
  if (!read_bounded(in, bytes, source, cap))
    throw Error(source, 0,
                cap == kMaxGalleryBytes ? "input larger than kMaxGalleryBytes (" + std::to_string(cap) + ")"
                                        : "input longer than " + std::to_string(cap) + " bytes, but " + header_says());
  return bytes;
}
}  // namespace detail

namespace detail {
/// A reader of the section `sec` of `payload` (every byte before the checksum): offsets in its
/// messages are the file's.
[[nodiscard]] inline ByteReader section_reader(std::string_view payload, const GallerySection& sec,
                                               const std::string& source) {
  ByteReader r(payload.substr(0, sec.offset + sec.length), source);
  r.skip(sec.offset, "section");
  return r;
}

/// Version 2 after the checksum was checked: the kind, the section table, CONF, the counts of
/// ENTR and (kinds 1, 2) min_common_joints of SETG, into `info`.
inline void inspect_gallery_v2(std::string_view payload, const std::string& source, GalleryFileInfo& info) {
  ByteReader h(payload, source);
  h.skip(12, "magic and version");
  const std::uint8_t kind = h.u8("gallery kind");
  if (kind < 1 || kind > 5)
    h.fail("unknown gallery kind " + std::to_string(kind) +
           " (this reader knows 1 gallery, 2 flann_gallery, 3 ratio_test_gallery, 4 pcm_gallery, 5 skeleton_gallery;"
           " a file of a newer reid?)");
  info.kind = static_cast<GalleryKind>(kind);
  const std::uint32_t count = h.u32("section count");
  if (count < 3 || count > kMaxGallerySections)
    h.fail("section count " + std::to_string(count) + " outside 3.." + std::to_string(kMaxGallerySections));
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::string tag(h.view(4, "section tag"));
    const std::uint64_t len = h.u64("section length");
    if (!known_gallery_section(tag))
      h.fail("section " + quote(tag) +
             " is not one this reader knows (CONF, SETG, ENTR, BOOK): a file of a newer reid?");
    // One canonical order, so that a file that loads is exactly what save_gallery writes for it.
    static constexpr std::string_view kOrder[] = {"CONF", "SETG", "ENTR", "BOOK"};
    if (i >= 4 || tag != kOrder[i])
      h.fail("section " + quote(tag) + " out of place: expected " +
             (i < 4 ? quote(kOrder[i]) : std::string("no more sections")) + " (the order is CONF, SETG, ENTR, BOOK)");
    if (len > h.left())
      h.fail("truncated: section " + quote(tag) + " of " + std::to_string(len) + " bytes, " + std::to_string(h.left()) +
             " left");
    info.sections.push_back(GallerySection{tag, h.pos(), static_cast<std::size_t>(len)});
    h.skip(static_cast<std::size_t>(len), "section");
  }
  if (h.left() != 0) h.fail(std::to_string(h.left()) + " bytes after the last section");
  for (const char* need : {"CONF", "SETG", "ENTR"})
    if (info.section(need) == nullptr) h.fail(std::string("no ") + need + " section");
  info.identity_book = info.section("BOOK") != nullptr;
  {
    ByteReader c = section_reader(payload, *info.section("CONF"), source);
    info.descriptor = c.str("descriptor configuration", false, kMaxConfigChars);
    info.distance = c.str("distance name", true);
    const std::uint8_t e = c.u8("element type");
    if (e != static_cast<std::uint8_t>(GalleryElement::kF32) && e != static_cast<std::uint8_t>(GalleryElement::kU8))
      c.fail("unknown element type code " + std::to_string(e) + " (1 = f32, 2 = u8)");
    info.element = static_cast<GalleryElement>(e);
    const std::uint32_t dims = c.u32("dims");
    if (dims > kMaxGalleryDims)
      c.fail("absurd dims " + std::to_string(dims) + " (at most " + std::to_string(kMaxGalleryDims) + ")");
    info.dims = static_cast<int>(dims);
    info.joint_set = c.str("joint-set name", true);
    const std::uint32_t joints = c.u32("joint count");
    if (info.joint_set.empty() ? joints != 0 : (joints < 1 || joints > 32))
      c.fail("joint count " + std::to_string(joints) +
             (info.joint_set.empty() ? " without a joint set (expected 0)" : " outside 1..32"));
    info.joints = static_cast<int>(joints);
    if (c.left() != 0) c.fail(std::to_string(c.left()) + " bytes left at the end of section 'CONF'");
  }
  const bool rows = info.kind == GalleryKind::kSps || info.kind == GalleryKind::kFlann;
  if (rows && info.joints == 0) h.fail(std::string(to_string(info.kind)) + " without a joint set");
  if (!rows && info.joints != 0) h.fail(std::string(to_string(info.kind)) + " with a joint set");
  ByteReader en = section_reader(payload, *info.section("ENTR"), source);
  info.identities = en.u64("identity count");
  info.signatures = en.u64("item count");
  if (info.signatures > en.left())  // every item takes at least a byte: bounds any reserve
    en.fail("absurd item count " + std::to_string(info.signatures) + " for the " + std::to_string(en.left()) +
            " bytes that follow");
  if (rows) {
    ByteReader st = section_reader(payload, *info.section("SETG"), source);
    info.min_common_joints = st.i32("min_common_joints");
    if (info.min_common_joints < 1 || info.min_common_joints > info.joints)
      st.fail("min_common_joints " + std::to_string(info.min_common_joints) + " outside 1.." +
              std::to_string(info.joints) + " (the joint count)");
    check_gallery_counts(en, info);
  } else {
    if (info.kind == GalleryKind::kRatioTest && (info.signatures > 0) != (info.dims > 0))
      en.fail("dims " + std::to_string(info.dims) + " with " + std::to_string(info.signatures) +
              " keypoint sets (0 exactly when the gallery is empty)");
    if (info.identities > info.signatures)
      en.fail("identity count " + std::to_string(info.identities) + " exceeds the item count " +
              std::to_string(info.signatures));
    if (info.signatures > 0 && info.identities == 0) en.fail("items without identities");
  }
}
}  // namespace detail

/// Checks the magic, the version and the checksum, and reads the header. Does not need the types:
/// use it to find out what a file holds (versions 1 and 2; for version 2 also the kind and the
/// section table). Throws reid::Error(source, 0, "at byte N: what") for a
/// file that is not a reid gallery, another format version, a checksum mismatch (a truncated or
/// corrupted file), an unknown kind or section (named), an unknown element type, absurd dims or
/// counts, a min_common_joints outside
/// 1..joint count.
[[nodiscard]] inline GalleryFileInfo inspect_gallery(std::string_view bytes,
                                                     const std::string& source = std::string(kMemorySource)) {
  detail::check_gallery_magic(bytes, source);
  detail::ByteReader r(bytes, source);
  (void)r.le(8, "magic");
  GalleryFileInfo info;
  info.version = r.u32("format version");
  if (info.version != kGalleryVersionV1 && info.version != kGalleryVersion)
    r.fail(detail::unsupported_version(info.version));
  constexpr std::size_t kTrailer = 8;
  if (bytes.size() < 12 + kTrailer)
    throw Error(source, 0, "truncated: " + std::to_string(bytes.size()) + " bytes is shorter than any gallery file");
  {
    const std::string_view payload = bytes.substr(0, bytes.size() - kTrailer);
    detail::ByteReader t(bytes.substr(payload.size()), source);
    const std::uint64_t stored = t.u64("checksum");
    const std::uint64_t computed = detail::fnv1a64(payload);
    if (stored != computed)
      throw Error(source, 0,
                  "checksum mismatch (file of " + std::to_string(bytes.size()) +
                      " bytes is truncated or corrupted): stored " + std::to_string(stored) + ", computed " +
                      std::to_string(computed));
  }
  if (info.version == kGalleryVersion) {
    detail::inspect_gallery_v2(bytes.substr(0, bytes.size() - kTrailer), source, info);
    return info;
  }
  detail::ByteReader h(bytes.substr(0, bytes.size() - kTrailer), source);
  h.skip(12, "magic and version");
  detail::read_gallery_header(h, info);
  // Bound the counts by the bytes that are there before anything is reserved: a signature needs
  // at least its id, its mask and one row.
  const std::size_t esize = info.element == GalleryElement::kF32 ? 4 : 1;
  const std::uint64_t min_sig = 12 + static_cast<std::uint64_t>(info.dims) * esize;
  if (info.signatures > h.left() / min_sig)
    h.fail("absurd signature count " + std::to_string(info.signatures) + " for the " + std::to_string(h.left()) +
           " bytes that follow");
  detail::check_gallery_counts(h, info);
  return info;
}
/// inspect_gallery over a file (read as load_gallery reads it).
[[nodiscard]] inline GalleryFileInfo inspect_gallery_file(const std::filesystem::path& path) {
  auto in = open_input(path);
  return inspect_gallery(detail::read_gallery_bytes(in, path.string(), detail::regular_file_size(path)), path.string());
}

}  // namespace reid::io
