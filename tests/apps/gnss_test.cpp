// SPDX-License-Identifier: Apache-2.0
// GNSS fixes (core/common/geodetic.h, `gnss` update lines): the conversion
// against GeographicLib's own published example, the heading convention,
// and the engine on examples/agriculture/farm.yaml: a fix places the
// harvester; a bad fix (not a number, latitude or longitude out of range,
// unknown frame, a frame not under `map`, a scene without an origin) is
// refused with its error code and changes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <limits>
#include <string>

#include "core/common/geodetic.h"
#include "core/scene/scene.h"
#include "incremental/update_batch.h"
#include "rules/semantic_map.h"

namespace semap {
namespace {

constexpr double kPi = 3.14159265358979323846;
const std::string kFarm =
    std::string(SEMAP_SOURCE_DIR) + "/examples/agriculture/farm.yaml";

// GeographicLib's CartConvert documentation: "echo 33.3 44.4 6000 |
// CartConvert -l 33 44 20" prints "37288.97 33374.29 5783.64" (two
// decimals, so within 0.01 m).
TEST(Geodetic, LocalCartesianMatchesGeographicLibsPublishedExample) {
  const GeodeticOrigin origin{33.0, 44.0, 20.0};
  const Vec3 p = GeodeticToMap(origin, 33.3, 44.4, 6000.0);
  EXPECT_NEAR(p.x(), 37288.97, 0.01);
  EXPECT_NEAR(p.y(), 33374.29, 0.01);
  EXPECT_NEAR(p.z(), 5783.64, 0.01);
  const GeodeticPoint back = MapToGeodetic(origin, p);
  EXPECT_NEAR(back.lat, 33.3, 1e-12);
  EXPECT_NEAR(back.lon, 44.4, 1e-12);
  EXPECT_NEAR(back.alt, 6000.0, 1e-6);
}

TEST(Geodetic, TheOriginIsTheMapOriginAndNorthIsPlusY) {
  const GeodeticOrigin origin{52.2833, 8.05, 60.0};
  EXPECT_LT(GeodeticToMap(origin, 52.2833, 8.05, 60.0).norm(), 1e-9);
  const Vec3 north = GeodeticToMap(origin, 52.2933, 8.05, 60.0);
  EXPECT_NEAR(north.x(), 0.0, 1e-6);
  EXPECT_GT(north.y(), 1100.0);  // 0.01 deg of latitude: about 1113 m
  const Vec3 east = GeodeticToMap(origin, 52.2833, 8.06, 60.0);
  EXPECT_GT(east.x(), 600.0);  // 0.01 deg of longitude here: about 682 m
  EXPECT_NEAR(east.y(), 0.0, 0.1);
}

double YawOf(const Transform& X) {
  const Vec3 x = X.linear().col(0);
  return std::atan2(x.y(), x.x());
}

TEST(Geodetic, HeadingIsDegreesClockwiseFromNorth) {
  const GeodeticOrigin origin{52.2833, 8.05, 60.0};
  const struct {
    double heading, yaw;
  } cases[] = {{0, kPi / 2}, {90, 0}, {180, -kPi / 2}, {270, kPi}, {45, kPi / 4},
               {-90, kPi}, {450, 0}};
  for (const auto& c : cases) {
    auto X = GnssPose(origin, {52.2833, 8.05, 60.0, c.heading}, "fix");
    ASSERT_TRUE(X.has_value());
    EXPECT_NEAR(std::remainder(YawOf(*X) - c.yaw, 2 * kPi), 0.0, 1e-6)
        << "heading " << c.heading;
    EXPECT_NEAR(X->linear().col(2).z(), 1.0, 1e-12);  // level
  }
}

TEST(Geodetic, BadFixesAreRefusedWithTheirCodes) {
  const GeodeticOrigin o{52.0, 8.0, 0.0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const struct {
    GnssFix fix;
    ErrorCode code;
  } cases[] = {{{nan, 8, 0, 0}, ErrorCode::kNotANumber},
               {{52, inf, 0, 0}, ErrorCode::kNotANumber},
               {{52, 8, 0, nan}, ErrorCode::kNotANumber},
               {{90.5, 8, 0, 0}, ErrorCode::kBadValue},
               {{-91, 8, 0, 0}, ErrorCode::kBadValue},
               {{52, 180.5, 0, 0}, ErrorCode::kBadValue},
               {{52, 8, 2e7, 0}, ErrorCode::kBadValue}};
  for (const auto& c : cases) {
    auto X = GnssPose(o, c.fix, "fix");
    ASSERT_FALSE(X.has_value()) << c.fix.lat << " " << c.fix.lon;
    EXPECT_EQ(X.errors().front().code, c.code) << X.errors().front().ToString();
  }
}

TEST(GeodeticOrigin, IsReadCheckedAndWrittenBack) {
  const std::string head = "semap: 1\ngeodetic_origin: ";
  const SceneDescription s =
      LoadSceneString(head + "{lat: 52.5, lon: -3.25, alt: 12}\n", ".", "o.yaml");
  ASSERT_TRUE(s.geodetic_origin.has_value());
  EXPECT_EQ(*s.geodetic_origin, (GeodeticOrigin{52.5, -3.25, 12.0}));
  for (const std::string& text : {SceneToYaml(s), SceneToJson(s)}) {
    EXPECT_EQ(LoadSceneString(text, ".", "back").geodetic_origin, s.geodetic_origin)
        << text;
  }
  EXPECT_FALSE(LoadSceneString("semap: 1\n", ".", "none.yaml").geodetic_origin);
  const struct {
    std::string value;
    ErrorCode code;
    std::string needle;
  } bad[] = {{"{lat: 95, lon: 0}", ErrorCode::kBadValue, "latitude 95"},
             {"{lat: 0, lon: 200}", ErrorCode::kBadValue, "longitude 200"},
             {"{lat: .nan, lon: 0}", ErrorCode::kNotANumber, "geodetic_origin.lat"},
             {"{lon: 0}", ErrorCode::kMissingField, "lat"},
             {"{lat: 1, lon: 2, height: 3}", ErrorCode::kBadValue, "height"}};
  for (const auto& c : bad) {
    try {
      LoadSceneString(head + c.value + "\n", ".", "bad.yaml");
      ADD_FAILURE() << c.value << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), c.code) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.yaml:2"), std::string::npos) << e.what();
    }
  }
}

class FarmGnss : public ::testing::Test {
 protected:
  static const SceneDescription& Farm() {
    static const SceneDescription kScene = LoadScene(kFarm);
    return kScene;
  }
  static GnssFix FixAt(double x, double y, std::optional<double> heading) {
    const GeodeticPoint g = MapToGeodetic(*Farm().geodetic_origin, Vec3(x, y, 0));
    return {g.lat, g.lon, g.alt, heading};
  }
};

TEST_F(FarmGnss, AFixPlacesTheHarvesterAndItsAuger) {
  rules::SemanticMap map(Farm());
  const World& world = map.engine().world();
  incremental::UpdateBatch batch;
  batch.Gnss("harvester", FixAt(100.0, 150.0, 90.0));
  auto result = map.Apply(batch);
  ASSERT_TRUE(result.has_value()) << result.errors().front().ToString();
  const Transform& X = world.world_pose(*world.FindInstance("harvester"));
  EXPECT_NEAR(X.translation().x(), 100.0, 1e-6);
  EXPECT_NEAR(X.translation().y(), 150.0, 1e-6);
  EXPECT_NEAR(X.translation().z(), 0.0, 1e-6);
  EXPECT_NEAR(YawOf(X), 0.0, 1e-4);  // east, up to the meridian convergence
  // The auger rides the swivel link: 1 m behind and 1.2 m left of the
  // harvester's centre, which now faces east.
  const Transform& A = world.world_pose(*world.FindInstance("auger"));
  EXPECT_NEAR(A.translation().x(), 99.0, 1e-3);
  EXPECT_NEAR(A.translation().y(), 151.2, 1e-3);
}

TEST_F(FarmGnss, AFixWithoutHeadingKeepsTheOrientation) {
  rules::SemanticMap map(Farm());
  const World& world = map.engine().world();
  incremental::UpdateBatch batch;
  batch.Gnss("harvester", FixAt(100.0, 150.0, 90.0));
  // Later in the same batch: a fix without heading, then one more.
  batch.Gnss("harvester", FixAt(110.0, 140.0, std::nullopt));
  ASSERT_TRUE(map.Apply(batch).has_value());
  const InstanceId harvester = *world.FindInstance("harvester");
  const Transform X = world.world_pose(harvester);
  EXPECT_NEAR(X.translation().x(), 110.0, 1e-6);
  EXPECT_NEAR(X.translation().y(), 140.0, 1e-6);
  EXPECT_NEAR(YawOf(X), 0.0, 1e-4);  // still east
  incremental::UpdateBatch again;
  again.Gnss("harvester", FixAt(120.0, 130.0, std::nullopt));
  ASSERT_TRUE(map.Apply(again).has_value());
  const Transform Y = world.world_pose(harvester);
  EXPECT_NEAR(Y.translation().x(), 120.0, 1e-6);
  EXPECT_TRUE(Y.linear().isApprox(X.linear(), 1e-12));
  // The line form: no "heading" key.
  auto line = incremental::ParseUpdateStream(
      "{\"gnss\": {\"frame\": \"harvester\", \"lat\": 52.1, \"lon\": 8.2}}\n");
  ASSERT_TRUE(line.has_value());
  const auto& g = std::get<incremental::GnssUpdate>(line->front().updates[0].op);
  EXPECT_FALSE(g.fix.heading.has_value());
  EXPECT_EQ(incremental::WriteUpdateLines(line->front()).find("heading"),
            std::string::npos);
}

TEST_F(FarmGnss, ABadFixChangesNothing) {
  rules::SemanticMap map(Farm());
  const World& world = map.engine().world();
  const InstanceId harvester = *world.FindInstance("harvester");
  const Transform before = world.world_pose(harvester);
  const size_t facts = map.engine().num_facts();
  const uint64_t seq = map.engine().seq();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const struct {
    std::string frame;
    GnssFix fix;
    ErrorCode code;
  } cases[] = {
      {"harvester", {nan, 8.05, 60, 0}, ErrorCode::kNotANumber},
      {"harvester", {95.0, 8.05, 60, 0}, ErrorCode::kBadValue},
      {"harvester", {52.2833, -200, 60, 0}, ErrorCode::kBadValue},
      {"combine", FixAt(10, 10, 0), ErrorCode::kUnknownFrame},
      {"auger", FixAt(10, 10, 0), ErrorCode::kInvalidState},
      {"harvester/auger_mount", FixAt(10, 10, 0), ErrorCode::kInvalidState},
      {"map", FixAt(10, 10, 0), ErrorCode::kInvalidState},
  };
  for (const auto& c : cases) {
    // A good fix of the tractor first: the whole batch must be refused.
    incremental::UpdateBatch batch;
    batch.Gnss("tractor", FixAt(50, 50, 0));
    batch.Gnss(c.frame, c.fix);
    auto result = map.Apply(batch);
    ASSERT_FALSE(result.has_value()) << c.frame;
    EXPECT_EQ(result.errors().front().code, c.code)
        << result.errors().front().ToString();
    EXPECT_NE(result.errors().front().location.find("gnss frame \"" + c.frame),
              std::string::npos)
        << result.errors().front().ToString();
    EXPECT_TRUE(world.world_pose(harvester).isApprox(before, 0.0));
    EXPECT_NEAR(world.world_pose(*world.FindInstance("tractor")).translation().y(),
                40.0, 1e-12);
    EXPECT_EQ(map.engine().num_facts(), facts);
    EXPECT_EQ(map.engine().seq(), seq);
  }
}

TEST_F(FarmGnss, ASceneWithoutAnOriginRefusesFixes) {
  SceneDescription scene = Farm();
  scene.geodetic_origin.reset();
  rules::SemanticMap map(scene);
  incremental::UpdateBatch batch;
  batch.Gnss("harvester", {52.2833, 8.05, 60.0, 0.0});
  auto result = map.Apply(batch);
  ASSERT_FALSE(result.has_value());
  EXPECT_EQ(result.errors().front().code, ErrorCode::kInvalidState);
  EXPECT_NE(result.errors().front().message.find("geodetic_origin"),
            std::string::npos);
}

// The auger's parent is a link frame of the harvester; only non-root links
// of the instance's model are frames an instance may hang from.
TEST_F(FarmGnss, InstancesHangFromLinkFramesOnly) {
  std::ifstream in(kFarm);
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  const std::string dir = std::string(SEMAP_SOURCE_DIR) + "/examples/agriculture";
  const std::string good = "parent: harvester/auger_mount";
  ASSERT_NE(text.find(good), std::string::npos);
  for (const char* parent : {"harvester/body", "harvester/wheel",
                            "combine/auger_mount", "harvester/"}) {
    std::string bad = text;
    bad.replace(bad.find(good), good.size(), std::string("parent: ") + parent);
    try {
      LoadSceneString(bad, dir, "farm.yaml");
      ADD_FAILURE() << parent << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kUnknownFrame) << e.what();
      EXPECT_NE(std::string(e.what()).find("instances[7].parent"), std::string::npos)
          << e.what();
    }
  }
}

TEST(GnssLine, ParsesAndRefusesLikeEveryUpdateLine) {
  auto ok = incremental::ParseUpdateStream(
      "{\"gnss\": {\"frame\": \"harvester\", \"lat\": 52.1, \"lon\": 8.2, "
      "\"heading\": 270}}\n");
  ASSERT_TRUE(ok.has_value());
  const auto& g = std::get<incremental::GnssUpdate>(ok->front().updates[0].op);
  EXPECT_EQ(g.frame, "harvester");
  EXPECT_EQ(g.fix, (GnssFix{52.1, 8.2, 0.0, 270.0}));
  // Written back and read again: the same batch.
  auto again = incremental::ParseUpdateStream(
      incremental::WriteUpdateLines(ok->front()));
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(std::get<incremental::GnssUpdate>(again->front().updates[0].op), g);
  auto missing = incremental::ParseUpdateStream(
      "{\"gnss\": {\"frame\": \"harvester\", \"lon\": 8.2, \"heading\": 0}}\n");
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.errors().front().code, ErrorCode::kMissingField);
  auto unknown = incremental::ParseUpdateStream(
      "{\"gnss\": {\"frame\": \"h\", \"lat\": 1, \"lon\": 2, \"heading\": 0, "
      "\"speed\": 3}}\n");
  ASSERT_FALSE(unknown.has_value());
  EXPECT_EQ(unknown.errors().front().code, ErrorCode::kBadValue);
}

}  // namespace
}  // namespace semap
