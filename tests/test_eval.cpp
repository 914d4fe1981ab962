// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "reid/eval/cmc.hpp"
#include "reid/eval/report.hpp"
#include "support/splitmix.hpp"
#include "test_support.hpp"

namespace {

using reid::IdentityId;
using reid::eval::Averaging;
using reid::eval::Query;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

using Rng = reid::test::SplitMix64;

/// A query over identities ids with the given scores.
Query make_query(IdentityId truth, std::vector<IdentityId> ids, std::vector<float> scores) {
  Query q;
  q.truth = truth;
  q.scores.ids = std::move(ids);
  q.scores.scores = std::move(scores);
  return q;
}

/// Gallery identities 100, 101, ... (not 0.., so an index is never mistaken for an id).
std::vector<IdentityId> gallery_ids(std::size_t n) {
  std::vector<IdentityId> ids(n);
  for (std::size_t i = 0; i < n; ++i) ids[i] = 100 + static_cast<IdentityId>(i);
  return ids;
}

/// A random query: scores drawn from few levels (many ties), with some NaN and +inf.
Query random_query(Rng& rng, std::size_t n) {
  std::vector<float> sc(n);
  for (float& v : sc) {
    const std::size_t u = rng.below(20);
    v = u == 0 ? kNaN : u == 1 ? kInf : static_cast<float>(rng.below(6));
  }
  return make_query(100 + static_cast<IdentityId>(rng.below(n)), gallery_ids(n), sc);
}

/// Oracle: sort all identities by (NaN last, score, truth after its equals) and read off the
/// truth's position. A different algorithm from rank_of's counting.
std::size_t naive_rank(const Query& q) {
  using Key = std::tuple<int, float, int>;
  std::vector<std::pair<Key, IdentityId>> order;
  for (std::size_t i = 0; i < q.scores.ids.size(); ++i) {
    const float s = q.scores.scores[i];
    const bool nan = std::isnan(s);
    order.push_back({Key{nan ? 1 : 0, nan ? 0.0f : s, q.scores.ids[i] == q.truth ? 1 : 0}, q.scores.ids[i]});
  }
  std::sort(order.begin(), order.end());
  for (std::size_t r = 0; r < order.size(); ++r)
    if (order[r].second == q.truth) return r + 1;
  return order.size() + 1;
}

/// Oracle of the CMC by its definition (SPS Sec. III): at rank k a probe is correct when its
/// truth is among the k best identities of the naive ordering; rates per subject, averaged.
std::vector<double> naive_cmc(const std::vector<Query>& qs, Averaging a) {
  std::size_t n = 0;
  for (const Query& q : qs) n = std::max(n, q.scores.ids.size());
  std::vector<double> curve(n, 0.0);
  std::map<IdentityId, std::vector<const Query*>> groups;
  if (a == Averaging::kPerSubject) {
    for (const Query& q : qs) groups[q.truth].push_back(&q);
  } else {
    for (const Query& q : qs) groups[0].push_back(&q);
  }
  for (std::size_t k = 1; k <= n; ++k) {
    double sum = 0;
    for (const auto& [id, members] : groups) {
      std::size_t hit = 0;
      for (const Query* q : members) hit += naive_rank(*q) <= std::min(k, q->scores.ids.size()) ? 1 : 0;
      sum += static_cast<double>(hit) / static_cast<double>(members.size());
    }
    curve[k - 1] = sum / static_cast<double>(groups.size());
  }
  return curve;
}

// ---- rank_of -----------------------------------------------------------------------------------

TEST(EvalRankOf, MatchesANaiveRankingOnRandomScores) {
  Rng rng{42};
  for (int trial = 0; trial < 2000; ++trial) {
    const Query q = random_query(rng, 1 + rng.below(12));
    ASSERT_EQ(reid::eval::rank_of(q), naive_rank(q)) << "trial " << trial;
  }
}

TEST(EvalRankOf, BestDistinctScoreIsRankOne) {
  EXPECT_EQ(reid::eval::rank_of(make_query(101, gallery_ids(3), {0.5f, 0.1f, 0.9f})), 1u);
  EXPECT_EQ(reid::eval::rank_of(make_query(102, gallery_ids(3), {0.5f, 0.1f, 0.9f})), 3u);
}

TEST(EvalRankOf, TiesArePessimisticTruthTiedWithTwoOthersAtTheBestScoreIsRankThree) {
  EXPECT_EQ(reid::eval::rank_of(make_query(101, gallery_ids(4), {0.2f, 0.2f, 0.2f, 0.7f})), 3u);
}

TEST(EvalRankOf, AProbeThatMatchedNobodyRanksLast) {
  EXPECT_EQ(reid::eval::rank_of(make_query(100, gallery_ids(5), std::vector<float>(5, kInf))), 5u);
}

TEST(EvalRankOf, NaNScoresCountAsWorst) {
  // Another identity's NaN is behind the truth; a NaN truth is behind everything.
  EXPECT_EQ(reid::eval::rank_of(make_query(101, gallery_ids(3), {kNaN, 0.4f, kNaN})), 1u);
  EXPECT_EQ(reid::eval::rank_of(make_query(101, gallery_ids(3), {kNaN, kNaN, 0.3f})), 3u);
  EXPECT_EQ(reid::eval::rank_of(make_query(101, gallery_ids(3), {kInf, kNaN, kInf})), 3u);
  // NaN is behind +inf.
  EXPECT_EQ(reid::eval::rank_of(make_query(100, gallery_ids(2), {kInf, kNaN})), 1u);
}

TEST(EvalRankOf, MissingScoresCountAsNaN) {
  EXPECT_EQ(reid::eval::rank_of(make_query(100, gallery_ids(3), {0.5f})), 1u);
  EXPECT_EQ(reid::eval::rank_of(make_query(102, gallery_ids(3), {0.5f})), 3u);
}

TEST(EvalRankOf, TruthAbsentFromTheGalleryIsNPlusOne) {
  EXPECT_EQ(reid::eval::rank_of(make_query(7, gallery_ids(4), {0.1f, 0.2f, 0.3f, 0.4f})), 5u);
  EXPECT_EQ(reid::eval::rank_of(make_query(7, {}, {})), 1u);  // N = 0: N + 1, never found
}

// ---- cmc -----------------------------------------------------------------------------------------

std::vector<Query> random_queries(Rng& rng, std::size_t count, std::size_t n) {
  std::vector<Query> qs;
  for (std::size_t i = 0; i < count; ++i) qs.push_back(random_query(rng, n));
  return qs;
}

TEST(Cmc, MatchesTheDefinitionOnRandomQueries) {
  Rng rng{7};
  for (int trial = 0; trial < 50; ++trial) {
    const auto qs = random_queries(rng, 1 + rng.below(40), 1 + rng.below(15));
    for (Averaging a : {Averaging::kPerSubject, Averaging::kPerQuery}) {
      const auto c = reid::eval::cmc(qs, a);
      const auto oracle = naive_cmc(qs, a);
      ASSERT_EQ(c.curve.size(), oracle.size());
      for (std::size_t k = 0; k < oracle.size(); ++k) EXPECT_NEAR(c.curve[k], oracle[k], 1e-12) << "rank " << k + 1;
    }
  }
}

TEST(Cmc, IsMonotoneNonDecreasingAndEndsAtOneWhenEveryTruthIsInTheGallery) {
  Rng rng{11};
  for (int trial = 0; trial < 50; ++trial) {
    const auto qs = random_queries(rng, 1 + rng.below(60), 1 + rng.below(20));
    for (Averaging a : {Averaging::kPerSubject, Averaging::kPerQuery}) {
      const auto c = reid::eval::cmc(qs, a);
      ASSERT_FALSE(c.curve.empty());
      for (std::size_t k = 1; k < c.curve.size(); ++k) EXPECT_LE(c.curve[k - 1], c.curve[k]);
      for (double v : c.curve) {
        EXPECT_GE(v, 0.0);
        EXPECT_LE(v, 1.0);
      }
      EXPECT_EQ(c.curve.back(), 1.0);
    }
  }
}

TEST(Cmc, Rank1IsTheFirstPointAndNaucIsTheMeanOfTheCurve) {
  Rng rng{13};
  const auto qs = random_queries(rng, 80, 12);
  for (Averaging a : {Averaging::kPerSubject, Averaging::kPerQuery}) {
    const auto c = reid::eval::cmc(qs, a);
    ASSERT_EQ(c.curve.size(), 12u);
    EXPECT_EQ(c.rank1, c.curve[0]);
    const double mean = std::accumulate(c.curve.begin(), c.curve.end(), 0.0) / static_cast<double>(c.curve.size());
    EXPECT_NEAR(c.nauc, mean, 1e-15);
    EXPECT_EQ(c.queries, qs.size());
    std::set<IdentityId> truths;
    for (const Query& q : qs) truths.insert(q.truth);
    EXPECT_EQ(c.subjects, truths.size());
  }
}

TEST(Cmc, PerSubjectAndPerQueryDifferOnUnbalancedSubjects) {
  // Subject A (100): 3 probes, all right at rank 1. Subject B (101): 1 probe, at rank 2.
  const auto ids = gallery_ids(2);
  std::vector<Query> qs(3, make_query(100, ids, {0.1f, 0.9f}));
  qs.push_back(make_query(101, ids, {0.1f, 0.9f}));
  const auto per_query = reid::eval::cmc(qs, Averaging::kPerQuery);
  const auto per_subject = reid::eval::cmc(qs, Averaging::kPerSubject);
  EXPECT_DOUBLE_EQ(per_query.rank1, 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(per_subject.rank1, (1.0 + 0.0) / 2.0);
  EXPECT_DOUBLE_EQ(per_query.nauc, (3.0 / 4.0 + 1.0) / 2.0);
  EXPECT_DOUBLE_EQ(per_subject.nauc, (0.5 + 1.0) / 2.0);
  EXPECT_EQ(per_subject.subjects, 2u);
  EXPECT_EQ(per_subject.queries, 4u);
}

TEST(Cmc, DefaultAveragingIsPerSubject) {
  Rng rng{17};
  const auto qs = random_queries(rng, 30, 6);
  EXPECT_EQ(reid::eval::cmc(qs).curve, reid::eval::cmc(qs, Averaging::kPerSubject).curve);
}

TEST(Cmc, RandomScoresGiveANaucNearOneHalfLikeFreakInTheSpsPaper) {
  // A random ranking finds the truth uniformly in 1..N, so E[nAUC] = (N+1)/(2N).
  Rng rng{19};
  const std::size_t n = 50;
  std::vector<Query> qs;
  for (int i = 0; i < 20000; ++i) {
    std::vector<float> sc(n);
    for (float& v : sc) v = static_cast<float>(rng.next() >> 40);
    qs.push_back(make_query(100 + static_cast<IdentityId>(rng.below(n)), gallery_ids(n), sc));
  }
  const auto c = reid::eval::cmc(qs, Averaging::kPerQuery);
  EXPECT_NEAR(c.nauc, static_cast<double>(n + 1) / static_cast<double>(2 * n), 0.01);
  EXPECT_NEAR(c.rank1, 1.0 / static_cast<double>(n), 0.005);
}

TEST(Cmc, EmptyInputGivesAnEmptyCurveAndZeros) {
  const auto c = reid::eval::cmc({});
  EXPECT_TRUE(c.curve.empty());
  EXPECT_EQ(c.rank1, 0.0);
  EXPECT_EQ(c.nauc, 0.0);
  EXPECT_EQ(c.queries, 0u);
  EXPECT_EQ(c.subjects, 0u);
}

TEST(Cmc, OnlyEmptyGalleriesGiveAnEmptyCurve) {
  const auto c = reid::eval::cmc({make_query(1, {}, {})});
  EXPECT_TRUE(c.curve.empty());
  EXPECT_EQ(c.rank1, 0.0);
  EXPECT_EQ(c.queries, 1u);
  EXPECT_EQ(c.subjects, 1u);
}

TEST(Cmc, TruthAbsentFromTheGalleryIsNeverFound) {
  const auto ids = gallery_ids(3);
  const std::vector<Query> qs = {make_query(100, ids, {0.1f, 0.2f, 0.3f}), make_query(5, ids, {0.1f, 0.2f, 0.3f})};
  const auto c = reid::eval::cmc(qs, Averaging::kPerQuery);
  EXPECT_EQ(c.curve, (std::vector<double>{0.5, 0.5, 0.5}));
}

TEST(Cmc, DifferentGallerySizesUseTheLargestAndSaturate) {
  // Probe 1 in a 4-identity gallery at rank 3; probe 2 in a 2-identity gallery at rank 2;
  // probe 3's empty gallery never finds it (the aggregators return empty scores on failure).
  const std::vector<Query> qs = {make_query(102, gallery_ids(4), {0.1f, 0.2f, 0.3f, 0.4f}),
                                 make_query(101, gallery_ids(2), {0.1f, 0.2f}), make_query(100, {}, {})};
  const auto c = reid::eval::cmc(qs, Averaging::kPerQuery);
  EXPECT_EQ(c.curve, (std::vector<double>{0.0, 1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0}));
}

TEST(Cmc, R1MultiIsThePerSubjectRank1OfTheSequencesAndNaNWhenEmpty) {
  EXPECT_TRUE(std::isnan(reid::eval::r1_multi({})));
  Rng rng{23};
  const auto qs = random_queries(rng, 25, 8);
  EXPECT_EQ(reid::eval::r1_multi(qs), reid::eval::cmc(qs, Averaging::kPerSubject).rank1);
}

// ---- a tiny JSON reader (test-side oracle for the emitter) ----------------------------------------

struct Json {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject } type = Type::kNull;
  bool b = false;
  double num = 0;
  std::string str;
  std::vector<Json> arr;
  std::vector<std::pair<std::string, Json>> obj;

  [[nodiscard]] const Json* find(const std::string& key) const {
    for (const auto& [k, v] : obj)
      if (k == key) return &v;
    return nullptr;
  }
};

/// Strict RFC 8259 reader; throws std::runtime_error on anything malformed.
class JsonReader {
 public:
  explicit JsonReader(std::string text) : s_(std::move(text)) {}
  Json parse() {
    Json v = value();
    ws();
    if (i_ != s_.size()) fail("trailing characters");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("json: " + why + " at offset " + std::to_string(i_));
  }
  void ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\r' || s_[i_] == '\t')) ++i_;
  }
  char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
  void expect(char c) {
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++i_;
  }
  bool literal(const char* w) {
    const std::string word(w);
    if (s_.compare(i_, word.size(), word) != 0) return false;
    i_ += word.size();
    return true;
  }
  Json value() {
    ws();
    Json v;
    const char c = peek();
    if (c == '{') {
      v.type = Json::Type::kObject;
      ++i_;
      ws();
      if (peek() == '}') {
        ++i_;
        return v;
      }
      for (;;) {
        ws();
        std::string k = string();
        ws();
        expect(':');
        v.obj.emplace_back(std::move(k), value());
        ws();
        if (peek() == ',') {
          ++i_;
          continue;
        }
        expect('}');
        return v;
      }
    }
    if (c == '[') {
      v.type = Json::Type::kArray;
      ++i_;
      ws();
      if (peek() == ']') {
        ++i_;
        return v;
      }
      for (;;) {
        v.arr.push_back(value());
        ws();
        if (peek() == ',') {
          ++i_;
          continue;
        }
        expect(']');
        return v;
      }
    }
    if (c == '"') {
      v.type = Json::Type::kString;
      v.str = string();
      return v;
    }
    if (literal("null")) return v;
    if (literal("true")) {
      v.type = Json::Type::kBool;
      v.b = true;
      return v;
    }
    if (literal("false")) {
      v.type = Json::Type::kBool;
      return v;
    }
    return number();
  }
  Json number() {
    // -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?
    const std::size_t start = i_;
    const auto digits = [&] {
      const std::size_t d = i_;
      while (std::isdigit(static_cast<unsigned char>(peek()))) ++i_;
      if (i_ == d) fail("expected a digit");
    };
    if (peek() == '-') ++i_;
    if (peek() == '0') {
      ++i_;
    } else {
      digits();
    }
    if (peek() == '.') {
      ++i_;
      digits();
    }
    if (peek() == 'e' || peek() == 'E') {
      ++i_;
      if (peek() == '+' || peek() == '-') ++i_;
      digits();
    }
    Json v;
    v.type = Json::Type::kNumber;
    std::istringstream is(s_.substr(start, i_ - start));
    is.imbue(std::locale::classic());
    is >> v.num;
    return v;
  }
  std::string string() {
    expect('"');
    std::string out;
    for (;;) {
      if (i_ >= s_.size()) fail("unterminated string");
      const auto c = static_cast<unsigned char>(s_[i_++]);
      if (c == '"') return out;
      if (c < 0x20) fail("raw control character in string");
      if (c != '\\') {
        out += static_cast<char>(c);
        continue;
      }
      const char e = s_[i_++];
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          if (i_ + 4 > s_.size()) fail("short \\u escape");
          const unsigned long cp = std::stoul(s_.substr(i_, 4), nullptr, 16);
          i_ += 4;
          if (cp >= 0x80) fail("test reader handles only ASCII \\u escapes");
          out += static_cast<char>(cp);
          break;
        }
        default:
          fail("bad escape");
      }
    }
  }
  std::string s_;
  std::size_t i_ = 0;
};

/// RFC 4180 reader: rows of fields; throws on a malformed quoted field.
std::vector<std::vector<std::string>> read_csv(const std::string& s) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, any = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < s.size() && s[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field += c;
      }
      continue;
    }
    any = true;
    if (c == '"') {
      if (!field.empty()) throw std::runtime_error("csv: quote inside an unquoted field");
      quoted = true;
    } else if (c == ',') {
      row.push_back(std::move(field));
      field.clear();
    } else if (c == '\n') {
      row.push_back(std::move(field));
      field.clear();
      rows.push_back(std::move(row));
      row.clear();
      any = false;
    } else {
      field += c;
    }
  }
  if (quoted) throw std::runtime_error("csv: unterminated quote");
  if (any) throw std::runtime_error("csv: last line has no line end");
  return rows;
}

// ---- reports -------------------------------------------------------------------------------------

/// Two methods with hand-made CMCs; the second has awkward names and no R1-Multi.
std::vector<reid::eval::MethodResult> sample_results() {
  const auto ids = gallery_ids(3);
  std::vector<Query> frames = {make_query(100, ids, {0.1f, 0.5f, 0.9f}), make_query(100, ids, {0.4f, 0.2f, 0.9f}),
                               make_query(101, ids, {0.3f, 0.1f, 0.2f}), make_query(102, ids, {0.9f, 0.8f, 0.1f})};
  reid::eval::MethodResult a;
  a.method = "SIFT";
  a.dataset = "BIWI RGBD-ID";
  a.cmc = reid::eval::cmc(frames, Averaging::kPerSubject);
  a.cmc_per_query = reid::eval::cmc(frames, Averaging::kPerQuery);
  a.r1_multi = reid::eval::r1_multi({make_query(100, ids, {0.1f, 0.5f, 0.9f})});
  a.probes = frames.size();
  a.sequences = 1;
  a.extraction_ms_per_frame = 185.45;
  a.matching_ms_per_frame = 0.00045;
  a.notes = {{"joint_policy", "tj"}, {"aggregator", "vote"}};

  reid::eval::MethodResult b = a;
  b.method = "ORB, \"fast\" \\ v2\n\ttab\x01\x1f end";
  b.dataset = "IAS-Lab, \"A\"";
  b.r1_multi = std::numeric_limits<double>::quiet_NaN();
  b.extraction_ms_per_frame = std::numeric_limits<double>::infinity();
  b.matching_ms_per_frame = 1.0 / 3.0;
  b.notes = {{"quote\"key", "back\\slash"}};
  return {a, b};
}

TEST(ReportJson, ParsesBackWithEveryRequiredKeyAndTheSameValues) {
  const auto results = sample_results();
  const Json root = JsonReader(reid::eval::to_json(results)).parse();
  ASSERT_EQ(root.type, Json::Type::kArray);
  ASSERT_EQ(root.arr.size(), results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    const Json& o = root.arr[i];
    const auto& r = results[i];
    ASSERT_EQ(o.type, Json::Type::kObject);
    for (const char* key : {"method", "dataset", "rank1", "nauc", "r1_multi", "cmc", "probes",
                            "extraction_ms_per_frame", "matching_ms_per_frame", "rank1_per_query", "nauc_per_query",
                            "cmc_per_query", "sequences", "subjects", "notes"})
      ASSERT_NE(o.find(key), nullptr) << key;
    EXPECT_EQ(o.find("method")->str, r.method);
    EXPECT_EQ(o.find("dataset")->str, r.dataset);
    // Numbers read back to exactly the same doubles.
    EXPECT_EQ(o.find("rank1")->num, r.cmc.rank1);
    EXPECT_EQ(o.find("nauc")->num, r.cmc.nauc);
    EXPECT_EQ(o.find("rank1_per_query")->num, r.cmc_per_query.rank1);
    EXPECT_EQ(o.find("nauc_per_query")->num, r.cmc_per_query.nauc);
    EXPECT_EQ(o.find("matching_ms_per_frame")->num, r.matching_ms_per_frame);
    EXPECT_EQ(o.find("probes")->num, static_cast<double>(r.probes));
    EXPECT_EQ(o.find("sequences")->num, static_cast<double>(r.sequences));
    EXPECT_EQ(o.find("subjects")->num, static_cast<double>(r.cmc.subjects));
    for (const auto& [key, curve] :
         {std::pair{"cmc", &r.cmc.curve}, std::pair{"cmc_per_query", &r.cmc_per_query.curve}}) {
      const Json& c = *o.find(key);
      ASSERT_EQ(c.type, Json::Type::kArray);
      ASSERT_EQ(c.arr.size(), curve->size());
      for (std::size_t k = 0; k < curve->size(); ++k) EXPECT_EQ(c.arr[k].num, (*curve)[k]);
    }
    const Json& notes = *o.find("notes");
    ASSERT_EQ(notes.type, Json::Type::kObject);
    ASSERT_EQ(notes.obj.size(), r.notes.size());
    for (std::size_t k = 0; k < r.notes.size(); ++k) {
      EXPECT_EQ(notes.obj[k].first, r.notes[k].first);
      EXPECT_EQ(notes.obj[k].second.str, r.notes[k].second);
    }
  }
  EXPECT_EQ(root.arr[0].find("r1_multi")->num, 1.0);
  EXPECT_EQ(root.arr[0].find("extraction_ms_per_frame")->num, 185.45);
}

TEST(ReportJson, EscapesQuotesBackslashesAndControlCharacters) {
  const std::string json = reid::eval::to_json(sample_results());
  EXPECT_NE(json.find(R"("ORB, \"fast\" \\ v2\n\ttab\u0001\u001f end")"), std::string::npos) << json;
  // No raw control character except the layout's newlines survives.
  for (const char c : json) EXPECT_TRUE(static_cast<unsigned char>(c) >= 0x20 || c == '\n') << static_cast<int>(c);
}

TEST(ReportJson, WritesNaNAndInfinityAsNull) {
  const Json root = JsonReader(reid::eval::to_json(sample_results())).parse();
  EXPECT_EQ(root.arr[1].find("r1_multi")->type, Json::Type::kNull);
  EXPECT_EQ(root.arr[1].find("extraction_ms_per_frame")->type, Json::Type::kNull);
  EXPECT_EQ(root.arr[0].find("r1_multi")->type, Json::Type::kNumber);
}

TEST(ReportJson, KeepsEnoughDigitsThatNumbersReadBackExactly) {
  reid::eval::MethodResult r;
  r.method = "m";
  r.cmc.curve = {0.1, 1.0 / 3.0, 1e-300, 0.999999999999};
  reid::detail::finish_cmc(r.cmc);
  r.matching_ms_per_frame = 4.5e-7;
  const Json root = JsonReader(reid::eval::to_json({r})).parse();
  const Json& c = *root.arr[0].find("cmc");
  for (std::size_t k = 0; k < r.cmc.curve.size(); ++k) EXPECT_EQ(c.arr[k].num, r.cmc.curve[k]);
  EXPECT_EQ(root.arr[0].find("matching_ms_per_frame")->num, 4.5e-7);
}

TEST(ReportJson, EmptyListIsAnEmptyArray) {
  const Json root = JsonReader(reid::eval::to_json({})).parse();
  EXPECT_EQ(root.type, Json::Type::kArray);
  EXPECT_TRUE(root.arr.empty());
}

TEST(ReportCsv, HasTheHeaderAndOneRowPerMethodWithQuotedFields) {
  const auto results = sample_results();
  const auto rows = read_csv(reid::eval::to_csv(results));
  ASSERT_EQ(rows.size(), 1 + results.size());
  EXPECT_EQ(rows[0], (std::vector<std::string>{"method", "dataset", "rank1", "nauc", "r1_multi", "rank1_per_query",
                                               "nauc_per_query", "probes", "sequences", "extraction_ms_per_frame",
                                               "matching_ms_per_frame", "cmc"}));
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& row = rows[i + 1];
    const auto& r = results[i];
    ASSERT_EQ(row.size(), rows[0].size());
    EXPECT_EQ(row[0], r.method);
    EXPECT_EQ(row[1], r.dataset);
    EXPECT_EQ(std::strtod(row[2].c_str(), nullptr), r.cmc.rank1);
    EXPECT_EQ(std::strtod(row[3].c_str(), nullptr), r.cmc.nauc);
    EXPECT_EQ(std::strtod(row[5].c_str(), nullptr), r.cmc_per_query.rank1);
    EXPECT_EQ(std::strtod(row[6].c_str(), nullptr), r.cmc_per_query.nauc);
    EXPECT_EQ(row[7], std::to_string(r.probes));
    EXPECT_EQ(row[8], std::to_string(r.sequences));
    EXPECT_EQ(std::strtod(row[10].c_str(), nullptr), r.matching_ms_per_frame);
    std::vector<double> curve;
    std::istringstream cs(row[11]);
    for (std::string tok; std::getline(cs, tok, ';');) curve.push_back(std::strtod(tok.c_str(), nullptr));
    EXPECT_EQ(curve, r.cmc.curve);
  }
  EXPECT_EQ(std::strtod(rows[1][4].c_str(), nullptr), 1.0);
  EXPECT_EQ(rows[2][4], "");  // NaN R1-Multi
  EXPECT_EQ(rows[2][9], "");  // infinite timing
}

TEST(ReportCsv, EmptyListIsJustTheHeader) { EXPECT_EQ(read_csv(reid::eval::to_csv({})).size(), 1u); }

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

TEST(ReportFiles, WriteJsonAndCsvWriteExactlyTheStrings) {
  const auto results = sample_results();
  const auto dir = reid::test::tmp_dir();
  const auto json = (dir / "report_test.json").string(), csv = (dir / "report_test.csv").string();
  reid::eval::write_json(json, results);
  reid::eval::write_csv(csv, results);
  EXPECT_EQ(slurp(json), reid::eval::to_json(results));
  EXPECT_EQ(slurp(csv), reid::eval::to_csv(results));
  std::filesystem::remove(json);
  std::filesystem::remove(csv);
}

template <class F>
void expect_error_naming(const std::string& path, F write) {
  try {
    write(path);
    ADD_FAILURE() << "no reid::Error for " << path;
  } catch (const reid::Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), path);
  }
}

TEST(ReportFiles, UnwritablePathsThrowAnErrorNamingThePath) {
  const auto results = sample_results();
  const std::string missing_dir = (reid::test::tmp_dir() / "no_such_dir_for_reports" / "out").string();
  const std::string a_directory = reid::test::tmp_dir().string();
  for (const std::string& path : {missing_dir + ".json", a_directory}) {
    expect_error_naming(path, [&](const std::string& p) { reid::eval::write_json(p, results); });
    expect_error_naming(path, [&](const std::string& p) { reid::eval::write_csv(p, results); });
  }
}

}  // namespace
