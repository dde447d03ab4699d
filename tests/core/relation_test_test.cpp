// SPDX-License-Identifier: Apache-2.0
// Tests for the test catalogue: directional tests (paper Fig. 8), `on`, the
// calculi on non-box kinds, names and parameters.
#include "core/spatial/relation_test.h"

#include <memory>

#include <gtest/gtest.h>

#include "tests/common/expect_error.h"

namespace semap {
namespace {

// A box body of the given size standing on z = 0 in its own frame (REP-103:
// the base at the bottom), placed at xyz with yaw.
GeometrySet BoxAt(const Vec3& size, const Vec3& xyz, double yaw) {
  Shape shape;
  shape.kind = ShapeKind::kBox;
  shape.size = size;
  shape.origin = MakeTransformRpy(Vec3(0, 0, size.z() / 2), {0, 0, 0});
  auto body = std::make_shared<const TriangleMesh>(Tessellate(shape));
  return TransformGeometrySet(ComputeGeometrySet(body),
                              MakeTransformRpy(xyz, {0, 0, yaw}));
}

TestParams Relaxed() {
  TestParams p;
  p.mode = Mode::kRelaxed;
  return p;
}

TestParams WithGap(double gap) {
  TestParams p;
  p.gap = gap;
  return p;
}

TestParams WithRange(double range) {
  TestParams p;
  p.range = range;
  return p;
}

Operand Op(const GeometrySet& set, GeometryKind kind, const char* name) {
  return Operand{&set, kind, name};
}

bool Holds(TestKind kind, const GeometrySet& s, const GeometrySet& o,
           GeometryKind k = GeometryKind::kAabb3d, TestParams p = {}) {
  return Evaluate(kind, p, Op(s, k, "s"), Op(o, k, "o")).holds;
}

// Paper Fig. 8a: a table, one chair in front of it facing it and one chair
// behind another, facing away. Directions read in the object's own frame.
class Figure8 : public ::testing::Test {
 protected:
  GeometrySet table = BoxAt({1.6, 0.8, 0.75}, {0, 0, 0}, 0.0);
  // The chair at +x of the table faces the table (its front, +x, turned to
  // -x by a yaw of pi); the chair at -x faces away from the table.
  GeometrySet chair_facing = BoxAt({0.5, 0.5, 0.9}, {1.2, 0, 0}, M_PI);
  GeometrySet chair_away = BoxAt({0.5, 0.5, 0.9}, {-1.2, 0, 0}, M_PI);
};

TEST_F(Figure8, TableIsInFrontOfTheChairFacingIt) {
  EXPECT_TRUE(Holds(TestKind::kInFrontOf, table, chair_facing,
                    GeometryKind::kAabb3d, Relaxed()));
  EXPECT_FALSE(Holds(TestKind::kBehind, table, chair_facing,
                     GeometryKind::kAabb3d, Relaxed()));
}

TEST_F(Figure8, TableIsBehindTheChairFacingAway) {
  EXPECT_TRUE(Holds(TestKind::kBehind, table, chair_away,
                    GeometryKind::kAabb3d, Relaxed()));
  EXPECT_FALSE(Holds(TestKind::kInFrontOf, table, chair_away,
                     GeometryKind::kAabb3d, Relaxed()));
}

TEST_F(Figure8, ExtrinsicDirectionsIgnoreTheObjectsYaw) {
  TestParams p = Relaxed();
  p.frame = FrameMode::kExtrinsic;
  // In world axes the table lies at -x of the chair at +x: behind it.
  EXPECT_TRUE(Holds(TestKind::kBehind, table, chair_facing,
                    GeometryKind::kAabb3d, p));
  EXPECT_FALSE(Holds(TestKind::kInFrontOf, table, chair_facing,
                     GeometryKind::kAabb3d, p));
}

TEST_F(Figure8, StrictNeedsTheSubjectInsideTheProjection) {
  // The table (1.6 long) does not fit in the 0.5 wide projection of a chair.
  EXPECT_FALSE(Holds(TestKind::kInFrontOf, table, chair_facing));
  // A small box right in front of the facing chair does.
  const GeometrySet box = BoxAt({0.2, 0.2, 0.2}, {0.8, 0, 0}, 0.0);
  EXPECT_TRUE(Holds(TestKind::kInFrontOf, box, chair_facing));
}

TEST_F(Figure8, TwoDimensionalDirectionsUseFootprints) {
  EXPECT_TRUE(Holds(TestKind::kLeftOf, BoxAt({0.2, 0.2, 0.2}, {0, 0.6, 0}, 0),
                    table, GeometryKind::kHull2d));
  EXPECT_TRUE(Holds(TestKind::kRightOf,
                    BoxAt({0.2, 0.2, 0.2}, {0, -0.6, 0}, 0), table,
                    GeometryKind::kObb2d));
  EXPECT_THROW(Holds(TestKind::kAbove, table, table, GeometryKind::kHull2d),
               Error);
}

// Paper Fig. 8b: a teapot hovering 0.5 m over the table is above it but not
// on it; one resting on the top is both.
TEST(OnTest, HoveringTeapotIsAboveButNotOn) {
  const GeometrySet table = BoxAt({1.6, 0.8, 0.75}, {0, 0, 0}, 0.3);
  const GeometrySet hovering = BoxAt({0.25, 0.2, 0.2}, {0, 0, 1.25}, 1.0);
  const GeometrySet resting = BoxAt({0.25, 0.2, 0.2}, {0.3, 0.1, 0.75}, 1.0);
  EXPECT_TRUE(Holds(TestKind::kAbove, hovering, table));
  EXPECT_FALSE(Holds(TestKind::kOn, hovering, table));
  const TestOutcome on =
      Evaluate(TestKind::kOn, {}, Op(resting, GeometryKind::kAabb3d, "t"),
               Op(table, GeometryKind::kAabb3d, "table"));
  EXPECT_TRUE(on.holds);
  ASSERT_TRUE(on.value.has_value());
  EXPECT_NEAR(*on.value, 0.0, 1e-12);
  const TestOutcome hover =
      Evaluate(TestKind::kOn, {}, Op(hovering, GeometryKind::kAabb3d, "t"),
               Op(table, GeometryKind::kAabb3d, "table"));
  EXPECT_NEAR(*hover.value, 0.5, 1e-12);
  // A larger gap accepts the hovering teapot.
  EXPECT_TRUE(Holds(TestKind::kOn, hovering, table, GeometryKind::kAabb3d,
                    WithGap(0.6)));
}

TEST(OnTest, TallObjectOnADeskIsOn) {
  const GeometrySet desk = BoxAt({1.6, 0.8, 0.75}, {0, 0, 0}, 0.0);
  const GeometrySet monitor = BoxAt({0.2, 0.6, 1.5}, {0, 0, 0.75}, 0.0);
  EXPECT_TRUE(Holds(TestKind::kOn, monitor, desk));
}

TEST(OnTest, ObjectBesideTheTableIsNotOn) {
  const GeometrySet table = BoxAt({1.0, 1.0, 0.75}, {0, 0, 0}, 0.0);
  const GeometrySet overhanging = BoxAt({0.4, 0.4, 0.1}, {0.55, 0, 0.75}, 0);
  EXPECT_FALSE(Holds(TestKind::kOn, overhanging, table));
}

TEST(CalculusTest, Rcc8OnHullsAndFootprints) {
  const GeometrySet room = BoxAt({4, 4, 3}, {0, 0, 0}, 0.4);
  const GeometrySet inner = BoxAt({0.5, 0.5, 0.5}, {0, 0, 0}, 0.0);
  const GeometrySet far = BoxAt({0.5, 0.5, 0.5}, {10, 0, 0}, 0.0);
  auto label = [](TestKind k, const GeometrySet& a, const GeometrySet& b,
                  GeometryKind kind) {
    return Evaluate(k, {}, Op(a, kind, "a"), Op(b, kind, "b")).label;
  };
  // Resting on the floor: tangential proper part in 3D, ntpp in 2D.
  EXPECT_EQ(label(TestKind::kRcc8, inner, room, GeometryKind::kHull3d), "tpp");
  EXPECT_EQ(label(TestKind::kRcc8, inner, room, GeometryKind::kHull2d),
            "ntpp");
  EXPECT_EQ(label(TestKind::kRcc8, room, inner, GeometryKind::kObb3d), "tppi");
  EXPECT_EQ(label(TestKind::kRcc8, far, room, GeometryKind::kHull3d), "dc");
  EXPECT_EQ(label(TestKind::kRcc5, inner, room, GeometryKind::kHull2d), "pp");
  EXPECT_EQ(label(TestKind::kRcc8, room, room, GeometryKind::kHull2d), "eq");
  EXPECT_EQ(label(TestKind::kCardinal, far, room, GeometryKind::kAabb2d), "e");
  EXPECT_THROW(label(TestKind::kRcc8, inner, room, GeometryKind::kBody),
               Error);
}

TEST(CatalogueTest, NamesRoundTripAndRangeIsRequired) {
  for (const char* name :
       {"min_distance", "within_range", "in_front_of", "on", "rcc8",
        "rectangle", "fully_within_range", "contains", "in"}) {
    const auto kind = ParseTestKind(name);
    ASSERT_TRUE(kind.has_value()) << name;
    EXPECT_STREQ(ToString(*kind), name);
  }
  EXPECT_FALSE(ParseTestKind("near").has_value());
  const GeometrySet a = BoxAt({1, 1, 1}, {0, 0, 0}, 0);
  test::ExpectError([&] { Holds(TestKind::kWithinRange, a, a); },
                    ErrorCode::kBadValue, "", "range");
  EXPECT_TRUE(Holds(TestKind::kWithinRange, a, BoxAt({1, 1, 1}, {1.5, 0, 0}, 0),
                    GeometryKind::kAabb3d, WithRange(0.5)));
}

}  // namespace
}  // namespace semap
