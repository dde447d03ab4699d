// SPDX-License-Identifier: Apache-2.0
// Unit tests for the qualitative calculi: labels and their parsing, the
// boundary conventions of RCC8 on 2D and 3D boxes (with and without the
// quantisation factor), cardinal sectors, Allen's relations against the
// textbook definitions, the exact orientation predicate, convex polygon
// validation and RCC8 on polygons. QSRlib's recorded outputs are checked in
// qsr_qsrlib_test.cpp.
#include "core/qsr/qsr.h"

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace semap {
namespace {

QsrBox2 Box(double x0, double y0, double x1, double y1) {
  return QsrBox2{Vec2(x0, y0), Vec2(x1, y1)};
}

QsrBox3 Box3(double x0, double y0, double z0, double x1, double y1, double z1) {
  return QsrBox3{Vec3(x0, y0, z0), Vec3(x1, y1, z1)};
}

ConvexPolygon2 Poly(std::vector<Vec2> points) {
  auto p = ConvexPolygon2::Make(std::move(points), "test");
  EXPECT_TRUE(p.has_value());
  return p.value();
}

TEST(Qsr, LabelsAreQsrlibsAndRoundTrip) {
  const std::vector<std::string> rcc8 = {"dc",   "ec",   "po",    "tpp",
                                         "ntpp", "tppi", "ntppi", "eq"};
  for (std::size_t i = 0; i < rcc8.size(); ++i) {
    const auto r = static_cast<Rcc8>(i);
    EXPECT_EQ(ToString(r), rcc8[i]);
    EXPECT_EQ(ParseRcc8(rcc8[i]), r);
  }
  EXPECT_EQ(ToString(Rcc5::kDr), std::string("dr"));
  EXPECT_EQ(ToString(Rcc4::kPpi), std::string("ppi"));
  EXPECT_EQ(ToString(Rcc3::kO), std::string("o"));
  EXPECT_EQ(ToString(Rcc2::kC), std::string("c"));
  EXPECT_EQ(ParseCardinalDirection("nw"), CardinalDirection::kNw);
  EXPECT_EQ(ToString(CardinalDirection::kEq), std::string("eq"));
  const std::vector<std::string> allen = {
      "<", ">", "m", "mi", "o", "oi", "s", "si", "d", "di", "f", "fi", "="};
  for (std::size_t i = 0; i < allen.size(); ++i) {
    EXPECT_EQ(ToString(static_cast<AllenRelation>(i)), allen[i]);
    EXPECT_EQ(ParseAllenRelation(allen[i]), static_cast<AllenRelation>(i));
  }
  const RectangleRelation ra{AllenRelation::kMetBy, AllenRelation::kBefore};
  EXPECT_EQ(ToString(ra), "mi,<");
  EXPECT_EQ(ParseRectangleRelation("mi,<"), ra);
  EXPECT_EQ(ParseRectangleRelation("mi"), std::nullopt);
  EXPECT_EQ(ParseRcc8("EC"), std::nullopt);
  EXPECT_EQ(ParseQsrCalculus("cardir"), QsrCalculus::kCardir);
  EXPECT_EQ(ToString(QsrCalculus::kRa), std::string("ra"));
  EXPECT_EQ(
      ToString(BlockRelation{AllenRelation::kBefore, AllenRelation::kEquals,
                             AllenRelation::kMeets}),
      "<,=,m");
}

TEST(Qsr, CoarseningsFollowQsrlibsTable) {
  // Columns of the table in docs/qsr.md: rcc5, rcc4, rcc3, rcc2.
  struct Row {
    Rcc8 r8;
    const char *r5, *r4, *r3, *r2;
  };
  const std::vector<Row> rows = {
      {Rcc8::kDc, "dr", "dc", "dc", "dc"},
      {Rcc8::kEc, "dr", "po", "po", "c"},
      {Rcc8::kPo, "po", "po", "po", "c"},
      {Rcc8::kTpp, "pp", "pp", "o", "c"},
      {Rcc8::kNtpp, "pp", "pp", "o", "c"},
      {Rcc8::kEq, "eq", "pp", "o", "c"},
      {Rcc8::kTppi, "ppi", "ppi", "o", "c"},
      {Rcc8::kNtppi, "ppi", "ppi", "o", "c"},
  };
  for (const Row& row : rows) {
    SCOPED_TRACE(ToString(row.r8));
    EXPECT_EQ(ToString(ToRcc5(row.r8)), std::string(row.r5));
    EXPECT_EQ(ToString(ToRcc4(row.r8)), std::string(row.r4));
    EXPECT_EQ(ToString(ToRcc3(row.r8)), std::string(row.r3));
    EXPECT_EQ(ToString(ToRcc2(row.r8)), std::string(row.r2));
    EXPECT_EQ(Converse(Converse(row.r8)), row.r8);
  }
}

TEST(Qsr, BoxFromCentreAndSizeIsCentrePlusMinusHalf) {
  const QsrBox2 b = QsrBoxFromCenterSize(Vec2(1.0, 5.0), Vec2(5.0, 3.0));
  EXPECT_EQ(b.min, Vec2(-1.5, 3.5));
  EXPECT_EQ(b.max, Vec2(3.5, 6.5));
  const QsrBox3 c =
      QsrBoxFromCenterSize(Vec3(0.0, 0.0, 1.0), Vec3(2.0, 4.0, 0.0));
  EXPECT_EQ(c.min, Vec3(-1.0, -2.0, 1.0));
  EXPECT_EQ(c.max, Vec3(1.0, 2.0, 1.0));
}

TEST(Qsr, Rcc8OnBoxesBoundaryConventions) {
  const QsrBox2 a = Box(0, 0, 2, 2);
  EXPECT_EQ(ComputeRcc8(a, Box(0, 0, 2, 2)), Rcc8::kEq);
  EXPECT_EQ(ComputeRcc8(a, Box(2.5, 0, 4, 2)), Rcc8::kDc);
  // Touching along an edge or at a single corner is ec, never po.
  EXPECT_EQ(ComputeRcc8(a, Box(2, 0, 4, 2)), Rcc8::kEc);
  EXPECT_EQ(ComputeRcc8(a, Box(2, 2, 4, 4)), Rcc8::kEc);
  EXPECT_EQ(ComputeRcc8(a, Box(-1, 2, 0, 3)), Rcc8::kEc);
  EXPECT_EQ(ComputeRcc8(a, Box(1, 1, 3, 3)), Rcc8::kPo);
  // Containment sharing an edge line is tangential.
  EXPECT_EQ(ComputeRcc8(a, Box(0, 0.5, 1, 1)), Rcc8::kTppi);
  EXPECT_EQ(ComputeRcc8(Box(0, 0.5, 1, 1), a), Rcc8::kTpp);
  EXPECT_EQ(ComputeRcc8(Box(0.5, 0.5, 1, 1), a), Rcc8::kNtpp);
  EXPECT_EQ(ComputeRcc8(a, Box(0.5, 0.5, 1, 1)), Rcc8::kNtppi);
  // The README's data2 example: o1 inside o3 sharing the x edges.
  EXPECT_EQ(ComputeRcc8(Box(28, 17.5, 32, 20.5), Box(28, 17, 32, 21)),
            Rcc8::kTpp);
  // Points (QSRlib boxes without a size).
  const QsrBox2 p = Box(1, 1, 1, 1);
  EXPECT_EQ(ComputeRcc8(p, p), Rcc8::kEq);
  EXPECT_EQ(ComputeRcc8(p, Box(1, 2, 1, 2)), Rcc8::kDc);
  EXPECT_EQ(ComputeRcc8(p, a), Rcc8::kNtpp);
  EXPECT_EQ(ComputeRcc8(Box(2, 1, 2, 1), a), Rcc8::kTpp);
  EXPECT_EQ(ComputeRcc5(p, a), Rcc5::kPp);
  EXPECT_EQ(ComputeRcc4(a, a), Rcc4::kPp);
  EXPECT_EQ(ComputeRcc3(a, Box(2, 0, 4, 2)), Rcc3::kPo);
  EXPECT_EQ(ComputeRcc2(a, Box(2, 0, 4, 2)), Rcc2::kC);
}

TEST(Qsr, Rcc8QuantisationFactorKeepsQsrlibsQuirks) {
  const double q = 2.0;
  const QsrBox2 a = Box(0, 0, 2, 2);
  // dc needs a gap larger than 2q.
  EXPECT_EQ(ComputeRcc8(a, Box(6.5, 0, 8, 2), q), Rcc8::kDc);
  // A gap in [q, 2q] is ec; a smaller gap and a real overlap are po.
  EXPECT_EQ(ComputeRcc8(a, Box(5, 0, 7, 2), q), Rcc8::kEc);
  EXPECT_EQ(ComputeRcc8(a, Box(4, 0, 6, 2), q), Rcc8::kEc);
  EXPECT_EQ(ComputeRcc8(a, Box(3, 0, 5, 2), q), Rcc8::kPo);
  EXPECT_EQ(ComputeRcc8(a, Box(1, 1, 3, 3), q), Rcc8::kPo);
  // Containment ignores q; tangency uses it.
  const QsrBox2 big = Box(0, 0, 10, 10);
  EXPECT_EQ(ComputeRcc8(Box(1.5, 4, 5, 5), big, q), Rcc8::kTpp);
  EXPECT_EQ(ComputeRcc8(Box(2.5, 2.5, 7, 7), big, q), Rcc8::kNtpp);
  EXPECT_EQ(ComputeRcc8(Box(2.5, 2.5, 7, 7), big), Rcc8::kNtpp);
}

TEST(Qsr, Rcc8On3dBoxes) {
  const QsrBox3 room = Box3(0, 0, 0, 10, 10, 3);
  // A box resting on the floor touches the room's boundary: tpp.
  EXPECT_EQ(ComputeRcc8(Box3(1, 1, 0, 2, 2, 1), room), Rcc8::kTpp);
  EXPECT_EQ(ComputeRcc8(Box3(1, 1, 0.5, 2, 2, 1), room), Rcc8::kNtpp);
  EXPECT_EQ(ComputeRcc8(room, Box3(1, 1, 0.5, 2, 2, 1)), Rcc8::kNtppi);
  EXPECT_EQ(ComputeRcc8(room, room), Rcc8::kEq);
  // Stacked boxes share a face; edge and corner contacts are ec too.
  const QsrBox3 desk = Box3(0, 0, 0, 2, 1, 1);
  EXPECT_EQ(ComputeRcc8(Box3(0.5, 0.2, 1, 0.7, 0.4, 1.2), desk), Rcc8::kEc);
  EXPECT_EQ(ComputeRcc8(Box3(2, 1, 0, 3, 2, 1), desk), Rcc8::kEc);
  EXPECT_EQ(ComputeRcc8(Box3(2, 1, 1, 3, 2, 2), desk), Rcc8::kEc);
  // A gap along z alone disconnects boxes whose footprints overlap.
  EXPECT_EQ(ComputeRcc8(Box3(0.5, 0.2, 1.1, 0.7, 0.4, 1.2), desk), Rcc8::kDc);
  EXPECT_EQ(ComputeRcc8(Box3(1, 0.5, 0.5, 3, 2, 2), desk), Rcc8::kPo);
  EXPECT_EQ(ComputeRcc5(Box3(1, 1, 0, 2, 2, 1), room), Rcc5::kPp);
  // q acts on z as on x and y: a 0.1 gap within q is po.
  EXPECT_EQ(ComputeRcc8(Box3(0.5, 0.2, 1.1, 0.7, 0.4, 1.2), desk, 0.5),
            Rcc8::kPo);
}

TEST(Qsr, Rcc8On3dBoxesAgreesWith2dForThinSlabs) {
  // Both boxes on the same z slab: relations without containment are the
  // 2D ones; containment becomes tangential (the slab faces coincide).
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> coord(0, 8);
  for (int i = 0; i < 2000; ++i) {
    auto rnd_box = [&]() {
      int x0 = coord(rng), x1 = coord(rng), y0 = coord(rng), y1 = coord(rng);
      if (x0 > x1) std::swap(x0, x1);
      if (y0 > y1) std::swap(y0, y1);
      return Box(x0, y0, x1, y1);
    };
    const QsrBox2 a = rnd_box(), b = rnd_box();
    const Rcc8 r2 = ComputeRcc8(a, b);
    const Rcc8 r3 =
        ComputeRcc8(Box3(a.min.x(), a.min.y(), 0, a.max.x(), a.max.y(), 1),
                    Box3(b.min.x(), b.min.y(), 0, b.max.x(), b.max.y(), 1));
    Rcc8 want = r2;
    if (r2 == Rcc8::kNtpp) want = Rcc8::kTpp;
    if (r2 == Rcc8::kNtppi) want = Rcc8::kTppi;
    EXPECT_EQ(r3, want) << ToString(r2);
  }
}

TEST(Qsr, CardinalDirectionSectorsAndConvention) {
  // data1 frame 1: o1 at (5,5), o2 at (2,2): o1 is north-east of o2.
  const QsrBox2 o1 = QsrBoxFromCenterSize(Vec2(5, 5), Vec2(2, 2));
  const QsrBox2 o2 = QsrBoxFromCenterSize(Vec2(2, 2), Vec2(2, 2));
  EXPECT_EQ(ComputeCardinalDirection(o1, o2), CardinalDirection::kNe);
  EXPECT_EQ(ComputeCardinalDirection(o2, o1), CardinalDirection::kSw);
  EXPECT_EQ(ComputeCardinalDirection(o1, o1), CardinalDirection::kEq);
  const Vec2 origin(0, 0);
  EXPECT_EQ(ComputeCardinalDirection(Vec2(0, 1), origin),
            CardinalDirection::kN);
  EXPECT_EQ(ComputeCardinalDirection(Vec2(1, 0), origin),
            CardinalDirection::kE);
  EXPECT_EQ(ComputeCardinalDirection(Vec2(0, -1), origin),
            CardinalDirection::kS);
  EXPECT_EQ(ComputeCardinalDirection(Vec2(-1, 0), origin),
            CardinalDirection::kW);
  EXPECT_EQ(ComputeCardinalDirection(Vec2(1, 1), origin),
            CardinalDirection::kNe);
  EXPECT_EQ(ComputeCardinalDirection(Vec2(1, -1), origin),
            CardinalDirection::kSe);
  EXPECT_EQ(ComputeCardinalDirection(Vec2(-1, -1), origin),
            CardinalDirection::kSw);
  EXPECT_EQ(ComputeCardinalDirection(Vec2(-1, 1), origin),
            CardinalDirection::kNw);
  // Bearings up to 21.8 degrees either side of a sector's centre keep the
  // sector's label, and the converse pair gets the opposite one.
  for (int k = 0; k < 8; ++k) {
    const double centre = k * 45.0 * std::acos(-1.0) / 180.0;
    for (double off : {-0.38, 0.0, 0.38}) {  // radians, < 22.5 degrees
      const Vec2 a(std::sin(centre + off), std::cos(centre + off));
      const CardinalDirection d = ComputeCardinalDirection(a, origin);
      EXPECT_EQ(static_cast<int>(d), k) << k << " " << off;
      EXPECT_EQ(ComputeCardinalDirection(origin, a), Converse(d));
    }
  }
}

// Allen's relations from their textbook definitions, for s < e.
AllenRelation TextbookAllen(int s1, int e1, int s2, int e2) {
  using A = AllenRelation;
  if (e1 < s2) return A::kBefore;
  if (e2 < s1) return A::kAfter;
  if (e1 == s2) return A::kMeets;
  if (e2 == s1) return A::kMetBy;
  if (s1 == s2 && e1 == e2) return A::kEquals;
  if (s1 == s2) return e1 < e2 ? A::kStarts : A::kStartedBy;
  if (e1 == e2) return s1 > s2 ? A::kFinishes : A::kFinishedBy;
  if (s2 < s1 && e1 < e2) return A::kDuring;
  if (s1 < s2 && e2 < e1) return A::kContains;
  return s1 < s2 ? A::kOverlaps : A::kOverlappedBy;
}

TEST(Qsr, AllenRelationsMatchTextbookAndConverse) {
  std::set<AllenRelation> seen;
  for (int s1 = 0; s1 < 5; ++s1) {
    for (int e1 = s1; e1 < 5; ++e1) {
      for (int s2 = 0; s2 < 5; ++s2) {
        for (int e2 = s2; e2 < 5; ++e2) {
          const AllenRelation r = ComputeAllenRelation(s1, e1, s2, e2);
          seen.insert(r);
          // Converse consistency, except two equal points (m both ways).
          if (!(s1 == e1 && s1 == s2 && s2 == e2)) {
            EXPECT_EQ(ToString(ComputeAllenRelation(s2, e2, s1, e1)),
                      std::string(ToString(Converse(r))));
          }
          if (s1 < e1 && s2 < e2) {
            EXPECT_EQ(ToString(r),
                      std::string(ToString(TextbookAllen(s1, e1, s2, e2))))
                << s1 << " " << e1 << " " << s2 << " " << e2;
          }
        }
      }
    }
  }
  EXPECT_EQ(seen.size(), 13u);
  // Two equal points meet (QSRlib: rule m fires before =).
  EXPECT_EQ(ComputeAllenRelation(1, 1, 1, 1), AllenRelation::kMeets);
  // The README's data2 example, frame 1 on x.
  EXPECT_EQ(ComputeAllenRelation(22.5, 27.5, 19.5, 22.5),
            AllenRelation::kMetBy);
  const BlockRelation block =
      ComputeBlockRelation(Box3(0, 0, 0, 1, 1, 1), Box3(1, 0, 0.5, 2, 1, 0.7));
  EXPECT_EQ(ToString(block), "m,=,di");
}

TEST(Qsr, Orient2dIsExactNearDegenerateInput) {
  // Points near the line y = x on a grid of ulps: the exact sign is the
  // sign of (y - x); a plain double evaluation gets many of these wrong.
  const double ulp = std::nextafter(0.5, 1.0) - 0.5;
  const Vec2 b(12, 12), c(24, 24);
  for (int i = 0; i < 32; ++i) {
    for (int j = 0; j < 32; ++j) {
      const Vec2 a(0.5 + i * ulp, 0.5 + j * ulp);
      const int want = j > i ? 1 : (j < i ? -1 : 0);
      EXPECT_EQ(internal::Orient2d(b, c, a), want) << i << " " << j;
      EXPECT_EQ(internal::Orient2d(a, b, c), want) << i << " " << j;
    }
  }
  EXPECT_EQ(internal::Orient2d(Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)), 1);
  EXPECT_EQ(internal::Orient2d(Vec2(0, 0), Vec2(1, 0), Vec2(0, -1)), -1);
  // Collinear by construction, exactly representable: zero.
  EXPECT_EQ(
      internal::Orient2d(Vec2(0.25, 0.5), Vec2(1.25, 2.5), Vec2(3.25, 6.5)), 0);
}

TEST(Qsr, ConvexPolygonValidation) {
  // Clockwise input is reversed to counter-clockwise.
  const auto cw =
      ConvexPolygon2::Make({Vec2(0, 0), Vec2(0, 1), Vec2(1, 1), Vec2(1, 0)});
  ASSERT_TRUE(cw.has_value());
  EXPECT_EQ(
      internal::Orient2d(cw->points()[0], cw->points()[1], cw->points()[2]), 1);
  // A repeated closing vertex and a collinear vertex are accepted.
  const auto closed = ConvexPolygon2::Make(
      {Vec2(0, 0), Vec2(1, 0), Vec2(2, 0), Vec2(2, 2), Vec2(0, 0)});
  ASSERT_TRUE(closed.has_value());
  EXPECT_EQ(closed->num_points(), 4);

  auto expect_error = [](std::vector<Vec2> pts, ErrorCode code,
                         const std::string& part) {
    const auto p = ConvexPolygon2::Make(std::move(pts), "hull of desk");
    ASSERT_FALSE(p.has_value());
    EXPECT_EQ(p.errors().front().code, code);
    EXPECT_EQ(p.errors().front().location, "hull of desk");
    EXPECT_NE(p.errors().front().message.find(part), std::string::npos)
        << p.errors().front().message;
  };
  expect_error({Vec2(0, 0), Vec2(1, 0)}, ErrorCode::kBadValue, "at least 3");
  expect_error({Vec2(0, 0), Vec2(1, 0), Vec2(2, 0)}, ErrorCode::kBadValue,
               "doubles back");
  expect_error({Vec2(0, 0), Vec2(2, 0), Vec2(1, 0.2), Vec2(2, 2), Vec2(0, 2)},
               ErrorCode::kBadValue, "not convex");
  expect_error({Vec2(0, 0), Vec2(1, std::nan("")), Vec2(0, 1)},
               ErrorCode::kNotANumber, "vertex 1");
  // A pentagram turns the same way at every vertex but winds twice.
  std::vector<Vec2> star;
  for (int i = 0; i < 5; ++i) {
    const double t = i * 4.0 * std::acos(-1.0) / 5.0;
    star.emplace_back(std::cos(t), std::sin(t));
  }
  expect_error(star, ErrorCode::kBadValue, "winds");
  EXPECT_FALSE(ConvexPolygon2::FromBox(Box(0, 0, 0, 1)).has_value());
}

TEST(Qsr, Rcc8OnConvexPolygons) {
  const ConvexPolygon2 square =
      Poly({Vec2(0, 0), Vec2(4, 0), Vec2(4, 4), Vec2(0, 4)});
  // A diamond touching the square at one corner, rotated squares apart.
  const ConvexPolygon2 diamond =
      Poly({Vec2(5, 4), Vec2(6, 5), Vec2(5, 6), Vec2(4, 5)});
  EXPECT_EQ(ComputeRcc8(square, diamond), Rcc8::kDc);
  const ConvexPolygon2 touching =
      Poly({Vec2(4, 4), Vec2(5, 3), Vec2(6, 4), Vec2(5, 5)});
  EXPECT_EQ(ComputeRcc8(square, touching), Rcc8::kEc);
  EXPECT_EQ(ComputeRcc8(touching, square), Rcc8::kEc);
  // Separated only along a diagonal axis: the bounding boxes overlap.
  const ConvexPolygon2 tri1 = Poly({Vec2(0, 0), Vec2(2, 0), Vec2(0, 2)});
  const ConvexPolygon2 tri2 = Poly({Vec2(2, 2), Vec2(0.1, 2), Vec2(2, 0.1)});
  EXPECT_EQ(ComputeRcc8(tri1, tri2), Rcc8::kDc);
  const ConvexPolygon2 tri3 = Poly({Vec2(2, 2), Vec2(0, 2), Vec2(2, 0)});
  EXPECT_EQ(ComputeRcc8(tri1, tri3), Rcc8::kEc);  // share the diagonal
  // Containment: a triangle with a vertex on the square's edge is tpp.
  const ConvexPolygon2 inner_touch = Poly({Vec2(1, 1), Vec2(4, 2), Vec2(1, 3)});
  EXPECT_EQ(ComputeRcc8(inner_touch, square), Rcc8::kTpp);
  EXPECT_EQ(ComputeRcc8(square, inner_touch), Rcc8::kTppi);
  const ConvexPolygon2 inner = Poly({Vec2(1, 1), Vec2(3, 2), Vec2(1, 3)});
  EXPECT_EQ(ComputeRcc8(inner, square), Rcc8::kNtpp);
  EXPECT_EQ(ComputeRcc8(square, inner), Rcc8::kNtppi);
  EXPECT_EQ(ComputeRcc5(inner, square), Rcc5::kPp);
  // The same square with a different start vertex and an extra collinear
  // vertex is eq.
  const ConvexPolygon2 same =
      Poly({Vec2(4, 4), Vec2(0, 4), Vec2(0, 0), Vec2(2, 0), Vec2(4, 0)});
  EXPECT_EQ(ComputeRcc8(square, same), Rcc8::kEq);
  const ConvexPolygon2 overlap =
      Poly({Vec2(3, 3), Vec2(6, 3), Vec2(6, 6), Vec2(3, 6)});
  EXPECT_EQ(ComputeRcc8(square, overlap), Rcc8::kPo);
  EXPECT_EQ(ComputeRcc5(square, touching), Rcc5::kDr);
}

TEST(Qsr, ComputeQsrLabelUsesQsrlibsText) {
  const QsrBox2 a = Box(22.5, 0, 27.5, 1);
  const QsrBox2 b = Box(19.5, 5, 22.5, 6);
  EXPECT_EQ(ComputeQsrLabel(QsrCalculus::kRa, a, b), "mi,<");
  EXPECT_EQ(ComputeQsrLabel(QsrCalculus::kRcc8, a, b), "dc");
  EXPECT_EQ(ComputeQsrLabel(QsrCalculus::kRcc5, a, b), "dr");
  EXPECT_EQ(ComputeQsrLabel(QsrCalculus::kRcc2, a, b, 10.0), "c");
  EXPECT_EQ(ComputeQsrLabel(QsrCalculus::kCardir, a, b), "se");
}

}  // namespace
}  // namespace semap
