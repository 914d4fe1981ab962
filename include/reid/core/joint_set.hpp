// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Joint sets: one type per tracker or dataset joint order, with the traits below. Each set
// lives in reid/core/joint_sets/; this header includes them all and adds the contract check,
// look-up by name and the mapping between joint sets through the common (Kinect v2) order.

#include <array>
#include <cstddef>
#include <string_view>
#include <type_traits>

#include "reid/core/joint_sets/base.hpp"
#include "reid/core/joint_sets/kinect_v1.hpp"
#include "reid/core/joint_sets/kinect_v2.hpp"
#include "reid/core/joint_sets/nite.hpp"
#include "reid/core/joint_sets/nite2.hpp"
#include "reid/core/joint_sets/ucalgary18.hpp"

namespace reid {

/// Joint-set traits. Each joint set is a type with:
///   kName, kCount, kNames[kCount], kLinks[], kSymmetric[kCount] (mirror joint, itself for
///   joints on the mid-line), kHandsFeet[] (the subset the NHF signature drops, SPS Sec. III-A)
///   and kToCommon[kCount] (index in the common order, which is the Kinect v2 order).
/// A Skeleton and a Signature carry their joint set as a template argument, so signatures of
/// different joint sets cannot be compared: that is a compile error, not a run-time surprise.

namespace detail {
template <class T, class = void>
struct is_joint_set : std::false_type {};
template <class T>
struct is_joint_set<T, std::void_t<decltype(T::kCount), decltype(T::kNames), decltype(T::kLinks),
                                   decltype(T::kSymmetric), decltype(T::kHandsFeet), decltype(T::kToCommon)>>
    : std::bool_constant<(T::kCount > 0 && T::kCount <= 32)> {};
}  // namespace detail

/// True when T satisfies the joint-set contract above (at most 32 joints: masks are 32-bit).
template <class T>
inline constexpr bool is_joint_set_v = detail::is_joint_set<T>::value;

/// Index of a joint by name, or -1.
template <class JS>
[[nodiscard]] constexpr int joint_index(std::string_view name) noexcept {
  for (int i = 0; i < JS::kCount; ++i)
    if (JS::kNames[static_cast<std::size_t>(i)] == name) return i;
  return -1;
}

/// Index in JS of the joint at common (Kinect v2) index c, or -1 when JS has no such joint.
template <class JS>
[[nodiscard]] constexpr int joint_from_common(int c) noexcept {
  for (int i = 0; i < JS::kCount; ++i)
    if (JS::kToCommon[static_cast<std::size_t>(i)] == c) return i;
  return -1;
}

/// Index in To of joint j of From (the joint with the same common index), or -1 when To has no
/// such joint or j is out of range. The mapping goes by the trackers' labels: Nite's Neck and
/// KinectV1's ShoulderCenter are both the common SpineShoulder, so they map to each other,
/// although the two trackers do not place them at exactly the same point of the body.
template <class From, class To>
[[nodiscard]] constexpr int map_joint(int j) noexcept {
  if (j < 0 || j >= From::kCount) return -1;
  return joint_from_common<To>(From::kToCommon[static_cast<std::size_t>(j)]);
}

/// map_joint<From, To> for every joint of From, as a table (-1 where To has no such joint).
template <class From, class To>
[[nodiscard]] constexpr std::array<int, From::kCount> joint_map() noexcept {
  std::array<int, From::kCount> m{};
  for (int j = 0; j < From::kCount; ++j) m[static_cast<std::size_t>(j)] = map_joint<From, To>(j);
  return m;
}

}  // namespace reid
