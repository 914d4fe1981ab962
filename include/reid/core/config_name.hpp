// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The name of a policy's configuration, as gallery files record it (io/gallery_file.hpp): a
// pipeline's config_name() joins those of its policies, so a gallery made with another
// descriptor setting, joint policy or distance is refused when loaded.

#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace reid {

namespace detail {
template <class P, class = void>
struct has_config_name_member : std::false_type {};
template <class P>
struct has_config_name_member<P, std::void_t<decltype(std::string(std::declval<const P&>().config_name()))>>
    : std::true_type {};
template <class P, class = void>
struct has_policy_kname : std::false_type {};
template <class P>
struct has_policy_kname<P, std::void_t<decltype(std::string_view(P::kName))>> : std::true_type {};
}  // namespace detail

/// A setting value in a configuration name: the shortest "%.9g" text (round-trips a float).
[[nodiscard]] inline std::string config_number(double v) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.9g", v);
  return std::string(buf, n > 0 ? static_cast<std::size_t>(n) : 0u);
}

/// The fallback name of a policy that has neither config_name() nor kName.
inline constexpr std::string_view kUnnamedPolicy = "unnamed";

/// A policy's configuration name: `p.config_name()` when it has one (its kName and the setting
/// values that change its output, e.g. "sift{grid_radius_factor=1,...}"); else `P::kName`; else
/// "unnamed" (documented fallback: a user-written policy still works, but a gallery file then
/// cannot tell it from another unnamed policy; add `static constexpr std::string_view kName`).
template <class P>
[[nodiscard]] std::string policy_config_name(const P& p) {
  if constexpr (detail::has_config_name_member<P>::value) {
    return std::string(p.config_name());
  } else if constexpr (detail::has_policy_kname<P>::value) {
    (void)p;
    return std::string(std::string_view(P::kName));
  } else {
    (void)p;
    return std::string(kUnnamedPolicy);
  }
}

}  // namespace reid
