// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Counts heap allocations of the calling thread through a replaced global operator new.
// Include this header in exactly ONE translation unit of a test program (it defines the
// replacement operators); other units of the same program declare what they use with
// REID_TEST_ALLOCATION_COUNTER_DECLARE_ONLY defined before including it.

#include <cstddef>
#include <cstdlib>
#include <new>

namespace reid::test {

/// Allocations made by this thread while counting was on.
struct AllocationCounter {
  static std::size_t& count() noexcept {
    static thread_local std::size_t n = 0;
    return n;
  }
  static bool& counting() noexcept {
    static thread_local bool on = false;
    return on;
  }
};

/// Counts the heap allocations of `f()` on this thread.
template <class F>
std::size_t allocations_of(F&& f) {
  AllocationCounter::count() = 0;
  AllocationCounter::counting() = true;
  f();
  AllocationCounter::counting() = false;
  return AllocationCounter::count();
}

}  // namespace reid::test

#ifndef REID_TEST_ALLOCATION_COUNTER_DECLARE_ONLY
namespace reid::test::detail {
inline void* counted_alloc(std::size_t n, std::size_t align) {
  if (AllocationCounter::counting()) ++AllocationCounter::count();
  if (n == 0) n = 1;
  void* p = nullptr;
  if (align > alignof(std::max_align_t)) {
    const std::size_t rounded = (n + align - 1) / align * align;
    p = std::aligned_alloc(align, rounded);
  } else {
    p = std::malloc(n);
  }
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace reid::test::detail

void* operator new(std::size_t n) { return reid::test::detail::counted_alloc(n, 0); }
void* operator new[](std::size_t n) { return reid::test::detail::counted_alloc(n, 0); }
void* operator new(std::size_t n, std::align_val_t a) {
  return reid::test::detail::counted_alloc(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return reid::test::detail::counted_alloc(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#endif
