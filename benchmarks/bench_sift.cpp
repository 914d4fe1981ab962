// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// SIFT at the 20 joints of a standing person: reid::Sift (local patches) against OpenCV's
// whole-image cv::SIFT::compute (reid::opencv::OpenCvSift), grey conversion included on
// both sides. The radius comes from SPS Eq. 1 with R = 0.10 m, z = 2.5 m, f = 525 px
// (640x480) or 1050 px (1280x960). The image is the real uva-cv2-person-turn frame 0
// (resized for 1280x960) when present, else a procedural texture.
//
//   sift_extract/<opencv|reid>/<size>     OpenCV with its default thread count
//   sift_extract/opencv_1thread/<size>    OpenCV with cv::setNumThreads(1)
// reid runs on the caller's thread. Counters: joints, described, cosine_min (each row
// against the other policy's), radius_px of the hip joint.
//
// Allocator: OpenCV allocates and frees a whole-image float pyramid on every call. With
// glibc's default (dynamic) thresholds those buffers are often returned to the kernel and
// faulted in again on the next call, which makes OpenCV's time depend on the heap's history
// (we saw 17 ms or 110 ms for the same call at 1280x960). This file therefore fixes the
// trim and mmap thresholds at start-up so freed buffers stay mapped: the numbers measure
// computation, and favour OpenCV. Set REID_BENCH_DEFAULT_MALLOC=1 to keep glibc's defaults.
// The setting is process-wide, so it applies to the other benchmarks of this binary too.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_support.hpp"
#include "reid/core/camera.hpp"
#include "reid/core/joint_set.hpp"
#include "reid/core/skeleton.hpp"
#include "reid/descriptors/sift.hpp"
#include "reid/keypoints/skeleton_joints.hpp"
#include "reid/opencv/convert.hpp"
#include "reid/opencv/sift.hpp"

namespace {

using reid::bench::bench_image;
using reid::bench::standing_person;

const bool kAllocatorFixed = [] {
#if defined(__GLIBC__)
  const char* keep = std::getenv("REID_BENCH_DEFAULT_MALLOC");
  if (keep && *keep && std::string(keep) != "0") return false;
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);  // glibc's maximum; larger blocks still mmap
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  return true;
#else
  return false;
#endif
}();

/// Smallest cosine between the rows of a and b that both describe.
double min_cosine(const std::vector<float>& a, const std::vector<std::uint8_t>& oka, const std::vector<float>& b,
                  const std::vector<std::uint8_t>& okb) {
  double lo = 1.0;
  for (std::size_t i = 0; i < oka.size(); ++i) {
    if (!oka[i] || !okb[i]) continue;
    double ab = 0, aa = 0, bb = 0;
    for (std::size_t k = 0; k < 128; ++k) {
      const double x = a[i * 128 + k], y = b[i * 128 + k];
      ab += x * y;
      aa += x * x;
      bb += y * y;
    }
    lo = std::min(lo, aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0.0);
  }
  return lo;
}

/// Descriptor = the timed policy, Other = the one its rows are compared with. opencv_threads
/// > 0 sets cv::setNumThreads for the run (restored afterwards).
template <class Descriptor, class Other>
void sift_extract(benchmark::State& state, int width, int height, int opencv_threads) {
  const int threads_before = cv::getNumThreads();
  if (opencv_threads > 0) cv::setNumThreads(opencv_threads);
  const cv::Mat img = bench_image(width, height);
  const reid::ImageView view = *reid::opencv::view_of(img);
  const reid::PinholeCamera cam = reid::PinholeCamera{}.scaled(static_cast<float>(width) / 640.f);  // f = 525 or 1050
  reid::SkeletonJoints<reid::KinectV1> source;
  source.setting.radius_m = 0.10f;
  const std::vector<reid::Keypoint> kps = source(standing_person(2.5f), cam).points.to_vector();
  const Descriptor d{};
  std::vector<float> rows(kps.size() * 128);
  std::vector<std::uint8_t> ok(kps.size());
  for (auto _ : state) {
    d.compute(view, kps, rows.data(), ok.data());
    benchmark::DoNotOptimize(rows.data());
    benchmark::ClobberMemory();
  }
  std::vector<float> other_rows(kps.size() * 128);
  std::vector<std::uint8_t> other_ok(kps.size());
  Other{}.compute(view, kps, other_rows.data(), other_ok.data());
  int described = 0;
  for (const auto o : ok) described += o;
  state.counters["joints"] = static_cast<double>(kps.size());
  state.counters["described"] = described;
  state.counters["cosine_min"] = min_cosine(rows, ok, other_rows, other_ok);
  state.counters["radius_px"] = kps.empty() ? 0.0 : static_cast<double>(kps[0].radius);
  state.counters["cv_threads"] = cv::getNumThreads();
  state.counters["malloc_fixed"] = kAllocatorFixed ? 1 : 0;
  cv::setNumThreads(threads_before);
}

// Wall-clock time: OpenCV may spread its blurs over threads, ours runs on the caller's.
const int kRegistered = [] {
  using reid::Sift;
  using reid::opencv::OpenCvSift;
  for (const auto& [w, h] : {std::pair{640, 480}, std::pair{1280, 960}}) {
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    benchmark::RegisterBenchmark(("sift_extract/opencv/" + size).c_str(), sift_extract<OpenCvSift, Sift>, w, h, 0)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("sift_extract/reid/" + size).c_str(), sift_extract<Sift, OpenCvSift>, w, h, 0)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("sift_extract/opencv_1thread/" + size).c_str(), sift_extract<OpenCvSift, Sift>, w, h,
                                 1)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  }
  return 0;
}();

}  // namespace
