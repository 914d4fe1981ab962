// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>

#include "reid/core/identity_scores.hpp"

namespace reid {

/// Names and enrolment times of identities: id -> {name, enrolled}, ordered by id. Galleries know
/// identities by IdentityId only; a robot that greets people keeps this beside its gallery, and
/// io/gallery_file.hpp saves it with any gallery kind (optional).
/// Thread safety: a plain value type; const members may run concurrently, mutation (set, erase,
/// assignment) needs exclusive access.
class IdentityBook {
 public:
  /// What is known of one identity.
  struct Entry {
    std::string name;              ///< display name (any UTF-8 without control characters; may be empty)
    std::int64_t enrolled_ns = 0;  ///< enrolment time, nanoseconds since the Unix epoch (UTC)
    friend bool operator==(const Entry& a, const Entry& b) {
      return a.name == b.name && a.enrolled_ns == b.enrolled_ns;
    }
  };

  /// The system clock now, in nanoseconds since the Unix epoch.
  [[nodiscard]] static std::int64_t now_ns() {
    return static_cast<std::int64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count());
  }

  /// Sets (adds or replaces) the entry of `id`.
  void set(IdentityId id, std::string name, std::int64_t enrolled_ns) {
    entries_[id] = Entry{std::move(name), enrolled_ns};
  }
  /// Removes the entry of `id`; false when there was none.
  bool erase(IdentityId id) { return entries_.erase(id) > 0; }
  /// The entry of `id`, or nullptr (valid until the book is changed).
  [[nodiscard]] const Entry* find(IdentityId id) const {
    const auto it = entries_.find(id);
    return it == entries_.end() ? nullptr : &it->second;
  }
  [[nodiscard]] std::size_t size() const noexcept { return entries_.size(); }
  [[nodiscard]] bool empty() const noexcept { return entries_.empty(); }
  /// Every entry, ascending id.
  [[nodiscard]] const std::map<IdentityId, Entry>& entries() const noexcept { return entries_; }
  void clear() noexcept { entries_.clear(); }
  friend bool operator==(const IdentityBook& a, const IdentityBook& b) { return a.entries_ == b.entries_; }
  friend bool operator!=(const IdentityBook& a, const IdentityBook& b) { return !(a == b); }

 private:
  std::map<IdentityId, Entry> entries_;
};

}  // namespace reid
