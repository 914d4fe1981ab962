// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Run-time dispatch of the 2D descriptors' hot loops on x86-64 (GCC and Clang): a loop is written
// once as an always-inlined body and compiled twice, for the baseline target the user builds for
// and for AVX2 (plus FMA where the body asks for fused multiply-adds), and the copy is chosen by
// what the CPU reports. Every copy gives the same values: the AVX2 copies perform the same IEEE
// operations in the same order (only wider), and hardware FMA is used only where the portable
// copy computes the same correctly rounded fused result. Define REID_NO_RUNTIME_DISPATCH to
// compile the portable copies only. Thread safety: the CPU queries are answered once, thread-safely.

#if defined(__GNUC__) && defined(__x86_64__) && !defined(REID_NO_RUNTIME_DISPATCH)
/// 1 when the AVX2 / FMA copies exist.
#define REID_DISPATCH 1
/// Forces a body into each copy that calls it (so it is compiled for that copy's target).
#define REID_DISPATCH_INLINE __attribute__((always_inline)) inline
#else
#define REID_DISPATCH 0
#define REID_DISPATCH_INLINE inline
#endif

namespace reid::detail {

#if REID_DISPATCH
/// Whether the CPU runs AVX2 (asked once).
[[nodiscard]] inline bool cpu_has_avx2() noexcept {
  static const bool yes = __builtin_cpu_supports("avx2") != 0;
  return yes;
}
/// Whether the CPU runs AVX2 and FMA (asked once).
[[nodiscard]] inline bool cpu_has_fma() noexcept {
  static const bool yes = __builtin_cpu_supports("avx2") != 0 && __builtin_cpu_supports("fma") != 0;
  return yes;
}
#endif

}  // namespace reid::detail
