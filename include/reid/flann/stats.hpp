// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// What FlannGallery::stats() reports, and the per-thread counter shards behind it.

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace reid::flann {

/// How the FlannGallery answered: so you can see how often it fell back to brute force.
/// A plain value (a snapshot returned by FlannGallery::stats()); no shared state.
struct FlannGalleryStats {
  std::size_t indexed_signatures = 0;   ///< gallery signatures whose mask covers the index mask (in the index)
  std::size_t fallback_signatures = 0;  ///< the others: compared by brute force with every indexed probe
  std::uint64_t index_builds = 0;       ///< index (re)builds so far
  std::uint64_t probes_indexed = 0;     ///< probes answered through the index (plus the fallback signatures)
  std::uint64_t probes_fallback = 0;    ///< probes not covering the index mask: brute force on the whole gallery
  std::uint64_t fallback_pairs = 0;     ///< signature_distance evaluations made by the fallbacks
};

namespace detail {

/// Counter shards of FlannGallery::stats(). Each thread increments the shard it was given
/// when it first matched (threads take shards in turn), each shard on its own cache line, so
/// concurrent matches do not contend on one counter (with more than kCounterShards threads,
/// some share a shard: still exact, since the increments are atomic).
inline constexpr std::size_t kCounterShards = 16;

struct alignas(64) CounterShard {
  std::atomic<std::uint64_t> probes_indexed{0}, probes_fallback{0}, fallback_pairs{0};
};

/// The shard of the calling thread (assigned on its first call: one atomic increment per thread).
[[nodiscard]] inline std::size_t counter_shard() noexcept {
  static std::atomic<std::size_t> next{0};
  thread_local const std::size_t mine = next.fetch_add(1, std::memory_order_relaxed) % kCounterShards;
  return mine;
}

}  // namespace detail
}  // namespace reid::flann
