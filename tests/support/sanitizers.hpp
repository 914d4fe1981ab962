// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// Which sanitizer this unit is built with, the same for g++ (which defines __SANITIZE_ADDRESS__ /
// __SANITIZE_THREAD__) and clang (which only answers __has_feature):
//   REID_TEST_ASAN  AddressSanitizer      REID_TEST_TSAN  ThreadSanitizer
//   REID_TEST_SANITIZED  either, or MemorySanitizer (they own malloc and reserve terabytes of
//   address space: no malloc replacement, no RLIMIT_AS).

#if defined(__SANITIZE_ADDRESS__)
#define REID_TEST_ASAN 1
#endif
#if defined(__SANITIZE_THREAD__)
#define REID_TEST_TSAN 1
#endif
#if defined(__has_feature)
#if __has_feature(address_sanitizer) && !defined(REID_TEST_ASAN)
#define REID_TEST_ASAN 1
#endif
#if __has_feature(thread_sanitizer) && !defined(REID_TEST_TSAN)
#define REID_TEST_TSAN 1
#endif
#if __has_feature(memory_sanitizer)
#define REID_TEST_MSAN 1
#endif
#endif
#if defined(REID_TEST_ASAN) || defined(REID_TEST_TSAN) || defined(REID_TEST_MSAN)
#define REID_TEST_SANITIZED 1
#endif
