// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <bitset>
#include <cstdint>

namespace reid {

/// A set of joints, one bit per joint index (joint sets have at most 32 joints).
/// Thread safety: a plain value type; const members may be used from several threads at once,
/// changing one needs exclusive access.
class JointMask {
 public:
  constexpr JointMask() noexcept = default;
  constexpr explicit JointMask(std::uint32_t bits) noexcept : bits_(bits) {}

  /// The mask with joints 0..n-1 set.
  [[nodiscard]] static constexpr JointMask first(int n) noexcept {
    return JointMask(n >= 32 ? 0xffffffffu : ((1u << n) - 1u));
  }
  [[nodiscard]] constexpr bool test(int j) const noexcept { return (bits_ >> j) & 1u; }
  constexpr void set(int j, bool on = true) noexcept { bits_ = on ? (bits_ | (1u << j)) : (bits_ & ~(1u << j)); }
  [[nodiscard]] int count() const noexcept { return static_cast<int>(std::bitset<32>(bits_).count()); }
  /// Number of set joints with an index below j: the row of joint j in a packed signature.
  [[nodiscard]] int rank(int j) const noexcept {
    return j == 0 ? 0 : static_cast<int>(std::bitset<32>(bits_ & ((1u << j) - 1u)).count());
  }
  [[nodiscard]] constexpr bool empty() const noexcept { return bits_ == 0; }
  [[nodiscard]] constexpr std::uint32_t bits() const noexcept { return bits_; }
  [[nodiscard]] constexpr JointMask operator&(JointMask o) const noexcept { return JointMask(bits_ & o.bits_); }
  [[nodiscard]] constexpr JointMask operator|(JointMask o) const noexcept { return JointMask(bits_ | o.bits_); }
  [[nodiscard]] constexpr JointMask operator~() const noexcept { return JointMask(~bits_); }
  [[nodiscard]] constexpr bool operator==(JointMask o) const noexcept { return bits_ == o.bits_; }
  [[nodiscard]] constexpr bool operator!=(JointMask o) const noexcept { return bits_ != o.bits_; }

 private:
  std::uint32_t bits_ = 0;
};

}  // namespace reid
