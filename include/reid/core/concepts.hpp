// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Policy contracts of reid, one trait per requirement. Pipelines check each with a
// static_assert whose message starts with "reid:" and says how to fix the policy; the
// compile-fail tests in tests/compile_fail prove that every message fires.
//
// Descriptor policy D:
//   using value_type = float;            // float rows (Euclidean) or std::uint8_t packed bits (Hamming)
//   static constexpr int dims = 128;     // elements per row; -1 when known only at run time,
//                                        // then `int runtime_dims() const` gives it
//   and either, per keypoint,
//     bool operator()(const ImageView& image, const Keypoint& kp, value_type* row) const;
//   or, for a whole frame (lets a policy share work between joints),
//     void compute(const ImageView& image, const std::vector<Keypoint>& kps,
//                  value_type* rows, std::uint8_t* ok) const;   // row i at rows + i * dims
//   Both return/flag false when the keypoint cannot be described (e.g. too close to the border).
//   dims = -1 needs `int runtime_dims() const`; any other dims must be positive.
// Distance policy: value_type, float row(const T*, const T*, int) const, float finish(float, int) const.
// Joint policy: template <class JS> JointPlan plan(const Keypoints&) const.
// Keypoint source: using joint_set; and either
//     Keypoints operator()(const Skeleton<JS>&, const PinholeCamera&) const;   // from the skeleton
//   or Keypoints operator()(const Frame<JS>&) const;                            // from the whole frame
//   (e.g. joints placed from the image of a person crop). The pipeline prefers the frame form.
// Aggregator: start() returning an accumulator with add(const IdentityScores&) and result().

#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "reid/core/camera.hpp"
#include "reid/core/frame.hpp"
#include "reid/core/identity_scores.hpp"
#include "reid/core/image_view.hpp"
#include "reid/core/joint_plan.hpp"
#include "reid/core/keypoint.hpp"
#include "reid/core/skeleton.hpp"

namespace reid {
class FrameCloud;  // reid/descriptors3d/frame_cloud.hpp: what 3D descriptors take

namespace detail {

template <class T>
inline constexpr bool dependent_false_v = false;

/// What default_distance gives for an element type that has no default distance: not a
/// distance; naming it is fine, using it gives one readable error.
template <class T>
struct NoDefaultDistance {
  static_assert(dependent_false_v<T>,
                "reid: no default distance for this descriptor element type; use float rows (Euclidean) or "
                "packed std::uint8_t rows (Hamming), or pass a distance policy explicitly");
};
/// What default_distance_t gives for a descriptor without value_type (the descriptor check
/// reports that; this marker only keeps the error from cascading).
struct DescriptorWithoutValueType {};

template <class T>
struct is_no_default_distance : std::false_type {};
template <class T>
struct is_no_default_distance<NoDefaultDistance<T>> : std::true_type {};

template <class T, class = void>
struct has_value_type : std::false_type {};
template <class T>
struct has_value_type<T, std::void_t<typename T::value_type>> : std::true_type {};

template <class T, class = void>
struct has_dims : std::false_type {};
template <class T>
struct has_dims<T, std::void_t<decltype(T::dims)>> : std::is_convertible<decltype(T::dims), int> {};

template <class D, class = void>
struct has_keypoint_call : std::false_type {};
template <class D>
struct has_keypoint_call<
    D, std::void_t<decltype(std::declval<const D&>()(std::declval<const ImageView&>(), std::declval<const Keypoint&>(),
                                                     std::declval<typename D::value_type*>()))>>
    : std::is_convertible<decltype(std::declval<const D&>()(std::declval<const ImageView&>(),
                                                            std::declval<const Keypoint&>(),
                                                            std::declval<typename D::value_type*>())),
                          bool> {};

template <class D, class = void>
struct has_batch_compute : std::false_type {};
template <class D>
struct has_batch_compute<D, std::void_t<decltype(std::declval<const D&>().compute(
                                std::declval<const ImageView&>(), std::declval<const std::vector<Keypoint>&>(),
                                std::declval<typename D::value_type*>(), std::declval<std::uint8_t*>()))>>
    : std::true_type {};

/// A 3D descriptor: `void compute(FrameCloud&, const std::vector<Keypoint>&, value_type*, std::uint8_t*) const`.
template <class D, class = void>
struct has_cloud_compute : std::false_type {};
template <class D>
struct has_cloud_compute<D, std::void_t<decltype(std::declval<const D&>().compute(
                                std::declval<FrameCloud&>(), std::declval<const std::vector<Keypoint>&>(),
                                std::declval<typename D::value_type*>(), std::declval<std::uint8_t*>()))>>
    : std::true_type {};

template <class D, class = void>
struct has_runtime_dims : std::false_type {};
template <class D>
struct has_runtime_dims<D, std::void_t<decltype(std::declval<const D&>().runtime_dims())>> : std::true_type {};

template <class Dist, class = void>
struct is_distance : std::false_type {};
template <class Dist>
struct is_distance<
    Dist, std::void_t<typename Dist::value_type,
                      decltype(std::declval<const Dist&>().row(std::declval<const typename Dist::value_type*>(),
                                                               std::declval<const typename Dist::value_type*>(), 1)),
                      decltype(std::declval<const Dist&>().finish(0.f, 1))>> : std::true_type {};

template <class P, class JS, class = void>
struct is_joint_policy : std::false_type {};
template <class P, class JS>
struct is_joint_policy<
    P, JS, std::void_t<decltype(std::declval<const P&>().template plan<JS>(std::declval<const Keypoints&>()))>>
    : std::is_same<decltype(std::declval<const P&>().template plan<JS>(std::declval<const Keypoints&>())), JointPlan> {
};

template <class S, class = void>
struct is_skeleton_keypoint_source : std::false_type {};
template <class S>
struct is_skeleton_keypoint_source<
    S, std::void_t<typename S::joint_set,
                   decltype(std::declval<const S&>()(std::declval<const Skeleton<typename S::joint_set>&>(),
                                                     std::declval<const PinholeCamera&>()))>>
    : std::is_same<decltype(std::declval<const S&>()(std::declval<const Skeleton<typename S::joint_set>&>(),
                                                     std::declval<const PinholeCamera&>())),
                   Keypoints> {};

template <class S, class = void>
struct is_frame_keypoint_source : std::false_type {};
template <class S>
struct is_frame_keypoint_source<
    S, std::void_t<typename S::joint_set,
                   decltype(std::declval<const S&>()(std::declval<const Frame<typename S::joint_set>&>()))>>
    : std::is_same<decltype(std::declval<const S&>()(std::declval<const Frame<typename S::joint_set>&>())), Keypoints> {
};

template <class S>
struct is_keypoint_source
    : std::bool_constant<is_skeleton_keypoint_source<S>::value || is_frame_keypoint_source<S>::value> {};

template <class A, class = void>
struct is_aggregator : std::false_type {};
template <class A>
struct is_aggregator<A,
                     std::void_t<decltype(std::declval<const A&>().start()),
                                 decltype(std::declval<decltype(std::declval<const A&>().start())&>().add(
                                     std::declval<const IdentityScores&>())),
                                 decltype(std::declval<const decltype(std::declval<const A&>().start())&>().result())>>
    : std::true_type {};

template <class D>
constexpr bool valid_dims() {
  if constexpr (has_dims<D>::value) {
    return D::dims > 0 || (D::dims == -1 && has_runtime_dims<D>::value);
  } else {
    return false;
  }
}
template <class D>
constexpr bool has_call() {
  if constexpr (has_value_type<D>::value) {
    return has_keypoint_call<D>::value || has_batch_compute<D>::value || has_cloud_compute<D>::value;
  } else {
    return false;
  }
}
}  // namespace detail

template <class D>
inline constexpr bool is_descriptor_v =
    detail::has_value_type<D>::value&& detail::valid_dims<D>() && detail::has_call<D>();
template <class Dist>
inline constexpr bool is_distance_v = detail::is_distance<Dist>::value;

#if defined(__cpp_concepts) && __cpp_concepts >= 201907L
/// Under C++20 the same traits are concepts, for constraining user code.
template <class D>
concept Descriptor = is_descriptor_v<D>;
template <class Dist>
concept Distance = is_distance_v<Dist>;
template <class P, class JS>
concept JointPolicy = detail::is_joint_policy<P, JS>::value;
template <class S>
concept KeypointSource = detail::is_keypoint_source<S>::value;
template <class A>
concept Aggregator = detail::is_aggregator<A>::value;
#endif

/// Compile-time check of a descriptor policy: at most one `reid:` message, the first unmet
/// requirement, and no cascade. Returns whether D is a descriptor.
template <class D>
constexpr bool check_descriptor() {
  if constexpr (!detail::has_value_type<D>::value) {
    static_assert(detail::dependent_false_v<D>,
                  "reid: a descriptor policy needs `using value_type = float;` (real rows) or "
                  "`using value_type = std::uint8_t;` (packed binary rows)");
    return false;
  } else if constexpr (!detail::has_dims<D>::value) {
    static_assert(
        detail::dependent_false_v<D>,
        "reid: a descriptor policy needs `static constexpr int dims = N;` (elements per row, -1 for run time)");
    return false;
  } else if constexpr (D::dims == -1 && !detail::has_runtime_dims<D>::value) {
    static_assert(detail::dependent_false_v<D>,
                  "reid: a descriptor policy with `dims = -1` needs `int runtime_dims() const` giving the row length "
                  "at run time");
    return false;
  } else if constexpr (!(D::dims > 0 || D::dims == -1)) {
    static_assert(detail::dependent_false_v<D>,
                  "reid: a descriptor policy's `dims` must be positive, or -1 with `int runtime_dims() const`");
    return false;
  } else if constexpr (!detail::has_call<D>()) {
    static_assert(
        detail::dependent_false_v<D>,
        "reid: a descriptor policy needs `bool operator()(const ImageView&, const Keypoint&, value_type* row) "
        "const` or `void compute(const ImageView&, const std::vector<Keypoint>&, value_type*, std::uint8_t*) "
        "const` (or, for a 3D descriptor, `void compute(FrameCloud&, const std::vector<Keypoint>&, value_type*, "
        "std::uint8_t*) const`)");
    return false;
  } else {
    return true;
  }
}

/// Compile-time check of a distance for descriptor D (call after check_descriptor<D>()): at
/// most one `reid:` message. Returns whether the pair works.
template <class D, class Dist>
constexpr bool check_distance() {
  if constexpr (std::is_same_v<Dist, detail::DescriptorWithoutValueType> || !detail::has_value_type<D>::value) {
    return false;  // the descriptor check has said it: D has no value_type
  } else if constexpr (detail::is_no_default_distance<Dist>::value) {
    static_assert(detail::dependent_false_v<D>,
                  "reid: no default distance for this descriptor element type; use float rows (Euclidean) or "
                  "packed std::uint8_t rows (Hamming), or pass a distance policy explicitly");
    return false;
  } else if constexpr (!is_distance_v<Dist>) {
    static_assert(detail::dependent_false_v<D>,
                  "reid: a distance policy needs value_type, `float row(const T*, const T*, int) const` and "
                  "`float finish(float, int) const`; see reid::Euclidean");
    return false;
  } else if constexpr (std::is_same_v<typename Dist::value_type, std::uint8_t> &&
                       !std::is_same_v<typename D::value_type, std::uint8_t>) {
    static_assert(
        detail::dependent_false_v<D>,
        "reid: Hamming distance needs a binary (std::uint8_t) descriptor; use Euclidean for float descriptors");
    return false;
  } else if constexpr (std::is_floating_point_v<typename Dist::value_type> &&
                       std::is_same_v<typename D::value_type, std::uint8_t>) {
    static_assert(detail::dependent_false_v<D>,
                  "reid: Euclidean distance needs a real (float) descriptor; use Hamming for binary (std::uint8_t) "
                  "descriptors");
    return false;
  } else if constexpr (!std::is_same_v<typename Dist::value_type, typename D::value_type>) {
    static_assert(detail::dependent_false_v<D>,
                  "reid: the distance's value_type must equal the descriptor's value_type");
    return false;
  } else {
    return true;
  }
}

/// Both checks, each reporting at most one message.
template <class D, class Dist>
constexpr bool check_descriptor_and_distance() {
  constexpr bool d = check_descriptor<D>();
  constexpr bool dist = check_distance<D, Dist>();
  return d && dist;
}

/// Compile-time check of a keypoint source: one message when it is not one.
template <class S>
constexpr bool check_keypoint_source() {
  if constexpr (!detail::is_keypoint_source<S>::value) {
    static_assert(
        detail::dependent_false_v<S>,
        "reid: the keypoint source needs `using joint_set = JS;` and `Keypoints operator()(const Skeleton<JS>&, "
        "const PinholeCamera&) const` or `Keypoints operator()(const Frame<JS>&) const`; see reid::SkeletonJoints");
    return false;
  } else {
    return true;
  }
}

/// Compile-time check of a joint policy for joint set JS.
template <class P, class JS>
constexpr bool check_joint_policy() {
  if constexpr (!detail::is_joint_policy<P, JS>::value) {
    static_assert(detail::dependent_false_v<P>,
                  "reid: a joint policy needs `template <class JS> JointPlan plan(const Keypoints&) const`; see "
                  "reid::TrackedJoints");
    return false;
  } else {
    return true;
  }
}

/// Compile-time check of an aggregator.
template <class A>
constexpr bool check_aggregator() {
  if constexpr (!detail::is_aggregator<A>::value) {
    static_assert(detail::dependent_false_v<A>,
                  "reid: an aggregator needs `start()` returning an accumulator with add(const IdentityScores&) and "
                  "result(); see reid::Vote");
    return false;
  } else {
    return true;
  }
}

}  // namespace reid
