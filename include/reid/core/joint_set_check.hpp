// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Compile-time check of a joint-set type, member by member: a custom joint set that lacks
// one member is told which, in one `reid:` message, with no cascade.

#include <cstddef>
#include <type_traits>
#include <utility>

#include "reid/core/joint_set.hpp"

namespace reid {
namespace detail {

template <class T>
inline constexpr bool joint_set_false_v = false;

#define REID_DETAIL_HAS_MEMBER(trait, member) \
  template <class T, class = void>            \
  struct trait : std::false_type {};          \
  template <class T>                          \
  struct trait<T, std::void_t<decltype(T::member)>> : std::true_type {};
REID_DETAIL_HAS_MEMBER(js_has_count, kCount)
REID_DETAIL_HAS_MEMBER(js_has_names, kNames)
REID_DETAIL_HAS_MEMBER(js_has_links, kLinks)
REID_DETAIL_HAS_MEMBER(js_has_symmetric, kSymmetric)
REID_DETAIL_HAS_MEMBER(js_has_hands_feet, kHandsFeet)
REID_DETAIL_HAS_MEMBER(js_has_to_common, kToCommon)
#undef REID_DETAIL_HAS_MEMBER

}  // namespace detail

/// True when JS is a joint set; otherwise one static_assert names the first missing member.
template <class JS>
constexpr bool check_joint_set() {
  using detail::joint_set_false_v;
  if constexpr (!detail::js_has_count<JS>::value) {
    static_assert(
        joint_set_false_v<JS>,
        "reid: not a joint set: a joint set type (such as reid::KinectV1) needs `static constexpr int kCount`");
    return false;
  } else if constexpr (!(JS::kCount > 0 && JS::kCount <= 32)) {
    static_assert(joint_set_false_v<JS>, "reid: a joint set's kCount must be between 1 and 32 (masks are 32-bit)");
    return false;
  } else if constexpr (!detail::js_has_names<JS>::value) {
    static_assert(joint_set_false_v<JS>,
                  "reid: a joint set needs `static constexpr std::array<std::string_view, kCount> kNames`");
    return false;
  } else if constexpr (!detail::js_has_links<JS>::value) {
    static_assert(joint_set_false_v<JS>, "reid: a joint set needs `static constexpr std::array<JointLink, N> kLinks`");
    return false;
  } else if constexpr (!detail::js_has_symmetric<JS>::value) {
    static_assert(joint_set_false_v<JS>,
                  "reid: a joint set needs `static constexpr std::array<int, kCount> kSymmetric` (the mirror joint, "
                  "itself on the mid-line)");
    return false;
  } else if constexpr (!detail::js_has_hands_feet<JS>::value) {
    static_assert(joint_set_false_v<JS>,
                  "reid: a joint set needs `static constexpr std::array<int, N> kHandsFeet` (the joints NHF drops)");
    return false;
  } else if constexpr (!detail::js_has_to_common<JS>::value) {
    static_assert(
        joint_set_false_v<JS>,
        "reid: a joint set needs `static constexpr std::array<int, kCount> kToCommon` (index in the Kinect v2 "
        "order)");
    return false;
  } else if constexpr (std::size(JS::kNames) != static_cast<std::size_t>(JS::kCount) ||
                       std::size(JS::kSymmetric) != static_cast<std::size_t>(JS::kCount) ||
                       std::size(JS::kToCommon) != static_cast<std::size_t>(JS::kCount)) {
    static_assert(joint_set_false_v<JS>,
                  "reid: a joint set's kNames, kSymmetric and kToCommon need kCount entries each");
    return false;
  } else {
    return true;
  }
}

namespace detail {
/// JS::kCount for a joint set, 1 otherwise (keeps a failed check from cascading).
template <class JS>
constexpr int joint_count_or_one() {
  if constexpr (js_has_count<JS>::value) {
    if constexpr (JS::kCount > 0 && JS::kCount <= 32)
      return JS::kCount;
    else
      return 1;
  } else {
    return 1;
  }
}
}  // namespace detail

}  // namespace reid
