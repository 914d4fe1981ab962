// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// FlannGallery files (io/flann_gallery_file.hpp, issue 11): the signatures and the whole Setting
// round-trip; in exact mode match() gives identical scores after loading; every truncation and bit
// flip of a small file is refused; a FlannGallery file is not a reid::Gallery file.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "reid/core/joint_sets/kinect_v1.hpp"
#include "reid/io/flann_gallery_file.hpp"

namespace {

using FG = reid::flann::FlannGallery<float, reid::KinectV1>;

reid::Signature<float, reid::KinectV1> random_signature(std::mt19937& rng, int dims, std::uint32_t mask) {
  reid::Signature<float, reid::KinectV1> s(dims);
  std::vector<float> row(static_cast<std::size_t>(dims));
  for (int j = 0; j < reid::KinectV1::kCount; ++j) {
    if (!((mask >> j) & 1u)) continue;
    for (auto& v : row) v = std::uniform_real_distribution<float>(0.f, 1.f)(rng);
    s.push_row(j, row.data());
  }
  return s;
}

FG flann_gallery(int ids, int per, int dims) {
  std::mt19937 rng(6);
  FG::Setting s;
  s.exact = true;
  s.knn = 1000;
  s.checks = 77;
  s.trees = 3;
  s.index_mask = reid::JointMask::first(6);
  s.min_common_joints = 2;
  FG g(s);
  for (int k = 0; k < per; ++k)
    for (int i = 0; i < ids; ++i) EXPECT_EQ(g.enrol(i, random_signature(rng, dims, 0xfffffu)), reid::Status::kOk);
  return g;
}

std::uint32_t bits_of(float f) {
  std::uint32_t b = 0;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

TEST(FlannGalleryFiles, ExactFlannGalleryRoundTripsWithItsSettingAndIdenticalScores) {
  const FG g = flann_gallery(5, 2, 8);
  const auto h = reid::io::parse_gallery_as<FG>(reid::io::serialize_gallery(g, "sift"), "sift");
  EXPECT_TRUE(h.setting().exact);
  EXPECT_EQ(h.setting().knn, 1000);
  EXPECT_EQ(h.setting().checks, 77);
  EXPECT_EQ(h.setting().trees, 3);
  EXPECT_EQ(h.setting().index_mask, reid::JointMask::first(6));
  EXPECT_EQ(h.setting().min_common_joints, 2);
  std::mt19937 rng(9);
  for (int i = 0; i < 8; ++i) {
    const auto probe = random_signature(rng, 8, static_cast<std::uint32_t>(rng()) | 0x3fu);
    const auto a = g.match(probe), b = h.match(probe);
    ASSERT_EQ(a.ids, b.ids);
    for (std::size_t k = 0; k < a.scores.size(); ++k) EXPECT_EQ(bits_of(a.scores[k]), bits_of(b.scores[k]));
  }
}

TEST(FlannGalleryFiles, EveryTruncationAndBitFlipIsRefusedAndItIsNotAPlainGalleryFile) {
  const std::string good = reid::io::serialize_gallery(flann_gallery(2, 1, 2), "s");
  for (std::size_t n = 0; n < good.size(); ++n)
    EXPECT_THROW((void)reid::io::parse_gallery_as<FG>(good.substr(0, n), "s"), reid::Error) << n;
  std::string b = good;
  for (std::size_t i = 0; i < b.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      b[i] = static_cast<char>(b[i] ^ (1 << bit));
      EXPECT_THROW((void)reid::io::parse_gallery_as<FG>(b, "s"), reid::Error) << i << ":" << bit;
      b[i] = good[i];
    }
  try {
    (void)reid::io::parse_gallery<float, reid::KinectV1>(good, "s");
    ADD_FAILURE() << "loaded a flann_gallery as a gallery";
  } catch (const reid::Error& e) {
    EXPECT_NE(std::string(e.what()).find("the file holds a flann_gallery, not a gallery"), std::string::npos);
  }
}

}  // namespace
