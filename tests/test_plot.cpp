// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string>
#include <vector>

#include "reid/eval/cmc.hpp"
#include "reid/opencv/plot.hpp"
#include "support/splitmix.hpp"
#include "test_support.hpp"

namespace {

using reid::eval::MethodResult;

using Rng = reid::test::SplitMix64;

/// A method whose per-identity scores are uniform noise, the truth's lowered by `signal`:
/// signal 0 is a random ranking (nAUC about 0.5), large signal near-perfect.
MethodResult synthetic_method(const std::string& name, double signal, std::size_t identities, std::uint64_t seed) {
  Rng rng{seed};
  std::vector<reid::eval::Query> qs;
  for (std::size_t p = 0; p < 40 * identities; ++p) {
    reid::eval::Query q;
    q.truth = static_cast<reid::IdentityId>(p % identities);
    for (std::size_t i = 0; i < identities; ++i) {
      q.scores.ids.push_back(static_cast<reid::IdentityId>(i));
      const double d = rng.uniform() - (static_cast<reid::IdentityId>(i) == q.truth ? signal : 0.0);
      q.scores.scores.push_back(static_cast<float>(d));
    }
    qs.push_back(std::move(q));
  }
  MethodResult m;
  m.method = name;
  m.dataset = "synthetic";
  m.cmc = reid::eval::cmc(qs);
  return m;
}

/// A method with a constant CMC at `rate` over `n` ranks.
MethodResult flat_method(const std::string& name, double rate, std::size_t n) {
  MethodResult m;
  m.method = name;
  m.cmc.curve.assign(n, rate);
  m.cmc.rank1 = rate;
  m.cmc.nauc = rate;
  return m;
}

std::vector<MethodResult> paper_like_methods() {
  return {synthetic_method("SIFT", 0.9, 50, 1), synthetic_method("BRIEF", 0.6, 50, 2),
          synthetic_method("ORB", 0.45, 50, 3), synthetic_method("SURF", 0.25, 50, 4),
          synthetic_method("FREAK", 0.0, 50, 5)};
}

std::string tmp_path(const std::string& name) { return (reid::test::tmp_dir() / name).string(); }

/// Pixels within `tol` (per channel) of `colour`.
std::vector<cv::Point> pixels_near(const cv::Mat& img, const cv::Scalar& colour, int tol, cv::Rect region) {
  std::vector<cv::Point> out;
  for (int y = region.y; y < region.y + region.height; ++y)
    for (int x = region.x; x < region.x + region.width; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      bool near = true;
      for (int c = 0; c < 3; ++c) near = near && std::abs(static_cast<int>(p[c]) - static_cast<int>(colour[c])) <= tol;
      if (near) out.push_back({x, y});
    }
  return out;
}

double median_row(std::vector<cv::Point> pts) {
  std::nth_element(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(pts.size() / 2), pts.end(),
                   [](const cv::Point& a, const cv::Point& b) { return a.y < b.y; });
  return pts[pts.size() / 2].y;
}

TEST(PlotCmc, WritesAPngThatReadsBackWithTheRequestedSize) {
  const auto methods = paper_like_methods();
  for (const auto& [w, h] : {std::pair{800, 600}, std::pair{640, 480}, std::pair{1200, 500}}) {
    const std::string path = tmp_path("plot_size_" + std::to_string(w) + "x" + std::to_string(h) + ".png");
    reid::opencv::PlotSetting s;
    s.width = w;
    s.height = h;
    reid::opencv::write_cmc_plot(path, methods, s);
    const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty()) << path;
    EXPECT_EQ(img.cols, w);
    EXPECT_EQ(img.rows, h);
    std::filesystem::remove(path);
  }
}

TEST(PlotCmc, WritesExactlyTheRenderedImage) {
  const auto methods = paper_like_methods();
  const std::string path = tmp_path("plot_same.png");
  reid::opencv::write_cmc_plot(path, methods);
  const cv::Mat read = cv::imread(path, cv::IMREAD_COLOR);
  const cv::Mat rendered = reid::opencv::render_cmc_plot(methods);
  ASSERT_EQ(read.size(), rendered.size());
  EXPECT_EQ(cv::norm(read, rendered, cv::NORM_INF), 0.0);
  std::filesystem::remove(path);
}

TEST(PlotCmc, IsNotBlankAndDrawsEveryCurveInItsColour) {
  const auto methods = paper_like_methods();
  const cv::Mat img = reid::opencv::render_cmc_plot(methods);
  std::set<std::uint32_t> colours;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      colours.insert(static_cast<std::uint32_t>(p[0]) << 16 | static_cast<std::uint32_t>(p[1]) << 8 | p[2]);
    }
  EXPECT_GT(colours.size(), 2 * methods.size() + 2);  // white, black, grid grey, curves and their anti-aliasing
  const cv::Rect all(0, 0, img.cols, img.rows);
  for (std::size_t i = 0; i < methods.size(); ++i)
    EXPECT_GT(pixels_near(img, reid::opencv::cmc_plot_colour(i), 12, all).size(), 300u) << methods[i].method;
}

TEST(PlotCmc, CurvesSitAtTheirRatesOnALinearYAxis) {
  // Flat curves at 90 %, 60 % and 30 %: the 60 % curve lies midway between the other two, and
  // higher rates are drawn higher. Measured left of the legend, which sits lower right.
  const std::vector<MethodResult> methods = {flat_method("high", 0.9, 20), flat_method("mid", 0.6, 20),
                                             flat_method("low", 0.3, 20)};
  const cv::Mat img = reid::opencv::render_cmc_plot(methods);
  const cv::Rect band(img.cols / 5, 0, img.cols / 4, img.rows);
  std::vector<double> rows;
  for (std::size_t i = 0; i < methods.size(); ++i) {
    const auto pts = pixels_near(img, reid::opencv::cmc_plot_colour(i), 12, band);
    ASSERT_GT(pts.size(), 50u) << methods[i].method;
    rows.push_back(median_row(pts));
  }
  EXPECT_LT(rows[0], rows[1]);
  EXPECT_LT(rows[1], rows[2]);
  EXPECT_NEAR(rows[1], (rows[0] + rows[2]) / 2.0, 2.0);
}

TEST(PlotCmc, DrawsTheWholeCurveAcrossTheXAxisUpToMaxRank) {
  // A flat curve spans (almost) the full plot width; with max_rank = half its length it still
  // spans the full width, and the image stays the requested size.
  for (int max_rank : {0, 10}) {
    reid::opencv::PlotSetting s;
    s.max_rank = max_rank;
    const cv::Mat img = reid::opencv::render_cmc_plot({flat_method("m", 0.5, 20)}, s);
    ASSERT_EQ(img.cols, s.width);
    const auto pts = pixels_near(img, reid::opencv::cmc_plot_colour(0), 12, cv::Rect(0, 0, img.cols / 2, img.rows));
    ASSERT_FALSE(pts.empty());
    int min_x = img.cols;
    for (const auto& p : pts) min_x = std::min(min_x, p.x);
    EXPECT_LT(min_x, img.cols / 6) << "max_rank " << max_rank;
  }
}

TEST(PlotCmc, SurvivesDegenerateCurves) {
  std::vector<MethodResult> methods = {flat_method("one rank", 1.0, 1), flat_method("empty", 0.0, 0),
                                       flat_method("with NaN", 0.5, 5),
                                       flat_method(std::string("odd\tname \xC3\xBC\x01"), 0.2, 3)};
  methods[2].cmc.curve[2] = std::numeric_limits<double>::quiet_NaN();
  methods[2].cmc.nauc = std::numeric_limits<double>::quiet_NaN();
  for (int max_rank : {0, 1, 3, 100}) {
    reid::opencv::PlotSetting s;
    s.max_rank = max_rank;
    s.width = reid::opencv::PlotSetting::kMinWidth;
    s.height = reid::opencv::PlotSetting::kMinHeight;
    const cv::Mat img = reid::opencv::render_cmc_plot(methods, s);
    EXPECT_EQ(img.size(), cv::Size(s.width, s.height));
  }
  const std::string path = tmp_path("plot_degenerate.png");
  reid::opencv::write_cmc_plot(path, {flat_method("one rank", 1.0, 1)});
  EXPECT_FALSE(cv::imread(path).empty());
  std::filesystem::remove(path);
}

template <class F>
void expect_error_naming(const std::string& path, F write) {
  try {
    write();
    ADD_FAILURE() << "no reid::Error for " << path;
  } catch (const reid::Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(PlotCmc, ThrowsAnErrorNamingThePathOnAnEmptyMethodList) {
  const std::string path = tmp_path("plot_empty.png");
  expect_error_naming(path, [&] { reid::opencv::write_cmc_plot(path, {}); });
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(PlotCmc, ThrowsAnErrorNamingThePathWhenItCannotWrite) {
  const auto methods = paper_like_methods();
  for (const std::string& path : {tmp_path("no_such_dir_for_plots/cmc.png"), reid::test::tmp_dir().string()})
    expect_error_naming(path, [&] { reid::opencv::write_cmc_plot(path, methods); });
}

TEST(PlotCmc, ThrowsAnErrorNamingThePathForATooSmallSize) {
  reid::opencv::PlotSetting s;
  s.width = 50;
  const std::string path = tmp_path("plot_small.png");
  expect_error_naming(path, [&] { reid::opencv::write_cmc_plot(path, paper_like_methods(), s); });
}

TEST(PlotCmc, WritesAPaperLikeFigureForInspection) {
  // Kept in the scratch folder (REID_TEST_TMP) so a person can look at it.
  const std::string path = tmp_path("cmc_example.png");
  reid::opencv::PlotSetting s;
  s.title = "CMC - synthetic gallery of 50 identities";
  reid::opencv::write_cmc_plot(path, paper_like_methods(), s);
  EXPECT_FALSE(cv::imread(path).empty());
}

}  // namespace
