// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// SharedGallery: the same scores as a Gallery with the same enrolments, snapshots that share rows
// and die with their last reader, and a hammer test (match, enrol, remove, save on several threads)
// that the tsan preset runs under ThreadSanitizer.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "reid/io/gallery_file.hpp"
#include "reid/matching/gallery.hpp"
#include "reid/matching/shared_gallery.hpp"
#include "support/splitmix.hpp"
#include "test_support.hpp"

namespace {

using JS = reid::KinectV1;
constexpr int kDims = 8;

// A deterministic signature of identity `id`, its k-th: joints and values drawn from (id, k), so
// a checker can rebuild every signature an identity was enrolled with.
template <class T>
reid::Signature<T, JS> make_sig(std::int64_t id, int k, int dims = kDims) {
  reid::test::SplitMix64 rng{static_cast<std::uint64_t>(id * 7919 + k)};
  reid::Signature<T, JS> s(dims);
  std::vector<T> row(static_cast<std::size_t>(dims));
  for (int j = 0; j < JS::kCount; ++j) {
    if (rng.below(3) == 0 && !(j == JS::kCount - 1 && s.empty())) continue;  // partial masks, never empty
    for (auto& v : row) {
      if constexpr (std::is_floating_point_v<T>)
        v = static_cast<T>(rng.uniformf());
      else
        v = static_cast<T>(rng.next() & 0xffu);
    }
    s.push_row(j, row.data());
  }
  return s;
}

template <class T>
void expect_same_scores(const reid::IdentityScores& a, const reid::IdentityScores& b, const std::string& where) {
  ASSERT_EQ(a.status, b.status) << where;
  ASSERT_EQ(a.ids, b.ids) << where;
  ASSERT_EQ(a.scores.size(), b.scores.size()) << where;
  for (std::size_t i = 0; i < a.scores.size(); ++i)
    EXPECT_EQ(a.scores[i], b.scores[i]) << where << " identity " << a.ids[i];
}

template <class T>
class SharedGalleryTyped : public ::testing::Test {};
using ElementTypes = ::testing::Types<float, std::uint8_t>;
/// Test names by element type (a name generator also keeps clang's -Wpedantic quiet about the
/// macro's empty variadic argument).
struct ElementName {
  template <class T>
  static std::string GetName(int) {
    return std::is_same_v<T, float> ? "float" : "binary";
  }
};
TYPED_TEST_SUITE(SharedGalleryTyped, ElementTypes, ElementName);

TYPED_TEST(SharedGalleryTyped, ScoresEqualAGalleryWithTheSameEnrolmentsAndRemovalsAfterEveryChange) {
  using T = TypeParam;
  using G = reid::Gallery<T, JS>;
  typename G::Setting setting;
  setting.min_common_joints = 3;  // some pairs score +infinity
  G plain(setting);
  reid::SharedGallery<G> shared(setting, {}, 4);  // small segments: appends, compactions, dropped segments
  reid::test::SplitMix64 rng{11};
  std::vector<int> next_k(40, 0);
  for (int step = 0; step < 400; ++step) {
    const auto id = static_cast<std::int64_t>(rng.below(40));
    if (rng.below(4) == 0) {
      EXPECT_EQ(shared.remove(id), plain.remove(id)) << "step " << step;
    } else if (rng.below(5) == 0) {  // a batch: several enrolments and a removal in one publication
      const auto other = static_cast<std::int64_t>(rng.below(40));
      const int k = next_k[static_cast<std::size_t>(id)]++;
      const auto st = shared.update([&](typename reid::SharedGallery<G>::Builder& b) {
        EXPECT_EQ(b.enrol(id, make_sig<T>(id, k)), reid::Status::kOk);
        EXPECT_EQ(b.enrol(id, make_sig<T>(id, k + 1000)), reid::Status::kOk);
        return b.remove(other);
      });
      ASSERT_EQ(plain.enrol(id, make_sig<T>(id, k)), reid::Status::kOk);
      ASSERT_EQ(plain.enrol(id, make_sig<T>(id, k + 1000)), reid::Status::kOk);
      EXPECT_EQ(st, plain.remove(other));
    } else {
      const int k = next_k[static_cast<std::size_t>(id)]++;
      ASSERT_EQ(shared.enrol(id, make_sig<T>(id, k)), plain.enrol(id, make_sig<T>(id, k)));
    }
    const auto snap = shared.snapshot();
    ASSERT_EQ(snap->identities(), plain.identities());
    ASSERT_EQ(snap->size(), plain.size());
    ASSERT_EQ(snap->dims(), plain.dims());
    EXPECT_LE(snap->slots(), 2 * snap->size() + snap->segments()) << "dead slots outgrow the live ones";
    for (int p = 0; p < 3; ++p) {
      const auto probe = make_sig<T>(100 + p, step);
      expect_same_scores<T>(snap->match(probe), plain.match(probe), "step " + std::to_string(step));
    }
  }
}

using G = reid::Gallery<float, JS>;
using Shared = reid::SharedGallery<G>;

TEST(SharedGallery, RefusesWhatGalleryRefusesAndPublishesNothingThen) {
  Shared g;
  ASSERT_EQ(g.enrol(1, make_sig<float>(1, 0)), reid::Status::kOk);
  const auto before = g.snapshot();
  EXPECT_EQ(g.enrol(2, reid::Signature<float, JS>(kDims)), reid::Status::kNoUsableJoints);
  EXPECT_EQ(g.enrol(2, make_sig<float>(2, 0, kDims + 1)), reid::Status::kLengthMismatch);
  reid::Signature<float, JS> bad(kDims);
  std::vector<float> row(kDims, std::numeric_limits<float>::quiet_NaN());
  bad.push_row(0, row.data());
  EXPECT_EQ(g.enrol(2, bad), reid::Status::kNonFiniteDescriptor);
  EXPECT_EQ(g.remove(99), reid::Status::kUnknownIdentity);
  EXPECT_EQ(g.snapshot(), before) << "a refused change published a snapshot";
  EXPECT_EQ(g.match(reid::Signature<float, JS>(kDims)).status, reid::Status::kNoUsableJoints);
  EXPECT_EQ(g.match(make_sig<float>(5, 0, kDims + 1)).status, reid::Status::kLengthMismatch);
  EXPECT_EQ(Shared{}.match(make_sig<float>(5, 0)).status, reid::Status::kEmptyGallery);
}

TEST(SharedGallery, ABatchedUpdateIsOnePublicationAndReadersSeeNoneOfItUntilThen) {
  Shared g;
  ASSERT_EQ(g.enrol(1, make_sig<float>(1, 0)), reid::Status::kOk);
  const auto before = g.snapshot();
  g.update([&](Shared::Builder& b) {
    ASSERT_EQ(b.enrol(2, make_sig<float>(2, 0)), reid::Status::kOk);
    ASSERT_EQ(b.enrol(3, make_sig<float>(3, 0)), reid::Status::kOk);
    ASSERT_EQ(b.remove(1), reid::Status::kOk);
    EXPECT_EQ(b.view().identities(), 2u);  // the builder sees its own changes ...
    // ... a reader on another thread does not, and does not wait for the update to finish
    // (the writer holds its mutex here: a reader that waited on it would deadlock the join).
    std::size_t seen = 0;
    std::thread reader([&] { seen = g.snapshot()->identities() + g.match(make_sig<float>(9, 0)).ids.size(); });
    reader.join();
    EXPECT_EQ(seen, 2u);
    EXPECT_EQ(g.snapshot(), before);
  });
  const auto after = g.snapshot();
  EXPECT_NE(after, before);
  EXPECT_EQ(after->version(), before->version() + 1) << "one update, one publication";
  EXPECT_EQ(after->identity_ids(), (std::vector<reid::IdentityId>{2, 3}));
  EXPECT_EQ(before->identity_ids(), (std::vector<reid::IdentityId>{1})) << "an old snapshot changed";
}

TEST(SharedGallery, AnUpdateThatThrowsPublishesNothingAndLaterUpdatesAreExact) {
  Shared g({}, {}, 4);
  G plain;
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(g.enrol(i, make_sig<float>(i, 0)), reid::Status::kOk);
    ASSERT_EQ(plain.enrol(i, make_sig<float>(i, 0)), reid::Status::kOk);
  }
  const auto before = g.snapshot();
  // The throwing update writes the free slots of the last segment and opens a new one.
  EXPECT_THROW(g.update([&](Shared::Builder& b) {
    for (int i = 10; i < 16; ++i) ASSERT_EQ(b.enrol(i, make_sig<float>(i, 0)), reid::Status::kOk);
    (void)b.remove(1);
    throw std::runtime_error("camera lost");
  }),
               std::runtime_error);
  EXPECT_EQ(g.snapshot(), before);
  // The slots it wrote are reused: scores stay exactly those of a Gallery with the same changes.
  for (int i = 20; i < 26; ++i) {
    ASSERT_EQ(g.enrol(i, make_sig<float>(i, 1)), reid::Status::kOk);
    ASSERT_EQ(plain.enrol(i, make_sig<float>(i, 1)), reid::Status::kOk);
  }
  ASSERT_EQ(g.remove(0), plain.remove(0));
  for (int p = 0; p < 4; ++p) {
    const auto probe = make_sig<float>(60 + p, p);
    expect_same_scores<float>(g.match(probe), plain.match(probe), "after a thrown update");
  }
}

TEST(SharedGallery, AnEnrolmentSharesTheRowsOfEarlierSignaturesInsteadOfCopyingThem) {
  Shared g;
  for (int i = 0; i < 10; ++i) ASSERT_EQ(g.enrol(i, make_sig<float>(i, 0)), reid::Status::kOk);
  const auto before = g.snapshot();
  ASSERT_EQ(g.enrol(10, make_sig<float>(10, 0)), reid::Status::kOk);
  std::vector<const float*> a, b;
  before->for_each_signature([&](reid::IdentityId, const auto& s) { a.push_back(s.data().data()); });
  g.snapshot()->for_each_signature([&](reid::IdentityId, const auto& s) { b.push_back(s.data().data()); });
  ASSERT_EQ(a.size(), 10u);
  ASSERT_EQ(b.size(), 11u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << "signature " << i << " was copied";
}

TEST(SharedGallery, AnOldSnapshotLivesWhileHeldAndIsFreedWhenItsLastReaderDropsIt) {
  Shared g({}, {}, 2);
  ASSERT_EQ(g.enrol(1, make_sig<float>(1, 0)), reid::Status::kOk);
  ASSERT_EQ(g.enrol(1, make_sig<float>(1, 1)), reid::Status::kOk);
  auto held = g.snapshot();
  const std::weak_ptr<const Shared::Snapshot> watch = held;
  const auto probe = make_sig<float>(7, 0);
  const auto expected = held->match(probe);
  ASSERT_EQ(g.remove(1), reid::Status::kOk);  // its segment is all dead: dropped from the new snapshot
  ASSERT_EQ(g.enrol(2, make_sig<float>(2, 0)), reid::Status::kOk);
  EXPECT_EQ(g.snapshot()->segments(), 1u);
  EXPECT_EQ(g.snapshot()->slots(), 1u);
  ASSERT_FALSE(watch.expired());
  expect_same_scores<float>(held->match(probe), expected, "held snapshot");  // unchanged by later updates
  held.reset();
  EXPECT_TRUE(watch.expired()) << "the gallery kept an old snapshot alive";
  // The current snapshot is freed too once the gallery and every reader let go of it.
  std::weak_ptr<const Shared::Snapshot> current;
  {
    Shared h;
    ASSERT_EQ(h.enrol(1, make_sig<float>(1, 0)), reid::Status::kOk);
    current = h.snapshot();
  }
  EXPECT_TRUE(current.expired());
}

TEST(SharedGallery, BuiltFromAGalleryItMatchesLikeItAndASnapshotSavesAndLoadsBack) {
  G plain;
  for (int i = 0; i < 30; ++i) ASSERT_EQ(plain.enrol(i % 7, make_sig<float>(i % 7, i)), reid::Status::kOk);
  ASSERT_EQ(plain.remove(3), reid::Status::kOk);
  const Shared shared(plain, 4);
  const auto snap = shared.snapshot();
  const auto path = reid::test::tmp_dir() / "shared_gallery_roundtrip.reidgal";
  reid::io::save_gallery(path, snap->to_gallery(), "test");
  const auto loaded = reid::io::load_gallery<float, JS>(path, "test", kDims);
  std::filesystem::remove(path);
  for (int p = 0; p < 5; ++p) {
    const auto probe = make_sig<float>(50 + p, p);
    expect_same_scores<float>(snap->match(probe), plain.match(probe), "built from a gallery");
    expect_same_scores<float>(loaded.match(probe), plain.match(probe), "loaded back");
  }
}

// A gallery with enrol / remove and a lazily built index, like FlannGallery.
struct IndexedToy {
  std::vector<reid::IdentityId> ids;
  mutable bool built = false;
  reid::Status enrol(reid::IdentityId id, int) {
    ids.push_back(id);
    built = false;
    return reid::Status::kOk;
  }
  reid::Status remove(reid::IdentityId id) {
    const auto it = std::find(ids.begin(), ids.end(), id);
    if (it == ids.end()) return reid::Status::kUnknownIdentity;
    ids.erase(it);
    built = false;
    return reid::Status::kOk;
  }
  void build() const { built = true; }
};

TEST(SharedGallery, CopyOnWriteSharingOfOtherGalleriesBuildsTheirIndexBeforePublishing) {
  reid::SharedGallery<IndexedToy> g;
  const auto empty = g.snapshot();
  ASSERT_EQ(g.enrol(1, 0), reid::Status::kOk);
  ASSERT_EQ(g.enrol(2, 0), reid::Status::kOk);
  EXPECT_TRUE(g.snapshot()->built) << "a reader would build the index itself";
  EXPECT_EQ(g.snapshot()->ids, (std::vector<reid::IdentityId>{1, 2}));
  EXPECT_TRUE(empty->ids.empty()) << "an old snapshot changed";
  const auto before = g.snapshot();
  EXPECT_EQ(g.remove(7), reid::Status::kUnknownIdentity);
  EXPECT_EQ(g.snapshot(), before) << "a refused removal published a snapshot";
  g.update([](IndexedToy& t) {
    (void)t.remove(1);
    (void)t.enrol(3, 0);
  });
  EXPECT_EQ(g.snapshot()->ids, (std::vector<reid::IdentityId>{2, 3}));
  EXPECT_TRUE(g.snapshot()->built);
}

// The hammer: two threads match (each answer checked against brute force over the identities its
// snapshot holds), one enrols identities three signatures at a time, one removes, one saves.
TEST(SharedGallery, SeveralThreadsMatchWhileOthersEnrolRemoveAndSaveAndEveryAnswerIsAConsistentSnapshot) {
  constexpr int kIdentities = 300;
  constexpr int kPerIdentity = 3;
  Shared g({}, {}, 8);
  std::atomic<bool> done{false};
  std::atomic<int> enrolled{0};
  std::atomic<long> checked{0};
  std::atomic<int> failures{0};
  const reid::Euclidean dist;

  std::vector<std::vector<std::uint64_t>> seen(2);  // snapshot versions each matcher saw, in order
  auto check = [&](const std::shared_ptr<const Shared::Snapshot>& snap, const reid::Signature<float, JS>& probe,
                   std::vector<std::uint64_t>& versions) {
    const auto out = snap->match(probe);
    if (!versions.empty() && snap->version() < versions.back()) ++failures;  // went back in time
    if (versions.empty() || versions.back() != snap->version()) versions.push_back(snap->version());
    if (snap->size() != snap->identities() * kPerIdentity) ++failures;  // half an update visible
    if (out.ids != snap->identity_ids()) ++failures;
    for (std::size_t i = 0; i < out.ids.size(); ++i) {
      float best = std::numeric_limits<float>::infinity();
      for (int k = 0; k < kPerIdentity; ++k)
        best = std::min(best, reid::signature_distance(dist, probe, make_sig<float>(out.ids[i], k), 1));
      if (best != out.scores[i]) ++failures;
    }
    ++checked;
  };

  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      const auto probe = make_sig<float>(1000 + t, 0);
      reid::IdentityScores out;
      int rounds = 0;
      while (!done.load() || rounds < 20) {
        check(g.snapshot(), probe, seen[static_cast<std::size_t>(t)]);
        (void)g.match(probe, out);  // the direct path, too
        ++rounds;
      }
    });
  threads.emplace_back([&] {  // enrols; every 10 identities it lets the matchers check twice
    for (int id = 0; id < kIdentities; ++id) {
      if (id % 10 == 0)
        for (const long target = checked.load() + 2; checked.load() < target;) std::this_thread::yield();
      g.update([&](Shared::Builder& b) {
        for (int k = 0; k < kPerIdentity; ++k)
          if (b.enrol(id, make_sig<float>(id, k)) != reid::Status::kOk) ++failures;
      });
      enrolled.store(id + 1);
    }
  });
  threads.emplace_back([&] {  // removes every identity but the last 20, in order, once it exists
    for (int id = 0; id < kIdentities - 20; ++id) {
      while (enrolled.load() <= id) std::this_thread::yield();
      if (g.remove(id) != reid::Status::kOk) ++failures;
    }
  });
  threads.emplace_back([&] {  // saves a snapshot now and then and checks the file holds it
    const auto path = reid::test::tmp_dir() / "shared_gallery_hammer.reidgal";
    for (int i = 0; i < 5; ++i) {
      const auto snap = g.snapshot();
      if (snap->size() == 0) {
        std::this_thread::yield();
        continue;
      }
      reid::io::save_gallery(path, snap->to_gallery(), "test");
      const auto back = reid::io::load_gallery<float, JS>(path, "test", kDims);
      if (back.identity_ids() != snap->identity_ids() || back.size() != snap->size()) ++failures;
    }
    std::filesystem::remove(path);
  });
  threads[2].join();
  threads[3].join();
  threads[4].join();
  done.store(true);
  threads[0].join();
  threads[1].join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_GE(checked.load(), 40);
  EXPECT_GE(seen[0].size() + seen[1].size(), 12u) << "the matchers did not see the gallery change";
  EXPECT_EQ(g.snapshot()->version(), static_cast<std::uint64_t>(kIdentities + kIdentities - 20));
  EXPECT_EQ(g.snapshot()->identities(), 20u);
  EXPECT_EQ(g.snapshot()->size(), 20u * kPerIdentity);
  EXPECT_LE(g.snapshot()->slots(), 2 * g.snapshot()->size() + g.snapshot()->segments());
}

}  // namespace
