// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "reid/core/error.hpp"
#include "reid/core/identity_scores.hpp"
#include "reid/core/signature.hpp"
#include "reid/distances/distance.hpp"

namespace reid {

/// A gallery of enrolled signatures, matched by brute force. Owns enrolment (identities can
/// be added and removed at run time) and returns per-identity scores: the minimum distance
/// between the probe and each identity's signatures (nearest neighbour), in enrolment order
/// of the identities.
/// Thread safety: `match` and the other const members may run concurrently from any number of
/// threads; `enrol` and `remove` need exclusive access. An enrol or remove while another thread
/// matches (or reads signatures(), identity_ids(), size()) is a data race: undefined behaviour,
/// in practice wrong scores or a crash in the distance loop when the signature vector
/// reallocates. Use reid::SharedGallery<Gallery> (matching/shared_gallery.hpp) to match from many
/// threads while one thread enrols or removes: a query there never waits on an enrolment.
template <class T, class JS, class Dist = typename detail::default_distance<T>::type>
class Gallery {
 public:
  using signature_type = Signature<T, JS>;
  using distance_type = Dist;

  struct Setting {
    int min_common_joints = 1;  ///< pairs sharing fewer joints score +infinity
  };

  Gallery() = default;
  explicit Gallery(Setting s, Dist d = Dist{}) : setting_(s), dist_(d) {}

  /// Adds a signature of identity `id`. Refuses (kLengthMismatch) a row length other than the
  /// gallery's, (kNoUsableJoints) an empty signature and (kNonFiniteDescriptor) a row with NaN
  /// or infinite values (it would compare as NaN with every probe); the gallery is unchanged then.
  [[nodiscard]] Status enrol(IdentityId id, signature_type sig) {
    if (sig.empty()) return Status::kNoUsableJoints;
    if (dims_ != 0 && sig.dims() != dims_) return Status::kLengthMismatch;
    if constexpr (std::is_floating_point_v<T>) {
      for (const T v : sig.data())
        if (!std::isfinite(v)) return Status::kNonFiniteDescriptor;
    }
    dims_ = sig.dims();
    std::size_t slot = slot_of(id);
    if (slot == ids_.size()) {
      slots_.emplace(id, slot);
      ids_.push_back(id);
    }
    signatures_.push_back(std::move(sig));
    owner_.push_back(slot);
    return Status::kOk;
  }

  /// Removes an identity and all its signatures; kUnknownIdentity when absent.
  Status remove(IdentityId id) {
    const std::size_t slot = slot_of(id);
    if (slot == ids_.size()) return Status::kUnknownIdentity;
    std::vector<signature_type> keep;
    std::vector<std::size_t> owner;
    keep.reserve(signatures_.size());
    for (std::size_t i = 0; i < signatures_.size(); ++i) {
      if (owner_[i] == slot) continue;
      keep.push_back(std::move(signatures_[i]));
      owner.push_back(owner_[i] > slot ? owner_[i] - 1 : owner_[i]);
    }
    ids_.erase(ids_.begin() + static_cast<std::ptrdiff_t>(slot));
    slots_.clear();
    for (std::size_t i = 0; i < ids_.size(); ++i) slots_.emplace(ids_[i], i);
    signatures_ = std::move(keep);
    owner_ = std::move(owner);
    if (signatures_.empty()) dims_ = 0;
    return Status::kOk;
  }

  /// Per-identity nearest-neighbour distances of `probe`.
  [[nodiscard]] IdentityScores match(const signature_type& probe) const {
    IdentityScores out;
    match(probe, out);
    return out;
  }

  /// The same into `out`, reusing its capacity: no allocation once `out` has held as many
  /// identities (the steady state of a robot matching every frame). Returns out.status.
  Status match(const signature_type& probe, IdentityScores& out) const {
    out.status = Status::kOk;
    out.ids.assign(ids_.begin(), ids_.end());
    out.scores.assign(ids_.size(), std::numeric_limits<float>::infinity());
    if (signatures_.empty()) return out.status = Status::kEmptyGallery;
    if (probe.empty()) return out.status = Status::kNoUsableJoints;
    if (probe.dims() != dims_) return out.status = Status::kLengthMismatch;
    for (std::size_t i = 0; i < signatures_.size(); ++i) {
      const float d = signature_distance(dist_, probe, signatures_[i], setting_.min_common_joints);
      float& s = out.scores[owner_[i]];
      s = std::min(s, d);
    }
    return out.status;
  }

  [[nodiscard]] std::size_t identities() const noexcept { return ids_.size(); }
  [[nodiscard]] std::size_t size() const noexcept { return signatures_.size(); }
  [[nodiscard]] const std::vector<IdentityId>& identity_ids() const noexcept { return ids_; }
  [[nodiscard]] const std::vector<signature_type>& signatures() const noexcept { return signatures_; }
  /// Identity of signature i.
  [[nodiscard]] IdentityId owner(std::size_t i) const noexcept { return ids_[owner_[i]]; }
  [[nodiscard]] int dims() const noexcept { return dims_; }
  [[nodiscard]] const Setting& setting() const noexcept { return setting_; }
  [[nodiscard]] const Dist& distance() const noexcept { return dist_; }

 private:
  std::size_t slot_of(IdentityId id) const noexcept {
    const auto it = slots_.find(id);
    return it == slots_.end() ? ids_.size() : it->second;
  }

  Setting setting_;
  Dist dist_;
  int dims_ = 0;
  std::vector<IdentityId> ids_;
  std::unordered_map<IdentityId, std::size_t> slots_;  // identity -> index in ids_
  std::vector<signature_type> signatures_;
  std::vector<std::size_t> owner_;
};

}  // namespace reid
