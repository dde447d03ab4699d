// SPDX-License-Identifier: Apache-2.0
// Reproduces QSRlib's recorded outputs (SEMAP_TEST_DATA/qsrlib, described
// in its README) line for line: every single-QSR file of rcc2..rcc8, cardir
// and ra, and the rcc*, cardir and ra values inside the *_multiple_* files.
// The inputs are read with a small CSV reader, the expected outputs with
// nlohmann_json; on a mismatch the frame, the pair, the expected and the
// computed line are printed.
#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/qsr/qsr.h"

namespace semap {
namespace {

const std::string kDataDir = std::string(SEMAP_TEST_DATA) + "/qsrlib/";
// Mismatches printed per file before the rest are only counted.
constexpr int kMaxReported = 20;

// One object in one frame, with QSRlib's box (size 0 when absent).
struct Object {
  std::string name;
  QsrBox2 box;
};

// Frames in row order; frame i has timestamp i + 1.
using Frames = std::vector<std::vector<Object>>;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) ADD_FAILURE() << "cannot open " << path;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> Split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, sep)) out.push_back(cell);
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

double ParseDouble(const std::string& text, const std::string& where) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') {
    ADD_FAILURE() << where << ": not a number: '" << text << "'";
  }
  return v;
}

// Columns oK, xK, yK and optionally wK, lK for K = 1, 2, ...
Frames ReadCsv(const std::string& file) {
  const std::string path = kDataDir + file;
  std::istringstream in(ReadFile(path));
  std::string line;
  auto next_line = [&]() {
    if (!std::getline(in, line)) return false;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  Frames frames;
  if (!next_line()) {
    ADD_FAILURE() << path << ": empty";
    return frames;
  }
  const std::vector<std::string> header = Split(line, ',');
  auto column = [&](const std::string& name) -> int {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    return -1;
  };
  struct Slot {
    int o, x, y, w, l;
  };
  std::vector<Slot> slots;
  // Column `<letter><k>`, e.g. x2 (appended, not operator+, which trips a
  // -Wrestrict false positive in g++ 12).
  auto slot_column = [&](char letter, int k) {
    std::string name(1, letter);
    name.append(std::to_string(k));
    return column(name);
  };
  for (int k = 1; slot_column('o', k) >= 0; ++k) {
    slots.push_back({slot_column('o', k), slot_column('x', k),
                     slot_column('y', k), slot_column('w', k),
                     slot_column('l', k)});
  }
  int row = 1;
  while (next_line()) {
    ++row;
    if (line.empty()) continue;
    const std::vector<std::string> cells = Split(line, ',');
    const std::string where = path + ":" + std::to_string(row);
    std::vector<Object> objects;
    for (const Slot& s : slots) {
      auto num = [&](int col) {
        return col < 0 ? 0.0 : ParseDouble(cells.at(col), where);
      };
      const Vec2 center(num(s.x), num(s.y));
      const Vec2 size(num(s.w), num(s.l));
      objects.push_back({cells.at(s.o), QsrBoxFromCenterSize(center, size)});
    }
    frames.push_back(std::move(objects));
  }
  return frames;
}

std::vector<std::string> ReadExpected(const std::string& file) {
  const auto json = nlohmann::json::parse(ReadFile(kDataDir + file));
  return json.get<std::vector<std::string>>();
}

// Python's repr of the float timestamp of frame `index` (0-based).
std::string Timestamp(std::size_t index) {
  return std::to_string(index + 1) + ".0";
}

using Pair = std::pair<std::string, std::string>;

// All ordered pairs of distinct objects, in QSRlib's output order (by the
// joined names).
std::vector<std::pair<const Object*, const Object*>> OrderedPairs(
    const std::vector<Object>& objects) {
  std::vector<std::pair<const Object*, const Object*>> pairs;
  for (const Object& a : objects) {
    for (const Object& b : objects) {
      if (&a != &b) pairs.emplace_back(&a, &b);
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const auto& l, const auto& r) {
    return l.first->name + "," + l.second->name <
           r.first->name + "," + r.second->name;
  });
  return pairs;
}

// ---------------------------------------------------------------------------
// Single-QSR files
// ---------------------------------------------------------------------------

struct SingleCase {
  std::string csv;
  std::string expected;
  QsrCalculus calculus;
  double q = 0.0;
  std::optional<Pair> only;  // qsrs_for with one pair
};

void PrintTo(const SingleCase& c, std::ostream* os) {
  *os << c.expected;
}

class QsrlibSingleTest : public ::testing::TestWithParam<SingleCase> {};

TEST_P(QsrlibSingleTest, EveryLineMatches) {
  const SingleCase& c = GetParam();
  const Frames frames = ReadCsv(c.csv);
  const std::vector<std::string> expected = ReadExpected(c.expected);
  const std::string calc = ToString(c.calculus);

  std::vector<std::string> got;
  std::vector<std::string> where;  // frame and pair of each computed line
  for (std::size_t f = 0; f < frames.size(); ++f) {
    for (const auto& [a, b] : OrderedPairs(frames[f])) {
      if (c.only && (a->name != c.only->first || b->name != c.only->second)) {
        continue;
      }
      const std::string value =
          ComputeQsrLabel(c.calculus, a->box, b->box, c.q);
      got.push_back(Timestamp(f) + "," + a->name + "," + b->name + ",{'" +
                    calc + "': '" + value + "'}");
      where.push_back("frame " + std::to_string(f + 1) + " pair " + a->name +
                      "," + b->name);
    }
  }
  ASSERT_EQ(got.size(), expected.size()) << c.expected;
  RecordProperty("lines", static_cast<int>(got.size()));
  int mismatches = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (got[i] == expected[i]) continue;
    if (++mismatches <= kMaxReported) {
      ADD_FAILURE() << c.expected << " line " << i << ", " << where[i]
                    << ": expected \"" << expected[i] << "\", got \"" << got[i]
                    << "\"";
    }
  }
  EXPECT_EQ(mismatches, 0) << c.expected << ": " << mismatches << " of "
                           << got.size() << " lines differ";
}

std::vector<SingleCase> SingleCases() {
  std::vector<SingleCase> cases;
  const Pair o1o2{"o1", "o2"};
  const Pair o2o1{"o2", "o1"};
  const std::vector<QsrCalculus> rcc = {QsrCalculus::kRcc2, QsrCalculus::kRcc3,
                                        QsrCalculus::kRcc4, QsrCalculus::kRcc5,
                                        QsrCalculus::kRcc8};
  std::vector<QsrCalculus> all = rcc;
  all.push_back(QsrCalculus::kCardir);
  all.push_back(QsrCalculus::kRa);
  for (QsrCalculus c : all) {
    const std::string p = std::string("data1_") + ToString(c);
    cases.push_back({"data1.csv", p + "_defaults.txt", c, 0.0, std::nullopt});
    cases.push_back(
        {"data1.csv", p + "_qsrs_for_qsr_namespace.txt", c, 0.0, o1o2});
    cases.push_back(
        {"data1.csv", p + "_qsrs_for_global_namespace.txt", c, 0.0, o2o1});
  }
  for (QsrCalculus c : rcc) {
    const std::string p = std::string("data1_") + ToString(c);
    cases.push_back(
        {"data1.csv", p + "_q_factor_2p0.txt", c, 2.0, std::nullopt});
    cases.push_back({"data1.csv", p + "_custom.txt", c, 2.0, o1o2});
  }
  cases.push_back({"data2.csv", "data2_rcc8_defaults.txt", QsrCalculus::kRcc8,
                   0.0, std::nullopt});
  cases.push_back({"data2.csv", "data2_ra_defaults.txt", QsrCalculus::kRa, 0.0,
                   std::nullopt});
  cases.push_back({"data4.csv", "data4_rcc8_defaults.txt", QsrCalculus::kRcc8,
                   0.0, std::nullopt});
  cases.push_back({"data4.csv", "data4_cardir_defaults.txt",
                   QsrCalculus::kCardir, 0.0, std::nullopt});
  return cases;
}

std::string CaseName(const ::testing::TestParamInfo<SingleCase>& info) {
  std::string name = info.param.expected;
  name = name.substr(0, name.find('.'));
  for (char& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Qsrlib, QsrlibSingleTest,
                         ::testing::ValuesIn(SingleCases()), CaseName);

// ---------------------------------------------------------------------------
// Multiple-QSR files
// ---------------------------------------------------------------------------

// Which (calculus, pair) keys a request computed.
enum class Selection {
  kAll,             // no qsrs_for
  kGlobalO2O1,      // for_all_qsrs: (o2, o1)
  kRcc2O1O2,        // rcc2: (o1, o2); the others all pairs
  kRcc2OverGlobal,  // rcc2: (o1, o2); the others fall back to (o2, o1)
};

bool Selected(Selection s, QsrCalculus c, const std::string& a,
              const std::string& b) {
  const bool o1o2 = a == "o1" && b == "o2";
  const bool o2o1 = a == "o2" && b == "o1";
  switch (s) {
    case Selection::kAll:
      return true;
    case Selection::kGlobalO2O1:
      return o2o1;
    case Selection::kRcc2O1O2:
      return c == QsrCalculus::kRcc2 ? o1o2 : true;
    case Selection::kRcc2OverGlobal:
      return c == QsrCalculus::kRcc2 ? o1o2 : o2o1;
  }
  return false;
}

struct MultipleCase {
  std::string csv;
  std::string expected;
  Selection selection;
};

void PrintTo(const MultipleCase& c, std::ostream* os) {
  *os << c.expected;
}

// "T,NAMES,['qsr:value', ...]" -> key "T,NAMES" and qsr -> value.
bool ParseMultipleLine(const std::string& line, std::string& key,
                       std::map<std::string, std::string>& values) {
  const std::size_t bracket = line.find(",[");
  if (bracket == std::string::npos) return false;
  key = line.substr(0, bracket);
  values.clear();
  std::size_t pos = bracket + 2;
  while (true) {
    const std::size_t open = line.find('\'', pos);
    if (open == std::string::npos) break;
    const std::size_t close = line.find('\'', open + 1);
    if (close == std::string::npos) return false;
    const std::string item = line.substr(open + 1, close - open - 1);
    const std::size_t colon = item.find(':');
    if (colon == std::string::npos) return false;
    values[item.substr(0, colon)] = item.substr(colon + 1);
    pos = close + 1;
  }
  return true;
}

class QsrlibMultipleTest : public ::testing::TestWithParam<MultipleCase> {};

TEST_P(QsrlibMultipleTest, BoxCalculusValuesMatch) {
  const MultipleCase& c = GetParam();
  const Frames frames = ReadCsv(c.csv);
  std::map<std::string, std::map<std::string, std::string>> expected;
  for (const std::string& line : ReadExpected(c.expected)) {
    std::string key;
    std::map<std::string, std::string> values;
    ASSERT_TRUE(ParseMultipleLine(line, key, values)) << line;
    expected[key] = std::move(values);
  }
  const std::vector<QsrCalculus> calculi = {
      QsrCalculus::kRcc2, QsrCalculus::kRcc3, QsrCalculus::kRcc4,
      QsrCalculus::kRcc5, QsrCalculus::kRcc8, QsrCalculus::kCardir,
      QsrCalculus::kRa};
  std::set<std::string> ours;
  for (QsrCalculus q : calculi) ours.insert(ToString(q));

  int checked = 0;
  int mismatches = 0;
  auto report = [&](const std::string& message) {
    if (++mismatches <= kMaxReported)
      ADD_FAILURE() << c.expected << " " << message;
  };
  std::set<std::string> predicted_keys;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    for (const auto& [a, b] : OrderedPairs(frames[f])) {
      const std::string key = Timestamp(f) + "," + a->name + "," + b->name;
      const auto line = expected.find(key);
      for (QsrCalculus q : calculi) {
        const std::string name = ToString(q);
        const bool selected = Selected(c.selection, q, a->name, b->name);
        const bool present =
            line != expected.end() && line->second.count(name) > 0;
        if (selected != present) {
          report("frame " + std::to_string(f + 1) + " pair " + a->name + "," +
                 b->name + ": " + name +
                 (selected ? " missing" : " unexpected"));
          continue;
        }
        if (!selected) continue;
        predicted_keys.insert(key);
        ++checked;
        const std::string got = ComputeQsrLabel(q, a->box, b->box);
        const std::string& want = line->second.at(name);
        if (got != want) {
          report("frame " + std::to_string(f + 1) + " pair " + a->name + "," +
                 b->name + " " + name + ": expected '" + want + "', got '" +
                 got + "'");
        }
      }
    }
  }
  // No line in the file carries one of our calculi for a key we did not
  // predict (e.g. a timestamp or pair outside the frames).
  for (const auto& [key, values] : expected) {
    for (const auto& [name, value] : values) {
      if (ours.count(name) && !predicted_keys.count(key)) {
        report("unpredicted " + name + " at " + key);
      }
    }
  }
  RecordProperty("values_checked", checked);
  EXPECT_GT(checked, 0);
  EXPECT_EQ(mismatches, 0) << c.expected << ": " << mismatches
                           << " problems in " << checked << " values";
}

std::vector<MultipleCase> MultipleCases() {
  return {
      {"data1.csv", "data1_multiple_defaults.txt", Selection::kAll},
      {"data2_first100.csv", "data2_first100_multiple_defaults.txt",
       Selection::kAll},
      {"data3_first100.csv", "data3_first100_multiple_defaults.txt",
       Selection::kAll},
      {"data4_first100.csv", "data4_first100_multiple_defaults.txt",
       Selection::kAll},
      {"data2_first100.csv",
       "data2_first100_multiple_qsrs_for_global_namespace.txt",
       Selection::kGlobalO2O1},
      {"data2_first100.csv",
       "data2_first100_multiple_qsrs_for_qsr_namespace.txt",
       Selection::kRcc2O1O2},
      {"data2_first100.csv",
       "data2_first100_multiple_qsrs_for_qsr_namespace_over_global.txt",
       Selection::kRcc2OverGlobal},
  };
}

std::string MultipleName(const ::testing::TestParamInfo<MultipleCase>& info) {
  std::string name = info.param.expected;
  name = name.substr(0, name.find('.'));
  for (char& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Qsrlib, QsrlibMultipleTest,
                         ::testing::ValuesIn(MultipleCases()), MultipleName);

// ---------------------------------------------------------------------------
// Properties on the QSRlib boxes
// ---------------------------------------------------------------------------

// On the random 10k-frame sets: polygons built from the boxes give the box
// answers (q = 0), and every calculus is consistent with its converse.
TEST(QsrlibData, PolygonsAndConversesAgreeWithBoxes) {
  for (const char* csv : {"data2.csv", "data4.csv"}) {
    const Frames frames = ReadCsv(csv);
    ASSERT_EQ(frames.size(), 10000u) << csv;
    int mismatches = 0;
    for (std::size_t f = 0; f < frames.size(); ++f) {
      for (const auto& [a, b] : OrderedPairs(frames[f])) {
        const Rcc8 box = ComputeRcc8(a->box, b->box);
        const auto pa = ConvexPolygon2::FromBox(a->box);
        const auto pb = ConvexPolygon2::FromBox(b->box);
        ASSERT_TRUE(pa.has_value() && pb.has_value());
        const Rcc8 poly = ComputeRcc8(*pa, *pb);
        const bool ok = poly == box &&
                        ComputeRcc8(b->box, a->box) == Converse(box) &&
                        ComputeRcc8(b->box, a->box, 2.0) ==
                            Converse(ComputeRcc8(a->box, b->box, 2.0)) &&
                        ComputeCardinalDirection(b->box, a->box) ==
                            Converse(ComputeCardinalDirection(a->box, b->box));
        const RectangleRelation ra = ComputeRectangleRelation(a->box, b->box);
        const RectangleRelation ar = ComputeRectangleRelation(b->box, a->box);
        if (!ok || ar.x != Converse(ra.x) || ar.y != Converse(ra.y)) {
          if (++mismatches <= kMaxReported) {
            ADD_FAILURE() << csv << " frame " << f + 1 << " pair " << a->name
                          << "," << b->name << ": box " << ToString(box)
                          << ", polygon " << ToString(poly);
          }
        }
      }
    }
    EXPECT_EQ(mismatches, 0) << csv;
  }
}

}  // namespace
}  // namespace semap
