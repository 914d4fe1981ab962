// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Thread safety: the functions here keep no shared state; calls on different objects or files may
// run on several threads at once.

// Person-crop data sets as the PETA copy names them: CAVIAR4REID (D. S. Cheng et al., BMVC 2011)
// and VIPeR (D. Gray et al., PETS 2007): file-name parsers and readers of the folders' manifest.csv.

#include <filesystem>
#include <istream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/io/text.hpp"

namespace reid::io {

/// A CAVIAR4REID crop named PPPP_III.jpg.
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
struct CaviarCrop {
  int person = 0;  ///< PPPP, 1..72 in the data set
  int index = 0;   ///< III, 1..20
  /// 1 for images 001-010, 2 for 011-020: the common usage (10 images per camera view). The data
  /// set's page does not state it; ../shared/data/README.md reports it checked by eye.
  int view = 0;
};

/// A VIPeR crop named PPP_AAA_C.bmp (AAA has 1 to 3 digits: 0, 45, 90, 135, 180, 315).
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
struct ViperCrop {
  int person = 0;     ///< PPP, the original VIPeR person number (0..873, not contiguous)
  int angle_deg = 0;  ///< viewpoint angle of the original file name, 0..359
  int camera = 0;     ///< 1 = original cam_a, 2 = cam_b
};

namespace detail {
[[nodiscard]] inline bool ends_with_ci(std::string_view s, std::string_view suffix) noexcept {
  return s.size() >= suffix.size() && iequals(s.substr(s.size() - suffix.size()), suffix);
}
}  // namespace detail

/// Parses "PPPP_III.jpg" (a directory part is ignored, the extension's case too); empty when the
/// name does not fit or the index is outside 1..20 (no camera view then).
[[nodiscard]] inline std::optional<CaviarCrop> try_parse_caviar_name(std::string_view name) noexcept {
  name = detail::file_name_of(name);
  if (name.size() != 12 || name[4] != '_' || !detail::ends_with_ci(name, ".jpg")) return std::nullopt;
  const std::string_view p = name.substr(0, 4), i = name.substr(5, 3);
  if (!detail::all_digits(p, 4) || !detail::all_digits(i, 3)) return std::nullopt;
  CaviarCrop c{detail::digits_value(p), detail::digits_value(i), 0};
  if (c.index < 1 || c.index > 20) return std::nullopt;
  c.view = c.index <= 10 ? 1 : 2;
  return c;
}

/// try_parse_caviar_name, throwing reid::Error(name, 0, what) when the name does not fit.
[[nodiscard]] inline CaviarCrop parse_caviar_name(std::string_view name) {
  if (auto c = try_parse_caviar_name(name)) return *c;
  throw Error(std::string(name), 0, "not a CAVIAR4REID crop name (expected PPPP_III.jpg with III in 001..020)");
}

/// Parses "PPP_AAA_C.bmp" (a directory part is ignored, the extension's case too); empty when the
/// name does not fit, the angle is not in 0..359 or the camera is not 1 or 2.
[[nodiscard]] inline std::optional<ViperCrop> try_parse_viper_name(std::string_view name) noexcept {
  name = detail::file_name_of(name);
  if (!detail::ends_with_ci(name, ".bmp")) return std::nullopt;
  name.remove_suffix(4);
  const std::size_t a = name.find('_');
  const std::size_t b = a == std::string_view::npos ? a : name.find('_', a + 1);
  if (b == std::string_view::npos) return std::nullopt;
  const std::string_view p = name.substr(0, a), g = name.substr(a + 1, b - a - 1), c = name.substr(b + 1);
  if (!detail::all_digits(p, 3) || !detail::all_digits(g) || g.size() > 3 || !detail::all_digits(c, 1))
    return std::nullopt;
  ViperCrop v{detail::digits_value(p), detail::digits_value(g), detail::digits_value(c)};
  if (v.angle_deg > 359 || (v.camera != 1 && v.camera != 2)) return std::nullopt;
  return v;
}

/// try_parse_viper_name, throwing reid::Error(name, 0, what) when the name does not fit.
[[nodiscard]] inline ViperCrop parse_viper_name(std::string_view name) {
  if (auto v = try_parse_viper_name(name)) return *v;
  throw Error(std::string(name), 0, "not a VIPeR crop name (expected PPP_AAA_C.bmp, AAA in 0..359, C 1 or 2)");
}

/// One row of caviar4reid/manifest.csv.
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
struct CaviarEntry {
  std::string file;           ///< relative to the folder, e.g. "images/0001_001.jpg"
  CaviarCrop crop;            ///< person_id, image_index, view_assumed (checked against the file name)
  int views_of_person = 0;    ///< n_views_of_person: 1 (10 images) or 2 (20 images)
  int width = 0, height = 0;  ///< pixels
};

/// One row of viper/manifest.csv.
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
struct ViperEntry {
  std::string file;           ///< relative to the folder, e.g. "images/000_45_1.bmp"
  ViperCrop crop;             ///< person_id, cam, viewpoint_angle_deg (checked against the file name)
  int width = 0, height = 0;  ///< pixels
};

namespace detail {
inline void expect_header(LineReader& r, std::string_view expected) {
  if (!r.next()) r.fail("empty file (expected the header " + quote(expected, 120) + ")");
  if (trim(r.line()) != expected)
    r.fail("unexpected header " + quote(r.line(), 120) + ", expected " + quote(expected, 120));
}
[[nodiscard]] inline std::string manifest_file(const LineReader& r, std::string_view f) {
  if (f.empty()) r.fail("column 1: empty file name");
  return std::string(f);
}
}  // namespace detail

/// Reads caviar4reid/manifest.csv: header "file,person_id,image_index,view_assumed,
/// n_views_of_person,width,height", then one row per image (CRLF or LF line ends). The numeric
/// columns must agree with the file name (PPPP_III.jpg).
/// Throws reid::Error(source, line, what) for an empty file, another header, a wrong column
/// count, a non-integer field, a file name that is not a crop name, a disagreement, or more
/// than `limits` allow (rows, lines, bytes).
[[nodiscard]] inline std::vector<CaviarEntry> read_caviar_manifest(std::istream& in,
                                                                   std::string source = std::string(kMemorySource),
                                                                   const TextLimits& limits = {}) {
  LineReader r(in, std::move(source), limits);
  detail::expect_header(r, "file,person_id,image_index,view_assumed,n_views_of_person,width,height");
  std::vector<CaviarEntry> out;
  while (r.next()) {
    if (detail::trim(r.line()).empty()) continue;
    const auto t = r.columns(7, ',', "file,person_id,image_index,view_assumed,n_views_of_person,width,height");
    r.count_row("manifest rows");
    CaviarEntry e;
    e.file = detail::manifest_file(r, t[0]);
    const auto c = try_parse_caviar_name(e.file);
    if (!c) r.fail("column 1: " + detail::quote(e.file) + " is not a CAVIAR4REID crop name PPPP_III.jpg");
    e.crop.person = static_cast<int>(r.integer(t[1], 2, 0, 9999));
    e.crop.index = static_cast<int>(r.integer(t[2], 3, 1, 20));
    e.crop.view = static_cast<int>(r.integer(t[3], 4, 1, 2));
    e.views_of_person = static_cast<int>(r.integer(t[4], 5, 1, 2));
    e.width = static_cast<int>(r.integer(t[5], 6, 1, 1 << 20));
    e.height = static_cast<int>(r.integer(t[6], 7, 1, 1 << 20));
    if (e.crop.person != c->person || e.crop.index != c->index || e.crop.view != c->view)
      r.fail("person/index/view " + std::to_string(e.crop.person) + "/" + std::to_string(e.crop.index) + "/" +
             std::to_string(e.crop.view) + " disagree with the file name " + detail::quote(e.file) + " (" +
             std::to_string(c->person) + "/" + std::to_string(c->index) + "/" + std::to_string(c->view) + ")");
    if (e.crop.view > e.views_of_person)
      r.fail("view_assumed " + std::to_string(e.crop.view) + " of a person seen in " +
             std::to_string(e.views_of_person) + " view(s)");
    out.push_back(std::move(e));
  }
  if (out.empty()) r.fail("no rows after the header");
  return out;
}

/// Reads viper/manifest.csv: header "file,person_id,cam,original_folder,viewpoint_angle_deg,
/// width,height", then one row per image; original_folder is cam_a for cam 1 and cam_b for cam 2.
/// The numeric columns must agree with the file name (PPP_AAA_C.bmp).
/// Throws reid::Error(source, line, what) as read_caviar_manifest.
[[nodiscard]] inline std::vector<ViperEntry> read_viper_manifest(std::istream& in,
                                                                 std::string source = std::string(kMemorySource),
                                                                 const TextLimits& limits = {}) {
  LineReader r(in, std::move(source), limits);
  detail::expect_header(r, "file,person_id,cam,original_folder,viewpoint_angle_deg,width,height");
  std::vector<ViperEntry> out;
  while (r.next()) {
    if (detail::trim(r.line()).empty()) continue;
    const auto t = r.columns(7, ',', "file,person_id,cam,original_folder,viewpoint_angle_deg,width,height");
    r.count_row("manifest rows");
    ViperEntry e;
    e.file = detail::manifest_file(r, t[0]);
    const auto v = try_parse_viper_name(e.file);
    if (!v) r.fail("column 1: " + detail::quote(e.file) + " is not a VIPeR crop name PPP_AAA_C.bmp");
    e.crop.person = static_cast<int>(r.integer(t[1], 2, 0, 999));
    e.crop.camera = static_cast<int>(r.integer(t[2], 3, 1, 2));
    const std::string_view folder = e.crop.camera == 1 ? "cam_a" : "cam_b";
    if (t[3] != folder)
      r.fail("column 4: original_folder " + detail::quote(t[3]) + " for cam " + std::to_string(e.crop.camera) +
             ", expected " + std::string(folder));
    e.crop.angle_deg = static_cast<int>(r.integer(t[4], 5, 0, 359));
    e.width = static_cast<int>(r.integer(t[5], 6, 1, 1 << 20));
    e.height = static_cast<int>(r.integer(t[6], 7, 1, 1 << 20));
    if (e.crop.person != v->person || e.crop.camera != v->camera || e.crop.angle_deg != v->angle_deg)
      r.fail("person/angle/cam " + std::to_string(e.crop.person) + "/" + std::to_string(e.crop.angle_deg) + "/" +
             std::to_string(e.crop.camera) + " disagree with the file name " + detail::quote(e.file) + " (" +
             std::to_string(v->person) + "/" + std::to_string(v->angle_deg) + "/" + std::to_string(v->camera) + ")");
    out.push_back(std::move(e));
  }
  if (out.empty()) r.fail("no rows after the header");
  return out;
}

/// read_caviar_manifest over a file. Throws reid::Error(path, 0, "cannot open ...") when it cannot.
[[nodiscard]] inline std::vector<CaviarEntry> read_caviar_manifest(const std::filesystem::path& path,
                                                                   const TextLimits& limits = {}) {
  auto in = open_input(path);
  return read_caviar_manifest(in, path.string(), limits);
}

/// read_viper_manifest over a file. Throws reid::Error(path, 0, "cannot open ...") when it cannot.
[[nodiscard]] inline std::vector<ViperEntry> read_viper_manifest(const std::filesystem::path& path,
                                                                 const TextLimits& limits = {}) {
  auto in = open_input(path);
  return read_viper_manifest(in, path.string(), limits);
}

/// The manifest readers over bytes in memory (for tests and fuzzing).
[[nodiscard]] inline std::vector<CaviarEntry> parse_caviar_manifest(std::string_view text,
                                                                    std::string source = std::string(kMemorySource),
                                                                    const TextLimits& limits = {}) {
  std::istringstream in{std::string(text)};
  return read_caviar_manifest(in, std::move(source), limits);
}
[[nodiscard]] inline std::vector<ViperEntry> parse_viper_manifest(std::string_view text,
                                                                  std::string source = std::string(kMemorySource),
                                                                  const TextLimits& limits = {}) {
  std::istringstream in{std::string(text)};
  return read_viper_manifest(in, std::move(source), limits);
}

}  // namespace reid::io
