// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace reid {

/// Thrown by the default assertion handler. Robot code must not abort, so a violated
/// precondition (a programmer error, never bad user data) becomes an exception that the
/// caller can catch, unless the user installs a handler of their own.
class AssertionError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// Signature of an assertion handler: the failed expression, a message, the source location.
/// A handler may throw (the default throws reid::AssertionError) or terminate. It must not
/// return: code after a failed check relies on it (an index out of range would be used), so
/// when a handler returns, reid calls std::abort() right after it. Log, then throw.
using AssertionHandler = void (*)(const char* expr, const char* msg, const char* file, int line);

namespace detail {
[[noreturn]] inline void default_assertion_handler(const char* expr, const char* msg, const char* file, int line) {
  throw AssertionError(std::string("reid: assertion failed: ") + expr + " (" + msg + ") at " + file + ":" +
                       std::to_string(line));
}
inline std::atomic<AssertionHandler>& assertion_handler_slot() {
  static std::atomic<AssertionHandler> slot{&default_assertion_handler};
  return slot;
}
}  // namespace detail

/// Replaces the assertion handler; returns the previous one. Passing nullptr restores the default.
inline AssertionHandler set_assertion_handler(AssertionHandler handler) noexcept {
  return detail::assertion_handler_slot().exchange(handler ? handler : &detail::default_assertion_handler);
}

namespace detail {
[[noreturn]] inline void assertion_failed(const char* expr, const char* msg, const char* file, int line) {
  detail::assertion_handler_slot().load()(expr, msg, file, line);
  std::abort();  // the handler returned: continuing past a failed precondition is never safe
}
}  // namespace detail

}  // namespace reid

/// Always-on check of a programmer error (violated precondition). Routed to the replaceable
/// handler; never used for bad user data, which gets a result struct or std::optional instead.
#define REID_CHECK(expr, msg)                                                      \
  do {                                                                             \
    if (!(expr)) ::reid::detail::assertion_failed(#expr, msg, __FILE__, __LINE__); \
  } while (false)

/// Debug-only variant of REID_CHECK, compiled out with NDEBUG.
#ifdef NDEBUG
#define REID_ASSERT(expr, msg) \
  do {                         \
  } while (false)
#else
#define REID_ASSERT(expr, msg) REID_CHECK(expr, msg)
#endif
