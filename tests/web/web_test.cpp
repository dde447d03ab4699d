// SPDX-License-Identifier: Apache-2.0
// The web view in process: the floor plan's items and colours, the SSE and
// JSON formats, MapFeed's copy-and-fold between the update thread and the
// readers, and the HTTP endpoints through cpp-httplib's client against the
// server on 127.0.0.1 at an ephemeral port.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "incremental/engine.h"
#include "incremental/update_batch.h"
#include "maps/occupancy_grid.h"
#include "tests/common/builders.h"
#include "web/floor_plan.h"
#include "web/map_feed.h"
#include "web/sse.h"
#include "web/web_server.h"

// After Eigen: httplib.h brings <resolv.h>, whose `_res` macro breaks
// Eigen's headers.
#include <httplib.h>

namespace semap::web {
namespace {

using ::testing::HasSubstr;
using ::testing::UnorderedElementsAre;
using incremental::ChangeSet;
using incremental::Engine;
using incremental::UpdateBatch;

const std::string kScene = test::kTableMugCabinetYaml + std::string(R"(
instances:
  - name: table1
    model: table
    pose: {xyz: [0, 0, 0]}
  - name: mug1
    model: mug
    pose: {xyz: [0.1, 0.1, 0.75]}
  - name: cab1
    model: cabinet
    pose: {xyz: [0, 2, 0]}
relations:
  - name: mug_on_table
    test: "on"
    subject: {class: Mug}
    object: {class: Table}
)");

// An engine on kScene whose initial state the feed has seen.
class FeedTest : public ::testing::Test {
 protected:
  FeedTest()
      : scene_(LoadSceneString(kScene, ".", "web_test.yaml")),
        engine_(BuildWorld(scene_), scene_.relations),
        feed_(std::make_shared<MapFeed>()) {
    feed_->Observe(engine_.world(), nullptr, engine_.InitialGrounding());
  }

  // Applies the batch and shows it to the feed, as semapd's observer does.
  ChangeSet Apply(const UpdateBatch& batch, MapFeed& feed) {
    auto result = engine_.Apply(batch);
    EXPECT_TRUE(result) << result.errors().front().ToString();
    feed.Observe(engine_.world(), &batch, *result);
    return *result;
  }
  ChangeSet Apply(const UpdateBatch& batch) { return Apply(batch, *feed_); }

  static UpdateBatch MoveMug(double x, double y) {
    UpdateBatch batch;
    batch.Pose("mug1", test::Translation(x, y, 0.75));
    return batch;
  }

  SceneDescription scene_;
  Engine engine_;
  std::shared_ptr<MapFeed> feed_;
};

Vec2 Centre(const std::vector<Vec2>& points) {
  Vec2 sum = Vec2::Zero();
  for (const Vec2& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

std::vector<std::string> Names(const std::vector<PlanItem>& items) {
  std::vector<std::string> names;
  for (const PlanItem& item : items) names.push_back(item.name);
  return names;
}

// ---- floor plan ----------------------------------------------------------

TEST(FloorPlan, ColourGroupIsTheClassBelowItsRoot) {
  Taxonomy t;
  ASSERT_TRUE(t.AddClass("Object"));
  ASSERT_TRUE(t.AddClass("Furniture", "Object"));
  ASSERT_TRUE(t.AddClass("Table", "Furniture"));
  ASSERT_TRUE(t.AddClass("DeskTable", "Table"));
  EXPECT_EQ(ColourGroup(t, "DeskTable"), "Furniture");
  EXPECT_EQ(ColourGroup(t, "Furniture"), "Furniture");
  EXPECT_EQ(ColourGroup(t, "Object"), "Object");
  EXPECT_EQ(ColourGroup(t, "Unknown"), "Unknown");
  EXPECT_EQ(ColourGroup(t, ""), "");
}

TEST(FloorPlan, GroupColourIsStableHexAndTellsGroupsApart) {
  EXPECT_EQ(GroupColour("Furniture"), GroupColour("Furniture"));
  EXPECT_NE(GroupColour("Furniture"), GroupColour("Container"));
  EXPECT_THAT(GroupColour("Device"),
              ::testing::MatchesRegex("#[0-9a-f]{6}"));
}

TEST(FloorPlan, RoomsFirstThenLargerFootprints) {
  std::vector<PlanItem> items(3);
  items[0] = {"small", "Mug", "Container", false,
              {{0, 0}, {1, 0}, {1, 1}}};
  items[1] = {"big", "Table", "Furniture", false,
              {{0, 0}, {4, 0}, {4, 4}}};
  items[2] = {"room", "Office", "Office", true, {{0, 0}, {1, 0}, {0, 1}}};
  SortForDrawing(items);
  EXPECT_EQ(Names(items), (std::vector<std::string>{"room", "big", "small"}));
}

TEST(FloorPlan, SvgEscapesNamesAndSkipsItemsWithoutFootprint) {
  FloorPlan plan;
  plan.items.push_back({"a<b&\"c'", "Mug", "Container", false,
                        {{0, 0}, {1, 0}, {1, 1}}});
  plan.items.push_back({"ghost", "Marker", "Marker", false, {}});
  const std::string svg = RenderSvg(plan);
  EXPECT_THAT(svg, HasSubstr("data-name=\"a&lt;b&amp;&quot;c&apos;\""));
  EXPECT_THAT(svg, HasSubstr("<title>a&lt;b&amp;&quot;c&apos; (Mug)</title>"));
  EXPECT_THAT(svg, HasSubstr("points=\"0,0 1,0 1,1\""));
  EXPECT_THAT(svg, ::testing::Not(HasSubstr("ghost")));
}

TEST(FloorPlan, CoordinatesHaveFourDecimalsAndNoNegativeZero) {
  EXPECT_EQ(FormatCoordinate(1.23456), "1.2346");
  EXPECT_EQ(FormatCoordinate(2.0), "2");
  EXPECT_EQ(FormatCoordinate(-0.00001), "0");
  EXPECT_EQ(FormatCoordinate(-1.5), "-1.5");
}

// ---- SSE and JSON ----------------------------------------------------------

TEST(Sse, MessageHasOneDataLinePerLineAndEndsWithABlankLine) {
  EXPECT_EQ(FormatSseMessage("changes", "7", {"a", "b\nc", "d\r\ne"}),
            "event: changes\nid: 7\ndata: a\ndata: b\ndata: c\ndata: d\n"
            "data: e\n\n");
  EXPECT_EQ(FormatSseMessage("reset", "", {}), "event: reset\ndata: \n\n");
}

TEST(Sse, FeedEventSendsChangeLinesAsTheChangeStreamPrintsThem) {
  FeedEvent event;
  event.seq = 12;
  ChangeLine line;
  line.seq = 12;
  line.op = '-';
  line.rel = "mug_on_table";
  line.subject = "mug1";
  line.object = "table1";
  event.changes.push_back(line);
  event.moved.push_back({"mug1", "Mug", "Object", false, {{1, 2}, {3, 4.5}}});
  event.removed.push_back("mug9");
  EXPECT_EQ(
      FormatFeedEvent(event),
      "event: changes\nid: 12\ndata: " + FormatChangeLine(line) +
          "\n\n"
          "event: footprints\nid: 12\n"
          "data: {\"class\":\"Mug\",\"colour\":\"" + GroupColour("Object") +
          "\",\"group\":\"Object\",\"name\":\"mug1\",\"points\":[[1.0,2.0],"
          "[3.0,4.5]],\"room\":false}\n"
          "data: {\"name\":\"mug9\",\"removed\":true}\n\n");
  EXPECT_EQ(FormatFeedEvent(FeedEvent{}), "");
}

TEST(Sse, NavmapJsonRunLengthEncodesTheCells) {
  maps::OccupancyGrid grid;
  grid.resolution = 0.5;
  grid.origin_x = -1;
  grid.origin_y = 2;
  grid.width = 3;
  grid.height = 2;
  grid.data = {0, 0, 100, 100, -1, -1};
  const auto j = nlohmann::json::parse(NavmapJson(grid));
  EXPECT_EQ(j["rle"], nlohmann::json({0, 2, 100, 2, -1, 2}));
  EXPECT_EQ(j["width"], 3);
  EXPECT_EQ(j["origin"], nlohmann::json({-1.0, 2.0, 0.0}));
  grid.data.pop_back();
  try {
    NavmapJson(grid);
    ADD_FAILURE() << "a grid with too few cells was encoded";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadValue);
    EXPECT_THAT(e.what(), HasSubstr("5 cells"));
  }
}

// ---- MapFeed ---------------------------------------------------------------

TEST_F(FeedTest, InitialStateHoldsEveryFactAndFootprint) {
  const FeedState state = feed_->Current();
  ASSERT_TRUE(state.ready);
  EXPECT_EQ(state.seq, 0u);
  ASSERT_EQ(state.facts.size(), 1u);
  EXPECT_EQ(state.facts[0].rel, "mug_on_table");
  EXPECT_EQ(state.facts[0].subject, "mug1");
  EXPECT_THAT(Names(state.plan.items),
              UnorderedElementsAre("table1", "mug1", "cab1"));
  for (const PlanItem& item : state.plan.items) {
    const InstanceId id = *engine_.world().FindInstance(item.name);
    EXPECT_EQ(item.footprint, engine_.world().geometry(id)->hull2.points)
        << item.name;
  }
  // The initial event is the state, not a batch to stream.
  EXPECT_TRUE(feed_->After(0, std::chrono::milliseconds(0)).events.empty());
}

TEST_F(FeedTest, BatchQueuesItsChangesAndTheMovedFootprintOnly) {
  const ChangeSet changes = Apply(MoveMug(3, 3));
  const FeedEvents got = feed_->After(0, std::chrono::milliseconds(0));
  ASSERT_EQ(got.events.size(), 1u);
  const FeedEvent& event = *got.events[0];
  EXPECT_EQ(event.seq, 1u);
  ASSERT_EQ(event.changes.size(), changes.changes.size());
  EXPECT_EQ(FormatChangeLine(event.changes[0]),
            FormatChangeLine(changes.changes[0]));
  EXPECT_EQ(event.changes[0].op, '-');
  ASSERT_EQ(Names(event.moved), std::vector<std::string>{"mug1"});
  EXPECT_NEAR(Centre(event.moved[0].footprint).x(), 3.0, 1e-9);
  EXPECT_NEAR(Centre(event.moved[0].footprint).y(), 3.0, 1e-9);
  const FeedState state = feed_->Current();
  EXPECT_EQ(state.seq, 1u);
  EXPECT_TRUE(state.facts.empty());
}

TEST_F(FeedTest, MovingAFrameMovesEveryInstanceBelowIt) {
  UpdateBatch attach;
  attach.Reparent("mug1", "table1");
  Apply(attach);
  UpdateBatch move;
  move.Pose("table1", test::Translation(5, 0, 0));
  Apply(move);
  const FeedEvents got = feed_->After(1, std::chrono::milliseconds(0));
  ASSERT_EQ(got.events.size(), 1u);
  EXPECT_EQ(Names(got.events[0]->moved),
            (std::vector<std::string>{"mug1", "table1"}));
  // The mug still stands on the table, 5 m further.
  for (const PlanItem& item : feed_->Current().plan.items) {
    if (item.name == "mug1") {
      EXPECT_NEAR(Centre(item.footprint).x(), 5.1, 1e-9);
    }
  }
}

TEST_F(FeedTest, AddedAndRemovedInstancesJoinAndLeaveThePlan) {
  UpdateBatch add;
  add.Add("mug2", "mug", "map", test::Translation(1, 1, 0));
  Apply(add);
  UpdateBatch remove;
  remove.Remove("cab1");
  Apply(remove);
  const FeedEvents got = feed_->After(0, std::chrono::milliseconds(0));
  ASSERT_EQ(got.events.size(), 2u);
  EXPECT_EQ(Names(got.events[0]->moved), std::vector<std::string>{"mug2"});
  EXPECT_EQ(got.events[1]->removed, std::vector<std::string>{"cab1"});
  EXPECT_THAT(Names(feed_->Current().plan.items),
              UnorderedElementsAre("table1", "mug1", "mug2"));
}

TEST_F(FeedTest, ReadersBehindTheKeptBatchesAreToldToReload) {
  MapFeed small(2);
  small.Observe(engine_.world(), nullptr, engine_.InitialGrounding());
  for (int i = 1; i <= 4; ++i) Apply(MoveMug(i, 0), small);
  EXPECT_TRUE(small.After(1, std::chrono::milliseconds(0)).gap);
  EXPECT_TRUE(small.After(9, std::chrono::milliseconds(0)).gap);
  const FeedEvents got = small.After(2, std::chrono::milliseconds(0));
  EXPECT_FALSE(got.gap);
  ASSERT_EQ(got.events.size(), 2u);
  EXPECT_EQ(got.events[0]->seq, 3u);
  EXPECT_EQ(got.events[1]->seq, 4u);
  // Nobody read while the batches came, yet the state has all of them.
  const FeedState state = small.Current();
  EXPECT_EQ(state.seq, 4u);
  for (const PlanItem& item : state.plan.items) {
    if (item.name == "mug1") {
      EXPECT_NEAR(Centre(item.footprint).x(), 4, 1e-9);
    }
  }
}

TEST_F(FeedTest, CloseWakesAWaitingReader) {
  std::atomic<bool> closed{false};
  std::thread reader([&] {
    closed = feed_->After(0, std::chrono::seconds(30)).closed;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  feed_->Close();
  reader.join();
  EXPECT_TRUE(closed);
}

// ---- HTTP address ----------------------------------------------------------

TEST(HttpAddress, PortAloneMeansLoopback) {
  const auto a = ParseHttpAddress("8080");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->host, "127.0.0.1");
  EXPECT_EQ(a->port, 8080);
  const auto b = ParseHttpAddress("localhost:0");
  ASSERT_TRUE(b);
  EXPECT_EQ(b->host, "127.0.0.1");
  EXPECT_EQ(b->port, 0);
}

TEST(HttpAddress, BadAddressesNameWhatIsWrong) {
  for (const char* text : {"", "abc", "127.0.0.1:", "127.0.0.1:70000",
                           "1.2.3:80", "example.org:80", "127.0.0.1:-1"}) {
    const auto a = ParseHttpAddress(text);
    ASSERT_FALSE(a) << text;
    EXPECT_EQ(a.errors().front().code, ErrorCode::kBadValue);
    EXPECT_THAT(a.errors().front().message,
                HasSubstr("\"" + std::string(text) + "\""));
  }
}

// ---- HTTP endpoints --------------------------------------------------------

maps::OccupancyGrid TestGrid() {
  maps::OccupancyGrid grid;
  grid.resolution = 0.25;
  grid.origin_x = -0.5;
  grid.origin_y = -0.5;
  grid.width = 8;
  grid.height = 4;
  grid.data.assign(32, maps::kFree);
  for (uint32_t col = 2; col < 6; ++col) grid.data[1 * 8 + col] = maps::kOccupied;
  grid.data[31] = maps::kUnknown;
  return grid;
}

class ServerTest : public FeedTest {
 protected:
  void StartServer(NavmapProvider navmap) {
    WebOptions options;
    options.address = {"127.0.0.1", 0};
    options.navmap = std::move(navmap);
    server_ = std::make_unique<WebServer>(feed_, options);
    server_->Start();
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
    client_->set_read_timeout(10, 0);
  }

  std::unique_ptr<WebServer> server_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(ServerTest, PagePlanAndStateShowTheMap) {
  StartServer(nullptr);
  ASSERT_GT(server_->port(), 0);
  auto page = client_->Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_THAT(page->get_header_value("Content-Type"), HasSubstr("text/html"));
  EXPECT_THAT(page->body, HasSubstr("new EventSource("));
  EXPECT_THAT(page->body, ::testing::Not(HasSubstr("http://"
                                                   "cdn")));

  auto plan = client_->Get("/plan.svg");
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->status, 200);
  EXPECT_EQ(plan->body, RenderSvg(MakeFloorPlan(engine_.world())));

  auto state = client_->Get("/state.json");
  ASSERT_TRUE(state);
  ASSERT_EQ(state->status, 200);
  const auto j = nlohmann::json::parse(state->body);
  EXPECT_EQ(j["seq"], 0);
  EXPECT_EQ(j["navmap"], false);
  ASSERT_EQ(j["facts"].size(), 1u);
  EXPECT_EQ(j["facts"][0]["rel"], "mug_on_table");
  EXPECT_EQ(j["items"].size(), 3u);

  auto navmap = client_->Get("/navmap.json");
  ASSERT_TRUE(navmap);
  EXPECT_EQ(navmap->status, 404);
  EXPECT_THAT(navmap->body, HasSubstr("no navigation map provider"));
  auto missing = client_->Get("/nothing");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
}

TEST_F(ServerTest, NavmapComesFromTheProvider) {
  bool have = false;
  StartServer([&]() -> std::optional<maps::OccupancyGrid> {
    if (!have) return std::nullopt;
    return TestGrid();
  });
  auto none = client_->Get("/navmap.json");
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 404);
  EXPECT_THAT(none->body, HasSubstr("no navigation map yet"));
  have = true;
  auto res = client_->Get("/navmap.json");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  const auto j = nlohmann::json::parse(res->body);
  std::vector<int8_t> cells;
  for (size_t i = 0; i < j["rle"].size(); i += 2) {
    cells.insert(cells.end(), j["rle"][i + 1].get<size_t>(),
                 static_cast<int8_t>(j["rle"][i].get<int>()));
  }
  EXPECT_EQ(cells, TestGrid().data);
  EXPECT_EQ(j["resolution"], 0.25);
  auto state = client_->Get("/state.json");
  ASSERT_TRUE(state);
  EXPECT_EQ(nlohmann::json::parse(state->body)["navmap"], true);
}

TEST_F(ServerTest, EventsStreamEachBatchAfterTheSeqAsked) {
  StartServer(nullptr);
  std::string received;
  std::thread reader([&] {
    httplib::Client events("127.0.0.1", server_->port());
    events.set_read_timeout(10, 0);
    events.Get("/events?since=0", [&](const char* data, size_t n) {
      received.append(data, n);
      return received.find("event: footprints") == std::string::npos;
    });
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const ChangeSet changes = Apply(MoveMug(3, 3));
  reader.join();
  std::string expected_changes = "event: changes\nid: 1\n";
  for (const ChangeLine& line : changes.changes) {
    expected_changes += "data: " + FormatChangeLine(line) + "\n";
  }
  EXPECT_THAT(received, HasSubstr(expected_changes + "\n"));
  EXPECT_THAT(received, HasSubstr("event: footprints\nid: 1\ndata: {"));
  EXPECT_THAT(received, HasSubstr("\"name\":\"mug1\""));
}

TEST_F(ServerTest, EventsRefuseABadSeqAndResetAStaleOne) {
  StartServer(nullptr);
  auto bad = client_->Get("/events?since=x1");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  // A seq this map has not reached: the page must reload the state.
  auto stale = client_->Get("/events?since=99");
  ASSERT_TRUE(stale);
  EXPECT_EQ(stale->status, 200);
  EXPECT_THAT(stale->body, HasSubstr("event: reset\n"));
}

TEST_F(ServerTest, ABusyPortIsRefused) {
  StartServer(nullptr);
  WebOptions options;
  options.address = {"127.0.0.1", server_->port()};
  try {
    WebServer second(feed_, options);
    ADD_FAILURE() << "a second server bound the same port";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadValue);
    EXPECT_THAT(e.what(), HasSubstr(std::to_string(server_->port())));
  }
}

}  // namespace
}  // namespace semap::web
