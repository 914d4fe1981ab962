// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// Writes the seed corpus of fuzz_gallery_file: small galleries saved by reid itself, one or more
// of every kind the fuzz target loads (float/SIFT on Kinect v1 and binary/ORB on NITE as version 2
// and version 1, keypoint sets, PCM models, skeleton descriptors; some with an identity book),
// including empty ones. Usage: fuzz_make_gallery_seed OUTPUT_DIR
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "reid/io/gallery_file.hpp"

namespace {

template <class T, class JS>
reid::Gallery<T, JS> make(unsigned seed, int dims, int identities, int per_identity) {
  std::mt19937 rng(seed);
  reid::Gallery<T, JS> g;
  std::vector<T> row(static_cast<std::size_t>(dims));
  for (int k = 0; k < per_identity; ++k) {
    for (int i = 0; i < identities; ++i) {
      reid::Signature<T, JS> s(dims);
      const std::uint32_t mask = (static_cast<std::uint32_t>(rng()) & reid::JointMask::first(JS::kCount).bits()) | 1u;
      for (int j = 0; j < JS::kCount; ++j) {
        if (!((mask >> j) & 1u)) continue;
        for (auto& v : row) {
          if constexpr (std::is_same_v<T, float>)
            v = std::uniform_real_distribution<float>(0.f, 1.f)(rng);
          else
            v = static_cast<std::uint8_t>(rng() & 0xffu);
        }
        s.push_row(j, row.data());
      }
      if (g.enrol(100 + i, std::move(s)) != reid::Status::kOk) std::abort();
    }
  }
  return g;
}

reid::RatioTestGallery<float> make_ratio(unsigned seed, int dims, int identities, int sets, int rows) {
  std::mt19937 rng(seed);
  reid::RatioTestGallery<float> g;
  std::vector<float> row(static_cast<std::size_t>(dims));
  for (int k = 0; k < sets; ++k)
    for (int i = 0; i < identities; ++i) {
      reid::KeypointSet<float> s(dims);
      for (int r = 0; r < rows; ++r) {
        for (auto& v : row) v = std::uniform_real_distribution<float>(0.f, 1.f)(rng);
        s.push(reid::FeaturePoint{}, row.data());
      }
      if (g.enrol(7 * i - 3, s) != reid::Status::kOk) std::abort();
    }
  return g;
}

reid::pcm::PcmGallery make_pcm(unsigned seed, int identities, int points) {
  std::mt19937 rng(seed);
  reid::pcm::PcmGallery::Setting st;
  st.min_model_points = 4;
  reid::pcm::PcmGallery g(st);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  for (int i = 0; i < identities; ++i) {
    reid::Cloud c;
    for (int p = 0; p < points; ++p) c.points.emplace_back(u(rng), 3.f * u(rng), u(rng));
    if (g.enrol(i + 1, std::move(c)) != reid::Status::kOk) std::abort();
  }
  return g;
}

reid::pcm::SkeletonGallery<13> make_skeleton(unsigned seed, int identities, int frames) {
  std::mt19937 rng(seed);
  reid::pcm::SkeletonGallery<13> g;
  std::normal_distribution<float> n(0.f, 0.01f);
  for (int i = 0; i < identities; ++i) {
    std::vector<reid::pcm::SkeletonGallery<13>::Vector> seq(static_cast<std::size_t>(frames));
    for (auto& f : seq)
      for (int k = 0; k < 13; ++k) f[k] = 0.3f + 0.05f * static_cast<float>(i + k) + n(rng);
    if (g.enrol(10 * i, seq) != reid::Status::kOk) std::abort();
  }
  return g;
}

void write_bytes(const std::filesystem::path& p, const std::string& bytes) {
  std::FILE* f = std::fopen(p.string().c_str(), "wb");
  if (f == nullptr || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size() || std::fclose(f) != 0)
    std::abort();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT_DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  try {
    reid::io::save_gallery(dir / "sift_kinect_v1_small.reidgal", make<float, reid::KinectV1>(1, 4, 2, 1), "sift");
    reid::io::save_gallery(dir / "sift_kinect_v1_multi.reidgal", make<float, reid::KinectV1>(2, 8, 3, 2), "sift");
    reid::io::save_gallery(dir / "sift_kinect_v1_empty.reidgal", reid::Gallery<float, reid::KinectV1>{}, "sift");
    reid::io::save_gallery(dir / "orb_nite_small.reidgal", make<std::uint8_t, reid::Nite>(3, 4, 2, 2), "orb");
    reid::io::save_gallery(dir / "orb_nite_one.reidgal", make<std::uint8_t, reid::Nite>(4, 1, 1, 1), "orb");
    reid::IdentityBook book;
    book.set(100, "Ada", 1'700'000'000'000'000'000);
    book.set(101, "Zo\xc3\xab", -1);
    reid::io::save_gallery(dir / "sift_kinect_v1_book.reidgal", make<float, reid::KinectV1>(5, 4, 2, 1), "sift", &book);
    write_bytes(dir / "sift_kinect_v1_v1.reidgal",
                reid::io::detail::serialize_gallery_v1(make<float, reid::KinectV1>(6, 4, 2, 1), "sift"));
    write_bytes(dir / "orb_nite_v1.reidgal",
                reid::io::detail::serialize_gallery_v1(make<std::uint8_t, reid::Nite>(7, 4, 1, 2), "orb"));
    reid::io::save_gallery(dir / "ratio_small.reidgal", make_ratio(8, 4, 2, 2, 3), "sift");
    reid::io::save_gallery(dir / "ratio_empty.reidgal", reid::RatioTestGallery<float>{}, "sift");
    reid::io::save_gallery(dir / "pcm_small.reidgal", make_pcm(9, 2, 6), "pcm", &book);
    reid::io::save_gallery(dir / "pcm_empty.reidgal", reid::pcm::PcmGallery{}, "pcm");
    reid::io::save_gallery(dir / "skeleton_small.reidgal", make_skeleton(10, 2, 2), "skeleton_d13");
    reid::io::save_gallery(dir / "skeleton_empty.reidgal", reid::pcm::SkeletonGallery<13>{}, "skeleton_d13");
  } catch (const reid::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
