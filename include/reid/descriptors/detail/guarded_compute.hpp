// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The refusal boilerplate of the noexcept batch descriptors (reid::Orb, reid::Freak): null
// pointers or no keypoints write nothing; otherwise every row and flag starts "not described",
// an empty image or an unusable setting stops there, and an exception from the body (allocation
// failure) resets everything to "not described" instead of escaping.
// Thread safety: a free function; it touches only the caller's buffers.

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "reid/core/image_view.hpp"
#include "reid/core/keypoint.hpp"

namespace reid::detail {

/// Runs `body()` (which writes rows of `dims` values and ok flags for `count` keypoints) under
/// the rules of the file comment; `usable` is the descriptor's valid_setting().
template <class T, class Body>
inline void guarded_compute(const ImageView& image, const Keypoint* kps, std::size_t count, T* rows, std::uint8_t* ok,
                            std::size_t dims, bool usable, Body&& body) noexcept {
  if (count == 0 || kps == nullptr || rows == nullptr || ok == nullptr) return;
  const auto clear = [&] {
    std::fill_n(rows, count * dims, T{});
    std::fill_n(ok, count, std::uint8_t{0});
  };
  clear();
  if (image.empty() || !usable) return;
  try {
    body();
  } catch (...) {  // allocation failure: report "not described", never throw
    clear();
  }
}

}  // namespace reid::detail
