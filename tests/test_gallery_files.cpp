// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers

// Persistent galleries (issue 11): every gallery kind of the core round-trips through a file with
// identical scores; every truncation and every bit flip of a small file of each kind is refused
// with a reid::Error; version-1 files still load; another version, kind, section or configuration
// is refused naming both; a failed load changes nothing; a save is durable and each of its
// failures is reported with the operating system's reason, leaving no temporary behind.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#include <unistd.h>
#endif

#include "reid/core/config_name.hpp"
#include "reid/core/identity_book.hpp"
#include "reid/core/joint_sets/kinect_v1.hpp"
#include "reid/descriptors/sift.hpp"
#include "reid/io/gallery_file.hpp"
#include "reid/keypoints/skeleton_joints.hpp"
#include "reid/pipeline/sps_pipeline.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

using FloatGallery = reid::Gallery<float, reid::KinectV1>;
using RatioGallery = reid::RatioTestGallery<float>;
using SkelGallery = reid::pcm::SkeletonGallery<13>;

/// Runs `f`, expecting a reid::Error whose message contains `what` (and nothing else escaping).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const reid::Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a reid::Error: " << e.what();
    return "";
  }
  return "<no error>";
}
#define EXPECT_ERROR_HAS(stmt, what)                                              \
  do {                                                                            \
    const std::string msg_ = error_of([&] { (void)(stmt); });                     \
    EXPECT_NE(msg_.find(what), std::string::npos) << "message: " << msg_ << "\n"; \
  } while (false)

std::uint32_t bits_of(float f) {
  std::uint32_t b = 0;
  std::memcpy(&b, &f, sizeof b);
  return b;
}
void expect_identical(const reid::IdentityScores& a, const reid::IdentityScores& b) {
  EXPECT_EQ(a.status, b.status);
  ASSERT_EQ(a.ids, b.ids);
  ASSERT_EQ(a.scores.size(), b.scores.size());
  for (std::size_t i = 0; i < a.scores.size(); ++i) EXPECT_EQ(bits_of(a.scores[i]), bits_of(b.scores[i])) << i;
}

reid::Signature<float, reid::KinectV1> random_signature(std::mt19937& rng, int dims, std::uint32_t mask) {
  reid::Signature<float, reid::KinectV1> s(dims);
  std::vector<float> row(static_cast<std::size_t>(dims));
  for (int j = 0; j < reid::KinectV1::kCount; ++j) {
    if (!((mask >> j) & 1u)) continue;
    for (auto& v : row) v = std::uniform_real_distribution<float>(-1.f, 1.f)(rng);
    s.push_row(j, row.data());
  }
  return s;
}

FloatGallery sps_gallery(int dims, int ids, int per, unsigned seed = 3) {
  std::mt19937 rng(seed);
  FloatGallery::Setting st;
  st.min_common_joints = 2;
  FloatGallery g(st);
  for (int k = 0; k < per; ++k)
    for (int i = 0; i < ids; ++i)
      EXPECT_EQ(g.enrol(10 + i, random_signature(rng, dims, (static_cast<std::uint32_t>(rng()) & 0xfffffu) | 1u)),
                reid::Status::kOk);
  return g;
}

reid::KeypointSet<float> random_set(std::mt19937& rng, int dims, int n) {
  reid::KeypointSet<float> s(dims);
  std::vector<float> row(static_cast<std::size_t>(dims));
  for (int i = 0; i < n; ++i) {
    for (auto& v : row) v = std::uniform_real_distribution<float>(0.f, 1.f)(rng);
    s.push(reid::FeaturePoint{}, row.data());
  }
  return s;
}

RatioGallery ratio_gallery(int dims, int ids, int sets, int rows, reid::RatioPooling pooling, unsigned seed = 5) {
  std::mt19937 rng(seed);
  RatioGallery::Setting st;
  st.ratio = 0.9f;
  st.pooling = pooling;
  RatioGallery g(st);
  for (int k = 0; k < sets; ++k)
    for (int i = 0; i < ids; ++i) EXPECT_EQ(g.enrol(-5 + 7 * i, random_set(rng, dims, rows)), reid::Status::kOk);
  return g;
}

reid::Cloud random_body(std::mt19937& rng, int n, float shift) {
  reid::Cloud c;
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  for (int i = 0; i < n; ++i)
    c.points.emplace_back(0.2f * u(rng) + shift, 0.8f * u(rng), 0.12f * u(rng) + 0.5f * shift * shift);
  return c;
}

reid::pcm::PcmGallery pcm_gallery(int ids, int points, unsigned seed = 9) {
  std::mt19937 rng(seed);
  reid::pcm::PcmGallery::Setting st;
  st.min_model_points = 10;
  st.min_probe_points = 10;
  st.icp.max_iterations = 12;
  reid::pcm::PcmGallery g(st);
  for (int i = 0; i < ids; ++i)
    EXPECT_EQ(g.enrol(100 + i, random_body(rng, points, 0.05f * static_cast<float>(i))), reid::Status::kOk);
  return g;
}

std::vector<SkelGallery::Vector> skeleton_frames(std::mt19937& rng, float centre, int n) {
  std::normal_distribution<float> noise(0.f, 0.01f);
  std::vector<SkelGallery::Vector> frames;
  for (int f = 0; f < n; ++f) {
    SkelGallery::Vector v;
    for (int k = 0; k < 13; ++k) v[k] = centre * static_cast<float>(k + 1) * 0.1f + noise(rng);
    frames.push_back(v);
  }
  return frames;
}

SkelGallery skeleton_gallery(int ids, int sequences, int frames, unsigned seed = 13) {
  std::mt19937 rng(seed);
  SkelGallery g;  // discriminant metric: what it learns must come back identical
  for (int s = 0; s < sequences; ++s)
    for (int i = 0; i < ids; ++i)
      EXPECT_EQ(g.enrol(i * 3, skeleton_frames(rng, 1.f + 0.2f * static_cast<float>(i), frames)), reid::Status::kOk);
  return g;
}

reid::IdentityBook sample_book() {
  reid::IdentityBook b;
  b.set(10, "Ada", 1'700'000'000'123'456'789);
  b.set(11, "Zoë Müller", -5);  // UTF-8 and a time before the epoch
  b.set(99, "", 0);
  return b;
}

/// The bytes with the checksum recomputed (to reach the checks behind it).
std::string resealed(std::string b) {
  const std::uint64_t h = reid::io::detail::fnv1a64(std::string_view(b).substr(0, b.size() - 8));
  for (int i = 0; i < 8; ++i)
    b[b.size() - 8 + static_cast<std::size_t>(i)] = static_cast<char>(static_cast<std::uint8_t>(h >> (8 * i)));
  return b;
}

/// A scratch directory removed at the end.
struct ScratchDir {
  fs::path path;
  explicit ScratchDir(const std::string& name) : path(reid::test::tmp_dir() / ("reid_gallery_files_" + name)) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::permissions(path, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path, ec);
  }
  [[nodiscard]] std::size_t entries() const {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(path)) n += e.path().empty() ? 0 : 1;
    return n;
  }
};

// ---- round trips -----------------------------------------------------------------------------

TEST(GalleryFiles, SpsGalleryRoundTripsThroughAFileWithIdenticalScoresAndItsIdentityBook) {
  const FloatGallery g = sps_gallery(16, 4, 3);
  const ScratchDir dir("sps");
  const fs::path p = dir.path / "g.reidgal";
  const reid::IdentityBook book = sample_book();
  reid::io::save_gallery(p, g, "sift", &book);
  EXPECT_EQ(dir.entries(), 1u);  // no temporary left
  reid::IdentityBook got;
  const auto h = reid::io::load_gallery_as<FloatGallery>(p, "sift", &got);
  EXPECT_EQ(got, book);
  std::mt19937 rng(77);
  for (int i = 0; i < 10; ++i) {
    const auto probe = random_signature(rng, 16, static_cast<std::uint32_t>(rng()) | 1u);
    expect_identical(g.match(probe), h.match(probe));
  }
  const auto info = reid::io::inspect_gallery_file(p);
  EXPECT_EQ(info.version, reid::io::kGalleryVersion);
  EXPECT_EQ(info.kind, reid::io::GalleryKind::kSps);
  EXPECT_TRUE(info.identity_book);
  EXPECT_EQ(info.min_common_joints, 2);
  EXPECT_EQ(info.signatures, 12u);
  // The old entry point reads version 2 too (and skips the book).
  const auto k = reid::io::load_gallery<float, reid::KinectV1>(p, "sift", 16);
  EXPECT_EQ(k.size(), g.size());
}

TEST(GalleryFiles, RatioTestGalleryRoundTripsWithIdenticalScoresForBothPoolings) {
  for (const auto pooling : {reid::RatioPooling::kPerIdentity, reid::RatioPooling::kPerSet}) {
    const RatioGallery g = ratio_gallery(8, 3, 2, 6, pooling);
    std::stringstream ss;
    reid::io::write_gallery(ss, g, "sift-keypoints");
    const auto h = reid::io::read_gallery_as<RatioGallery>(ss, "sift-keypoints");
    EXPECT_EQ(h.setting().pooling, pooling);
    EXPECT_EQ(h.size(), g.size());
    std::mt19937 rng(3);
    for (int i = 0; i < 8; ++i) {
      const auto probe = random_set(rng, 8, 10);
      expect_identical(g.match(probe), h.match(probe));
    }
  }
}

TEST(GalleryFiles, PcmGalleryRoundTripsWithIdenticalFitnessScores) {
  const auto g = pcm_gallery(3, 120);
  const std::string bytes = reid::io::serialize_gallery(g, "pcm-test");
  const auto h = reid::io::parse_gallery_as<reid::pcm::PcmGallery>(bytes, "pcm-test");
  ASSERT_EQ(h.size(), g.size());
  EXPECT_EQ(h.setting().icp.max_iterations, 12);
  std::mt19937 rng(8);
  for (int i = 0; i < 3; ++i) {
    const reid::Cloud probe = random_body(rng, 150, 0.05f * static_cast<float>(i));
    reid::IdentityScores a, b;
    g.match(probe, a);
    h.match(probe, b);
    expect_identical(a, b);
  }
  EXPECT_EQ(reid::io::serialize_gallery(h, "pcm-test"), bytes);  // saved again: the same bytes
}

TEST(GalleryFiles, SkeletonGalleryRoundTripsWithTheSameLearnedProjectionAndScores) {
  const SkelGallery g = skeleton_gallery(3, 2, 5);
  const auto h =
      reid::io::parse_gallery_as<SkelGallery>(reid::io::serialize_gallery(g, "skeleton_d13"), "skeleton_d13");
  EXPECT_EQ(h.sequences(), g.sequences());
  EXPECT_EQ(h.frames(), g.frames());
  ASSERT_EQ(h.projection().rows(), g.projection().rows());
  EXPECT_TRUE(h.projection() == g.projection());
  std::mt19937 rng(21);
  for (int i = 0; i < 3; ++i) {
    const auto frames = skeleton_frames(rng, 1.f + 0.2f * static_cast<float>(i), 4);
    reid::IdentityScores a, b;
    g.match_sequence(frames, a);
    h.match_sequence(frames, b);
    expect_identical(a, b);
  }
}

TEST(GalleryFiles, EmptyGalleriesOfEveryKindRoundTrip) {
  EXPECT_EQ(reid::io::parse_gallery_as<FloatGallery>(reid::io::serialize_gallery(FloatGallery{}, "d"), "d").size(), 0u);
  EXPECT_EQ(reid::io::parse_gallery_as<RatioGallery>(reid::io::serialize_gallery(RatioGallery{}, "d"), "d").size(), 0u);
  EXPECT_EQ((reid::io::parse_gallery_as<reid::pcm::PcmGallery>(
                 reid::io::serialize_gallery(reid::pcm::PcmGallery{}, "d"), "d"))
                .size(),
            0u);
  EXPECT_EQ(reid::io::parse_gallery_as<SkelGallery>(reid::io::serialize_gallery(SkelGallery{}, "d"), "d").frames(), 0u);
}

// ---- every truncation, every bit flip ----------------------------------------------------------

template <class G>
void expect_every_truncation_and_flip_refused(const std::string& good, const char* descriptor) {
  ASSERT_NO_THROW((void)reid::io::parse_gallery_as<G>(good, descriptor));
  for (std::size_t n = 0; n < good.size(); ++n) {
    const std::string msg = error_of([&] { (void)reid::io::parse_gallery_as<G>(good.substr(0, n), descriptor); });
    ASSERT_NE(msg, "<no error>") << "truncated to " << n << " of " << good.size() << " bytes";
    ASSERT_NE(msg, "");
  }
  std::string b = good;
  for (std::size_t i = 0; i < b.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      b[i] = static_cast<char>(b[i] ^ (1 << bit));
      const std::string msg = error_of([&] { (void)reid::io::parse_gallery_as<G>(b, descriptor); });
      ASSERT_NE(msg, "<no error>") << "bit " << bit << " of byte " << i;
      ASSERT_NE(msg, "");
      b[i] = good[i];
    }
  // And through the stream reader (bounded reading): the same refusal, never a crash.
  for (std::size_t n = 0; n < good.size(); n += 7) {
    std::istringstream in(good.substr(0, n));
    ASSERT_NE(error_of([&] { (void)reid::io::read_gallery_as<G>(in, descriptor); }), "<no error>") << n;
  }
}

TEST(GalleryFiles, EveryTruncationAndEveryBitFlipOfASmallSpsFileIsRefused) {
  const reid::IdentityBook book = sample_book();
  expect_every_truncation_and_flip_refused<FloatGallery>(
      reid::io::serialize_gallery(sps_gallery(2, 2, 1), "s", std::string(reid::io::kMemorySource), &book), "s");
}
TEST(GalleryFiles, EveryTruncationAndEveryBitFlipOfASmallRatioTestFileIsRefused) {
  expect_every_truncation_and_flip_refused<RatioGallery>(
      reid::io::serialize_gallery(ratio_gallery(2, 2, 1, 2, reid::RatioPooling::kPerSet), "r"), "r");
}
TEST(GalleryFiles, EveryTruncationAndEveryBitFlipOfASmallPcmFileIsRefused) {
  expect_every_truncation_and_flip_refused<reid::pcm::PcmGallery>(reid::io::serialize_gallery(pcm_gallery(1, 12), "p"),
                                                                  "p");
}
TEST(GalleryFiles, EveryTruncationAndEveryBitFlipOfASmallSkeletonFileIsRefused) {
  expect_every_truncation_and_flip_refused<SkelGallery>(reid::io::serialize_gallery(skeleton_gallery(2, 1, 1), "k"),
                                                        "k");
}
TEST(GalleryFiles, EveryTruncationOfAVersion1FileIsRefused) {
  expect_every_truncation_and_flip_refused<FloatGallery>(
      reid::io::detail::serialize_gallery_v1(sps_gallery(2, 2, 1), "s"), "s");
}

// ---- versions, kinds, sections, configurations ------------------------------------------------

TEST(GalleryFiles, Version1FilesOfTheOldWriterStillLoadWithIdenticalScores) {
  const FloatGallery g = sps_gallery(8, 3, 2);
  const std::string v1 = reid::io::detail::serialize_gallery_v1(g, "sift");
  ASSERT_EQ(v1.substr(8, 4), std::string("\x01\0\0\0", 4));
  reid::IdentityBook book = sample_book();
  const auto h = reid::io::parse_gallery_as<FloatGallery>(v1, "sift", "old.bin", &book);
  EXPECT_TRUE(book.empty());  // a version-1 file has no book
  const auto k = reid::io::parse_gallery<float, reid::KinectV1>(v1, "sift", 8);
  std::mt19937 rng(4);
  for (int i = 0; i < 6; ++i) {
    const auto probe = random_signature(rng, 8, static_cast<std::uint32_t>(rng()) | 1u);
    expect_identical(g.match(probe), h.match(probe));
    expect_identical(g.match(probe), k.match(probe));
  }
  EXPECT_EQ(reid::io::inspect_gallery(v1).version, 1u);
}

TEST(GalleryFiles, AnotherVersionIsRefusedNamingTheVersionsThisReaderKnows) {
  std::string b = reid::io::serialize_gallery(sps_gallery(4, 1, 1), "s");
  b[8] = 3;
  EXPECT_ERROR_HAS((reid::io::parse_gallery_as<FloatGallery>(resealed(b), "s")),
                   "unsupported format version 3, this reader knows versions 1 and 2 (a file of a newer reid?)");
  std::istringstream in(resealed(b));
  EXPECT_ERROR_HAS((reid::io::read_gallery_as<FloatGallery>(in, "s")), "unsupported format version 3");
}

TEST(GalleryFiles, AnUnknownSectionIsRefusedByItsTag) {
  std::string b = reid::io::serialize_gallery(sps_gallery(4, 1, 1), "s");
  // The first section (CONF) starts at byte 17: rename its tag.
  ASSERT_EQ(b.substr(17, 4), "CONF");
  b.replace(17, 4, "XTRA");
  EXPECT_ERROR_HAS((reid::io::parse_gallery_as<FloatGallery>(resealed(b), "s")),
                   "section 'XTRA' is not one this reader knows (CONF, SETG, ENTR, BOOK)");
}

TEST(GalleryFiles, AnUnknownKindOrAnotherKindIsRefusedNamingBoth) {
  std::string b = reid::io::serialize_gallery(pcm_gallery(1, 12), "p");
  EXPECT_ERROR_HAS((reid::io::parse_gallery_as<SkelGallery>(b, "p")),
                   "the file holds a pcm_gallery, not a skeleton_gallery");
  EXPECT_ERROR_HAS((reid::io::parse_gallery<float, reid::KinectV1>(b, "p")),
                   "the file holds a pcm_gallery, not a gallery");
  b[12] = 9;
  EXPECT_ERROR_HAS((reid::io::parse_gallery_as<reid::pcm::PcmGallery>(resealed(b), "p")), "unknown gallery kind 9");
}

TEST(GalleryFiles, AGalleryOfAnotherPipelineConfigurationIsRefusedNamingBoth) {
  using Pipeline = reid::SpsPipeline<reid::SkeletonJoints<reid::KinectV1>, reid::Sift>;
  Pipeline a, b;
  b.descriptor.setting.grid_radius_factor = 6.f;
  EXPECT_NE(a.config_name(), b.config_name());
  EXPECT_EQ(a.config_name(),
            "sps(skeleton,sift{grid_radius_factor=1,describe_partial=0,border=0,share_patches=1,min_gradient="
            "0.0500000007,root=0},tj,euclidean)");
  reid::Gallery<float, reid::KinectV1> g = sps_gallery(128, 1, 1);
  const std::string bytes = reid::io::serialize_gallery(g, a.config_name());
  const std::string msg =
      error_of([&] { (void)reid::io::parse_gallery_as<Pipeline::gallery_type>(bytes, b.config_name(), "g.reidgal"); });
  EXPECT_NE(msg.find("g.reidgal"), std::string::npos) << msg;
  EXPECT_NE(msg.find("descriptor differs: expected '" + b.config_name()), std::string::npos) << msg;
  EXPECT_NE(msg.find("found '" + a.config_name()), std::string::npos) << msg;
  EXPECT_NO_THROW((void)reid::io::parse_gallery_as<Pipeline::gallery_type>(bytes, a.config_name()));
  // The distance and the joint set are part of the configuration too.
  EXPECT_ERROR_HAS((reid::io::parse_gallery_as<reid::Gallery<float, reid::KinectV2>>(bytes, a.config_name())),
                   "joint set differs: expected 'kinect_v2', found 'kinect_v1'");
  EXPECT_ERROR_HAS((reid::io::parse_gallery<float, reid::KinectV1>(bytes, a.config_name(), 64)),
                   "dims differs: expected '64', found '128'");
}

struct UnnamedPolicy {};
struct NamedPolicy {
  static constexpr std::string_view kName = "named";
};
TEST(GalleryFiles, APolicyWithoutANameFallsBackToUnnamed) {
  EXPECT_EQ(reid::policy_config_name(UnnamedPolicy{}), "unnamed");
  EXPECT_EQ(reid::policy_config_name(NamedPolicy{}), "named");
  EXPECT_EQ(reid::policy_config_name(reid::TrackedJoints{}), "tj");
}

// ---- a failed load changes nothing -----------------------------------------------------------

TEST(GalleryFiles, AFailedLoadLeavesTheCallersGalleryAndBookUntouched) {
  const ScratchDir dir("untouched");
  const fs::path p = dir.path / "g.reidgal";
  const reid::IdentityBook saved = sample_book();
  reid::io::save_gallery(p, sps_gallery(8, 2, 2, 1), "s", &saved);
  std::string bytes = reid::io::serialize_gallery(sps_gallery(8, 3, 1, 2), "s");
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
  FloatGallery g = reid::io::load_gallery_as<FloatGallery>(p, "s");
  reid::IdentityBook book;
  book.set(1, "kept", 7);
  const std::size_t before = g.size();
  const auto ids = g.identity_ids();
  EXPECT_ERROR_HAS((g = reid::io::parse_gallery_as<FloatGallery>(bytes, "s", "x", &book)), "checksum mismatch");
  EXPECT_ERROR_HAS((g = reid::io::parse_gallery_as<FloatGallery>(bytes.substr(0, 40), "s", "x", &book)), "truncated");
  EXPECT_ERROR_HAS((g = reid::io::load_gallery_as<FloatGallery>(p, "other", &book)), "descriptor differs");
  EXPECT_EQ(g.size(), before);
  EXPECT_EQ(g.identity_ids(), ids);
  ASSERT_EQ(book.size(), 1u);
  EXPECT_EQ(book.find(1)->name, "kept");
}

TEST(GalleryFiles, ANameWithAControlCharacterIsRefusedOnSave) {
  reid::IdentityBook book;
  book.set(3, "bad\nname", 0);
  EXPECT_ERROR_HAS(reid::io::serialize_gallery(FloatGallery{}, "s", "g.bin", &book),
                   "identity 3: name 'bad\\x0aname' is longer than 1024 bytes or holds a control character");
}

// ---- durable save: each failure with its reason, no temporary left, the old file kept ---------

#if defined(__unix__) || defined(__APPLE__)
TEST(GalleryFiles, EveryFailingStepOfASaveIsReportedWithTheReasonAndLeavesTheOldFile) {
  const ScratchDir dir("faults");
  const fs::path p = dir.path / "g.reidgal";
  const FloatGallery old_g = sps_gallery(4, 1, 1, 1), new_g = sps_gallery(4, 3, 1, 2);
  reid::io::save_gallery(p, old_g, "s");
  struct Case {
    int reid::io::detail::ReplaceFileFaults::*step;
    int err;
    const char* what;
  };
  const Case cases[] = {
      {&reid::io::detail::ReplaceFileFaults::write, ENOSPC, "failed after 0 of"},
      {&reid::io::detail::ReplaceFileFaults::fsync, EIO, "to the disk (fsync) failed"},
      {&reid::io::detail::ReplaceFileFaults::close, EDQUOT, "closing"},
      {&reid::io::detail::ReplaceFileFaults::rename, EXDEV, "cannot replace the file with"},
  };
  for (const Case& c : cases) {
    reid::io::detail::ReplaceFileFaults faults;
    faults.*(c.step) = c.err;
    reid::io::detail::replace_file_faults() = &faults;
    const std::string msg = error_of([&] { reid::io::save_gallery(p, new_g, "s"); });
    reid::io::detail::replace_file_faults() = nullptr;
    EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.what), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::strerror(c.err)), std::string::npos) << msg;
    EXPECT_NE(msg.find("(the temporary was removed, the file is unchanged): "), std::string::npos) << msg;
    EXPECT_EQ(dir.entries(), 1u) << "a temporary was left behind after: " << msg;
    EXPECT_EQ(reid::io::load_gallery_as<FloatGallery>(p, "s").identities(), 1u);  // the old file
  }
  // The directory's flush failing after the rename: the new file is in place, and the message says
  // that the replacement may not survive a power cut.
  reid::io::detail::ReplaceFileFaults faults;
  faults.dir_fsync = EIO;
  reid::io::detail::replace_file_faults() = &faults;
  const std::string msg = error_of([&] { reid::io::save_gallery(p, new_g, "s"); });
  reid::io::detail::replace_file_faults() = nullptr;
  EXPECT_NE(msg.find("the new file is in place, but flushing its directory"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::strerror(EIO)), std::string::npos) << msg;
  EXPECT_EQ(dir.entries(), 1u);
  EXPECT_EQ(reid::io::load_gallery_as<FloatGallery>(p, "s").identities(), 3u);
}

TEST(GalleryFiles, SavingOverADirectoryOrIntoAMissingOrUnwritableFolderIsAnErrorWithTheReason) {
  const ScratchDir dir("paths");
  const fs::path sub = dir.path / "a_directory";
  fs::create_directories(sub);
  EXPECT_ERROR_HAS(reid::io::save_gallery(sub, FloatGallery{}, "s"), std::strerror(EISDIR));
  EXPECT_EQ(dir.entries(), 1u);  // only the directory: the temporary was removed
  EXPECT_ERROR_HAS(reid::io::save_gallery(dir.path / "missing" / "g.reidgal", FloatGallery{}, "s"),
                   std::strerror(ENOENT));
  if (::geteuid() != 0) {  // root writes anywhere
    const fs::path ro = dir.path / "read_only";
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_ERROR_HAS(reid::io::save_gallery(ro / "g.reidgal", FloatGallery{}, "s"), std::strerror(EACCES));
    fs::permissions(ro, fs::perms::owner_all);
  }
}
#endif

}  // namespace
