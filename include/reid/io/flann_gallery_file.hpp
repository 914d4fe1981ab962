// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Saving and loading reid::flann::FlannGallery (component reid::flann) with the functions of
// io/gallery_file.hpp: serialize_gallery / save_gallery and parse_gallery_as / load_gallery_as
// <FlannGallery<T, JS, Dist>>. Kind 2 (flann_gallery) of the format in io/gallery_format.hpp:
// CONF as for reid::Gallery; SETG: i32 min_common_joints, u8 exact, i32 checks, i32 knn, u32
// index_mask, i32 trees, i32 branching, i32 leaf_max_size; ENTR: the signatures as for
// reid::Gallery. The index is not saved: it is built again on the first match after loading
// (FLANN seeds its approximate builds at random, so only exact mode gives identical scores).
// The only io header that includes FLANN (the header check compiles it with the flann group).
// Thread safety: as io/gallery_file.hpp (saving only reads the gallery: const members).

#include <cstdint>
#include <string>
#include <string_view>

#include "reid/flann/flann_gallery.hpp"
#include "reid/io/gallery_file.hpp"

namespace reid::io::detail {

template <class T, class JS, class Dist>
struct GalleryCodec<reid::flann::FlannGallery<T, JS, Dist>> {
  using G = reid::flann::FlannGallery<T, JS, Dist>;
  static constexpr GalleryKind kind = GalleryKind::kFlann;
  static GalleryConfig config(const G& g, std::string_view descriptor) {
    return signature_config<T, JS, Dist>(descriptor, g.dims());
  }
  static GalleryConfig expected(std::string_view descriptor, int dims = -1) {
    return signature_config<T, JS, Dist>(descriptor, dims);
  }
  static void write_setting(ByteWriter& w, const G& g, const std::string& source) {
    const auto& s = g.setting();
    if (s.min_common_joints < 1 || s.min_common_joints > JS::kCount)
      throw Error(source, 0,
                  "Setting::min_common_joints " + std::to_string(s.min_common_joints) + " outside 1.." +
                      std::to_string(JS::kCount) + " (the joint count); refusing to save");
    if ((s.index_mask & ~JointMask::first(JS::kCount)) != JointMask())
      throw Error(source, 0, "Setting::index_mask has joints beyond the joint set; refusing to save");
    if (s.knn < 1 || s.trees < 1 || s.branching < 2 || s.leaf_max_size < 1)
      throw Error(source, 0, "Setting knn, trees, leaf_max_size must be >= 1 and branching >= 2; refusing to save");
    w.i32(static_cast<std::int32_t>(s.min_common_joints));
    w.u8(s.exact ? 1 : 0);
    w.i32(s.checks);
    w.i32(s.knn);
    w.u32(s.index_mask.bits());
    w.i32(s.trees);
    w.i32(s.branching);
    w.i32(s.leaf_max_size);
  }
  static void write_entries(ByteWriter& w, const G& g, const std::string& source) { write_signatures(w, g, source); }
  static G read(std::string_view payload, const GalleryFileInfo& info, const std::string& source, Dist dist = Dist{}) {
    typename G::Setting s;
    {
      ByteReader st = section_reader(payload, *info.section("SETG"), source);
      s.min_common_joints = st.i32("min_common_joints");  // checked by inspect_gallery
      const std::uint8_t exact = st.u8("Setting::exact");
      if (exact > 1) st.fail("Setting::exact " + std::to_string(exact) + " (0 or 1)");
      s.exact = exact == 1;
      s.checks = st.i32("Setting::checks");
      s.knn = st.i32("Setting::knn");
      s.index_mask = JointMask(st.u32("Setting::index_mask"));
      if ((s.index_mask & ~JointMask::first(JS::kCount)) != JointMask())
        st.fail("Setting::index_mask has joints beyond the " + std::to_string(JS::kCount) + " of the joint set");
      s.trees = st.i32("Setting::trees");
      s.branching = st.i32("Setting::branching");
      s.leaf_max_size = st.i32("Setting::leaf_max_size");
      if (s.knn < 1 || s.trees < 1 || s.branching < 2 || s.leaf_max_size < 1)
        st.fail("Setting knn, trees, leaf_max_size must be >= 1 and branching >= 2");
      if (st.left() != 0) st.fail(std::to_string(st.left()) + " bytes left at the end of section 'SETG'");
    }
    G g(s, dist);
    read_signatures(payload, info, source, g);
    return g;
  }
};

}  // namespace reid::io::detail
