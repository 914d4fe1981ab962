// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// Steady-state heap allocations of the 2D descriptors, counted through a replaced global
// operator new (tests/support/allocation_counter.hpp) (every C++ allocation: std::vector, std::string, cv::Ptr, ...)
// and, where the C library allows it, through the malloc family too (cv::Mat buffers come from cv::fastMalloc, i.e.
// posix_memalign / malloc, and never pass through operator new).
//
// The counters are per thread: OpenCV's worker threads, if any, are not counted, and neither are
// the other tests of this binary running before or after. The replacements forward to the C
// library, so the other tests of the binary run as before.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "reid/descriptors/shifted.hpp"
#include "reid/descriptors/sift.hpp"
#include "reid/opencv/convert.hpp"
#include "reid/opencv/orb.hpp"
#include "support/allocation_counter.hpp"  // replaces operator new in this program
#include "support/sanitizers.hpp"
#include "support/splitmix.hpp"

namespace {
// Trivially initialised thread-local: safe to touch from inside malloc, before any constructor
// has run. (operator new is counted by tests/support/allocation_counter.hpp.)
thread_local long t_mallocs = 0;
}  // namespace

// The malloc family, forwarded to glibc's own entry points. Not under the sanitizers (they
// own malloc) and only with glibc (which exports __libc_*).
#if defined(__GLIBC__) && !defined(REID_TEST_SANITIZED)
#define REID_COUNT_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* malloc(std::size_t n) {
  ++t_mallocs;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) {
  ++t_mallocs;
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) {
  ++t_mallocs;
  return __libc_realloc(p, n);
}
void* memalign(std::size_t a, std::size_t n) {
  ++t_mallocs;
  return __libc_memalign(a, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  ++t_mallocs;
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  ++t_mallocs;
  void* p = __libc_memalign(a, n);
  if (!p) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}
#else
#define REID_COUNT_MALLOC 0
#endif

namespace {

using reid::Keypoint;

struct Counts {
  long news = 0, mallocs = 0;
};

/// Allocations made by f() on this thread.
template <class F>
Counts count(F&& f) {
  const long m0 = t_mallocs;
  const auto news = static_cast<long>(reid::test::allocations_of(f));
  return {news, t_mallocs - m0};
}

/// A smooth random BGR texture (every keypoint has gradients to describe).
cv::Mat texture(int w, int h) {
  cv::Mat img(h, w, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 2.0);
  return img;
}

/// 20 keypoints, radii 5..80 px, inside the image with their windows.
std::vector<Keypoint> twenty_keypoints(int w, int h) {
  reid::test::SplitMix64 rng{3};
  std::vector<Keypoint> kps;
  for (int i = 0; i < 20; ++i) {
    Keypoint k;
    k.joint = i;
    k.radius = 5.f + 75.f * static_cast<float>(i) / 19.f;
    const float m = 2.f * k.radius + 30.f;
    k.x = m + (static_cast<float>(w) - 1.f - 2.f * m) * rng.uniformf();
    k.y = m + (static_cast<float>(h) - 1.f - 2.f * m) * rng.uniformf();
    k.angle = 360.f * rng.uniformf();
    kps.push_back(k);
  }
  return kps;
}

TEST(DescriptorAllocations, SiftBatchComputeAllocatesNothingAfterWarmUp) {
  const cv::Mat img = texture(640, 480);
  const reid::ImageView v = *reid::opencv::view_of(img);
  const auto kps = twenty_keypoints(640, 480);
  std::vector<float> rows(kps.size() * 128);
  std::vector<std::uint8_t> ok(kps.size());
  const reid::Sift sift;
  for (int warm = 0; warm < 2; ++warm) sift.compute(v, kps, rows.data(), ok.data());
  for (int call = 0; call < 3; ++call) {
    const Counts c = count([&] { sift.compute(v, kps, rows.data(), ok.data()); });
    std::printf("[ alloc    ] reid::Sift::compute, 20 keypoints: %ld operator new, %ld malloc (counted: %d)\n", c.news,
                c.mallocs, REID_COUNT_MALLOC);
    EXPECT_EQ(c.news, 0) << "call " << call;
    EXPECT_EQ(c.mallocs, 0) << "call " << call;
  }
  int described = 0;
  for (const auto o : ok) described += o;
  EXPECT_EQ(described, 20);  // the calls did work
}

TEST(DescriptorAllocations, SiftSingleKeypointCallAllocatesNothingAfterWarmUp) {
  const cv::Mat img = texture(640, 480);
  const reid::ImageView v = *reid::opencv::view_of(img);
  const auto kps = twenty_keypoints(640, 480);
  float row[128];
  const reid::Sift sift;
  for (int warm = 0; warm < 2; ++warm)
    for (const auto& k : kps) (void)sift(v, k, row);
  const Counts c = count([&] {
    for (const auto& k : kps) EXPECT_TRUE(sift(v, k, row));
  });
  std::printf("[ alloc    ] reid::Sift::operator(), 20 keypoints: %ld operator new, %ld malloc\n", c.news, c.mallocs);
  EXPECT_EQ(c.news, 0);
  EXPECT_EQ(c.mallocs, 0);
}

TEST(DescriptorAllocations, ShiftedSingleKeypointCallGivesTheBatchRowAndAllocatesNothing) {
  // operator() goes through the pointer form of compute: no per-thread vector of one keypoint.
  const cv::Mat img = texture(640, 480);
  const reid::ImageView v = *reid::opencv::view_of(img);
  const auto kps = twenty_keypoints(640, 480);
  const reid::Shifted<reid::Sift> shifted;
  constexpr auto d = static_cast<std::size_t>(reid::Shifted<reid::Sift>::dims);
  std::vector<float> batch(kps.size() * d), row(d);
  std::vector<std::uint8_t> ok(kps.size());
  shifted.compute(v, kps, batch.data(), ok.data());
  for (int warm = 0; warm < 2; ++warm)
    for (const auto& k : kps) (void)shifted(v, k, row.data());
  int described = 0;
  const Counts c = count([&] {
    for (std::size_t i = 0; i < kps.size(); ++i) {
      const bool got = shifted(v, kps[i], row.data());
      described += got ? 1 : 0;
      EXPECT_EQ(got, ok[i] != 0) << i;
      EXPECT_TRUE(std::equal(row.begin(), row.end(), batch.begin() + static_cast<std::ptrdiff_t>(i * d))) << i;
    }
  });
  std::printf("[ alloc    ] reid::Shifted<Sift>::operator(), 20 keypoints: %ld operator new, %ld malloc\n", c.news,
              c.mallocs);
  EXPECT_GT(described, 0);
  EXPECT_EQ(c.news, 0);
  EXPECT_EQ(c.mallocs, 0);
}

TEST(DescriptorAllocations, OrbBatchComputeAllocatesOnlyInsideOpenCvsOrbAfterWarmUp) {
  const cv::Mat img = texture(640, 480);
  const reid::ImageView v = *reid::opencv::view_of(img);
  const auto kps = twenty_keypoints(640, 480);
  std::vector<std::uint8_t> rows(kps.size() * 32), ok(kps.size());
  const reid::opencv::Orb orb;
  for (int warm = 0; warm < 2; ++warm) orb.compute(v, kps, rows.data(), ok.data());
  const Counts ours = count([&] { orb.compute(v, kps, rows.data(), ok.data()); });
  int described = 0;
  for (const auto o : ok) described += o;
  ASSERT_EQ(described, 20);
  // What cv::ORB::compute alone allocates on the same window stack (warm, same thread): its
  // image pyramid, per-level keypoint vectors and sampling pattern, none of which a caller
  // can hand in. Everything else Orb does is in reused per-thread buffers.
  auto& s = reid::opencv::detail::orb_scratch();
  const cv::Mat stack = s.stack_rows.rowRange(0, 20 * reid::opencv::detail::kOrbWindow);
  std::vector<cv::KeyPoint> cv_kps = s.cv_kps;
  cv::Mat desc;
  for (int warm = 0; warm < 2; ++warm) {
    cv_kps = s.cv_kps;
    reid::opencv::detail::window_orb().compute(stack, cv_kps, desc);
  }
  cv_kps = s.cv_kps;
  const Counts opencv = count([&] { reid::opencv::detail::window_orb().compute(stack, cv_kps, desc); });
  std::printf(
      "[ alloc    ] reid::opencv::Orb::compute, 20 keypoints: %ld operator new, %ld malloc; of which "
      "cv::ORB::compute: %ld operator new, %ld malloc\n",
      ours.news, ours.mallocs, opencv.news, opencv.mallocs);
  ::testing::Test::RecordProperty("orb_operator_new", static_cast<int>(ours.news));
  ::testing::Test::RecordProperty("orb_malloc", static_cast<int>(ours.mallocs));
  EXPECT_LE(ours.news, opencv.news);
  if (REID_COUNT_MALLOC) {
    EXPECT_LE(ours.mallocs, opencv.mallocs);
  }
  // Measured with OpenCV 4.6 (Debian 12): 30 operator new, 38 malloc in all (before the
  // per-thread buffers: 196 and 221). The bound leaves room for another OpenCV version only.
  EXPECT_LE(ours.news, 60);
}

}  // namespace
