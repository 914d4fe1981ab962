// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string_view>
#include <type_traits>

#include "reid/core/concepts.hpp"
#include "reid/core/signature.hpp"

namespace reid {

// Distances are stateless value types: every member is const and safe to call concurrently.

/// Euclidean distance, SPS Eq. 5, for real-valued (float) descriptors.
/// `row` returns the squared L2 distance of two rows; `finish` turns the sum over the compared
/// joints into the distance, normalised per compared joint: sqrt(sum / joints).
/// Thread safety: stateless; every member is const and safe to call from several threads at once.
struct Euclidean {
  using value_type = float;
  static constexpr std::string_view kName = "euclidean";
  [[nodiscard]] float row(const float* a, const float* b, int n) const noexcept {
    using V = Eigen::Map<const Eigen::VectorXf>;
    return (V(a, n) - V(b, n)).squaredNorm();
  }
  [[nodiscard]] float finish(float sum, int joints) const noexcept {
    return std::sqrt(sum / static_cast<float>(joints));
  }
};

/// Euclidean distance averaged per joint: `row` is the L2 distance of two rows and `finish` their
/// mean over the compared joints, where Euclidean (SPS Eq. 5) takes the root of the mean square.
/// A joint that is far off (misplaced, occluded) then weighs linearly, not quadratically, so a few
/// bad joints cannot outvote the rest. Measured on CAVIAR4REID M = 5 (RootSIFT at CropJoints, the
/// mean over shots): rank-1 17.0 % with Euclidean, 18.4 % with this.
/// Thread safety: stateless; every member is const and safe to call from several threads at once.
struct EuclideanPerJoint {
  using value_type = float;
  static constexpr std::string_view kName = "euclidean-per-joint";
  [[nodiscard]] float row(const float* a, const float* b, int n) const noexcept {
    using V = Eigen::Map<const Eigen::VectorXf>;
    return (V(a, n) - V(b, n)).norm();
  }
  [[nodiscard]] float finish(float sum, int joints) const noexcept { return sum / static_cast<float>(joints); }
};

/// Hamming distance, SPS Eq. 6, for binary descriptors packed 8 bits per std::uint8_t.
/// `row` counts differing bits with popcount; `finish` divides by the compared joints.
/// Thread safety: stateless; every member is const and safe to call from several threads at once.
struct Hamming {
  using value_type = std::uint8_t;
  static constexpr std::string_view kName = "hamming";
  [[nodiscard]] float row(const std::uint8_t* a, const std::uint8_t* b, int n) const noexcept {
    std::uint64_t bits = 0;
    int i = 0;
    for (; i + 8 <= n; i += 8) {
      std::uint64_t x, y;
      std::memcpy(&x, a + i, 8);
      std::memcpy(&y, b + i, 8);
      bits += popcount64(x ^ y);
    }
    for (; i < n; ++i) bits += popcount64(static_cast<std::uint64_t>(a[i] ^ b[i]));
    return static_cast<float>(bits);
  }
  /// Bit count without a libgcc call when the target has no POPCNT instruction enabled (the
  /// default x86-64 flags): a branch-free SWAR count, which the compiler can also vectorise.
  [[nodiscard]] static constexpr std::uint64_t popcount64(std::uint64_t x) noexcept {
#if defined(__POPCNT__)
    return static_cast<std::uint64_t>(__builtin_popcountll(x));
#else
    x = x - ((x >> 1) & 0x5555555555555555ull);
    x = (x & 0x3333333333333333ull) + ((x >> 2) & 0x3333333333333333ull);
    x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0full;
    return (x * 0x0101010101010101ull) >> 56;
#endif
  }
  [[nodiscard]] float finish(float sum, int joints) const noexcept { return sum / static_cast<float>(joints); }
};

/// Bhattacharyya distance of histograms (SPS Sec. III-A's colour baselines, after Bhattacharyya
/// 1943): each row is an L1-normalised histogram; `row` is sqrt(1 - BC) with the coefficient
/// BC = sum_i sqrt(a_i b_i) (0 for equal histograms, 1 for disjoint ones: OpenCV's
/// HISTCMP_BHATTACHARYYA on normalised histograms), `finish` the mean over the compared joints
/// (rows), so per-part histograms count equally. Rows that are not normalised are compared as
/// they are (BC is clamped to [0, 1]).
/// Thread safety: stateless; every member is const and safe to call from several threads at once.
struct Bhattacharyya {
  using value_type = float;
  static constexpr std::string_view kName = "bhattacharyya";
  [[nodiscard]] float row(const float* a, const float* b, int n) const noexcept {
    float bc = 0.f;
    for (int i = 0; i < n; ++i) bc += std::sqrt(std::max(0.f, a[i]) * std::max(0.f, b[i]));
    return std::sqrt(std::max(0.f, 1.f - std::min(1.f, bc)));
  }
  [[nodiscard]] float finish(float sum, int joints) const noexcept { return sum / static_cast<float>(joints); }
};

namespace detail {
template <class T>
struct default_distance {
  using type = std::conditional_t<std::is_same_v<T, float>, Euclidean,
                                  std::conditional_t<std::is_same_v<T, std::uint8_t>, Hamming, NoDefaultDistance<T>>>;
};
template <class D, class = void>
struct default_distance_for {
  using type = DescriptorWithoutValueType;
};
template <class D>
struct default_distance_for<D, std::void_t<typename D::value_type>> {
  using type = typename default_distance<typename D::value_type>::type;
};
}  // namespace detail

namespace detail {
/// True when Dist combines the per-joint row values itself: `float combine(float* values, int n)`
/// (values may be reordered), instead of `finish(sum, n)`. Robust aggregations (a trimmed mean
/// over the joints) need every value, not only their sum.
template <class Dist, class = void>
struct has_combine : std::false_type {};
template <class Dist>
struct has_combine<Dist, std::void_t<decltype(std::declval<const Dist&>().combine(std::declval<float*>(), 0))>>
    : std::true_type {};
}  // namespace detail

/// The distance a descriptor gets unless another is named: binary (std::uint8_t) -> Hamming,
/// real (float) -> Euclidean. D is a descriptor policy (anything with a value_type).
template <class D>
using default_distance_t = typename detail::default_distance_for<D>::type;

/// Distance of two signatures over the joints present in both (the TJ rule), normalised per
/// compared joint by the distance's `finish` (or, when the distance has one, by its
/// `combine(values, n)` of the per-joint row values). Returns +infinity when they share fewer than
/// `min_common` joints or their row lengths differ: such a pair ranks after every real match.
template <class Dist, class T, class JS, class U, class JS2>
[[nodiscard]] float signature_distance(const Dist& dist, const Signature<T, JS>& a, const Signature<U, JS2>& b,
                                       int min_common = 1) noexcept {
  static_assert(std::is_same_v<JS, JS2>,
                "reid: signatures of different joint sets cannot be compared; build both with one joint set "
                "(map joints through JointSet::kToCommon first)");
  static_assert(std::is_same_v<T, U>, "reid: signatures with different element types cannot be compared");
  static_assert(std::is_same_v<typename Dist::value_type, T>,
                "reid: the distance's value_type differs from the signature's element type; Hamming needs a "
                "binary (std::uint8_t) descriptor, Euclidean a float descriptor");
  constexpr float kInf = std::numeric_limits<float>::infinity();
  if (a.dims() != b.dims()) return kInf;
  const JointMask common = a.mask() & b.mask();
  const int n = common.count();
  if (n == 0 || n < min_common) return kInf;
  std::uint32_t bits = common.bits();
  if constexpr (detail::has_combine<Dist>::value) {
    std::array<float, kMaxJoints> values{};
    int k = 0;
    while (bits) {
      const int j = __builtin_ctz(bits);
      bits &= bits - 1u;
      values[static_cast<std::size_t>(k++)] = dist.row(a.row(j), b.row(j), a.dims());
    }
    return dist.combine(values.data(), k);
  } else {
    float sum = 0.f;
    while (bits) {
      const int j = __builtin_ctz(bits);
      bits &= bits - 1u;
      sum += dist.row(a.row(j), b.row(j), a.dims());
    }
    return dist.finish(sum, n);
  }
}

/// Checked variant: empty when the lengths differ or no joint is shared.
template <class Dist, class T, class JS>
[[nodiscard]] std::optional<float> try_signature_distance(const Dist& dist, const Signature<T, JS>& a,
                                                          const Signature<T, JS>& b) noexcept {
  if (a.dims() != b.dims() || (a.mask() & b.mask()).empty()) return std::nullopt;
  return signature_distance(dist, a, b);
}

}  // namespace reid
