// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "reid/io/camera_xml.hpp"
#include "reid/io/crops.hpp"
#include "reid/io/gallery_file.hpp"
#include "reid/io/ucalgary.hpp"
#include "reid/io/utkinect.hpp"
#include "support/sanitizers.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using reid::io::detail::fnv1a64;

// ---- helpers ------------------------------------------------------------------------------------

/// Runs `f` and checks that it throws reid::Error for `file` at `line` with `what` in the message
/// (which must also name the file and, for line > 0, ":line:").
void expect_error(const std::function<void()>& f, const std::string& file, std::size_t line, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no reid::Error thrown (expected: " << what << ")";
  } catch (const reid::Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.file(), file) << msg;
    EXPECT_EQ(e.line(), line) << msg;
    EXPECT_NE(msg.find(file), std::string::npos) << msg;
    if (line > 0) {
      EXPECT_NE(msg.find(file + ":" + std::to_string(line) + ": "), std::string::npos) << msg;
    }
    EXPECT_NE(msg.find(what), std::string::npos) << "message: " << msg << "\nexpected to contain: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a reid::Error: " << e.what();
  }
}
#define EXPECT_REID_ERROR(stmt, file, line, what)          \
  do {                                                     \
    SCOPED_TRACE(#stmt);                                   \
    expect_error([&] { (void)(stmt); }, file, line, what); \
  } while (false)

/// A scratch file with `content`, removed at the end of the test.
class TempFile {
 public:
  TempFile(const std::string& name, const std::string& content)
      : path_(reid::test::tmp_dir() / (std::string("reid_test_io_") +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + name)) {
    std::ofstream(path_, std::ios::binary) << content;
  }
  ~TempFile() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  [[nodiscard]] const fs::path& path() const noexcept { return path_; }
  [[nodiscard]] std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

/// A valid UTKinect row: frame id and 60 coordinates.
std::string utk_row(int frame = 190, const std::string& value = "0.5") {
  return std::to_string(frame) + repeat("  " + value, 60) + "  \n";
}

/// A valid UCalgary line of 62 comma-separated values.
std::string ucal_row(const std::string& value = "0.25") {
  std::string s = value;
  for (int i = 1; i < 62; ++i) s += "," + value;
  return s + "\n";
}
const std::string kUcalHeader = [] {
  std::string s = "Foot Left X";
  for (int i = 1; i < 62; ++i) s += ", c" + std::to_string(i);
  return s + " \n";
}();

void expect_vec(const Eigen::Vector3f& p, float x, float y, float z) {
  EXPECT_FLOAT_EQ(p.x(), x);
  EXPECT_FLOAT_EQ(p.y(), y);
  EXPECT_FLOAT_EQ(p.z(), z);
}

// ---- UTKinect joints ----------------------------------------------------------------------------

TEST(UtkinectJoints, FirstRowOfS01E01IsTheReadmeRowWithYNegated) {
  const fs::path p = reid::test::data_dir() / "utkinect-joints" / "joints_s01_e01.txt";
  REID_REQUIRE_DATA(p);
  const auto frames = reid::io::read_utkinect_joints(p);
  ASSERT_EQ(frames.size(), 560u);
  EXPECT_EQ(frames[0].frame, 190);
  const auto& s = frames[0].skeleton;
  // README: 190  0.807139 -0.063421 1.998671  0.810986 -0.005124 1.992173  0.830225 0.286360 1.971896 ...
  expect_vec(s.position[reid::KinectV1::kHipCenter], 0.807139f, 0.063421f, 1.998671f);
  expect_vec(s.position[reid::KinectV1::kSpine], 0.810986f, 0.005124f, 1.992173f);
  expect_vec(s.position[reid::KinectV1::kShoulderCenter], 0.830225f, -0.286360f, 1.971896f);
  for (int j = 0; j < reid::KinectV1::kCount; ++j) EXPECT_TRUE(s.tracked(j)) << j;
  EXPECT_EQ(s.tracked_mask(), reid::JointMask::first(20));
}

TEST(UtkinectJoints, AllTwentyFilesGiveTheReadmeRowCountAndHeadsAboveFeet) {
  const fs::path dir = reid::test::data_dir() / "utkinect-joints";
  REID_REQUIRE_DATA(dir);
  std::size_t rows = 0, files = 0, head_above_feet = 0;
  std::set<std::pair<int, int>> seqs;
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto seq = reid::io::parse_utkinect_joints_name(e.path().filename().string());
    if (!seq) continue;
    ++files;
    seqs.insert({seq->subject, seq->session});
    const auto frames = reid::io::read_utkinect_joints(e.path());
    rows += frames.size();
    for (const auto& f : frames) {
      for (int j = 0; j < 20; ++j) ASSERT_TRUE(f.skeleton.has_position(j));
      // y down: the head has a smaller y than both feet.
      const auto& P = f.skeleton.position;
      if (P[reid::KinectV1::kHead].y() < P[reid::KinectV1::kFootLeft].y() &&
          P[reid::KinectV1::kHead].y() < P[reid::KinectV1::kFootRight].y())
        ++head_above_feet;
    }
  }
  EXPECT_EQ(files, 20u);
  EXPECT_EQ(seqs.size(), 20u);
  EXPECT_EQ(rows, 15860u);  // README: 15,860 skeleton rows in total
  EXPECT_GT(static_cast<double>(head_above_feet), 0.99 * static_cast<double>(rows));
}

// The documented convention (y negated, x kept = the SDK's depth-image mapping) mirrors the scene:
// a person facing the sensor has the left shoulder at the smaller x.
TEST(UtkinectJoints, XIsTheSdkImageAxisSoTheLeftShoulderHasTheSmallerX) {
  const fs::path p = reid::test::data_dir() / "utkinect-joints" / "joints_s01_e01.txt";
  REID_REQUIRE_DATA(p);
  const auto frames = reid::io::read_utkinect_joints(p);
  std::size_t left_smaller = 0;
  for (const auto& f : frames)
    left_smaller += f.skeleton.position[reid::KinectV1::kShoulderLeft].x() <
                    f.skeleton.position[reid::KinectV1::kShoulderRight].x();
  EXPECT_GT(static_cast<double>(left_smaller), 0.95 * static_cast<double>(frames.size()));
}

TEST(UtkinectJoints, FileNamesGiveSubjectAndSession) {
  const auto s = reid::io::parse_utkinect_joints_name("some/dir/joints_s07_e02.txt");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->subject, 7);
  EXPECT_EQ(s->session, 2);
  EXPECT_EQ(reid::io::to_string(*s), "s07_e02");
  EXPECT_FALSE(reid::io::parse_utkinect_joints_name("joints_s07_e02.csv"));
  EXPECT_FALSE(reid::io::parse_utkinect_joints_name("joints_s07.txt"));
  EXPECT_FALSE(reid::io::parse_utkinect_joints_name("joints_sxx_e02.txt"));
  EXPECT_FALSE(reid::io::parse_utkinect_joints_name("joints_.txt"));
  EXPECT_FALSE(reid::io::parse_utkinect_joints_name("actionLabel.txt"));
}

TEST(UtkinectJoints, CrlfAndBlankLinesAreAccepted) {
  const auto f = reid::io::parse_utkinect_joints("\n" + utk_row(3) + "\r\n   \n" + utk_row(4, "-1.5e-1"));
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[1].frame, 4);
  expect_vec(f[1].skeleton.position[19], -0.15f, 0.15f, -0.15f);
}

TEST(UtkinectJoints, EmptyFileIsAnErrorAtLine1) {
  EXPECT_REID_ERROR(reid::io::parse_utkinect_joints("", "j.txt"), "j.txt", 1, "empty file");
}

TEST(UtkinectJoints, OnlyBlankLinesIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_utkinect_joints("\n  \n", "j.txt"), "j.txt", 3, "no skeleton rows");
}

TEST(UtkinectJoints, WrongColumnCountNamesTheLine) {
  const std::string short_row = "191" + repeat(" 0.5", 59) + "\n";
  EXPECT_REID_ERROR(reid::io::parse_utkinect_joints(utk_row() + short_row, "j.txt"), "j.txt", 2,
                    "wrong column count: expected 61, found 60");
  EXPECT_REID_ERROR(reid::io::parse_utkinect_joints(utk_row() + utk_row() + "1" + repeat(" 1", 61) + "\n", "j.txt"),
                    "j.txt", 3, "too many columns: expected 61");
}

TEST(UtkinectJoints, TruncatedLastLineIsReportedAsTruncated) {
  const std::string row = utk_row();
  EXPECT_REID_ERROR(reid::io::parse_utkinect_joints(row + row.substr(0, 100), "j.txt"), "j.txt", 2,
                    "truncated line (file ends without a newline)");
}

TEST(UtkinectJoints, NonNumericTokenNamesLineAndColumn) {
  std::string row = utk_row();
  row.replace(row.find("0.5"), 3, "0.5x");
  EXPECT_REID_ERROR(reid::io::parse_utkinect_joints(utk_row() + row, "j.txt"), "j.txt", 2,
                    "column 2: not a number: '0.5x'");
}

TEST(UtkinectJoints, NanAndInfCoordinatesAreRefused) {
  EXPECT_REID_ERROR(reid::io::parse_utkinect_joints(utk_row(1, "nan"), "j.txt"), "j.txt", 1,
                    "column 2: non-finite value 'nan'");
  EXPECT_REID_ERROR(reid::io::parse_utkinect_joints(utk_row(1, "-inf"), "j.txt"), "j.txt", 1,
                    "non-finite value '-inf'");
  EXPECT_REID_ERROR(reid::io::parse_utkinect_joints(utk_row(1, "1e39"), "j.txt"), "j.txt", 1,
                    "value out of float range");
}

TEST(UtkinectJoints, FrameIdMustBeANonNegativeInteger) {
  EXPECT_REID_ERROR(reid::io::parse_utkinect_joints(utk_row(-3), "j.txt"), "j.txt", 1,
                    "column 1: expected an integer in [0, 2147483647], found '-3'");
  std::string row = utk_row(12);
  row.replace(0, 2, "12.5");
  EXPECT_REID_ERROR(reid::io::parse_utkinect_joints(row, "j.txt"), "j.txt", 1, "found '12.5'");
}

TEST(UtkinectJoints, OverlongLineIsRefusedWithoutReadingItAll) {
  const std::string huge(reid::io::kMaxLineLength + 10, '1');
  EXPECT_REID_ERROR(reid::io::parse_utkinect_joints(utk_row() + huge, "j.txt"), "j.txt", 2,
                    "line longer than 65536 bytes");
}

TEST(UtkinectJoints, MissingFileCannotBeOpened) {
  const fs::path p = reid::test::tmp_dir() / "reid_no_such_joints.txt";
  EXPECT_REID_ERROR(reid::io::read_utkinect_joints(p), p.string(), 0, "cannot open: no such file");
  EXPECT_REID_ERROR(reid::io::read_utkinect_joints(reid::test::tmp_dir()), reid::test::tmp_dir().string(), 0,
                    "cannot open: is a directory");
}

TEST(UtkinectJoints, ErrorsFromAFileNameThePath) {
  TempFile f("bad_joints.txt", utk_row() + "x\n");
  EXPECT_REID_ERROR(reid::io::read_utkinect_joints(f.path()), f.str(), 2, "wrong column count");
}

// ---- UTKinect labels ----------------------------------------------------------------------------

TEST(UtkinectLabels, RealLabelsHaveTwentyBlocksOfTenActionsAndOneNan) {
  const fs::path p = reid::test::data_dir() / "utkinect-joints" / "actionLabel.txt";
  REID_REQUIRE_DATA(p);
  const auto labels = reid::io::read_utkinect_labels(p);
  ASSERT_EQ(labels.size(), 20u);
  for (const auto& b : labels) EXPECT_EQ(b.actions.size(), 10u) << reid::io::to_string(b.sequence);
  EXPECT_EQ(reid::io::to_string(labels[0].sequence), "s01_e01");
  EXPECT_EQ(labels[0].actions[0].name, "walk");
  EXPECT_EQ(labels[0].actions[0].start, 252);
  EXPECT_EQ(labels[0].actions[0].end, 390);
  EXPECT_EQ(labels[0].actions[1].name, "sitDown");
  EXPECT_EQ(labels[0].actions[1].start, 572);
  const auto& last = labels.back();
  EXPECT_EQ(reid::io::to_string(last.sequence), "s10_e02");
  EXPECT_EQ(last.actions[4].name, "carry");
  EXPECT_FALSE(last.actions[4].start);
  EXPECT_FALSE(last.actions[4].end);
  int nans = 0;
  for (const auto& b : labels)
    for (const auto& a : b.actions) nans += !a.start;
  EXPECT_EQ(nans, 1);
}

TEST(UtkinectLabels, ModifiedFileDiffersWhereTheAuthorsFixedIt) {
  const fs::path p = reid::test::data_dir() / "utkinect-joints" / "actionLabel_modified.txt";
  REID_REQUIRE_DATA(p);
  const auto labels = reid::io::read_utkinect_labels(p);
  ASSERT_EQ(labels.size(), 20u);
  EXPECT_EQ(reid::io::to_string(labels[1].sequence), "s01_e02");
  EXPECT_EQ(labels[1].actions[0].end, 270);  // 192 in actionLabel.txt
}

TEST(UtkinectLabels, EmptyFileIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_utkinect_labels("", "l.txt"), "l.txt", 1, "empty file");
}

TEST(UtkinectLabels, ActionBeforeAnyBlockIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_utkinect_labels("walk: 1 2\n", "l.txt"), "l.txt", 1,
                    "action line before the first sXX_eYY block");
}

TEST(UtkinectLabels, MalformedBlockNameIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_utkinect_labels("s01_e01\nwalk: 1 2\ns01e02\n", "l.txt"), "l.txt", 3,
                    "expected a block name sXX_eYY");
}

TEST(UtkinectLabels, WrongFrameCountIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_utkinect_labels("s01_e01\nwalk: 1\n", "l.txt"), "l.txt", 2,
                    "action line needs 2 frame ids");
  EXPECT_REID_ERROR(reid::io::parse_utkinect_labels("s01_e01\nwalk: 1 2 3\n", "l.txt"), "l.txt", 2, "found 3 or more");
}

TEST(UtkinectLabels, NonIntegerFrameIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_utkinect_labels("s01_e01\nwalk: 1 2.5\n", "l.txt"), "l.txt", 2,
                    "column 3: expected an integer");
  EXPECT_REID_ERROR(reid::io::parse_utkinect_labels("s01_e01\nwalk: inf 2\n", "l.txt"), "l.txt", 2,
                    "column 2: expected an integer");
}

TEST(UtkinectLabels, StartAfterEndIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_utkinect_labels("s01_e01\nwalk: 9 2\n", "l.txt"), "l.txt", 2,
                    "start frame 9 after end frame 2");
}

TEST(UtkinectLabels, DuplicatedBlockIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_utkinect_labels("s01_e01\nwalk: 1 2\ns01_e01\nwalk: 1 2\n", "l.txt"), "l.txt", 3,
                    "duplicated block");
}

TEST(UtkinectLabels, BlockWithoutActionsIsAnErrorAtTheBlock) {
  EXPECT_REID_ERROR(reid::io::parse_utkinect_labels("s01_e01\ns01_e02\nwalk: 1 2\n", "l.txt"), "l.txt", 1,
                    "block s01_e01 has no action lines");
  EXPECT_REID_ERROR(reid::io::parse_utkinect_labels("s01_e01\nwalk: 1 2\ns01_e02\n\n", "l.txt"), "l.txt", 3,
                    "block s01_e02 has no action lines");
}

TEST(UtkinectLabels, BadActionNameIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_utkinect_labels("s01_e01\nwa lk: 1 2\n", "l.txt"), "l.txt", 2,
                    "has characters other than letters");
  EXPECT_REID_ERROR(reid::io::parse_utkinect_labels("s01_e01\n: 1 2\n", "l.txt"), "l.txt", 2, "without an action name");
}

TEST(UtkinectLabels, NanEitherSideGivesAnEmptyOptional) {
  const auto l = reid::io::parse_utkinect_labels("s02_e01\r\nwalk: NaN 5 \r\npush: 3 nan\r\n");
  ASSERT_EQ(l.size(), 1u);
  EXPECT_FALSE(l[0].actions[0].start);
  EXPECT_EQ(l[0].actions[0].end, 5);
  EXPECT_EQ(l[0].actions[1].start, 3);
  EXPECT_FALSE(l[0].actions[1].end);
}

// ---- UCalgary -----------------------------------------------------------------------------------

TEST(UCalgary, FirstRowOfSub1Run1IsTheReadmeRowWithYNegated) {
  const fs::path p =
      reid::test::data_dir() / "ucalgary-gait-kinect2/sub1/Run1/subject1_Seq_1_Gen_F_GeometricPositions_N.csv";
  REID_REQUIRE_DATA(p);
  const auto frames = reid::io::read_ucalgary_positions(p);
  ASSERT_EQ(frames.size(), 120u);
  const auto& s = frames[0].skeleton;
  // README:
  // -0.216318,-0.19586,4.27166,-0.220506,-0.120775,4.36565,-0.212122,0.253807,4.36874,-0.209935,0.641429,4.45113
  expect_vec(s.position[reid::UCalgary18::kFootLeft], -0.216318f, 0.19586f, 4.27166f);
  expect_vec(s.position[reid::UCalgary18::kAnkleLeft], -0.220506f, 0.120775f, 4.36565f);
  expect_vec(s.position[reid::UCalgary18::kKneeLeft], -0.212122f, -0.253807f, 4.36874f);
  expect_vec(s.position[reid::UCalgary18::kHipLeft], -0.209935f, -0.641429f, 4.45113f);
  const std::array<float, 8> extras = {0.322256f, 0.447509f, 0.45044f,  0.146292f,
                                       0.362058f, 0.353063f, 0.322254f, 0.146087f};
  for (std::size_t i = 0; i < 8; ++i)
    EXPECT_FLOAT_EQ(frames[0].extras[i], extras[i]) << reid::io::kUCalgaryExtraNames[i];
  EXPECT_EQ(s.tracked_mask(), reid::JointMask::first(18));
  EXPECT_LT(s.position[reid::UCalgary18::kHead].y(), s.position[reid::UCalgary18::kFootLeft].y());
}

TEST(UCalgary, Every172NonEmptyRunHas120FramesAndTheEmptyOneIsAClearError) {
  const fs::path dir = reid::test::data_dir() / "ucalgary-gait-kinect2";
  REID_REQUIRE_DATA(dir);
  std::size_t runs = 0, frames = 0, empty = 0;
  std::set<int> subjects;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find("_GeometricPositions_") == std::string::npos) continue;
    const auto r = reid::io::parse_ucalgary_name(name);
    subjects.insert(r.subject);
    if (fs::file_size(e.path()) == 0) {
      ++empty;
      EXPECT_REID_ERROR(reid::io::read_ucalgary_positions(e.path()), e.path().string(), 1, "empty file");
      continue;
    }
    const auto f = reid::io::read_ucalgary_positions(e.path());
    EXPECT_EQ(f.size(), 120u) << name;
    ++runs;
    frames += f.size();
  }
  EXPECT_EQ(runs, 172u);
  EXPECT_EQ(frames, 20640u);
  EXPECT_EQ(empty, 1u);
  EXPECT_EQ(subjects.size(), 28u);
}

TEST(UCalgary, KnownEmptyFileSub21Run4GivesEmptyFileError) {
  const fs::path p =
      reid::test::data_dir() / "ucalgary-gait-kinect2/sub21/Run4/subject21_Seq_4_Gen_M_GeometricPositions_AR.csv";
  REID_REQUIRE_DATA(p);
  EXPECT_REID_ERROR(reid::io::read_ucalgary_positions(p), p.string(), 1, "empty file");
}

TEST(UCalgary, XIsTheSdkImageAxisSoTheLeftShoulderHasTheSmallerX) {
  const fs::path p =
      reid::test::data_dir() / "ucalgary-gait-kinect2/sub1/Run1/subject1_Seq_1_Gen_F_GeometricPositions_N.csv";
  REID_REQUIRE_DATA(p);
  const auto frames = reid::io::read_ucalgary_positions(p);
  std::size_t left_smaller = 0;
  for (const auto& f : frames)
    left_smaller += f.skeleton.position[reid::UCalgary18::kShoulderLeft].x() <
                    f.skeleton.position[reid::UCalgary18::kShoulderRight].x();
  EXPECT_EQ(left_smaller, frames.size());  // walking towards the sensor, facing it throughout
}

TEST(UCalgary, FileNamesGiveSubjectRunGenderAndCondition) {
  const auto r = reid::io::parse_ucalgary_name("sub21/Run4/subject21_Seq_4_Gen_M_GeometricPositions_AR.csv");
  EXPECT_EQ(r.subject, 21);
  EXPECT_EQ(r.run, 4);
  EXPECT_EQ(r.gender, reid::io::Gender::kMale);
  EXPECT_EQ(r.condition, reid::io::UCalgaryCondition::kAbnormalRight);
  const auto f = reid::io::parse_ucalgary_name("subject1_Seq_7_Gen_F_GeometricPositions_OA.csv");
  EXPECT_EQ(f.gender, reid::io::Gender::kFemale);
  EXPECT_EQ(f.condition, reid::io::UCalgaryCondition::kExperimental);
  EXPECT_EQ(reid::io::parse_ucalgary_name("subject3_Seq_5_Gen_F_GeometricPositions_AL.csv").condition,
            reid::io::UCalgaryCondition::kAbnormalLeft);
  EXPECT_EQ(reid::io::parse_ucalgary_name("subject3_Seq_1_Gen_F_GeometricPositions_N.csv").condition,
            reid::io::UCalgaryCondition::kNormal);
  for (const char* bad :
       {"subject1_Seq_1_Gen_F_Height_N.csv", "subject1_Seq_1_Gen_X_GeometricPositions_N.csv",
        "subject_Seq_1_Gen_F_GeometricPositions_N.csv", "subject1_Seq_1_Gen_F_GeometricPositions_AB.csv",
        "subject1_Seq_1_Gen_F_GeometricPositions_N.csv.bak", "subject1234567_Seq_1_Gen_F_GeometricPositions_N.csv", ""})
    EXPECT_FALSE(reid::io::try_parse_ucalgary_name(bad)) << bad;
  EXPECT_REID_ERROR(reid::io::parse_ucalgary_name("notes.txt"), "notes.txt", 0,
                    "not a UCalgary GeometricPositions file name");
}

TEST(UCalgary, HeaderOnlyIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_ucalgary_positions(kUcalHeader, "g.csv"), "g.csv", 2,
                    "no frame rows after the header");
}

TEST(UCalgary, MissingHeaderIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_ucalgary_positions(ucal_row() + ucal_row(), "g.csv"), "g.csv", 1,
                    "the header line is missing");
}

TEST(UCalgary, HeaderWithOtherColumnCountIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_ucalgary_positions("a,b,c\n" + ucal_row(), "g.csv"), "g.csv", 1,
                    "wrong column count: expected 62, found 3 (header");
}

TEST(UCalgary, WrongColumnCountNamesTheLine) {
  EXPECT_REID_ERROR(reid::io::parse_ucalgary_positions(kUcalHeader + ucal_row() + "1,2\n", "g.csv"), "g.csv", 3,
                    "wrong column count: expected 62, found 2");
  EXPECT_REID_ERROR(reid::io::parse_ucalgary_positions(kUcalHeader + "1," + ucal_row(), "g.csv"), "g.csv", 2,
                    "too many columns");
}

TEST(UCalgary, TruncatedLastLineIsReportedAsTruncated) {
  const std::string row = ucal_row();
  EXPECT_REID_ERROR(reid::io::parse_ucalgary_positions(kUcalHeader + row + row.substr(0, 40), "g.csv"), "g.csv", 3,
                    "truncated line");
}

TEST(UCalgary, EmptyFieldNamesTheColumn) {
  std::string row = ucal_row();
  row.replace(0, 4, "");
  EXPECT_REID_ERROR(reid::io::parse_ucalgary_positions(kUcalHeader + row, "g.csv"), "g.csv", 2,
                    "column 1: empty field");
}

TEST(UCalgary, NonNumericAndNonFiniteFieldsAreRefused) {
  std::string row = ucal_row();
  row.replace(5, 4, "abc");
  EXPECT_REID_ERROR(reid::io::parse_ucalgary_positions(kUcalHeader + row, "g.csv"), "g.csv", 2,
                    "column 2: not a number: 'abc'");
  EXPECT_REID_ERROR(reid::io::parse_ucalgary_positions(kUcalHeader + ucal_row("NaN"), "g.csv"), "g.csv", 2,
                    "column 1: non-finite value 'NaN'");
  std::string extra = ucal_row();
  extra.replace(extra.rfind("0.25"), 4, "inf");
  EXPECT_REID_ERROR(reid::io::parse_ucalgary_positions(kUcalHeader + extra, "g.csv"), "g.csv", 2,
                    "column 62: non-finite value 'inf'");
}

TEST(UCalgary, OverlongLineIsRefused) {
  EXPECT_REID_ERROR(reid::io::parse_ucalgary_positions(std::string(reid::io::kMaxLineLength + 1, ','), "g.csv"),
                    "g.csv", 1, "line longer than");
}

TEST(UCalgary, EmptyFileFromAPathNamesThePathAndLine1) {
  TempFile f("subject21_Seq_4_Gen_M_GeometricPositions_AR.csv", "");
  EXPECT_REID_ERROR(reid::io::read_ucalgary_positions(f.path()), f.str(), 1, "empty file");
}

// ---- crops --------------------------------------------------------------------------------------

TEST(Crops, CaviarNamesGivePersonIndexAndView) {
  const auto c = reid::io::parse_caviar_name("images/0072_011.jpg");
  EXPECT_EQ(c.person, 72);
  EXPECT_EQ(c.index, 11);
  EXPECT_EQ(c.view, 2);
  EXPECT_EQ(reid::io::parse_caviar_name("0001_010.JPG").view, 1);
  for (const char* bad : {"0001_000.jpg", "0001_021.jpg", "001_001.jpg", "0001-001.jpg", "0001_001.png", "0001_0a1.jpg",
                          "00001_001.jpg", "0001_001.jpgx", ""})
    EXPECT_FALSE(reid::io::try_parse_caviar_name(bad)) << bad;
  EXPECT_REID_ERROR(reid::io::parse_caviar_name("0001_021.jpg"), "0001_021.jpg", 0, "not a CAVIAR4REID crop name");
}

TEST(Crops, ViperNamesGivePersonAngleAndCamera) {
  const auto v = reid::io::parse_viper_name("images/873_180_2.bmp");
  EXPECT_EQ(v.person, 873);
  EXPECT_EQ(v.angle_deg, 180);
  EXPECT_EQ(v.camera, 2);
  EXPECT_EQ(reid::io::parse_viper_name("000_0_1.bmp").angle_deg, 0);
  for (const char* bad : {"000_360_1.bmp", "000_45_3.bmp", "000_45_0.bmp", "00_45_1.bmp", "000__1.bmp", "000_45.bmp",
                          "000_45_1_1.bmp", "000_4500_1.bmp", "000_45_1.jpg", ".bmp", ""})
    EXPECT_FALSE(reid::io::try_parse_viper_name(bad)) << bad;
  EXPECT_REID_ERROR(reid::io::parse_viper_name("x.bmp"), "x.bmp", 0, "not a VIPeR crop name");
}

TEST(Crops, CaviarManifestAndImageListingAgree) {
  const fs::path dir = reid::test::data_dir() / "caviar4reid";
  REID_REQUIRE_DATA(dir / "manifest.csv");
  const auto m = reid::io::read_caviar_manifest(dir / "manifest.csv");
  ASSERT_EQ(m.size(), 1220u);
  EXPECT_EQ(m[0].file, "images/0001_001.jpg");
  EXPECT_EQ(m[0].crop.person, 1);
  EXPECT_EQ(m[0].crop.index, 1);
  EXPECT_EQ(m[0].crop.view, 1);
  EXPECT_EQ(m[0].views_of_person, 1);
  EXPECT_EQ(m[0].width, 31);
  EXPECT_EQ(m[0].height, 80);
  std::set<std::string> listed;
  std::map<int, int> per_person;
  for (const auto& e : fs::directory_iterator(dir / "images")) {
    const auto c = reid::io::parse_caviar_name(e.path().filename().string());
    listed.insert("images/" + e.path().filename().string());
    ++per_person[c.person];
  }
  EXPECT_EQ(listed.size(), 1220u);
  EXPECT_EQ(per_person.size(), 72u);
  int twenty = 0, ten = 0;
  for (const auto& [p, n] : per_person) (n == 20 ? twenty : ten) += (n == 20 || n == 10) ? 1 : 0;
  EXPECT_EQ(twenty, 50);  // README: 50 identities seen in both views
  EXPECT_EQ(ten, 22);
  for (const auto& e : m) {
    EXPECT_TRUE(listed.count(e.file)) << e.file;
    EXPECT_EQ(e.views_of_person, per_person[e.crop.person] == 20 ? 2 : 1) << e.file;
  }
}

TEST(Crops, ViperManifestAndImageListingAgree) {
  const fs::path dir = reid::test::data_dir() / "viper";
  REID_REQUIRE_DATA(dir / "manifest.csv");
  const auto m = reid::io::read_viper_manifest(dir / "manifest.csv");
  ASSERT_EQ(m.size(), 1264u);
  EXPECT_EQ(m[0].file, "images/000_45_1.bmp");
  EXPECT_EQ(m[0].crop.person, 0);
  EXPECT_EQ(m[0].crop.angle_deg, 45);
  EXPECT_EQ(m[0].crop.camera, 1);
  EXPECT_EQ(m[0].width, 48);
  EXPECT_EQ(m[0].height, 128);
  std::map<int, std::set<int>> cams;
  std::size_t listed = 0;
  for (const auto& e : fs::directory_iterator(dir / "images")) {
    const auto v = reid::io::parse_viper_name(e.path().filename().string());
    cams[v.person].insert(v.camera);
    ++listed;
  }
  EXPECT_EQ(listed, 1264u);
  EXPECT_EQ(cams.size(), 632u);
  for (const auto& [p, c] : cams) EXPECT_EQ(c.size(), 2u) << p;
}

const std::string kCaviarHeader = "file,person_id,image_index,view_assumed,n_views_of_person,width,height\r\n";
const std::string kViperHeader = "file,person_id,cam,original_folder,viewpoint_angle_deg,width,height\r\n";

TEST(Crops, ManifestWithAnotherHeaderIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_caviar_manifest(kViperHeader, "m.csv"), "m.csv", 1, "unexpected header");
  EXPECT_REID_ERROR(reid::io::parse_viper_manifest(kCaviarHeader, "m.csv"), "m.csv", 1, "unexpected header");
}

TEST(Crops, EmptyManifestIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_caviar_manifest("", "m.csv"), "m.csv", 1, "empty file");
  EXPECT_REID_ERROR(reid::io::parse_viper_manifest(kViperHeader, "m.csv"), "m.csv", 2, "no rows after the header");
}

TEST(Crops, ManifestRowDisagreeingWithItsFileNameIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_caviar_manifest(kCaviarHeader + "images/0001_001.jpg,2,1,1,1,31,80\r\n", "m.csv"),
                    "m.csv", 2, "disagree with the file name");
  EXPECT_REID_ERROR(
      reid::io::parse_viper_manifest(kViperHeader + "images/000_45_1.bmp,0,1,cam_a,90,48,128\r\n", "m.csv"), "m.csv", 2,
      "disagree with the file name");
  EXPECT_REID_ERROR(
      reid::io::parse_viper_manifest(kViperHeader + "images/000_45_2.bmp,0,2,cam_a,45,48,128\r\n", "m.csv"), "m.csv", 2,
      "column 4: original_folder 'cam_a' for cam 2, expected cam_b");
  EXPECT_REID_ERROR(reid::io::parse_caviar_manifest(kCaviarHeader + "images/0001_011.jpg,1,11,2,1,31,80\r\n", "m.csv"),
                    "m.csv", 2, "view_assumed 2 of a person seen in 1 view");
}

TEST(Crops, ManifestWrongColumnCountOrBadNumberIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_caviar_manifest(kCaviarHeader + "images/0001_001.jpg,1,1,1,1,31\r\n", "m.csv"),
                    "m.csv", 2, "wrong column count: expected 7, found 6");
  EXPECT_REID_ERROR(reid::io::parse_caviar_manifest(kCaviarHeader + "images/0001_001.jpg,1,1,1,1,31,8x\r\n", "m.csv"),
                    "m.csv", 2, "column 7: expected an integer");
  EXPECT_REID_ERROR(
      reid::io::parse_viper_manifest(kViperHeader + "images/000_45_1.bmp,0,1,cam_a,45,0,128\r\n", "m.csv"), "m.csv", 2,
      "column 6: expected an integer in [1, 1048576], found '0'");
  EXPECT_REID_ERROR(reid::io::parse_viper_manifest(kViperHeader + ",0,1,cam_a,45,48,128\r\n", "m.csv"), "m.csv", 2,
                    "column 1: empty file name");
  EXPECT_REID_ERROR(reid::io::parse_caviar_manifest(kCaviarHeader + "images/x.jpg,1,1,1,1,31,80\r\n", "m.csv"), "m.csv",
                    2, "is not a CAVIAR4REID crop name");
}

// ---- camera XML ---------------------------------------------------------------------------------

TEST(CameraXml, Frame0HasFx525Cx320AndIdentityR) {
  const fs::path p = reid::test::data_dir() / "uva-cv2-person-turn" / "0000000000_camera.xml";
  REID_REQUIRE_DATA(p);
  const auto c = reid::io::read_camera_xml(p);
  EXPECT_FLOAT_EQ(c.camera.fx, 525.f);
  EXPECT_FLOAT_EQ(c.camera.fy, 525.f);
  EXPECT_FLOAT_EQ(c.camera.cx, 320.f);
  EXPECT_FLOAT_EQ(c.camera.cy, 240.f);
  EXPECT_EQ(c.camera.width, 640);
  EXPECT_EQ(c.camera.height, 480);
  EXPECT_TRUE(c.R.isApprox(Eigen::Matrix3f::Identity()));
  EXPECT_FLOAT_EQ(c.t.x(), 6.26666665e-001f);
  EXPECT_FLOAT_EQ(c.t.y(), 6.26666665e-001f);
  EXPECT_FLOAT_EQ(c.t.z(), -1.25333369e-001f);
}

TEST(CameraXml, AllHundredFramesShareTheIntrinsicsAndHaveRotations) {
  const fs::path dir = reid::test::data_dir() / "uva-cv2-person-turn";
  REID_REQUIRE_DATA(dir);
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.size() < 11 || name.substr(name.size() - 11) != "_camera.xml") continue;
    const auto c = reid::io::read_camera_xml(e.path());
    EXPECT_FLOAT_EQ(c.camera.fx, 525.f) << name;
    EXPECT_FLOAT_EQ(c.camera.cy, 240.f) << name;
    EXPECT_NEAR(c.R.determinant(), 1.f, 1e-3f) << name;
    ++n;
  }
  EXPECT_EQ(n, 100);
  // Frame 50 is the person's back: R is about a half turn about the vertical axis.
  const auto c50 = reid::io::read_camera_xml(dir / "0000000050_camera.xml");
  EXPECT_NEAR(c50.R(0, 0), -0.999886751f, 1e-6f);
  EXPECT_NEAR(c50.R(2, 2), -0.997512758f, 1e-6f);
}

std::string matrix_xml(const std::string& name, const std::string& rows, const std::string& cols,
                       const std::string& data, const std::string& dt = "f") {
  return "<" + name + " type_id=\"opencv-matrix\">\n  <rows>" + rows + "</rows>\n  <cols>" + cols + "</cols>\n  <dt>" +
         dt + "</dt>\n  <data>\n    " + data + "</data></" + name + ">\n";
}
std::string camera_xml(const std::string& K = "525. 0. 320. 0. 525. 240. 0. 0. 1.",
                       const std::string& R = "1. 0. 0. 0. 1. 0. 0. 0. 1.", const std::string& t = "1 2 3") {
  return "<?xml version=\"1.0\"?>\n<opencv_storage>\n" + matrix_xml("intrinsic", "3", "3", K) +
         matrix_xml("R", "3", "3", R) + matrix_xml("t", "3", "1", t) + "</opencv_storage>\n";
}

TEST(CameraXml, CommentsCdataEntitiesAndSingleQuotesAreAccepted) {
  const std::string xml =
      "\xEF\xBB\xBF<?xml version='1.0'?>\n<!-- written by hand -->\n<opencv_storage>\n<note>a &amp; b &#65;</note>\n" +
      matrix_xml("intrinsic", " 3 ", "3", "500 0 300 <!-- c --> 0 510 200 0 0 1", "1d") +
      "<R type_id='opencv-matrix'><rows>3</rows><cols>3</cols><dt>d</dt><data><![CDATA[1 0 0 0 1 0 0 0 "
      "1]]></data></R>\n" +
      "<t type_id=\"opencv-matrix\"><rows>1</rows><cols>3</cols><dt>f</dt><data>4 5 6</data></t><empty/>\n"
      "</opencv_storage>\n<!-- end -->\n";
  const auto c = reid::io::parse_camera_xml(xml);
  EXPECT_FLOAT_EQ(c.camera.fx, 500.f);
  EXPECT_FLOAT_EQ(c.camera.fy, 510.f);
  EXPECT_FLOAT_EQ(c.camera.cx, 300.f);
  EXPECT_FLOAT_EQ(c.t.z(), 6.f);
  const auto root = reid::io::parse_xml(xml);
  ASSERT_NE(root.child("note"), nullptr);
  EXPECT_EQ(root.child("note")->text, "a & b A");
}

TEST(CameraXml, EmptyFileIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_camera_xml("", "c.xml"), "c.xml", 1, "empty file");
  EXPECT_REID_ERROR(reid::io::parse_camera_xml("<?xml version=\"1.0\"?>\n\n", "c.xml"), "c.xml", 3, "no root element");
}

TEST(CameraXml, UnclosedElementIsAnErrorNamingItsLine) {
  std::string xml = camera_xml();
  xml.resize(xml.find("</opencv_storage>"));
  EXPECT_REID_ERROR(reid::io::parse_camera_xml(xml, "c.xml"), "c.xml", 21,
                    "element <opencv_storage> (line 2) is not closed");
}

TEST(CameraXml, MismatchedClosingTagIsAnError) {
  std::string xml = camera_xml();
  xml.replace(xml.find("</cols>"), 7, "</rows>");
  EXPECT_REID_ERROR(reid::io::parse_camera_xml(xml, "c.xml"), "c.xml", 5,
                    "closing tag </rows> does not match <cols> of line 5");
}

TEST(CameraXml, OtherRootIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_camera_xml("<?xml version=\"1.0\"?>\n<storage/>\n", "c.xml"), "c.xml", 2,
                    "root element is <storage>, expected <opencv_storage>");
}

TEST(CameraXml, MissingMatrixIsAnError) {
  EXPECT_REID_ERROR(
      reid::io::parse_camera_xml(
          "<opencv_storage>\n" + matrix_xml("R", "3", "3", "1 0 0 0 1 0 0 0 1") + "</opencv_storage>", "c.xml"),
      "c.xml", 1, "<opencv_storage> has no opencv-matrix <intrinsic>");
  std::string xml = camera_xml();
  xml.replace(xml.find("  <dt>f</dt>\n"), 13, "");
  EXPECT_REID_ERROR(reid::io::parse_camera_xml(xml, "c.xml"), "c.xml", 3, "matrix <intrinsic> has no <dt>");
}

TEST(CameraXml, DataCountOtherThanRowsTimesColsIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_camera_xml(camera_xml("525 0 320 0 525 240 0 0"), "c.xml"), "c.xml", 7,
                    "matrix <intrinsic>: 8 values, expected rows * cols = 9");
  EXPECT_REID_ERROR(
      reid::io::parse_camera_xml(camera_xml("525 0 320 0 525 240 0 0 1", "1 0 0 0 1 0 0 0 1", "1 2 3 4"), "c.xml"),
      "c.xml", 20, "matrix <t>: more than rows * cols = 3 values");
}

TEST(CameraXml, HugeRowsTimesColsWithLittleDataIsAnErrorNotAnAllocation) {
  const std::string xml = "<opencv_storage>" + matrix_xml("intrinsic", "65536", "65536", "1 2 3") + "</opencv_storage>";
  EXPECT_REID_ERROR(reid::io::parse_camera_xml(xml, "c.xml"), "c.xml", 5,
                    "3 values, expected rows * cols = 4294967296");
  EXPECT_REID_ERROR(
      reid::io::parse_camera_xml(
          "<opencv_storage>" + matrix_xml("intrinsic", "99999999999", "3", "1") + "</opencv_storage>", "c.xml"),
      "c.xml", 2, "<rows> must be an integer in 1..65536, found '99999999999'");
}

TEST(CameraXml, WrongShapeIsAnError) {
  const std::string xml =
      "<opencv_storage>\n" + matrix_xml("intrinsic", "1", "9", "525 0 320 0 525 240 0 0 1") + "</opencv_storage>";
  EXPECT_REID_ERROR(reid::io::parse_camera_xml(xml, "c.xml"), "c.xml", 2, "matrix <intrinsic> is 1x9, expected 3x3");
}

TEST(CameraXml, NonNumericAndNonFiniteValuesAreRefused) {
  EXPECT_REID_ERROR(reid::io::parse_camera_xml(camera_xml("525 0 320 0 five 240 0 0 1"), "c.xml"), "c.xml", 8,
                    "matrix <intrinsic>: not a number: 'five'");
  EXPECT_REID_ERROR(reid::io::parse_camera_xml(camera_xml("525 0 320 0 525 240 0 0 1", "1 0 0 0 nan 0 0 0 1"), "c.xml"),
                    "c.xml", 14, "matrix <R>: non-finite value 'nan'");
  EXPECT_REID_ERROR(
      reid::io::parse_camera_xml(camera_xml("525 0 320 0 525 240 0 0 1", "1 0 0 0 1 0 0 0 1", "1 2 1e300"), "c.xml"),
      "c.xml", 15, "matrix <t>: value out of float range");
}

TEST(CameraXml, UnsupportedDtIsAnError) {
  const std::string xml =
      "<opencv_storage>\n" + matrix_xml("intrinsic", "3", "3", "525 0 320 0 525 240 0 0 1", "3f") + "</opencv_storage>";
  EXPECT_REID_ERROR(reid::io::parse_camera_xml(xml, "c.xml"), "c.xml", 5, "unsupported dt '3f'");
}

TEST(CameraXml, SkewOrANonPinholeIntrinsicIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_camera_xml(camera_xml("525 1 320 0 525 240 0 0 1"), "c.xml"), "c.xml", 3,
                    "non-zero skew");
  EXPECT_REID_ERROR(reid::io::parse_camera_xml(camera_xml("525 0 320 0 525 240 0 0 2"), "c.xml"), "c.xml", 3,
                    "not of the form [fx 0 cx; 0 fy cy; 0 0 1]");
  EXPECT_REID_ERROR(reid::io::parse_camera_xml(camera_xml("-525 0 320 0 525 240 0 0 1"), "c.xml"), "c.xml", 3,
                    "focal lengths must be positive");
}

TEST(CameraXml, NonRotationRIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_camera_xml(camera_xml("525 0 320 0 525 240 0 0 1", "1 0 0 0 1 0 0 0 -1"), "c.xml"),
                    "c.xml", 9, "R is not a rotation matrix");
  EXPECT_REID_ERROR(reid::io::parse_camera_xml(camera_xml("525 0 320 0 525 240 0 0 1", "2 0 0 0 1 0 0 0 1"), "c.xml"),
                    "c.xml", 9, "R is not a rotation matrix");
}

TEST(CameraXml, DeepNestingIsRefusedBeforeTheStackRunsOut) {
  std::string xml;
  for (int i = 0; i < 100000; ++i) xml += "<a>";
  EXPECT_REID_ERROR(reid::io::parse_camera_xml(xml, "c.xml"), "c.xml", 1, "elements nested deeper than 64");
}

TEST(CameraXml, UnsupportedMarkupIsAnError) {
  EXPECT_REID_ERROR(reid::io::parse_camera_xml("<!DOCTYPE x>\n<opencv_storage/>", "c.xml"), "c.xml", 1,
                    "DOCTYPE declarations are not supported");
  EXPECT_REID_ERROR(reid::io::parse_camera_xml("<opencv_storage>\n<a>&nbsp;</a></opencv_storage>", "c.xml"), "c.xml", 2,
                    "unsupported entity 'nbsp'");
  EXPECT_REID_ERROR(reid::io::parse_camera_xml("<opencv_storage/>\n<second/>", "c.xml"), "c.xml", 2,
                    "content after the root element");
  EXPECT_REID_ERROR(reid::io::parse_camera_xml("<opencv_storage a=\"1\" a=\"2\"/>", "c.xml"), "c.xml", 1,
                    "duplicated attribute 'a'");
  EXPECT_REID_ERROR(reid::io::parse_camera_xml("<opencv_storage>\n<!-- never closed", "c.xml"), "c.xml", 2,
                    "unterminated comment");
  EXPECT_REID_ERROR(reid::io::parse_camera_xml("<opencv_storage><a>&#0;</a></opencv_storage>", "c.xml"), "c.xml", 1,
                    "only ASCII character references");
}

TEST(CameraXml, DuplicatedMatrixIsAnError) {
  std::string xml = camera_xml();
  xml.insert(xml.find("</opencv_storage>"), matrix_xml("R", "3", "3", "1 0 0 0 1 0 0 0 1"));
  EXPECT_REID_ERROR(reid::io::parse_camera_xml(xml, "c.xml"), "c.xml", 21, "matrix <R> appears twice");
}

TEST(CameraXml, MissingFileCannotBeOpened) {
  const fs::path p = reid::test::tmp_dir() / "reid_no_such_camera.xml";
  EXPECT_REID_ERROR(reid::io::read_camera_xml(p), p.string(), 0, "cannot open");
}

// ---- gallery files ------------------------------------------------------------------------------

using FloatGallery = reid::Gallery<float, reid::KinectV1>;
using BinaryGallery = reid::Gallery<std::uint8_t, reid::Nite>;

template <class T, class JS>
reid::Signature<T, JS> random_signature(std::mt19937& rng, int dims, std::uint32_t mask_bits) {
  reid::Signature<T, JS> s(dims);
  std::vector<T> row(static_cast<std::size_t>(dims));
  for (int j = 0; j < JS::kCount; ++j) {
    if (!((mask_bits >> j) & 1u)) continue;
    for (auto& v : row) {
      if constexpr (std::is_same_v<T, float>)
        v = std::uniform_real_distribution<float>(-1.f, 1.f)(rng);
      else
        v = static_cast<std::uint8_t>(rng() & 0xffu);
    }
    s.push_row(j, row.data());
  }
  return s;
}

template <class G>
G random_gallery(int dims, int identities, int per_identity, unsigned seed = 7) {
  using T = typename G::signature_type::value_type;
  using JS = typename G::signature_type::joint_set;
  std::mt19937 rng(seed);
  typename G::Setting setting;
  setting.min_common_joints = 3;
  G g(setting);
  const std::uint32_t all = reid::JointMask::first(JS::kCount).bits();
  for (int k = 0; k < per_identity; ++k)
    for (int i = 0; i < identities; ++i) {
      std::uint32_t mask = static_cast<std::uint32_t>(rng()) & all;
      if (mask == 0) mask = 1;
      EXPECT_EQ(g.enrol(1000 - 37 * i, random_signature<T, JS>(rng, dims, mask)), reid::Status::kOk);
    }
  return g;
}

/// The bit pattern of a float: identical scores, not merely equal ones (+inf included).
std::uint32_t float_bits(float f) {
  std::uint32_t b = 0;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

template <class G>
void expect_same_scores(const G& a, const G& b, int dims, unsigned seed) {
  using T = typename G::signature_type::value_type;
  using JS = typename G::signature_type::joint_set;
  std::mt19937 rng(seed);
  ASSERT_EQ(a.identity_ids(), b.identity_ids());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.signatures()[i], b.signatures()[i]);
    EXPECT_EQ(a.owner(i), b.owner(i));
  }
  EXPECT_EQ(a.setting().min_common_joints, b.setting().min_common_joints);
  for (int p = 0; p < 20; ++p) {
    const auto probe = random_signature<T, JS>(rng, dims, static_cast<std::uint32_t>(rng()) | 1u);
    const auto sa = a.match(probe), sb = b.match(probe);
    ASSERT_EQ(sa.ids, sb.ids);
    ASSERT_EQ(sa.scores.size(), sb.scores.size());
    for (std::size_t i = 0; i < sa.scores.size(); ++i)
      EXPECT_EQ(float_bits(sa.scores[i]), float_bits(sb.scores[i])) << sa.scores[i] << " vs " << sb.scores[i];
  }
}

TEST(GalleryFile, RoundTripThroughAFileReproducesIdenticalMatchScores) {
  FloatGallery g = random_gallery<FloatGallery>(16, 6, 3);
  ASSERT_EQ(g.remove(1000 - 37 * 2), reid::Status::kOk);  // an identity removed before saving
  const fs::path p = reid::test::tmp_dir() / "reid_test_io_gallery_f32.bin";
  reid::io::save_gallery(p, g, "sift");
  EXPECT_FALSE(fs::exists(fs::path(p.string() + ".tmp")));
  const auto h = reid::io::load_gallery<float, reid::KinectV1>(p, "sift", 16);
  expect_same_scores(g, h, 16, 99);
  const auto info = reid::io::inspect_gallery_file(p);
  EXPECT_EQ(info.descriptor, "sift");
  EXPECT_EQ(info.distance, "euclidean");
  EXPECT_EQ(info.element, reid::io::GalleryElement::kF32);
  EXPECT_EQ(info.dims, 16);
  EXPECT_EQ(info.joint_set, "kinect_v1");
  EXPECT_EQ(info.joints, 20);
  EXPECT_EQ(info.min_common_joints, 3);
  EXPECT_EQ(info.identities, 5u);
  EXPECT_EQ(info.signatures, 15u);
  fs::remove(p);
}

TEST(GalleryFile, BinaryHammingGalleryRoundTripsThroughMemory) {
  const BinaryGallery g = random_gallery<BinaryGallery>(32, 4, 2, 11);
  const std::string bytes = reid::io::serialize_gallery(g, "orb");
  EXPECT_EQ(bytes.substr(0, 8), "REIDGAL1");
  const auto h = reid::io::parse_gallery<std::uint8_t, reid::Nite>(bytes, "orb");
  expect_same_scores(g, h, 32, 5);
  std::stringstream ss;
  reid::io::write_gallery(ss, g, "orb");
  expect_same_scores(g, reid::io::read_gallery<std::uint8_t, reid::Nite>(ss, "orb", 32), 32, 6);
}

TEST(GalleryFile, EmptyGalleryRoundTrips) {
  const FloatGallery g;
  const auto h = reid::io::parse_gallery<float, reid::KinectV1>(reid::io::serialize_gallery(g, "sift"), "sift", 128);
  EXPECT_EQ(h.size(), 0u);
  EXPECT_EQ(h.identities(), 0u);
}

TEST(GalleryFile, TheBytesAreLittleEndianWhateverTheHost) {
  FloatGallery g;
  reid::Signature<float, reid::KinectV1> s(1);
  const float one = 1.f;
  s.push_row(3, &one);
  ASSERT_EQ(g.enrol(0x0102030405060708, s), reid::Status::kOk);
  const std::string b = reid::io::detail::serialize_gallery_v1(g, "d");
  // magic 8, version 4, "d" 2+1, "euclidean" 2+9, type 1, dims 4, "kinect_v1" 2+9, count 4, min 4, ids 8, sigs 8
  const std::size_t body = 8 + 4 + 3 + 11 + 1 + 4 + 11 + 4 + 4 + 8 + 8;
  ASSERT_EQ(b.size(), body + 8 + 4 + 4 + 8);
  EXPECT_EQ(b.substr(8, 4), std::string("\x01\x00\x00\x00", 4));
  EXPECT_EQ(b.substr(body, 8), std::string("\x08\x07\x06\x05\x04\x03\x02\x01", 8));
  EXPECT_EQ(b.substr(body + 8, 4), std::string("\x08\x00\x00\x00", 4));   // mask: joint 3
  EXPECT_EQ(b.substr(body + 12, 4), std::string("\x00\x00\x80\x3f", 4));  // 1.0f
}

/// A version-1 file (the writer of reid before issue 11): the tests below check the version-1
/// reader, which stays (tests/test_gallery_files.cpp checks version 2).
std::string small_gallery_bytes(std::string_view descriptor = "sift") {
  return reid::io::detail::serialize_gallery_v1(random_gallery<FloatGallery>(8, 3, 2), descriptor);
}

/// `b` with its trailing checksum recomputed (to reach the checks behind it).
std::string resealed(std::string b) {
  const std::uint64_t h = fnv1a64(std::string_view(b).substr(0, b.size() - 8));
  for (int i = 0; i < 8; ++i)
    b[b.size() - 8 + static_cast<std::size_t>(i)] = static_cast<char>(static_cast<std::uint8_t>(h >> (8 * i)));
  return b;
}

/// Offset of the header field after the descriptor "sift" and distance "euclidean".
constexpr std::size_t kTypeOffset = 8 + 4 + 2 + 4 + 2 + 9;
constexpr std::size_t kDimsOffset = kTypeOffset + 1;
constexpr std::size_t kIdsOffset = kDimsOffset + 4 + 2 + 9 + 4 + 4;
constexpr std::size_t kSigsOffset = kIdsOffset + 8;
constexpr std::size_t kBodyOffset = kSigsOffset + 8;

void put_u64(std::string& b, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i)
    b[at + static_cast<std::size_t>(i)] = static_cast<char>(static_cast<std::uint8_t>(v >> (8 * i)));
}

TEST(GalleryFile, OtherDescriptorIsRefusedNamingExpectedAndFound) {
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(small_gallery_bytes("surf"), "sift", -1, "g.bin")),
                    "g.bin", 0, "descriptor differs: expected 'sift', found 'surf'");
}

TEST(GalleryFile, OtherElementTypeIsRefused) {
  const std::string b =
      reid::io::serialize_gallery(random_gallery<reid::Gallery<std::uint8_t, reid::KinectV1>>(8, 2, 1), "orb");
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(b, "orb", -1, "g.bin")), "g.bin", 0,
                    "element type differs: expected 'f32', found 'u8'");
}

TEST(GalleryFile, OtherDimsAreRefused) {
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(small_gallery_bytes(), "sift", 128, "g.bin")),
                    "g.bin", 0, "dims differs: expected '128', found '8'");
}

TEST(GalleryFile, OtherJointSetIsRefused) {
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV2>(small_gallery_bytes(), "sift", -1, "g.bin")),
                    "g.bin", 0, "joint set differs: expected 'kinect_v2', found 'kinect_v1'");
}

/// A joint set that claims the Kinect v1 name with another joint count (a mislabelled custom set).
struct MislabelledKinectV1 : reid::Nite {
  static constexpr std::string_view kName = "kinect_v1";
};

TEST(GalleryFile, SameJointSetNameWithAnotherCountIsRefused) {
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, MislabelledKinectV1>(small_gallery_bytes(), "sift", -1, "g.bin")),
                    "g.bin", 0, "joint count differs: expected '15', found '20'");
}

/// A float distance other than Euclidean.
struct Manhattan {
  using value_type = float;
  static constexpr const char* kName = "manhattan";
  [[nodiscard]] float row(const float* a, const float* b, int n) const noexcept {
    float s = 0.f;
    for (int i = 0; i < n; ++i) s += std::fabs(a[i] - b[i]);
    return s;
  }
  [[nodiscard]] float finish(float sum, int joints) const noexcept { return sum / static_cast<float>(joints); }
};

TEST(GalleryFile, OtherDistanceIsRefused) {
  EXPECT_REID_ERROR(
      (reid::io::parse_gallery<float, reid::KinectV1, Manhattan>(small_gallery_bytes(), "sift", -1, "g.bin")), "g.bin",
      0, "distance differs: expected 'manhattan', found 'euclidean'");
}

TEST(GalleryFile, EveryTruncationIsAnError) {
  const std::string b = small_gallery_bytes();
  for (std::size_t n = 0; n < b.size(); ++n) {
    try {
      (void)reid::io::parse_gallery<float, reid::KinectV1>(std::string_view(b).substr(0, n), "sift", -1, "g.bin");
      ADD_FAILURE() << "a file truncated to " << n << " bytes loaded";
    } catch (const reid::Error& e) {
      EXPECT_EQ(e.file(), "g.bin");
    }
  }
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(b.substr(0, b.size() - 1), "sift", -1, "g.bin")),
                    "g.bin", 0,
                    "checksum mismatch (file of " + std::to_string(b.size() - 1) + " bytes is truncated or corrupted)");
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(b.substr(0, 5), "sift", -1, "g.bin")), "g.bin", 0,
                    "not a reid gallery file");
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>("", "sift", -1, "g.bin")), "g.bin", 0,
                    "empty file");
}

TEST(GalleryFile, FlippedByteFailsTheChecksum) {
  std::string b = small_gallery_bytes();
  b[b.size() / 2] = static_cast<char>(b[b.size() / 2] ^ 0x10);
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(b, "sift", -1, "g.bin")), "g.bin", 0,
                    "checksum mismatch");
}

TEST(GalleryFile, AbsurdSignatureCountIsRefusedBeforeReserving) {
  std::string b = small_gallery_bytes();
  put_u64(b, kSigsOffset, std::uint64_t{1} << 60);
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(resealed(b), "sift", -1, "g.bin")), "g.bin", 0,
                    "at byte " + std::to_string(kBodyOffset) + ": absurd signature count 1152921504606846976");
}

TEST(GalleryFile, AbsurdDimsAreRefused) {
  std::string b = small_gallery_bytes();
  b[kDimsOffset + 3] = '\x7f';
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(resealed(b), "sift", -1, "g.bin")), "g.bin", 0,
                    "absurd dims");
}

TEST(GalleryFile, IdentityCountDisagreeingWithTheSignaturesIsRefused) {
  std::string b = small_gallery_bytes();
  put_u64(b, kIdsOffset, 2);
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(resealed(b), "sift", -1, "g.bin")), "g.bin", 0,
                    "more distinct identities than the header's 2");
  put_u64(b, kIdsOffset, 4);
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(resealed(b), "sift", -1, "g.bin")), "g.bin", 0,
                    "3 distinct identities, the header says 4");
  put_u64(b, kIdsOffset, 7);
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(resealed(b), "sift", -1, "g.bin")), "g.bin", 0,
                    "identity count 7 exceeds the signature count 6");
}

TEST(GalleryFile, BadMasksAndRowsAreRefused) {
  std::string b = small_gallery_bytes();
  std::string empty_mask = b;
  empty_mask.replace(kBodyOffset + 8, 4, std::string(4, '\0'));
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(resealed(empty_mask), "sift", -1, "g.bin")),
                    "g.bin", 0, "signature 0 has an empty joint mask");
  std::string wide_mask = b;
  wide_mask[kBodyOffset + 8 + 3] = '\x80';  // joint 31
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(resealed(wide_mask), "sift", -1, "g.bin")), "g.bin",
                    0, "has joints beyond the 20 of kinect_v1");
  std::string nan_row = b;
  nan_row.replace(kBodyOffset + 12, 4, std::string("\x00\x00\xc0\x7f", 4));
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(resealed(nan_row), "sift", -1, "g.bin")), "g.bin",
                    0, "signature 0: non-finite row element");
}

TEST(GalleryFile, TrailingBytesAreRefused) {
  std::string b = small_gallery_bytes();
  b.insert(b.size() - 8, "xyz");
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(resealed(b), "sift", -1, "g.bin")), "g.bin", 0,
                    "3 bytes after the last signature");
}

TEST(GalleryFile, OtherMagicOrVersionIsRefused) {
  std::string b = small_gallery_bytes();
  b[7] = '2';
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(b, "sift", -1, "g.bin")), "g.bin", 0,
                    "unsupported gallery format 'REIDGAL2'");
  b = small_gallery_bytes();
  b[8] = '\x03';
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(b, "sift", -1, "g.bin")), "g.bin", 0,
                    "at byte 12: unsupported format version 3, this reader knows versions 1 and 2");
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>("PNG\x0d\x0a", "sift", -1, "g.bin")), "g.bin", 0,
                    "not a reid gallery file");
}

TEST(GalleryFile, SavingRefusesWhatCouldNotBeLoaded) {
  FloatGallery g;
  reid::Signature<float, reid::KinectV1> s(2);
  const float row[2] = {1.f, std::numeric_limits<float>::quiet_NaN()};
  s.push_row(0, row);
  // A NaN row never gets in (issue 6: it used to, and then the whole gallery could not be saved).
  EXPECT_EQ(g.enrol(1, s), reid::Status::kNonFiniteDescriptor);
  EXPECT_EQ(g.size(), 0u);
  EXPECT_REID_ERROR(reid::io::serialize_gallery(FloatGallery{}, "", "g.bin"), "g.bin", 0,
                    "descriptor name must be 1..1024");
  EXPECT_REID_ERROR(reid::io::serialize_gallery(FloatGallery{}, "a\nb", "g.bin"), "g.bin", 0,
                    "descriptor name must be 1..1024");
}

TEST(GalleryFile, UnwritableOrMissingPathsAreErrors) {
  const fs::path dir = reid::test::tmp_dir() / "reid_no_such_dir" / "g.bin";
  EXPECT_REID_ERROR(reid::io::save_gallery(dir, FloatGallery{}, "sift"), dir.string(), 0, "cannot open");
  EXPECT_REID_ERROR((reid::io::load_gallery<float, reid::KinectV1>(dir, "sift")), dir.string(), 0,
                    "cannot open: no such file");
}

// ---- bad input at the file boundary (issue 6) ---------------------------------------------------

/// An endless stream: `prefix` once, then `pattern` forever (a pipe that never ends, /dev/zero).
class EndlessBuf : public std::streambuf {
 public:
  EndlessBuf(std::string prefix, std::string pattern) : prefix_(std::move(prefix)), pattern_(std::move(pattern)) {
    chunk_.reserve(1 << 16);
    fill();
  }
  [[nodiscard]] std::uint64_t delivered() const noexcept { return delivered_; }

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    fill();
    return traits_type::to_int_type(*gptr());
  }

 private:
  void fill() {
    chunk_.clear();
    if (!prefix_.empty()) {
      chunk_.swap(prefix_);
    } else {
      while (chunk_.size() < (1u << 16) - pattern_.size()) chunk_ += pattern_;
    }
    delivered_ += chunk_.size();
    setg(chunk_.data(), chunk_.data(), chunk_.data() + chunk_.size());
  }
  std::string prefix_, pattern_, chunk_;
  std::uint64_t delivered_ = 0;
};

/// Seconds `f` takes.
double seconds_of(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// True in a build with AddressSanitizer, ThreadSanitizer or MemorySanitizer, which reserve
/// terabytes of address space: an RLIMIT_AS cannot be set under them.
constexpr bool kSanitized =
#if defined(REID_TEST_SANITIZED)
    true;
#else
    false;
#endif

/// A scratch folder, removed with everything in it at the end of the test.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(reid::test::tmp_dir() / (std::string("reid_test_io_") +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + name)) {
    std::error_code ec;
    fs::remove_all(path_, ec);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const fs::path& path() const noexcept { return path_; }
  /// The names in the folder, sorted.
  [[nodiscard]] std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  fs::path path_;
};

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_all(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

// -- item 1: the gallery loader checks size and magic first and reads in bounded pieces

TEST(GalleryFileBounded, TenGigabyteSparseFileOfZerosIsRefusedAtOnceWithoutReadingIt) {
  TempDir d("sparse");
  const fs::path p = d.path() / "zeros.reidgal";
  write_all(p, "");
  fs::resize_file(p, std::uintmax_t{10} << 30);  // sparse: no disk used
  double t = seconds_of([&] {
    EXPECT_REID_ERROR((reid::io::load_gallery<float, reid::KinectV1>(p, "sift")), p.string(), 0,
                      "file of 10737418240 bytes is larger than kMaxGalleryBytes (4294967296)");
  });
  EXPECT_LT(t, 1.0);
  t = seconds_of(
      [&] { EXPECT_REID_ERROR(reid::io::inspect_gallery_file(p), p.string(), 0, "is larger than kMaxGalleryBytes"); });
  EXPECT_LT(t, 1.0);
}

TEST(GalleryFileBounded, SparseFileWithTheMagicAndAHugeSizeIsRefusedBeforeReading) {
  TempDir d("sparse_magic");
  const fs::path p = d.path() / "big.reidgal";
  write_all(p, small_gallery_bytes().substr(0, 64));
  fs::resize_file(p, (std::uintmax_t{4} << 30) + 1);  // one byte over the limit
  const double t = seconds_of([&] {
    EXPECT_REID_ERROR((reid::io::load_gallery<float, reid::KinectV1>(p, "sift")), p.string(), 0,
                      "file of 4294967297 bytes is larger than kMaxGalleryBytes");
  });
  EXPECT_LT(t, 1.0);
}

TEST(GalleryFileBounded, FileOfASizeItsHeaderDoesNotAllowIsRefusedBeforeTheBodyIsRead) {
  TempDir d("header_size");
  const fs::path p = d.path() / "g.reidgal";
  const std::string good = small_gallery_bytes();
  // 6 signatures of 8 floats over 20 joints: 69 header bytes, 44..652 per signature, 8 trailer.
  const std::string allows = "its header (6 signatures of 8 elements, 20 joints) allows 341..3989 bytes";
  write_all(p, good + std::string(std::size_t{1} << 20, 'x'));
  EXPECT_REID_ERROR((reid::io::load_gallery<float, reid::KinectV1>(p, "sift")), p.string(), 0,
                    "file of " + std::to_string(good.size() + (1u << 20)) + " bytes, but " + allows);
  write_all(p, good.substr(0, 300));
  EXPECT_REID_ERROR(reid::io::inspect_gallery_file(p), p.string(), 0, "file of 300 bytes, but " + allows);
  // A stream is read no further than the largest size its header allows.
  EndlessBuf buf(good, std::string(4096, 'x'));
  std::istream in(&buf);
  EXPECT_REID_ERROR((reid::io::read_gallery<float, reid::KinectV1>(in, "sift", -1, "pipe")), "pipe", 0,
                    "input longer than 3989 bytes, but " + allows);
  EXPECT_LE(buf.delivered(), std::uint64_t{1} << 17);
  write_all(p, good);
  EXPECT_EQ((reid::io::load_gallery<float, reid::KinectV1>(p, "sift").size()), 6u);
}

TEST(GalleryFileBounded, SmallFileThatIsNotAGalleryIsRefusedOnItsMagic) {
  TempDir d("magic");
  const fs::path p = d.path() / "zeros.reidgal";
  write_all(p, std::string(100000, '\0'));
  EXPECT_REID_ERROR((reid::io::load_gallery<float, reid::KinectV1>(p, "sift")), p.string(), 0,
                    "not a reid gallery file (the magic is not REIDGAL1)");
}

TEST(GalleryFileBounded, DevZeroIsRefusedAtOnceAsNotAGallery) {
  if (!fs::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero";
  const double t = seconds_of([&] {
    EXPECT_REID_ERROR((reid::io::load_gallery<float, reid::KinectV1>("/dev/zero", "sift")), "/dev/zero", 0,
                      "not a reid gallery file");
    EXPECT_REID_ERROR(reid::io::inspect_gallery_file("/dev/zero"), "/dev/zero", 0, "not a reid gallery file");
  });
  EXPECT_LT(t, 1.0);
}

TEST(GalleryFileBounded, EndlessStreamOfZerosIsRefusedAfterEightBytes) {
  EndlessBuf buf("", std::string(64, '\0'));
  std::istream in(&buf);
  EXPECT_REID_ERROR((reid::io::read_gallery<float, reid::KinectV1>(in, "sift", -1, "pipe")), "pipe", 0,
                    "not a reid gallery file");
  EXPECT_LE(buf.delivered(), std::uint64_t{1} << 16);  // one piece of the stream, not gigabytes
}

TEST(GalleryFileBounded, StreamsAndFilesStillLoadThroughTheBoundedReader) {
  const FloatGallery g = random_gallery<FloatGallery>(8, 3, 2);
  std::istringstream in(reid::io::serialize_gallery(g, "sift"));
  expect_same_scores(g, reid::io::read_gallery<float, reid::KinectV1>(in, "sift", 8), 8, 3);
  std::istringstream seven("REIDGAL");
  EXPECT_REID_ERROR((reid::io::read_gallery<float, reid::KinectV1>(seven, "sift", -1, "s")), "s", 0,
                    "truncated: the file ends inside the magic");
  std::istringstream none("");
  EXPECT_REID_ERROR((reid::io::read_gallery<float, reid::KinectV1>(none, "sift", -1, "s")), "s", 0, "empty file");
}

// Under a memory limit (RLIMIT_AS, in a child process so that the test runner keeps its own),
// a file the limit cannot hold is a reid::Error, not an escaping std::bad_alloc.
TEST(GalleryFileBoundedDeathTest, OutOfMemoryIsAReidErrorNotBadAlloc) {
  if (kSanitized) GTEST_SKIP() << "RLIMIT_AS cannot be set under a sanitizer";
  if (!fs::exists("/proc/self/statm")) GTEST_SKIP() << "no /proc/self/statm to size the limit";
  TempDir d("oom");
  const fs::path p = d.path() / "three_gib.reidgal";
  // A header claiming 2^26 signatures of 8 floats: 3 GiB is a size it allows, and under
  // kMaxGalleryBytes, but over the memory limit below.
  std::string header = small_gallery_bytes().substr(0, kBodyOffset);
  put_u64(header, kSigsOffset, std::uint64_t{1} << 26);
  write_all(p, header);
  fs::resize_file(p, std::uintmax_t{3} << 30);
  const auto child = [&] {
    // The address space in use now plus 192 MiB: small, so that running into it is quick.
    std::uintmax_t pages = 0;
    std::ifstream("/proc/self/statm") >> pages;
    const auto cap =
        static_cast<rlim_t>(pages * static_cast<std::uintmax_t>(sysconf(_SC_PAGESIZE)) + (std::uintmax_t{192} << 20));
    const rlimit lim{cap, cap};
    if (pages == 0 || setrlimit(RLIMIT_AS, &lim) != 0) std::_Exit(3);
    int code = 0;
    const auto attempt = [&](const std::function<void()>& f, int bit) {
      try {
        f();
        code |= bit;  // loaded?!
      } catch (const reid::Error& e) {
        if (std::string(e.what()).find("out of memory") == std::string::npos) code |= bit;
      } catch (const std::bad_alloc&) {
        code |= bit << 4;
      } catch (...) {
        code |= bit;
      }
    };
    attempt([&] { (void)reid::io::load_gallery<float, reid::KinectV1>(p, "sift"); }, 1);
    // An endless stream that starts like a gallery grows until the memory runs out.
    EndlessBuf buf(header, std::string(4096, '\0'));
    std::istream in(&buf);
    attempt([&] { (void)reid::io::read_gallery<float, reid::KinectV1>(in, "sift", -1, "pipe"); }, 2);
    std::_Exit(code);
  };
  EXPECT_EXIT(child(), ::testing::ExitedWithCode(0), "");
}

// -- item 2: the text readers bound rows, lines and bytes (TextLimits, XmlLimits)

TEST(TextLimits, EndlessBlankLinesEndWithAnErrorNamingTheLimitAndTheSetting) {
  EndlessBuf buf("", "\n");
  std::istream in(&buf);
  EXPECT_REID_ERROR(reid::io::read_utkinect_joints(in, "pipe"), "pipe", reid::io::kMaxTextLines + 1,
                    "more than 4194304 lines (TextLimits::max_lines; pass a larger limit to read longer input)");
  EndlessBuf blanks("header\n", "  \r\n");
  std::istream in2(&blanks);
  reid::io::TextLimits lim;
  lim.max_lines = 1000;
  EXPECT_REID_ERROR(reid::io::read_caviar_manifest(in2, "m.csv", lim), "m.csv", 1, "unexpected header");
  EndlessBuf labels("", " \t\n");
  std::istream in3(&labels);
  EXPECT_REID_ERROR(reid::io::read_utkinect_labels(in3, "l.txt", lim), "l.txt", 1001,
                    "more than 1000 lines (TextLimits::max_lines");
}

TEST(TextLimits, EndlessLongBlankLinesEndAtTheByteLimit) {
  EndlessBuf buf("", std::string(60000, ' ') + "\n");
  std::istream in(&buf);
  reid::io::TextLimits lim;
  lim.max_bytes = 10'000'000;
  try {
    (void)reid::io::read_utkinect_joints(in, "pipe", lim);
    ADD_FAILURE() << "returned";
  } catch (const reid::Error& e) {
    EXPECT_NE(std::string(e.what()).find("more than 10000000 bytes (TextLimits::max_bytes"), std::string::npos)
        << e.what();
  }
  EXPECT_LT(buf.delivered(), 10'200'000u);
}

TEST(TextLimits, EndlessValidRowsEndWithAnErrorNamingTheRowLimit) {
  reid::io::TextLimits lim;
  lim.max_rows = 100;
  {
    EndlessBuf buf("", utk_row());
    std::istream in(&buf);
    EXPECT_REID_ERROR(reid::io::read_utkinect_joints(in, "j.txt", lim), "j.txt", 101,
                      "more than 100 skeleton rows (TextLimits::max_rows; pass a larger limit to read more)");
  }
  {
    EndlessBuf buf(kUcalHeader, ucal_row());
    std::istream in(&buf);
    EXPECT_REID_ERROR(reid::io::read_ucalgary_positions(in, "u.csv", lim), "u.csv", 102,
                      "more than 100 frame rows (TextLimits::max_rows");
  }
  {
    EndlessBuf buf("file,person_id,image_index,view_assumed,n_views_of_person,width,height\n",
                   "images/0001_001.jpg,1,1,1,2,40,100\n");
    std::istream in(&buf);
    EXPECT_REID_ERROR(reid::io::read_caviar_manifest(in, "c.csv", lim), "c.csv", 102,
                      "more than 100 manifest rows (TextLimits::max_rows");
  }
  {
    EndlessBuf buf("file,person_id,cam,original_folder,viewpoint_angle_deg,width,height\n",
                   "images/000_45_1.bmp,0,1,cam_a,45,48,128\n");
    std::istream in(&buf);
    EXPECT_REID_ERROR(reid::io::read_viper_manifest(in, "v.csv", lim), "v.csv", 102,
                      "more than 100 manifest rows (TextLimits::max_rows");
  }
}

TEST(TextLimits, EndlessLabelLinesStopAtTheDefaultRowLimit) {
  EndlessBuf buf("s01_e01\n", "walk: 1 2\n");
  std::istream in(&buf);
  EXPECT_REID_ERROR(reid::io::read_utkinect_labels(in, "l.txt"), "l.txt", reid::io::kMaxTextRows + 1,
                    "more than 262144 label blocks and actions (TextLimits::max_rows");
}

TEST(TextLimits, InputExactlyAtTheLimitsStillLoads) {
  reid::io::TextLimits lim;
  lim.max_rows = 3;
  lim.max_lines = 4;
  const std::string text = utk_row() + "\n" + utk_row() + utk_row();
  EXPECT_EQ(reid::io::parse_utkinect_joints(text, "j.txt", lim).size(), 3u);
  lim.max_bytes = text.size();
  EXPECT_EQ(reid::io::parse_utkinect_joints(text, "j.txt", lim).size(), 3u);
  lim.max_bytes = text.size() - 1;
  EXPECT_REID_ERROR(reid::io::parse_utkinect_joints(text, "j.txt", lim), "j.txt", 4, "TextLimits::max_bytes");
  lim = {};
  lim.max_line_bytes = 10;
  EXPECT_REID_ERROR(reid::io::parse_utkinect_joints(text, "j.txt", lim), "j.txt", 1,
                    "line longer than 10 bytes (not a text file of this kind? TextLimits::max_line_bytes");
}

TEST(XmlLimits, LimitsAreSettingsAndTheErrorNamesThem) {
  reid::io::XmlLimits lim;
  lim.max_nodes = 3;
  EXPECT_REID_ERROR(reid::io::parse_xml("<a><b/><c/><d/></a>", "x.xml", lim), "x.xml", 1,
                    "more than 3 elements (XmlLimits::max_nodes; pass a larger limit");
  EXPECT_NO_THROW((void)reid::io::parse_xml("<a><b/><c/></a>", "x.xml", lim));
  lim = {};
  lim.max_depth = 2;
  EXPECT_REID_ERROR(reid::io::parse_xml("<a><b><c/></b></a>", "x.xml", lim), "x.xml", 1,
                    "nested deeper than 2 (XmlLimits::max_depth");
  lim = {};
  lim.max_bytes = 10;
  EXPECT_REID_ERROR(reid::io::parse_camera_xml("<opencv_storage/>", "x.xml", lim), "x.xml", 1,
                    "file larger than 10 bytes (XmlLimits::max_bytes");
}

TEST(XmlLimits, EndlessCameraStreamIsRefusedAtTheByteLimit) {
  EndlessBuf buf("<opencv_storage>", " ");
  std::istream in(&buf);
  EXPECT_REID_ERROR(reid::io::read_camera_xml(in, "cam"), "cam", 0,
                    "input larger than 16777216 bytes (XmlLimits::max_bytes; raise it to read more)");
  EXPECT_LT(buf.delivered(), (std::uint64_t{16} << 20) + (1u << 17));
}

// -- item 3: a path with an embedded NUL is refused by every function of io/ that opens a file

TEST(IoPaths, EmbeddedNulIsRefusedByEveryFunctionThatOpensAFile) {
  TempDir d("nul");
  const auto with_nul = [&](const std::string& name) { return (d.path() / (name + std::string(1, '\0') + ".evil")); };
  const std::string gallery = reid::io::serialize_gallery(random_gallery<FloatGallery>(8, 2, 1), "sift");
  // Valid files under the shorter names: opening those instead would succeed silently.
  write_all(d.path() / "good.reidgal", gallery);
  write_all(d.path() / "j.txt", utk_row());
  write_all(d.path() / "l.txt", "s01_e01\nwalk: 1 2\n");
  write_all(d.path() / "u.csv", kUcalHeader + ucal_row());
  write_all(
      d.path() / "c.csv",
      "file,person_id,image_index,view_assumed,n_views_of_person,width,height\nimages/0001_001.jpg,1,1,1,2,40,100\n");
  write_all(
      d.path() / "v.csv",
      "file,person_id,cam,original_folder,viewpoint_angle_deg,width,height\nimages/000_45_1.bmp,0,1,cam_a,45,48,128\n");
  write_all(
      d.path() / "cam.xml",
      "<opencv_storage><intrinsic type_id=\"opencv-matrix\"><rows>3</rows><cols>3</cols><dt>d</dt><data>525 0 320 "
      "0 525 240 0 0 1</data></intrinsic><R type_id=\"opencv-matrix\"><rows>3</rows><cols>3</cols><dt>d</dt>"
      "<data>1 0 0 0 1 0 0 0 1</data></R><t type_id=\"opencv-matrix\"><rows>3</rows><cols>1</cols><dt>d</dt>"
      "<data>0 0 0</data></t></opencv_storage>");
  ASSERT_NO_THROW((void)reid::io::read_camera_xml(d.path() / "cam.xml"));
  const std::string what = "the path holds a NUL byte at offset";
  const auto check = [&](const std::string& name, const std::function<void()>& f) {
    SCOPED_TRACE(name);
    const fs::path p = with_nul(name);
    expect_error(f, reid::io::detail::path_text(p), 0, what);
  };
  check("good.reidgal", [&] { (void)reid::io::load_gallery<float, reid::KinectV1>(with_nul("good.reidgal"), "sift"); });
  check("good.reidgal", [&] { (void)reid::io::inspect_gallery_file(with_nul("good.reidgal")); });
  check("good.reidgal", [&] { reid::io::save_gallery(with_nul("good.reidgal"), FloatGallery{}, "sift"); });
  check("j.txt", [&] { (void)reid::io::read_utkinect_joints(with_nul("j.txt")); });
  check("l.txt", [&] { (void)reid::io::read_utkinect_labels(with_nul("l.txt")); });
  check("u.csv", [&] { (void)reid::io::read_ucalgary_positions(with_nul("u.csv")); });
  check("c.csv", [&] { (void)reid::io::read_caviar_manifest(with_nul("c.csv")); });
  check("v.csv", [&] { (void)reid::io::read_viper_manifest(with_nul("v.csv")); });
  check("cam.xml", [&] { (void)reid::io::read_camera_xml(with_nul("cam.xml")); });
  check("x", [&] { (void)reid::io::open_input(with_nul("x")); });
  EXPECT_EQ(read_all(d.path() / "good.reidgal"), gallery);  // the save did not write the shorter path
  EXPECT_EQ(reid::io::detail::path_text(with_nul("a")).substr(d.path().string().size()), "/a\\x00.evil");
}

// -- item 4: save_gallery writes an exclusive temporary, follows no link, reports the real cause

TEST(GallerySave, FailedRenameReportsTheOperatingSystemsReason) {
  TempDir d("rename");
  const fs::path p = d.path() / "g.reidgal";
  fs::create_directories(p / "occupied");  // a non-empty directory where the file should go
  try {
    reid::io::save_gallery(p, random_gallery<FloatGallery>(8, 2, 1), "sift");
    ADD_FAILURE() << "saved over a directory";
  } catch (const reid::Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.file(), p.string());
    EXPECT_NE(msg.find("cannot replace the file"), std::string::npos) << msg;
    const std::string reason = ": " + std::system_category().message(EISDIR);  // not ": Success"
    ASSERT_GT(msg.size(), reason.size());
    EXPECT_EQ(msg.substr(msg.size() - reason.size()), reason) << msg;
  }
  EXPECT_EQ(d.names(), std::vector<std::string>{"g.reidgal"});  // the temporary was removed
}

TEST(GallerySave, PlantedTmpSymlinkIsNotWrittenThrough) {
  TempDir d("symlink");
  const fs::path p = d.path() / "g.reidgal";
  write_all(d.path() / "victim", "precious");
  fs::create_symlink(d.path() / "victim", p.string() + ".tmp");
  const FloatGallery g = random_gallery<FloatGallery>(8, 2, 1);
  reid::io::save_gallery(p, g, "sift");
  EXPECT_EQ(read_all(d.path() / "victim"), "precious");
  EXPECT_TRUE(fs::is_symlink(p.string() + ".tmp"));
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(p)));
  expect_same_scores(g, reid::io::load_gallery<float, reid::KinectV1>(p, "sift"), 8, 1);
  EXPECT_EQ(d.names(), (std::vector<std::string>{"g.reidgal", "g.reidgal.tmp", "victim"}));
}

TEST(GallerySave, StaleTmpDirectoryDoesNotBlockSaving) {
  TempDir d("stale");
  const fs::path p = d.path() / "g.reidgal";
  fs::create_directories(p.string() + ".tmp");
  const FloatGallery g = random_gallery<FloatGallery>(8, 2, 1);
  reid::io::save_gallery(p, g, "sift");
  reid::io::save_gallery(p, g, "sift");  // and again, over the first
  expect_same_scores(g, reid::io::load_gallery<float, reid::KinectV1>(p, "sift"), 8, 2);
  EXPECT_EQ(d.names(), (std::vector<std::string>{"g.reidgal", "g.reidgal.tmp"}));
}

TEST(GallerySave, SymlinkAtThePathIsReplacedNotFollowed) {
  TempDir d("link_at_path");
  const fs::path p = d.path() / "g.reidgal";
  write_all(d.path() / "victim", "precious");
  fs::create_symlink(d.path() / "victim", p);
  reid::io::save_gallery(p, FloatGallery{}, "sift");
  EXPECT_EQ(read_all(d.path() / "victim"), "precious");
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(p)));
}

// A write that fails (here: over RLIMIT_FSIZE, in a child process) names the reason and leaves
// neither the temporary nor a truncated file behind.
TEST(GallerySaveDeathTest, WriteErrorNamesTheReasonAndRemovesTheTemporary) {
  TempDir d("write_error");
  const fs::path p = d.path() / "g.reidgal";
  write_all(p, "old content");
  const FloatGallery g = random_gallery<FloatGallery>(16, 4, 2);
  const auto child = [&] {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{64, 64};
    if (setrlimit(RLIMIT_FSIZE, &lim) != 0) std::_Exit(3);
    try {
      reid::io::save_gallery(p, g, "sift");
    } catch (const reid::Error& e) {
      const std::string msg = e.what();
      const bool named = msg.find("write to ") != std::string::npos &&
                         msg.find(std::system_category().message(EFBIG)) != std::string::npos;
      std::_Exit(named ? 0 : 1);
    } catch (...) {
      std::_Exit(2);
    }
    std::_Exit(4);
  };
  EXPECT_EXIT(child(), ::testing::ExitedWithCode(0), "");
  EXPECT_EQ(read_all(p), "old content");
  EXPECT_EQ(d.names(), std::vector<std::string>{"g.reidgal"});
}

TEST(GallerySave, MissingFolderNamesTheTemporaryAndTheReason) {
  const fs::path p = reid::test::tmp_dir() / "reid_no_such_dir" / "g.bin";
  EXPECT_REID_ERROR(reid::io::save_gallery(p, FloatGallery{}, "sift"), p.string(), 0,
                    std::system_category().message(ENOENT));
}

// -- item 5: min_common_joints is range-checked; a refused enrolment is an error, not a drop

TEST(GalleryFile, MinCommonJointsOutsideOneToTheJointCountIsRefused) {
  constexpr std::size_t kMinOffset = kIdsOffset - 4;
  for (const std::int32_t bad : {0, -1, 21, std::numeric_limits<std::int32_t>::min()}) {
    std::string b = small_gallery_bytes();
    const auto u = static_cast<std::uint32_t>(bad);
    for (int i = 0; i < 4; ++i)
      b[kMinOffset + static_cast<std::size_t>(i)] = static_cast<char>(static_cast<std::uint8_t>(u >> (8 * i)));
    EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(resealed(b), "sift", -1, "g.bin")), "g.bin", 0,
                      "min_common_joints " + std::to_string(bad) + " outside 1..20 (the joint count)");
  }
  for (const int good : {1, 20}) {
    FloatGallery::Setting s;
    s.min_common_joints = good;
    const FloatGallery g(s);
    EXPECT_EQ((reid::io::parse_gallery<float, reid::KinectV1>(reid::io::serialize_gallery(g, "sift"), "sift"))
                  .setting()
                  .min_common_joints,
              good);
  }
  FloatGallery::Setting s;
  s.min_common_joints = 0;
  EXPECT_REID_ERROR(reid::io::serialize_gallery(FloatGallery(s), "sift", "g.bin"), "g.bin", 0,
                    "Setting::min_common_joints 0 outside 1..20 (the joint count); refusing to save");
}

TEST(GalleryFile, RefusedEnrolmentIsAnErrorNamingTheFileTheSignatureAndTheReason) {
  FloatGallery g;
  std::mt19937 rng(2);
  ASSERT_EQ(g.enrol(1, random_signature<float, reid::KinectV1>(rng, 4, 1u)), reid::Status::kOk);
  EXPECT_REID_ERROR(
      reid::io::detail::enrol_loaded(g, 7, random_signature<float, reid::KinectV1>(rng, 8, 3u), 3, "g.bin"), "g.bin", 0,
      "signature 3 (identity 7) was refused by the gallery: descriptor or signature lengths differ");
  EXPECT_EQ(g.size(), 1u);
}

// ---- regressions: inputs the fuzzers (fuzz/) found ------------------------------------------------

// fuzz_gallery_file: a file of an empty gallery claiming dims 8 loaded, but saved back with dims 0
// (a Gallery without signatures has no row length), breaking load(save(g)) == g byte for byte.
TEST(FuzzRegression, EmptyGalleryClaimingNonZeroDimsIsRefused) {
  std::string b = reid::io::detail::serialize_gallery_v1(FloatGallery{}, "sift");
  b[kDimsOffset] = '\x08';
  EXPECT_REID_ERROR((reid::io::parse_gallery<float, reid::KinectV1>(resealed(b), "sift", -1, "g.bin")), "g.bin", 0,
                    "dims 8 in an empty gallery (expected 0)");
}

}  // namespace
