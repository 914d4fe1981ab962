// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// The PCL adapter (pcl/pcd_header.hpp, pcl/pcd.hpp) and the RGB-D dataset kinds (datasets/frames.hpp,
// datasets/pcd.hpp), on the real recordings and on malformed files. PCL's own writer is the oracle of
// the reader; the uva depth PNGs are the oracle of rendering an unorganised cloud. PCL's VoxelGrid,
// MovingLeastSquares and IterativeClosestPoint are the oracles of the PCM registration (end of file).
#include <gtest/gtest.h>
#include <pcl/console/print.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/surface/mls.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "reid/datasets/frames.hpp"
#include "reid/datasets/pcd.hpp"
#include "reid/io/camera_xml.hpp"
#include "reid/opencv/image_io.hpp"
#include "reid/pcm/fitness.hpp"
#include "reid/pcm/mls.hpp"
#include "reid/pcm/model_builder.hpp"
#include "reid/pcm/pcm_gallery.hpp"
#include "reid/pcm/voxel_grid.hpp"
#include "reid/registration/icp.hpp"
#include "reid/reid_pcl.hpp"
#include "reid/search/kdtree.hpp"
#include "support/five_people.hpp"
#include "support/sanitizers.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using reid::Error;

#if defined(REID_TEST_ASAN)
// This binary runs PCL's estimators as oracles. PCL 1.13's SHOTEstimation creates its reference-frame
// estimator inside libpcl_features (plain malloc under Debian's build), and the copy of its destructor
// instantiated here frees it with operator delete: ASan's alloc-dealloc-mismatch check fires inside PCL,
// not in reid. Only that check is turned off, only for this PCL-oracle binary (the ASan gate's
// ASAN_OPTIONS are read after these defaults and do not touch it).
extern "C" const char* __asan_default_options() { return "alloc_dealloc_mismatch=0"; }
#endif

namespace {

fs::path five_people() { return reid::test::data_dir() / "pcl-five-people" / "five_people.pcd"; }
fs::path uva() { return reid::test::data_dir() / "uva-cv2-person-turn"; }

/// A fresh scratch folder for one test.
fs::path scratch(const std::string& name) {
  const fs::path d = reid::test::tmp_dir() / ("pcl_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_file(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

/// The message of the reid::Error that `f` throws ("" when it throws none), with stderr captured:
/// `printed` receives what was written to stderr meanwhile.
template <class F>
std::string error_of(F&& f, std::string* printed = nullptr) {
  testing::internal::CaptureStderr();
  std::string msg;
  try {
    f();
  } catch (const Error& e) {
    msg = e.what();
  }
  const std::string err = testing::internal::GetCapturedStderr();
  if (printed) *printed = err;
  return msg;
}

const char* kXyzHeader =
    "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";

}  // namespace

// ---- the header parser ------------------------------------------------------------------------------

TEST(PcdHeader, ParsesFieldsOffsetsAndStorageOfAValidHeader) {
  const std::string text =
      std::string(kXyzHeader) + "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n";
  const auto h = reid::pcl::parse_pcd_header(text, text.size(), "mem");
  EXPECT_EQ(h.version, "0.7");
  ASSERT_EQ(h.fields.size(), 3u);
  EXPECT_EQ(h.fields[2].name, "z");
  EXPECT_EQ(h.fields[2].offset, 8);
  EXPECT_EQ(h.point_bytes, 12);
  EXPECT_EQ(h.points, 2);
  EXPECT_EQ(h.storage, reid::pcl::PcdStorage::kAscii);
  EXPECT_EQ(h.data_line, 11u);
  EXPECT_EQ(text.substr(h.data_offset, 5), "1 2 3");
  EXPECT_FALSE(h.organised());
}

TEST(PcdHeader, MalformedHeadersNameTheLineAndWhatIsWrong) {
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {"garbage\n", "mem:1: unknown header keyword \"garbage\""},
      {"FIELDS x y z\nSIZE 4 4\n", "mem:2: SIZE has 2 value(s) but FIELDS names 3"},
      {"SIZE 4 4 4\n", "mem:1: SIZE before FIELDS"},
      {"FIELDS x y z\nSIZE 4 4 3\n", "mem:2: SIZE of field z must be 1, 2, 4 or 8"},
      {"FIELDS x y z\nTYPE F F Q\n", "mem:2: TYPE of field z must be I, U or F"},
      {std::string(kXyzHeader) + "WIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n",
       "mem:10: WIDTH x HEIGHT = 2 x 2 is not POINTS 3"},
      {std::string(kXyzHeader) + "WIDTH -1\n", "mem:7: WIDTH needs one integer"},
      {std::string(kXyzHeader) + "WIDTH 2\nPOINTS 2\nDATA lzf\n", "mem:9: DATA \"lzf\": expected ascii"},
      {std::string(kXyzHeader) + "WIDTH 2\nPOINTS 2\n", "mem:8: the header ends without a DATA line"},
      {std::string(kXyzHeader) + " WIDTH 2\n", "mem:7: a header line starts with white space"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1000000000\nHEIGHT 1000\nPOINTS 1000000000000\n",
       "mem:6: POINTS 1000000000000, more than the limit of 16777216 (PcdLimits::max_points)"},
      {"FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA binary\n", "floating point needs SIZE 4 or 8"},
  };
  for (const auto& c : cases) {
    std::string msg;
    try {
      (void)reid::pcl::parse_pcd_header(c.text, c.text.size(), "mem");
    } catch (const Error& e) {
      msg = e.what();
    }
    EXPECT_NE(msg.find(c.expect), std::string::npos) << "input:\n" << c.text << "\nmessage: " << msg;
  }
}

TEST(PcdHeader, BodiesTooShortForTheirHeaderAreRefusedBeforeAnythingIsAllocated) {
  const std::string bin = std::string(kXyzHeader) + "WIDTH 4\nPOINTS 4\nDATA binary\nabc";
  EXPECT_NE(error_of([&] {
              (void)reid::pcl::parse_pcd_header(bin, bin.size(), "mem");
            }).find("truncated: DATA binary of 4 points of 12 bytes needs 48 bytes, the file has 3"),
            std::string::npos);
  const std::string ascii = std::string(kXyzHeader) + "WIDTH 16000000\nPOINTS 16000000\nDATA ascii\n1 2 3\n";
  EXPECT_NE(error_of([&] {
              (void)reid::pcl::parse_pcd_header(ascii, ascii.size(), "mem");
            }).find("truncated: DATA ascii of 16000000 points"),
            std::string::npos);
  std::string packed = std::string(kXyzHeader) + "WIDTH 4\nPOINTS 4\nDATA binary_compressed\n";
  packed += std::string("\x10\x00\x00\x00\x30\x00\x00\x00", 8) + "abc";  // 16 compressed bytes claimed, 3 there
  EXPECT_NE(error_of([&] {
              (void)reid::pcl::parse_pcd_header(packed, packed.size(), "mem");
            }).find("truncated: DATA binary_compressed of 16 compressed bytes"),
            std::string::npos);
}

// ---- read_pcd and pcd_images on the real clouds -----------------------------------------------------

TEST(ReadPcd, FivePeopleIsAnOrganised640x480BinaryCompressedCloudWithColour) {
  REID_REQUIRE_DATA(five_people());
  const auto c = reid::pcl::read_pcd(five_people());
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_TRUE(c.organised());
  EXPECT_EQ(c.storage, reid::pcl::PcdStorage::kBinaryCompressed);
  ASSERT_EQ(c.points.size(), 307200u);
  ASSERT_EQ(c.colours.size(), 307200u);
  EXPECT_EQ(c.finite_points(), 239075u);  // the data's README
  float zmin = 1e9f, zmax = 0.f;
  for (const auto& p : c.points)
    if (p.allFinite()) zmin = std::min(zmin, p.z()), zmax = std::max(zmax, p.z());
  EXPECT_NEAR(zmin, 1.76f, 0.01f);
  EXPECT_NEAR(zmax, 9.76f, 0.01f);
}

TEST(ReadPcd, ColoursAndPointsEqualWhatPclsOwnTypedLoaderGives) {
  REID_REQUIRE_DATA(five_people());
  const auto c = reid::pcl::read_pcd(five_people());
  ::pcl::PointCloud<::pcl::PointXYZRGBA> ref;
  ASSERT_EQ(::pcl::io::loadPCDFile(five_people().string(), ref), 0);
  ASSERT_EQ(ref.size(), c.points.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const auto& r = ref[i];
    const bool same_xyz = (std::isnan(r.x) && std::isnan(c.points[i].x())) ||
                          (r.x == c.points[i].x() && r.y == c.points[i].y() && r.z == c.points[i].z());
    if (!same_xyz || r.r != c.colours[i][0] || r.g != c.colours[i][1] || r.b != c.colours[i][2]) ++differ;
  }
  EXPECT_EQ(differ, 0u);
}

TEST(PcdImages, FittedIntrinsicsOfFivePeopleAreTheReadmesKinectIntrinsics) {
  REID_REQUIRE_DATA(five_people());
  const auto im = reid::pcl::pcd_images(reid::pcl::read_pcd(five_people()));
  EXPECT_TRUE(im.fitted);
  EXPECT_EQ(im.fit_points, 239075u);
  EXPECT_NEAR(im.camera.fx, 525.f, 0.01f);
  EXPECT_NEAR(im.camera.fy, 525.f, 0.01f);
  EXPECT_NEAR(im.camera.cx, 319.5f, 0.01f);
  EXPECT_NEAR(im.camera.cy, 239.5f, 0.01f);
  EXPECT_LT(im.fit_rms_px, 0.01f);
  EXPECT_EQ(im.camera.width, 640);
  EXPECT_EQ(im.camera.height, 480);
}

TEST(PcdImages, DepthIsEachPointsZAndColourFollowsTheRequestedChannelOrder) {
  REID_REQUIRE_DATA(five_people());
  const auto c = reid::pcl::read_pcd(five_people());
  const auto bgr = reid::pcl::pcd_images(c);
  reid::pcl::PcdImageSetting s;
  s.colour_format = reid::PixelFormat::kRGB8;
  s.camera = bgr.camera;
  const auto rgb = reid::pcl::pcd_images(c, s);
  EXPECT_FALSE(rgb.fitted);
  ASSERT_EQ(bgr.colour.format, reid::PixelFormat::kBGR8);
  ASSERT_EQ(rgb.colour.format, reid::PixelFormat::kRGB8);
  std::size_t zero = 0;
  for (int v = 0; v < 480; v += 7) {
    for (int u = 0; u < 640; u += 5) {
      const std::size_t i = static_cast<std::size_t>(v) * 640 + static_cast<std::size_t>(u);
      const auto& p = c.points[i];
      if (p.allFinite()) {
        EXPECT_EQ(bgr.depth.at(u, v), p.z());
      } else {
        EXPECT_EQ(bgr.depth.at(u, v), 0.f);
        ++zero;
      }
      const std::uint8_t* b = reinterpret_cast<const std::uint8_t*>(bgr.colour.pixels.data()) + i * 3;
      const std::uint8_t* r = reinterpret_cast<const std::uint8_t*>(rgb.colour.pixels.data()) + i * 3;
      ASSERT_EQ(b[2], c.colours[i][0]);
      ASSERT_EQ(r[0], c.colours[i][0]);
      ASSERT_EQ(b[0], r[2]);
    }
  }
  EXPECT_GT(zero, 0u);
}

TEST(PcdImages, FivePeopleFloorPointsLieOnTheReadmesGroundPlane) {
  REID_REQUIRE_DATA(five_people());
  const auto c = reid::pcl::read_pcd(five_people());
  const Eigen::Vector4f plane(-0.0103586f, 0.997011f, 0.0765573f, -1.26614f);
  // The bottom rows of the image look at the corridor floor.
  int on = 0, finite = 0;
  for (int v = 450; v < 480; ++v)
    for (int u = 200; u < 440; ++u) {
      const auto& p = c.points[static_cast<std::size_t>(v) * 640 + static_cast<std::size_t>(u)];
      if (!p.allFinite()) continue;
      ++finite;
      if (std::fabs(plane.head<3>().dot(p) + plane[3]) < 0.05f) ++on;
    }
  ASSERT_GT(finite, 1000);
  EXPECT_GT(on, finite * 9 / 10);
}

TEST(ReadPcd, UvaAsciiCloudIsUnorganisedAndItsImagesNeedACamera) {
  REID_REQUIRE_DATA(uva() / "0000000000.pcd");
  const auto c = reid::pcl::read_pcd(uva() / "0000000000.pcd");
  EXPECT_EQ(c.storage, reid::pcl::PcdStorage::kAscii);
  EXPECT_FALSE(c.organised());
  EXPECT_EQ(c.width, 68742);
  EXPECT_EQ(c.points.size(), 68742u);
  EXPECT_TRUE(c.has_colour());
  EXPECT_NEAR(c.points[0].x(), -0.070906661f, 1e-7f);
  EXPECT_NEAR(c.points[0].z(), 2.6589999f, 1e-6f);
  EXPECT_NE(error_of([&] { (void)reid::pcl::pcd_images(c); }).find("unorganised cloud (WIDTH 68742 HEIGHT 1)"),
            std::string::npos);
}

TEST(PcdImages, UvaCloudRenderedThroughItsCameraMatchesItsDepthPng) {
  REID_REQUIRE_DATA(uva() / "0000000000.pcd");
  reid::pcl::PcdImageSetting s;
  s.camera = reid::io::read_camera_xml(uva() / "0000000000_camera.xml").camera;
  const auto im = reid::pcl::pcd_images(reid::pcl::read_pcd(uva() / "0000000000.pcd"), s);
  const reid::DepthImage png = reid::opencv::read_depth_image(uva() / "0000000000_depth.png");
  ASSERT_EQ(im.depth.width, png.width);
  ASSERT_EQ(im.depth.height, png.height);
  int both = 0, close = 0;
  for (int v = 0; v < png.height; ++v)
    for (int u = 0; u < png.width; ++u) {
      const float a = im.depth.at(u, v), b = png.at(u, v);
      if (!(a > 0.f && a < 3.f) || !(b > 0.f)) continue;
      ++both;
      if (std::fabs(a - b) < 0.01f) ++close;
    }
  ASSERT_GT(both, 30000);
  EXPECT_GT(close, both * 95 / 100) << close << " of " << both;
}

// ---- read_pcd against PCL's writer ------------------------------------------------------------------

TEST(ReadPcd, ReadsWhatPclWritesInAsciiBinaryAndBinaryCompressedForXyzXyzrgbXyzrgba) {
  const fs::path d = scratch("roundtrip");
  ::pcl::PointCloud<::pcl::PointXYZRGBA> rgba(4, 3);
  for (std::size_t i = 0; i < rgba.size(); ++i) {
    auto& p = rgba[i];
    p.x = 0.25f * static_cast<float>(i);
    p.y = -0.5f + 0.125f * static_cast<float>(i);
    p.z = 1.f + 0.0625f * static_cast<float>(i);
    p.r = static_cast<std::uint8_t>(10 * i);
    p.g = static_cast<std::uint8_t>(200 - 7 * i);
    p.b = static_cast<std::uint8_t>(3 + i);
    p.a = 255;
  }
  rgba[5].x = rgba[5].y = rgba[5].z = std::numeric_limits<float>::quiet_NaN();
  ::pcl::PointCloud<::pcl::PointXYZRGB> rgb(4, 3);
  ::pcl::PointCloud<::pcl::PointXYZ> xyz(4, 3);
  for (std::size_t i = 0; i < rgba.size(); ++i) {
    rgb[i].x = xyz[i].x = rgba[i].x;
    rgb[i].y = xyz[i].y = rgba[i].y;
    rgb[i].z = xyz[i].z = rgba[i].z;
    rgb[i].r = rgba[i].r, rgb[i].g = rgba[i].g, rgb[i].b = rgba[i].b;
  }
  ::pcl::PCDWriter w;
  for (int mode = 0; mode < 3; ++mode) {
    const std::string tag = mode == 0 ? "ascii" : mode == 1 ? "binary" : "compressed";
    const auto save = [&](const std::string& type, const auto& cloud) {
      const std::string f = (d / (type + "_" + tag + ".pcd")).string();
      if (mode == 0) w.writeASCII(f, cloud);
      if (mode == 1) w.writeBinary(f, cloud);
      if (mode == 2) w.writeBinaryCompressed(f, cloud);
      return f;
    };
    for (const std::string& type : {std::string("xyz"), std::string("xyzrgb"), std::string("xyzrgba")}) {
      const std::string f = type == "xyz" ? save(type, xyz) : type == "xyzrgb" ? save(type, rgb) : save(type, rgba);
      SCOPED_TRACE(f);
      const auto c = reid::pcl::read_pcd(f);
      ASSERT_EQ(c.width, 4);
      ASSERT_EQ(c.height, 3);
      ASSERT_EQ(c.points.size(), 12u);
      EXPECT_EQ(c.has_colour(), type != "xyz");
      for (std::size_t i = 0; i < 12; ++i) {
        if (i == 5) {
          EXPECT_FALSE(c.points[i].allFinite());
          continue;
        }
        EXPECT_EQ(c.points[i], Eigen::Vector3f(rgba[i].x, rgba[i].y, rgba[i].z));
        if (c.has_colour()) {
          EXPECT_EQ(c.colours[i], reid::pcl::Rgb8(rgba[i].r, rgba[i].g, rgba[i].b));
        }
      }
    }
  }
}

// ---- malformed files: a reid::Error naming the file, nothing printed, PCL's verbosity restored --------

TEST(ReadPcd, MalformedFilesGiveAClearErrorAndPclPrintsNothing) {
  const fs::path d = scratch("malformed");
  struct Case {
    std::string name, bytes, expect;
  };
  std::vector<Case> cases = {
      {"garbage.pcd", "garbage\n", "garbage.pcd:1: unknown header keyword"},
      {"empty.pcd", "", "empty file (0 bytes)"},
      {"no_fields.pcd", "VERSION 0.7\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n", "no FIELDS line"},
      {"bomb.pcd", std::string(kXyzHeader) + "WIDTH 16000000\nHEIGHT 1\nPOINTS 16000000\nDATA ascii\n1 2 3\n",
       "truncated: DATA ascii of 16000000 points"},
      {"truncated_binary.pcd", std::string(kXyzHeader) + "WIDTH 4\nPOINTS 4\nDATA binary\nabcdefgh",
       "truncated: DATA binary"},
      // Long enough for its header, but the rows are short or not numbers: PCL would read zeros.
      {"short_rows.pcd", std::string(kXyzHeader) + "WIDTH 4\nPOINTS 4\nDATA ascii\n1 2\n3 4\n5 6\n7 8\n9 1\n2 3\n",
       "short_rows.pcd:10: row 1 of DATA ascii: 2 values, but FIELDS and COUNT make 3 per point"},
      {"word.pcd", std::string(kXyzHeader) + "WIDTH 2\nPOINTS 2\nDATA ascii\n1 2 3\n\n4 five 6\n",
       "word.pcd:12: row 2 of DATA ascii: \"five\" is not a number"},
      {"few_rows.pcd", std::string(kXyzHeader) + "WIDTH 3\nPOINTS 3\nDATA ascii\n1 2 3 4 5 6 7 8 9 1 2 3 4 5 6 7\n",
       "few_rows.pcd:10: row 1 of DATA ascii: 16 values"},
      {"missing_rows.pcd", std::string(kXyzHeader) + "WIDTH 3\nPOINTS 3\nDATA ascii\n1 2 3\n4 5 6\n          \n",
       "DATA ascii holds 2 rows but POINTS is 3"},
      {"no_xyz.pcd", "FIELDS a b\nSIZE 4 4\nTYPE F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2\n", "no field \"x\""},
      {"int_xyz.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE I I I\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
       "field \"x\" must be TYPE F"},
  };
  if (fs::exists(five_people())) {  // the real cloud cut at 1 MB
    std::ifstream in(five_people(), std::ios::binary);
    std::string bytes(1000000, '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    cases.push_back({"five_people_cut.pcd", bytes, "truncated: DATA binary_compressed of 2003521 compressed bytes"});
  }
  const auto level = ::pcl::console::getVerbosityLevel();
  for (const auto& c : cases) {
    const fs::path f = d / c.name;
    write_file(f, c.bytes);
    std::string printed;
    const std::string msg = error_of([&] { (void)reid::pcl::read_pcd(f); }, &printed);
    EXPECT_NE(msg.find(f.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.name << ": " << msg;
    EXPECT_EQ(printed, "") << c.name;
  }
  EXPECT_EQ(::pcl::console::getVerbosityLevel(), level);
}

TEST(ReadPcd, MissingFilesAndFoldersAreNamed) {
  const fs::path d = scratch("missing");
  EXPECT_NE(error_of([&] { (void)reid::pcl::read_pcd(d / "nope.pcd"); }).find("nope.pcd: cannot open: no such file"),
            std::string::npos);
  EXPECT_NE(error_of([&] { (void)reid::pcl::read_pcd(d); }).find("it is a directory"), std::string::npos);
}

TEST(ReadPcd, FilesBeyondTheLimitsAreRefused) {
  const fs::path d = scratch("limits");
  const std::string body = std::string(kXyzHeader) + "WIDTH 3\nPOINTS 3\nDATA ascii\n1 2 3\n4 5 6\n7 8 9\n";
  write_file(d / "three.pcd", body);
  reid::pcl::PcdLimits l;
  l.max_points = 2;
  EXPECT_NE(error_of([&] { (void)reid::pcl::read_pcd(d / "three.pcd", l); }).find("PcdLimits::max_points"),
            std::string::npos);
  l = {};
  l.max_file_bytes = 16;
  EXPECT_NE(error_of([&] { (void)reid::pcl::read_pcd(d / "three.pcd", l); }).find("PcdLimits::max_file_bytes"),
            std::string::npos);
  EXPECT_EQ(reid::pcl::read_pcd(d / "three.pcd").points.size(), 3u);
}

TEST(PcdImages, DegenerateOrTooSmallCloudsCannotBeFittedAndSaySo) {
  reid::pcl::PcdCloud c;
  c.width = 2;
  c.height = 2;
  c.source = "tiny";
  c.points.assign(4, Eigen::Vector3f(0.1f, 0.2f, 1.f));
  EXPECT_NE(error_of([&] { (void)reid::pcl::pcd_images(c); }).find("fewer than 100"), std::string::npos);
  reid::pcl::PcdImageSetting s;
  s.min_fit_points = 2;
  EXPECT_NE(error_of([&] { (void)reid::pcl::pcd_images(c, s); }).find("one column or one row"), std::string::npos);
  c.points.resize(3);
  EXPECT_NE(error_of([&] { (void)reid::pcl::pcd_images(c, s); }).find("not WIDTH x HEIGHT = 4"), std::string::npos);
}

// ---- the frames kind --------------------------------------------------------------------------------

namespace {
/// Links frame `n` of uva (all its parts) into `dir` under the number `as`.
void link_uva_frame(const fs::path& dir, int n, const std::string& as, bool depth = true, bool mask = true) {
  fs::create_directories(dir);
  char num[16];
  std::snprintf(num, sizeof num, "%010d", n);
  const std::string s = num;
  fs::create_symlink(uva() / (s + ".jpg"), dir / (as + ".jpg"));
  if (depth) fs::create_symlink(uva() / (s + "_depth.png"), dir / (as + "_depth.png"));
  if (mask) fs::create_symlink(uva() / (s + "_mask.jpg"), dir / (as + "_mask.jpg"));
  fs::create_symlink(uva() / (s + "_camera.xml"), dir / (as + "_camera.xml"));
}
}  // namespace

TEST(FramesDataset, UvaFolderIsOnePersonWhoseFramesSplitIntoGalleryAndProbeHalves) {
  REID_REQUIRE_DATA(uva());
  const reid::datasets::FramesDataset ds(uva());
  EXPECT_EQ(ds.kind(), "frames");
  const auto& seqs = ds.sequences();
  ASSERT_EQ(seqs.size(), 2u);
  EXPECT_EQ(seqs[0].frames, 50u);
  EXPECT_EQ(seqs[1].frames, 50u);
  EXPECT_EQ(seqs[0].view, 0);
  EXPECT_EQ(seqs[1].view, 1);
  EXPECT_EQ(seqs[0].identity, seqs[1].identity);
  const auto c = ds.contents();
  EXPECT_TRUE(c.colour && c.depth && c.mask);
  EXPECT_FALSE(c.skeleton);
  const auto p = ds.protocol();
  EXPECT_NE(p.description.find("first half"), std::string::npos);
  const auto trials = reid::datasets::draw_trials(seqs, p, 1);
  ASSERT_EQ(trials.size(), 1u);
  EXPECT_EQ(trials[0].probes.size(), 1u);
  ASSERT_NE(ds.files(1, 0), nullptr);
  EXPECT_EQ(ds.files(1, 0)->number, "0000000050");
  EXPECT_NE(ds.describe().find("100 frames (colour, depth, mask)"), std::string::npos) << ds.describe();
}

TEST(FramesDataset, FrameReadsColourDepthInMetresMaskAndTheCameraFile) {
  REID_REQUIRE_DATA(uva());
  const reid::datasets::FramesDataset ds(uva());
  const auto f = ds.frame(0, 0);
  EXPECT_EQ(f.colour.width, 640);
  EXPECT_EQ(f.colour.height, 480);
  EXPECT_EQ(f.colour.format, reid::PixelFormat::kBGR8);
  ASSERT_EQ(f.depth.width, 640);
  const float dmax = *std::max_element(f.depth.metres.begin(), f.depth.metres.end());
  EXPECT_NEAR(dmax, 2.743f, 0.001f);  // README: max ~2743 mm in frame 0
  EXPECT_EQ(f.mask.format, reid::PixelFormat::kGray8);
  EXPECT_GT(std::count(f.mask.pixels.begin(), f.mask.pixels.end(), 255), 10000);
  EXPECT_EQ(f.camera.fx, 525.f);
  EXPECT_EQ(f.camera.cx, 320.f);
  EXPECT_EQ(f.camera.cy, 240.f);
  EXPECT_FALSE(f.skeleton.has_value());
  EXPECT_TRUE(f.view().has_depth());
  EXPECT_NE(f.source.find("0000000000"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)ds.frame(1, 50); }).find("frame 50 of sequence 1 does not exist"), std::string::npos);
}

TEST(FramesDataset, PersonAndSequenceFoldersGiveIdentitiesAndViews) {
  REID_REQUIRE_DATA(uva());
  const fs::path d = scratch("frames_layout");
  link_uva_frame(d / "7" / "a", 0, "0");
  link_uva_frame(d / "7" / "a", 1, "1");
  link_uva_frame(d / "7" / "b", 50, "0");
  link_uva_frame(d / "12" / "x", 25, "0");
  link_uva_frame(d / "12" / "y", 75, "10", false, false);  // depth and mask are optional per frame
  link_uva_frame(d / "12" / "y", 76, "9", false, false);
  fs::create_directories(d / "12" / "empty");
  fs::create_directories(d / ".hidden" / "s");
  const reid::datasets::FramesDataset ds(d);
  const auto& s = ds.sequences();
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0].name, "12/x");
  EXPECT_EQ(s[0].identity, 12);
  EXPECT_EQ(s[0].view, 0);
  EXPECT_EQ(s[1].name, "12/y");
  EXPECT_EQ(s[1].view, 1);
  EXPECT_EQ(s[1].frames, 2u);
  EXPECT_EQ(s[2].name, "7/a");
  EXPECT_EQ(s[2].identity, 7);
  EXPECT_EQ(s[2].frames, 2u);
  EXPECT_EQ(s[3].view, 1);
  EXPECT_EQ(ds.files(1, 0)->number, "9");  // numeric order: 9 before 10
  EXPECT_FALSE(ds.contents().depth);
  const auto f = ds.frame(1, 0);
  EXPECT_TRUE(f.depth.metres.empty());
  EXPECT_TRUE(f.mask.empty());
  EXPECT_FALSE(f.colour.empty());
  const auto p = ds.protocol();
  EXPECT_EQ(p.gallery_views, std::vector<int>{0});
  EXPECT_EQ(p.probe_views, std::vector<int>{1});
  EXPECT_EQ(reid::datasets::draw_trials(s, p, 1)[0].probes.size(), 2u);
}

TEST(FramesDataset, AFrameWithoutItsColourImageIsNamedWhenOpening) {
  REID_REQUIRE_DATA(uva());
  const fs::path d = scratch("frames_no_colour");
  link_uva_frame(d, 0, "0");
  fs::create_symlink(uva() / "0000000001_depth.png", d / "1_depth.png");
  const std::string msg = error_of([&] { reid::datasets::FramesDataset ds(d); });
  EXPECT_NE(msg.find((d / "1.jpg").string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("no colour image"), std::string::npos) << msg;
}

TEST(FramesDataset, MissingFolderAndFolderWithoutFramesAreErrors) {
  const fs::path d = scratch("frames_empty");
  EXPECT_NE(error_of([&] { reid::datasets::FramesDataset ds(d / "nope"); }).find("no such folder"), std::string::npos);
  write_file(d / "README.txt", "not a frame");
  EXPECT_NE(error_of([&] { reid::datasets::FramesDataset ds(d); }).find("no frames (NNNN.jpg"), std::string::npos);
}

TEST(FramesDataset, DepthOfTheWrongSizeOrOf8BitsIsAClearErrorNamingTheFile) {
  REID_REQUIRE_DATA(uva());
  const fs::path d = scratch("frames_bad_depth");
  fs::create_directories(d);
  fs::create_symlink(uva() / "0000000000.jpg", d / "0.jpg");
  fs::create_symlink(uva() / "0000000000.jpg", d / "1.jpg");
  fs::create_symlink(uva() / "0000000000.jpg", d / "2.jpg");
  cv::imwrite((d / "0_depth.png").string(), cv::Mat(240, 320, CV_16UC1, cv::Scalar(1000)));
  cv::imwrite((d / "1_depth.png").string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(100)));
  cv::imwrite((d / "2_mask.png").string(), cv::Mat(480, 320, CV_8UC1, cv::Scalar(255)));
  const reid::datasets::FramesDataset ds(d);
  std::string msg = error_of([&] { (void)ds.frame(0, 0); });
  EXPECT_NE(msg.find("0_depth.png: the depth image is 320x240 but the colour image 0.jpg is 640x480"),
            std::string::npos)
      << msg;
  msg = error_of([&] { (void)ds.frame(0, 1); });
  EXPECT_NE(msg.find("1_depth.png: not a 16-bit single-channel depth image"), std::string::npos) << msg;
  msg = error_of([&] { (void)ds.frame(1, 0); });
  EXPECT_NE(msg.find("2_mask.png: the mask is 320x480"), std::string::npos) << msg;
}

// ---- the pcd kind -----------------------------------------------------------------------------------

TEST(PcdDataset, OneOrganisedFileIsOneFrameWithColourDepthAndAFittedCamera) {
  REID_REQUIRE_DATA(five_people());
  const reid::datasets::PcdDataset ds(five_people());
  EXPECT_EQ(ds.kind(), "pcd");
  ASSERT_EQ(ds.sequences().size(), 2u);  // halves of one frame: the gallery has it, the probe none
  EXPECT_EQ(ds.sequences()[0].frames, 1u);
  EXPECT_EQ(ds.sequences()[1].frames, 0u);
  EXPECT_TRUE(ds.contents().colour);
  const auto f = ds.frame(0, 0);
  EXPECT_EQ(f.colour.width, 640);
  EXPECT_EQ(f.depth.height, 480);
  EXPECT_NEAR(f.camera.fx, 525.f, 0.01f);
  EXPECT_TRUE(f.mask.empty());
  EXPECT_FALSE(f.skeleton.has_value());
}

TEST(PcdDataset, UnorganisedCloudsNeedTheCameraAndRenderThroughIt) {
  REID_REQUIRE_DATA(uva() / "0000000000.pcd");
  const reid::datasets::PcdDataset plain(uva());
  ASSERT_EQ(plain.sequences().size(), 2u);
  EXPECT_EQ(plain.sequences()[0].frames + plain.sequences()[1].frames, 5u);
  EXPECT_NE(error_of([&] { (void)plain.frame(0, 0); }).find("give PcdImageSetting::camera"), std::string::npos);
  reid::datasets::PcdDataset::Setting s;
  s.images.camera = reid::io::read_camera_xml(uva() / "0000000000_camera.xml").camera;
  const reid::datasets::PcdDataset ds(uva(), s);
  const auto f = ds.frame(0, 0);
  EXPECT_EQ(f.depth.width, 640);
  EXPECT_GT(std::count_if(f.depth.metres.begin(), f.depth.metres.end(), [](float z) { return z > 0.f; }), 30000);
}

TEST(PcdDataset, PersonFoldersOfPcdFilesGiveIdentitiesByPosition) {
  REID_REQUIRE_DATA(uva() / "0000000000.pcd");
  const fs::path d = scratch("pcd_layout");
  fs::create_directories(d / "bob" / "s1");
  fs::create_directories(d / "bob" / "s2");
  fs::create_directories(d / "alice");
  fs::create_symlink(uva() / "0000000000.pcd", d / "bob" / "s1" / "a.pcd");
  fs::create_symlink(uva() / "0000000025.pcd", d / "bob" / "s2" / "a.pcd");
  fs::create_symlink(uva() / "0000000050.pcd", d / "alice" / "f.pcd");
  const reid::datasets::PcdDataset ds(d);
  const auto& s = ds.sequences();
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].name, "alice");
  EXPECT_EQ(s[0].identity, 0);
  EXPECT_EQ(s[1].name, "bob/s1");
  EXPECT_EQ(s[1].identity, 1);
  EXPECT_EQ(s[2].view, 1);
  EXPECT_NE(ds.protocol().description.find("first sequence"), std::string::npos);
}

TEST(PcdDataset, AMalformedFirstHeaderFailsWhenOpening) {
  const fs::path d = scratch("pcd_bad");
  write_file(d / "a.pcd", "garbage\n");
  const std::string msg = error_of([&] { reid::datasets::PcdDataset ds(d); });
  EXPECT_NE(msg.find("a.pcd:1: unknown header keyword"), std::string::npos) << msg;
}

// ---- PCM registration against PCL, and on the real clouds ------------------------------------------
// Our voxel grid, MLS, ICP and fitness (search/, registration/, pcm/) with PCL as the oracle, on the real
// five_people.pcd; then a body model of the turning person of uva-cv2-person-turn from depth and mask
// (skeleton-free path) against the five people.

namespace {

/// The finite points of a PCD file as a reid::Cloud (positions only).
reid::Cloud finite_cloud(const reid::pcl::PcdCloud& c) {
  reid::Cloud out;
  for (const auto& p : c.points)
    if (p.allFinite()) out.points.push_back(p);
  return out;
}

::pcl::PointCloud<::pcl::PointXYZ>::Ptr to_pcl_xyz(const std::vector<Eigen::Vector3f>& pts) {
  auto out = std::make_shared<::pcl::PointCloud<::pcl::PointXYZ>>();
  for (const auto& p : pts) out->push_back(::pcl::PointXYZ(p.x(), p.y(), p.z()));
  return out;
}

/// The people of five_people.pcd (tests/support/five_people.hpp).
std::vector<reid::Cloud> five_people_segmented() { return reid::test::five_people_segmented(five_people()); }

Eigen::Vector3f centroid(const std::vector<Eigen::Vector3f>& pts) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (const auto& p : pts) s += p.cast<double>();
  return (s / static_cast<double>(pts.size())).cast<float>();
}

Eigen::Isometry3f shift(float rx, float ry, float rz, const Eigen::Vector3f& t) {
  Eigen::Isometry3f m = Eigen::Isometry3f::Identity();
  m.linear() = (Eigen::AngleAxisf(rz, Eigen::Vector3f::UnitZ()) * Eigen::AngleAxisf(ry, Eigen::Vector3f::UnitY()) *
                Eigen::AngleAxisf(rx, Eigen::Vector3f::UnitX()))
                   .toRotationMatrix();
  m.translation() = t;
  return m;
}

}  // namespace

TEST(PcmVsPcl, VoxelGridGivesPclVoxelGridsPointsOnFivePeople) {
  REID_REQUIRE_DATA(five_people());
  const reid::Cloud cloud = finite_cloud(reid::pcl::read_pcd(five_people()));
  ASSERT_EQ(cloud.size(), 239075u);  // the README's finite points
  for (const float leaf : {0.01f, 0.03f, 0.06f}) {
    reid::Cloud ours;
    ASSERT_EQ(reid::pcm::voxel_grid(cloud, leaf, ours), reid::Status::kOk);
    ::pcl::VoxelGrid<::pcl::PointXYZ> vg;
    vg.setInputCloud(to_pcl_xyz(cloud.points));
    vg.setLeafSize(leaf, leaf, leaf);
    ::pcl::PointCloud<::pcl::PointXYZ> theirs;
    vg.filter(theirs);
    ASSERT_EQ(ours.size(), theirs.size()) << leaf;
    float worst = 0.f;
    for (std::size_t i = 0; i < ours.size(); ++i)
      worst = std::max(worst, (ours.points[i] - theirs[i].getVector3fMap()).norm());
    EXPECT_LT(worst, 1e-5f) << leaf;  // same voxels, same order; float summation order only
  }
}

TEST(PcmVsPcl, MlsIsWithinAMicrometreOfPclMovingLeastSquaresOnARealPerson) {
  REID_REQUIRE_DATA(five_people());
  const auto people = five_people_segmented();
  ASSERT_FALSE(people.empty());
  reid::Cloud person;
  ASSERT_EQ(reid::pcm::voxel_grid(people[0], 0.01f, person), reid::Status::kOk);
  const float radius = 0.05f;
  reid::Cloud ours;
  ASSERT_EQ(reid::pcm::mls(person, ours, {radius, false}), reid::Status::kOk);
  ::pcl::MovingLeastSquares<::pcl::PointXYZ, ::pcl::PointXYZ> m;
  m.setInputCloud(to_pcl_xyz(person.points));
  m.setSearchRadius(radius);
  m.setPolynomialOrder(2);
  ::pcl::PointCloud<::pcl::PointXYZ> theirs;
  m.process(theirs);
  ASSERT_EQ(ours.size(), theirs.size());
  double sum = 0, moved = 0;
  float worst = 0.f;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    const float e = (ours.points[i] - theirs[i].getVector3fMap()).norm();
    worst = std::max(worst, e);
    sum += e;
    moved += (person.points[i] - theirs[i].getVector3fMap()).norm();
  }
  EXPECT_LT(worst, 1e-4f);
  EXPECT_LT(sum / static_cast<double>(ours.size()), 1e-6);
  EXPECT_GT(moved / static_cast<double>(ours.size()), 1e-4);  // MLS did move the points (not a no-op)
}

TEST(PcmVsPcl, IcpRecoversTheSameTransformAsPclAndTheSameWinnerOnFivePeople) {
  REID_REQUIRE_DATA(five_people());
  const auto people = five_people_segmented();
  ASSERT_GE(people.size(), 3u);
  std::vector<reid::Cloud> models(people.size());
  for (std::size_t i = 0; i < people.size(); ++i)
    ASSERT_EQ(reid::pcm::voxel_grid(people[i], 0.01f, models[i]), reid::Status::kOk);
  reid::registration::IcpSetting s;
  s.max_correspondence_distance = 0.1f;
  s.max_iterations = 50;
  for (std::size_t who = 0; who < people.size(); ++who) {
    // The probe: person `who`, moved by a small known motion about its own centroid, resampled.
    const Eigen::Vector3f c = centroid(models[who].points);
    const Eigen::Isometry3f motion =
        Eigen::Translation3f(c) * shift(0.03f, 0.08f, -0.02f, {0.03f, -0.02f, 0.02f}) * Eigen::Translation3f(-c);
    reid::Cloud moved_person, probe;
    for (const auto& p : people[who].points) moved_person.points.push_back(motion * p);
    ASSERT_EQ(reid::pcm::voxel_grid(moved_person, 0.02f, probe), reid::Status::kOk);
    // Every model, aligned from centroids (the skeleton-free rough alignment), by us and by PCL.
    std::size_t ours_best = 0, pcl_best = 0;
    float ours_f = 1e9f;
    double pcl_f = 1e9;
    for (std::size_t m = 0; m < models.size(); ++m) {
      const Eigen::Isometry3f init(Eigen::Translation3f(centroid(models[m].points) - centroid(probe.points)));
      const reid::registration::IcpTarget target(models[m].points);
      const auto r = reid::registration::icp(probe.points, target, init, s);
      const auto f = reid::pcm::fitness(probe.points, target.tree(), r.transform);
      ::pcl::IterativeClosestPoint<::pcl::PointXYZ, ::pcl::PointXYZ> icp;
      icp.setInputSource(to_pcl_xyz(probe.points));
      icp.setInputTarget(to_pcl_xyz(models[m].points));
      icp.setMaxCorrespondenceDistance(s.max_correspondence_distance);
      icp.setMaximumIterations(s.max_iterations);
      icp.setTransformationEpsilon(1e-8);
      ::pcl::PointCloud<::pcl::PointXYZ> aligned;
      icp.align(aligned, init.matrix());
      const double pf = icp.getFitnessScore();
      if (f.value < ours_f) {
        ours_f = f.value;
        ours_best = m;
      }
      if (pf < pcl_f) {
        pcl_f = pf;
        pcl_best = m;
      }
      if (m == who) {
        // Both find the inverse of the motion; within 1 cm and 0.02 rad of each other.
        const Eigen::Matrix4f pt = icp.getFinalTransformation();
        const Eigen::Matrix3f pr = pt.topLeftCorner<3, 3>();
        EXPECT_TRUE(r.converged);
        EXPECT_LT((r.transform.translation() - pt.topRightCorner<3, 1>()).norm(), 0.01f) << who;
        EXPECT_LT(Eigen::AngleAxisf(r.transform.linear().transpose() * pr).angle(), 0.02f) << who;
        EXPECT_LT((r.transform * motion).translation().norm(), 0.05f) << who;
      }
    }
    EXPECT_EQ(ours_best, who);
    EXPECT_EQ(pcl_best, who);
  }
}

TEST(PcmRealData, HeldOutFramesOfTheTurningPersonFitItsModelFarBetterThanTheFivePeople) {
  REID_REQUIRE_DATA(uva());
  REID_REQUIRE_DATA(five_people());
  const reid::datasets::FramesDataset ds(uva());
  // The person's cloud of frame g (0..99): masked pixels with a depth reading nearer than 2 m
  // (the README's cut), back-projected through the frame's camera; camera axes (y down).
  const auto person_cloud = [&](std::size_t g) {
    const auto f = ds.frame(g / 50, g % 50);
    reid::Cloud c;
    for (int v = 0; v < f.depth.height; ++v)
      for (int u = 0; u < f.depth.width; ++u) {
        const float z = f.depth.at(u, v);
        if (!(z > 0.f && z < 2.f) ||
            f.mask.pixels[static_cast<std::size_t>(v) * 640 + static_cast<std::size_t>(u)] == 0)
          continue;
        c.points.push_back(f.camera.back_project(static_cast<float>(u), static_cast<float>(v), z));
      }
    return c;
  };
  // Model: the even frames, skeleton-free path (whole-frame ICP from the previous frame's transform).
  reid::pcm::ModelBuilder::Setting bs;
  bs.per_part = false;
  bs.icp.max_iterations = 50;
  reid::pcm::ModelBuilder builder(bs);
  int added = 0;
  for (std::size_t g = 0; g < 100; g += 2) added += builder.add(person_cloud(g)) == reid::Status::kOk ? 1 : 0;
  EXPECT_GE(added, 40);  // measured 43 of 50: a frame whose ICP does not converge is left out, and said so
  reid::Cloud model;
  ASSERT_EQ(builder.finish(model), reid::Status::kOk);
  reid::pcm::PcmGallery::Setting gs;
  gs.probe_voxel = 0.02f;
  gs.icp.max_correspondence_distance = 0.1f;
  gs.icp.max_iterations = 50;
  reid::pcm::PcmGallery gallery(gs);
  ASSERT_EQ(gallery.enrol(1, model), reid::Status::kOk);
  // A probe's score: the rough alignment is the centroids' (no skeleton), tried at 8 turns about the
  // vertical (camera y) axis through the model's centroid; the best fitness of Eq. 1 after ICP.
  const Eigen::Vector3f mc = centroid(model.points);
  const auto score = [&](const reid::Cloud& probe) {
    const Eigen::Vector3f pc = centroid(probe.points);
    float best = std::numeric_limits<float>::infinity();
    reid::IdentityScores out;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Isometry3f init = Eigen::Translation3f(mc) *
                                     Eigen::AngleAxisf(0.785398f * static_cast<float>(k), Eigen::Vector3f::UnitY()) *
                                     Eigen::Translation3f(-pc);
      gallery.match(probe, init, out, nullptr);
      if (out.size() == 1) best = std::min(best, out.scores[0]);
    }
    return best;
  };
  std::vector<float> same, others;
  for (std::size_t g = 1; g < 100; g += 14) same.push_back(score(person_cloud(g)));  // 8 held-out frames
  for (const auto& p : five_people_segmented()) others.push_back(score(p));
  ASSERT_EQ(same.size(), 8u);
  ASSERT_GE(others.size(), 4u);
  const float worst_same = *std::max_element(same.begin(), same.end());
  const float best_other = *std::min_element(others.begin(), others.end());
  std::string figures = "held-out:";
  for (float f : same) figures += " " + std::to_string(f);
  figures += " | five people:";
  for (float f : others) figures += " " + std::to_string(f);
  RecordProperty("fitness", figures);
  std::printf("[ fitness  ] %s (metres, Eq. 1)\n", figures.c_str());
  EXPECT_LT(worst_same, 0.5f * best_other) << figures;  // far better: every held-out frame under half
}
