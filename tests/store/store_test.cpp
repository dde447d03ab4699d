// SPDX-License-Identifier: Apache-2.0
// The store (store/store.h): a map reopened at random moments of a random
// stream equals the map that never stopped (facts, values, seq, and the
// changes of every later batch), from snapshots and from replayed batches
// both; the fact history equals the intervals an independent reading of
// the change stream gives; bad files are refused with the right error; a
// batch that does not fit is refused and changes nothing; retention prunes
// closed intervals only.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "core/common/pose.h"
#include "core/scene/scene.h"
#include "rules/semantic_map.h"
#include "tests/common/office_moves.h"
#include "tests/common/test_scale.h"
#include "store/store.h"

namespace semap::store {
namespace {

namespace fs = std::filesystem;
using incremental::ChangeSet;
using incremental::UpdateBatch;

// Two rooms, two tables, four mugs, specs with hysteresis, a threshold and
// rules: small enough that the sanitizer build reopens it quickly.
const std::string kScene =
    std::string(SEMAP_SOURCE_DIR) + "/tests/data/store/two_rooms.yaml";

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("semap_store_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// Random batches over the scene: mugs onto table tops, tables moving,
// reparents, additions, removals; a spec with hysteresis and a threshold.
struct Stream {
  std::mt19937 rng;
  testing::OfficeSpots spots;
  int added = 0, n = 0;

  size_t Pick(size_t k) { return std::uniform_int_distribution<size_t>(0, k - 1)(rng); }

  Stream(const World& w, unsigned seed) : rng(seed), spots(w) {}

  UpdateBatch Next() {
    UpdateBatch b;
    ++n;
    if (n == 1) {
      RelationSpecDesc d;
      d.name = "mug_close_to_mug";
      d.test = "within_range";
      d.subject.class_name = "Mug";
      d.object.class_name = "Mug";
      d.range = 1.0;
      d.hysteresis_enter = 0.1;
      d.hysteresis_exit = 0.2;
      d.threshold = 0.05;
      b.AddRelation(d);
      b.updates.back().t = 100.0 + n;
      return b;
    }
    const size_t kind = Pick(10);
    const double t = 100.0 + n;
    if (kind < 6) {
      const Vec3 p = spots.tops[Pick(spots.tops.size())] + Vec3(0.07 * static_cast<double>(Pick(5)), 0, 0);
      b.Pose(spots.mugs[Pick(spots.mugs.size())], MakeTransform(p, Mat3::Identity()));
    } else if (kind < 7) {
      b.Reparent(spots.mugs[Pick(spots.mugs.size())], spots.tables[Pick(spots.tables.size())]);
    } else if (kind < 8) {
      b.Pose(spots.tables[Pick(spots.tables.size())],
             MakeTransform(spots.tops[Pick(spots.tops.size())] - Vec3(0, 0, 0.75), Mat3::Identity()));
    } else if (kind < 9 || spots.mugs.size() < 3) {
      const std::string name = "mug_new_" + std::to_string(added++);
      b.Add(name, "mug", "map", MakeTransform(spots.tops[Pick(spots.tops.size())], Mat3::Identity()));
      spots.mugs.push_back(name);
    } else {
      const size_t k = Pick(spots.mugs.size());
      b.Remove(spots.mugs[k]);
      spots.mugs.erase(spots.mugs.begin() + static_cast<long>(k));
    }
    for (auto& u : b.updates) u.t = t;
    return b;
  }
};

TEST_F(StoreTest, AReopenedMapEqualsTheMapThatNeverStopped) {
  StoreOptions options;
  options.snapshot_batches = 9;
  options.snapshot_seconds = 0;
  const std::string path = Path("office.semap");
  rules::SemanticMap reference(LoadScene(kScene));
  std::optional<Opened> live(CreateStore(path, kScene, options));
  ASSERT_EQ(testing::ChangeText(live->map.InitialGrounding().changes),
            testing::ChangeText(reference.InitialGrounding().changes));
  Stream stream(reference.engine().world(), 5);
  std::mt19937 when(9);
  int reopens = 0, from_snapshot = 0, with_replay = 0;
  const int rounds = std::max(4, testing::Scaled(10));
  for (int round = 0; round < rounds; ++round) {
    const int run = std::uniform_int_distribution<int>(1, 14)(when);
    for (int i = 0; i < run; ++i) {
      const UpdateBatch b = stream.Next();
      auto want = reference.Apply(b);
      ASSERT_TRUE(want) << want.errors().front().ToString();
      auto got = incremental::ApplyRecorded(live->map, b, live->store,
                                            live->store.base());
      ASSERT_TRUE(got) << got.errors().front().ToString();
      ASSERT_EQ(testing::ChangeText(got->changes), testing::ChangeText(want->changes));
    }
    live.reset();  // the process stops
    live.emplace(OpenStore(path, options));
    ++reopens;
    from_snapshot += live->snapshot_seq > 0;
    with_replay += live->replayed > 0;
    SCOPED_TRACE("reopen " + std::to_string(reopens));
    ASSERT_EQ(live->map.engine().seq(), reference.engine().seq());
    ASSERT_EQ(live->store.seq(), reference.engine().seq());
    ASSERT_EQ(testing::ChangeText(live->map.InitialGrounding().changes),
              testing::ChangeText(reference.InitialGrounding().changes));
  }
  EXPECT_EQ(reopens, rounds);
  EXPECT_GT(from_snapshot, 1);
  EXPECT_GT(with_replay, 1);
}

// The intervals of a change stream, read independently of the store.
std::vector<std::tuple<std::string, std::string, std::string, uint64_t, int64_t>>
IntervalsOf(const std::vector<ChangeSet>& stream) {
  std::map<std::tuple<std::string, std::string, std::string>, std::pair<uint64_t, std::string>> open;
  std::vector<std::tuple<std::string, std::string, std::string, uint64_t, int64_t>> out;
  for (const ChangeSet& cs : stream) {
    for (const ChangeLine& l : cs.changes) {
      const auto key = std::make_tuple(l.rel, l.subject, l.object);
      auto it = open.find(key);
      if (l.op == '-' || (l.op == '~' && it != open.end() && it->second.second != l.label)) {
        out.emplace_back(l.rel, l.subject, l.object, it->second.first,
                         static_cast<int64_t>(cs.seq));
        open.erase(it);
        if (l.op == '-') continue;
      } else if (l.op == '~') {
        continue;
      }
      open[key] = {cs.seq, l.label};
    }
  }
  for (const auto& [key, v] : open) {
    out.emplace_back(std::get<0>(key), std::get<1>(key), std::get<2>(key), v.first, -1);
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST_F(StoreTest, HistoryHoldsEveryIntervalOfTheChangeStream) {
  const std::string path = Path("history.semap");
  Opened live = CreateStore(path, kScene);
  std::vector<ChangeSet> stream{live.map.InitialGrounding()};
  Stream gen(live.map.engine().world(), 17);
  for (int i = 0; i < 60; ++i) {
    auto r = incremental::ApplyRecorded(live.map, gen.Next(), live.store, live.store.base());
    ASSERT_TRUE(r);
    stream.push_back(*r);
  }
  const auto want = IntervalsOf(stream);
  std::vector<std::tuple<std::string, std::string, std::string, uint64_t, int64_t>> got;
  int closed = 0;
  for (const Interval& i : live.store.History({})) {
    got.emplace_back(i.rel, i.subject, i.object, i.from_seq,
                     i.to_seq ? static_cast<int64_t>(*i.to_seq) : -1);
    closed += i.to_seq.has_value();
    if (i.from_seq == 0) {
      EXPECT_FALSE(i.t_from);
    } else {
      EXPECT_EQ(i.t_from.value_or(-1), 100.0 + static_cast<double>(i.from_seq));
    }
  }
  std::sort(got.begin(), got.end());
  EXPECT_GT(closed, 20);
  ASSERT_EQ(got, want);

  // "What held at t", "what held after batch k" and "the last interval".
  HistoryQuery at;
  at.at = 130.5;  // after batch 30 (t = 130), before batch 31
  HistoryQuery at_seq;
  at_seq.at_seq = 30;
  ASSERT_EQ(live.store.History(at).size(), live.store.History(at_seq).size());
  const Interval some = live.store.History({}).back();
  HistoryQuery last;
  last.rel = some.rel;
  last.subject = some.subject;
  last.object = some.object;
  last.last_only = true;
  const auto latest = live.store.History(last);
  ASSERT_EQ(latest.size(), 1u);
  EXPECT_EQ(latest[0].from_seq, some.from_seq);
}

void SetPragma(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
      << sqlite3_errmsg(db);
  sqlite3_close(db);
}

ErrorCode CodeOfOpen(const std::string& path) {
  try {
    OpenStore(path);
  } catch (const Error& e) {
    return e.info().code;
  }
  ADD_FAILURE() << "opened " << path;
  return ErrorCode::kBadValue;
}

TEST_F(StoreTest, BadFilesAreRefusedWithAClearError) {
  const std::string path = Path("a.semap");
  { Opened created = CreateStore(path, kScene); }
  try {
    CreateStore(path, kScene);
    ADD_FAILURE() << "created over an existing store";
  } catch (const Error& e) {
    EXPECT_EQ(e.info().code, ErrorCode::kDuplicateName);
  }
  EXPECT_EQ(CodeOfOpen(Path("missing.semap")), ErrorCode::kFileNotFound);
  {
    std::ofstream(Path("text.semap")) << "not a database at all, just text\n";
    EXPECT_EQ(CodeOfOpen(Path("text.semap")), ErrorCode::kParse);
  }
  SetPragma(Path("other.db"), "CREATE TABLE t(x); PRAGMA user_version=1;");
  EXPECT_EQ(CodeOfOpen(Path("other.db")), ErrorCode::kParse);

  fs::copy_file(path, Path("v2.semap"));
  SetPragma(Path("v2.semap"), "PRAGMA user_version=2;");
  try {
    OpenStore(Path("v2.semap"));
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.info().code, ErrorCode::kUnsupported);
    EXPECT_NE(std::string(e.what()).find("version 2"), std::string::npos) << e.what();
  }

  // A recorded batch whose changes no longer replay (as after a mesh edit).
  {
    Opened live = OpenStore(path);
    Stream gen(live.map.engine().world(), 3);
    for (int i = 0; i < 5; ++i) {
      ASSERT_TRUE(incremental::ApplyRecorded(live.map, gen.Next(), live.store, live.store.base()));
    }
  }
  fs::copy_file(path, Path("tampered.semap"));
  SetPragma(Path("tampered.semap"), "UPDATE batches SET changes_hash = 1 WHERE seq = 3;");
  EXPECT_EQ(CodeOfOpen(Path("tampered.semap")), ErrorCode::kInvalidState);

  // Overwritten pages: the header survives, the tables do not.
  fs::copy_file(path, Path("corrupt.semap"));
  {
    std::fstream f(Path("corrupt.semap"), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(4096);
    const std::string junk(8192, '\x5a');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  const ErrorCode corrupt = CodeOfOpen(Path("corrupt.semap"));
  EXPECT_TRUE(corrupt == ErrorCode::kParse || corrupt == ErrorCode::kInvalidState)
      << ToString(corrupt);
  // The original still opens.
  EXPECT_EQ(OpenStore(path).store.seq(), 5u);
}

TEST_F(StoreTest, ABatchThatDoesNotFitIsRefusedAndChangesNothing) {
  StoreOptions options;
  options.max_bytes = 0;
  const std::string path = Path("full.semap");
  uint64_t size = 0;
  { Opened created = CreateStore(path, kScene, options); }
  size = fs::file_size(path);
  options.max_bytes = size + 64 * 1024;
  Opened live = OpenStore(path, options);
  Stream gen(live.map.engine().world(), 4);
  int refused = 0, recorded = 0;
  for (int i = 0; i < 400 && refused < 3; ++i) {
    // A refused batch did not happen: the stream forgets its mugs too.
    const testing::OfficeSpots spots_before = gen.spots;
    const UpdateBatch b = gen.Next();
    const std::string before = testing::ChangeText(live.map.InitialGrounding().changes);
    const uint64_t seq = live.map.engine().seq();
    auto r = incremental::ApplyRecorded(live.map, b, live.store, live.store.base());
    if (r) {
      ++recorded;
      continue;
    }
    ++refused;
    gen.spots = spots_before;
    EXPECT_NE(r.errors().front().message.find("not recorded"), std::string::npos)
        << r.errors().front().ToString();
    EXPECT_EQ(live.map.engine().seq(), seq);
    EXPECT_EQ(live.store.seq(), seq);
    EXPECT_EQ(testing::ChangeText(live.map.InitialGrounding().changes), before);
    EXPECT_FALSE(live.store.History({}).empty());  // reads still served
  }
  EXPECT_GT(recorded, 0);
  ASSERT_GT(refused, 0);
  EXPECT_EQ(live.store.counters().refused, static_cast<uint64_t>(refused));
  const uint64_t seq = live.store.seq();
  const std::string facts = testing::ChangeText(live.map.InitialGrounding().changes);
  // Without the cap, the store reopens with exactly what was acknowledged.
  live = Opened(OpenStore(path));
  EXPECT_EQ(live.store.seq(), seq);
  EXPECT_EQ(testing::ChangeText(live.map.InitialGrounding().changes), facts);
}

TEST_F(StoreTest, RetentionPrunesOnlyClosedIntervals) {
  StoreOptions options;
  options.keep_intervals = 10;
  const std::string path = Path("keep.semap");
  Opened live = CreateStore(path, kScene, options);
  Stream gen(live.map.engine().world(), 8);
  for (int i = 0; i < 60; ++i) {
    ASSERT_TRUE(incremental::ApplyRecorded(live.map, gen.Next(), live.store, live.store.base()));
  }
  live.store.PruneNow();
  int closed = 0, open = 0;
  for (const Interval& i : live.store.History({})) (i.to_seq ? closed : open)++;
  EXPECT_EQ(closed, 10);
  EXPECT_EQ(static_cast<size_t>(open), live.map.InitialGrounding().changes.size());
  EXPECT_GT(live.store.counters().pruned, 0u);
}

}  // namespace
}  // namespace semap::store
