// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// JointIndexGallery::match allocates nothing in the steady state (indexed and brute-force paths),
// counted by test_alloc.cpp's replaced operator new.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "reid/core/joint_sets/kinect_v1.hpp"
#include "reid/matching/joint_index_gallery.hpp"
#define REID_TEST_ALLOCATION_COUNTER_DECLARE_ONLY  // operator new is replaced once, in test_alloc.cpp
#include "support/allocation_counter.hpp"
#include "support/splitmix.hpp"

namespace {

template <class T>
reid::Signature<T, reid::KinectV1> random_signature(reid::test::SplitMix64& r, int dims) {
  reid::Signature<T, reid::KinectV1> s(dims);
  std::vector<T> row(static_cast<std::size_t>(dims));
  for (int j = 0; j < reid::KinectV1::kCount; ++j) {
    if (r.uniform() < 0.3) continue;
    for (T& v : row) v = static_cast<T>(r.next() & 255u);
    s.push_row(j, row.data());
  }
  if (s.empty()) s.push_row(0, row.data());
  return s;
}

template <class T>
void expect_no_steady_state_allocation(int min_indexed) {
  typename reid::JointIndexGallery<T, reid::KinectV1>::Setting s;
  s.min_indexed = min_indexed;
  reid::JointIndexGallery<T, reid::KinectV1> g(s);
  reid::test::SplitMix64 r{3};
  for (int i = 0; i < 600; ++i) ASSERT_EQ(g.enrol(i / 4, random_signature<T>(r, 32)), reid::Status::kOk);
  ASSERT_EQ(g.indexed(), min_indexed <= 600);
  std::vector<reid::Signature<T, reid::KinectV1>> probes;
  for (int p = 0; p < 8; ++p) probes.push_back(random_signature<T>(r, 32));
  reid::IdentityScores out;
  for (const auto& p : probes) (void)g.match(p, out);  // warm: out and this thread's scratch grow
  for (const auto& p : probes) {
    const std::size_t n = reid::test::allocations_of([&] { (void)g.match(p, out); });
    EXPECT_EQ(n, 0u) << "heap allocations in one steady-state match";
  }
}

TEST(JointIndexGalleryAlloc, IndexedMatchAllocatesNothingInTheSteadyState) {
  expect_no_steady_state_allocation<float>(100);
  expect_no_steady_state_allocation<std::uint8_t>(100);
}

TEST(JointIndexGalleryAlloc, BruteForceMatchAllocatesNothingInTheSteadyState) {
  expect_no_steady_state_allocation<float>(100000);
}

}  // namespace
