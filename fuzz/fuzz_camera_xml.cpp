// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// libFuzzer target: OpenCV FileStorage camera XML (reid::io::parse_camera_xml and the XML subset
// parser under it). Only reid::Error may escape; anything else is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

#include "fuzz_limits.hpp"
#include "reid/io/camera_xml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto c = reid::io::parse_camera_xml(text);
    if (!(c.camera.fx > 0.f) || !(c.camera.fy > 0.f) || !std::isfinite(c.camera.cx) || !std::isfinite(c.camera.cy) ||
        !c.R.allFinite() || !c.t.allFinite())
      __builtin_trap();
  } catch (const reid::Error& e) {
    if (e.line() == 0 || e.file() != "<memory>" || std::string_view(e.what()).size() > 1024) __builtin_trap();
  }
  // Second pass through the bounded stream reader under tight limits: a success must be a
  // success of the in-memory parser under the defaults too, with the same camera.
  try {
    std::istringstream in{std::string(text)};
    const auto c = reid::io::read_camera_xml(in, "<memory>", reid_fuzz::tight_xml_limits());
    const auto d = reid::io::parse_camera_xml(text);
    if (c.camera.fx != d.camera.fx || c.camera.cy != d.camera.cy || c.R != d.R || c.t != d.t) __builtin_trap();
  } catch (const reid::Error& e) {
    if (e.file() != "<memory>" || std::string_view(e.what()).size() > 1024) __builtin_trap();
  }
  return 0;
}
