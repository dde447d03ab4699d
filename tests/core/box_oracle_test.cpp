// SPDX-License-Identifier: Apache-2.0
// The directional tests, `on`, RCC8/RCC5 and the cardinal direction checked
// against the independent box oracle (tests/core/box_oracle.h): exhaustively
// on small integer grids (touching faces, shared edges and corners, equal
// boxes, zero gaps, points on faces all occur exactly), for every subject
// kind, every parameter (model, mode, scale, frame, gap) and objects turned
// by quarter turns (so intrinsic and extrinsic differ); then random yawed
// boxes in general position. Each test prints how many configurations it
// compared.
#include "tests/core/box_oracle.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/geometry/geometry_set.h"
#include "core/geometry/mesh.h"
#include "core/spatial/relation_test.h"
#include "tests/common/test_scale.h"

namespace semap {
namespace {

using oracle::AxisTurn;
using oracle::Box;
using oracle::Dir;
using oracle::DirParams;
using oracle::P3;
using oracle::PosedBox;

const std::vector<GeometryKind> k3d = {
    GeometryKind::kPosition3d, GeometryKind::kAabb3d, GeometryKind::kObb3d,
    GeometryKind::kHull3d, GeometryKind::kBody};
const std::vector<GeometryKind> k2d = {
    GeometryKind::kPosition2d, GeometryKind::kAabb2d, GeometryKind::kObb2d,
    GeometryKind::kHull2d, GeometryKind::kFootprint2d};

bool IsPosition(GeometryKind k) {
  return k == GeometryKind::kPosition2d || k == GeometryKind::kPosition3d;
}
bool IsAabb(GeometryKind k) {
  return k == GeometryKind::kAabb2d || k == GeometryKind::kAabb3d;
}

// ---- The code under test: geometry sets of posed boxes ---------------------

Mat3 Matrix(const AxisTurn& t) {
  Mat3 R = Mat3::Zero();
  for (int i = 0; i < 3; ++i) R(t.axis[i], i) = t.sign[i];
  return R;
}

Vec3 V(const P3& p) {
  return Vec3(p[0], p[1], p[2]);
}

// The body set of a box given in its own frame, computed once per box.
const GeometrySet& BodySet(const Box& body) {
  static std::map<std::array<double, 6>, GeometrySet> cache;
  const std::array<double, 6> key = {body.lo[0], body.lo[1], body.lo[2],
                                     body.hi[0], body.hi[1], body.hi[2]};
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  Shape shape;
  shape.kind = ShapeKind::kBox;
  shape.size = V(body.hi) - V(body.lo);
  shape.origin =
      MakeTransform((V(body.hi) + V(body.lo)) / 2.0, Mat3::Identity());
  auto mesh = std::make_shared<const TriangleMesh>(Tessellate(shape));
  return cache.emplace(key, ComputeGeometrySet(mesh)).first->second;
}

GeometrySet SetOf(const Box& body, const Transform& X) {
  return TransformGeometrySet(BodySet(body), X);
}

GeometrySet SetOf(const PosedBox& b) {
  return SetOf(b.body, MakeTransform(V(b.origin), Matrix(b.turn)));
}

TestKind KindOf(Dir d) {
  switch (d) {
    case Dir::kFront:
      return TestKind::kInFrontOf;
    case Dir::kBehind:
      return TestKind::kBehind;
    case Dir::kLeft:
      return TestKind::kLeftOf;
    case Dir::kRight:
      return TestKind::kRightOf;
    case Dir::kAbove:
      return TestKind::kAbove;
    case Dir::kBelow:
      return TestKind::kBelow;
  }
  return TestKind::kAbove;
}

TestParams ParamsOf(const DirParams& p) {
  TestParams t;
  t.model =
      p.halfspace ? DirectionModel::kHalfSpace : DirectionModel::kProjection;
  t.mode = p.strict ? Mode::kStrict : Mode::kRelaxed;
  t.scale = p.scale;
  t.frame = p.extrinsic ? FrameMode::kExtrinsic : FrameMode::kIntrinsic;
  return t;
}

std::string Text(const Box& b) {
  char s[160];
  std::snprintf(s, sizeof s, "[%g %g %g]..[%g %g %g]", b.lo[0], b.lo[1],
                b.lo[2], b.hi[0], b.hi[1], b.hi[2]);
  return s;
}

std::string Text(const DirParams& p) {
  return std::string(p.halfspace ? "halfspace" : "projection") + " " +
         (p.strict ? "strict" : "relaxed") + " scale " +
         std::to_string(p.scale) + (p.extrinsic ? " extrinsic" : " intrinsic");
}

// Counts comparisons and keeps the first few disagreements.
class Tally {
 public:
  template <class T>
  void Compare(const T& want, const T& got,
               const std::function<std::string()>& describe) {
    ++checked_;
    if (want == got) return;
    if (++failed_ <= 12) report_ += describe() + "\n";
  }
  long checked() const { return checked_; }
  void Expect(const char* what) const {
    std::printf("%s: %ld configurations compared\n", what, checked_);
    EXPECT_EQ(failed_, 0) << failed_ << " of " << checked_
                          << " disagree with the oracle, e.g.\n"
                          << report_;
    EXPECT_GT(checked_, 0);
  }

 private:
  long checked_ = 0;
  long failed_ = 0;
  std::string report_;
};

// ---- Grid subjects
// -----------------------------------------------------------

// A subject: a box standing on its frame origin (REP-103: base at the
// bottom, the origin in the middle of the bottom face).
struct Subject {
  Box box;
  Box point;  // the origin
  GeometrySet set;
};

Subject MakeSubject(const Box& box) {
  Subject s;
  s.box = box;
  const P3 o = {(box.lo[0] + box.hi[0]) / 2, (box.lo[1] + box.hi[1]) / 2,
                box.lo[2]};
  s.point = {o, o};
  Box body;
  for (int i = 0; i < 3; ++i) {
    body.lo[i] = box.lo[i] - o[i];
    body.hi[i] = box.hi[i] - o[i];
  }
  s.set = SetOf(body, MakeTransform(V(o), Mat3::Identity()));
  return s;
}

// Every proper interval with integer end points in [lo, hi].
std::vector<std::pair<double, double>> Intervals(int lo, int hi) {
  std::vector<std::pair<double, double>> out;
  for (int a = lo; a <= hi; ++a) {
    for (int b = a + 1; b <= hi; ++b) out.emplace_back(a, b);
  }
  return out;
}

// Every box with integer corners in the three ranges.
std::vector<Subject> GridSubjects(std::array<std::pair<int, int>, 3> range) {
  std::vector<Subject> out;
  const auto xs = Intervals(range[0].first, range[0].second);
  const auto ys = Intervals(range[1].first, range[1].second);
  const auto zs = Intervals(range[2].first, range[2].second);
  for (const auto& x : xs) {
    for (const auto& y : ys) {
      for (const auto& z : zs) {
        out.push_back(MakeSubject(
            Box{{x.first, y.first, z.first}, {x.second, y.second, z.second}}));
      }
    }
  }
  return out;
}

// ---- Directional tests on the grid
// -------------------------------------------

// The object: the world box [1,3] x [1,2] x [1,2] (extents 2, 1, 1: the
// projection and half-space depths differ per axis), its own frame turned
// by a quarter turn, so that intrinsic front is another world direction.
const Box kObjectWorld = {{1, 1, 1}, {3, 2, 2}};

PosedBox TurnedObject(const AxisTurn& turn) {
  PosedBox o;
  o.turn = turn;
  o.origin = kObjectWorld.lo;
  for (int i = 0; i < 3; ++i) {
    const int a = turn.axis[i];
    const double e = kObjectWorld.hi[a] - kObjectWorld.lo[a];
    o.body.lo[i] = turn.sign[i] > 0 ? 0.0 : -e;
    o.body.hi[i] = turn.sign[i] > 0 ? e : 0.0;
  }
  return o;
}

// Identity, yaw 90, yaw 180, upside down (roll 180), front up (pitch -90).
const std::vector<AxisTurn> kTurns = {{{0, 1, 2}, {1, 1, 1}},
                                      {{1, 0, 2}, {1, -1, 1}},
                                      {{0, 1, 2}, {-1, -1, 1}},
                                      {{0, 1, 2}, {1, -1, -1}},
                                      {{2, 1, 0}, {1, 1, -1}}};

const std::vector<Dir> kDirs3d = {Dir::kFront, Dir::kBehind, Dir::kLeft,
                                  Dir::kRight, Dir::kAbove,  Dir::kBelow};
const std::vector<Dir> kDirs2d = {Dir::kFront, Dir::kBehind, Dir::kLeft,
                                  Dir::kRight};

// Every parameter combination: the frames (intrinsic for every turn,
// extrinsic for one turned object), models, scales and modes.
std::vector<std::pair<PosedBox, DirParams>> DirectionalConfigs() {
  std::vector<std::pair<PosedBox, DirParams>> out;
  for (size_t t = 0; t <= kTurns.size(); ++t) {
    const bool extrinsic = t == kTurns.size();
    const PosedBox object = TurnedObject(kTurns[extrinsic ? 1 : t]);
    for (bool halfspace : {false, true}) {
      for (double scale : {1.0, 0.5}) {
        for (bool strict : {true, false}) {
          out.push_back(
              {object, DirParams{halfspace, strict, scale, extrinsic}});
        }
      }
    }
  }
  return out;
}

// Compares one kind pair over the subjects (every `stride`-th).
void CompareDirectional(const std::vector<Subject>& subjects,
                        const std::vector<Dir>& dirs, GeometryKind sk,
                        GeometryKind ok, size_t stride, int dims,
                        Tally& tally) {
  for (const auto& config : DirectionalConfigs()) {
    // Named copies: clang 14 cannot capture structured bindings.
    const auto& object = config.first;
    const auto& p = config.second;
    const GeometrySet oset = SetOf(object);
    const Operand oo{&oset, ok, "object"};
    const TestParams tp = ParamsOf(p);
    for (size_t i = 0; i < subjects.size(); i += stride) {
      const Subject& s = subjects[i];
      const Box& sb = IsPosition(sk) ? s.point : s.box;
      const Operand so{&s.set, sk, "subject"};
      for (Dir d : dirs) {
        const bool want = oracle::Directional(sb, object, d, p, dims);
        const bool got = Evaluate(KindOf(d), tp, so, oo).holds;
        tally.Compare(want, got, [&] {
          return std::string(ToString(KindOf(d))) + " " + ToString(sk) +
                 " subject " + Text(sb) + " object " + Text(object.body) +
                 " turned to " + Text(oracle::WorldBox(object)) + " " +
                 Text(p) + ": oracle " + std::to_string(want) + ", code " +
                 std::to_string(got);
        });
      }
    }
  }
}

TEST(BoxOracle, TurnedObjectsLandOnTheirWorldBox) {
  for (const AxisTurn& t : kTurns) {
    const PosedBox o = TurnedObject(t);
    const Box w = oracle::WorldBox(o);
    const GeometrySet set = SetOf(o);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(w.lo[i], kObjectWorld.lo[i]);
      EXPECT_EQ(w.hi[i], kObjectWorld.hi[i]);
      EXPECT_EQ(set.aabb3.min[i], kObjectWorld.lo[i]);
      EXPECT_EQ(set.aabb3.max[i], kObjectWorld.hi[i]);
    }
  }
}

// Boxes with integer corners in x [-1, 5], y and z [-1, 4]; footprints
// with z [0, 1]. With the object at [1,3] x [1,2] x [1,2], every region
// boundary of scale 0.5 has grid lines on both sides, and the regions of
// scale 1 reach the grid's edge exactly.
const std::vector<Subject>& Grid3d() {
  static const std::vector<Subject> grid =
      GridSubjects({{{-1, 5}, {-1, 4}, {-1, 4}}});
  return grid;
}

const std::vector<Subject>& Grid2d() {
  static const std::vector<Subject> grid =
      GridSubjects({{{-1, 5}, {-1, 4}, {0, 1}}});
  return grid;
}

// Small boxes whose origins are the points of the half-integer grid over
// the same ranges (z: 0 for footprints).
std::vector<Subject> GridPoints(bool flat) {
  std::vector<Subject> out;
  for (double x = -1; x <= 5; x += 0.5) {
    for (double y = -1; y <= 4; y += 0.5) {
      for (double z = -1; z <= (flat ? -1 : 4); z += 0.5) {
        const double zz = flat ? 0.0 : z;
        out.push_back(MakeSubject(
            Box{{x - 0.25, y - 0.25, zz}, {x + 0.25, y + 0.25, zz + 0.5}}));
      }
    }
  }
  return out;
}

TEST(BoxOracle, DirectionalBoxesOnTheGrid3d) {
  // Every grid box for aabb3d; every 3rd (obb3d, hull3d) or 11th (body).
  const std::vector<std::pair<GeometryKind, size_t>> strides = {
      {GeometryKind::kAabb3d, 1},
      {GeometryKind::kObb3d, 3},
      {GeometryKind::kHull3d, 3},
      {GeometryKind::kBody, 11}};
  for (size_t i = 0; i < strides.size(); ++i) {
    Tally tally;
    CompareDirectional(Grid3d(), kDirs3d, strides[i].first,
                       k3d[(i + 2) % k3d.size()],
                       testing::ScaledStride(strides[i].second), 3, tally);
    tally.Expect(ToString(strides[i].first));
  }
}

TEST(BoxOracle, DirectionalPointsOnTheGrid) {
  // Points on faces, edges and corners of every region, and off them.
  Tally tally;
  CompareDirectional(GridPoints(false), kDirs3d, GeometryKind::kPosition3d,
                     GeometryKind::kHull3d, 1, 3, tally);
  tally.Expect("position3d");
  Tally flat;
  CompareDirectional(GridPoints(true), kDirs2d, GeometryKind::kPosition2d,
                     GeometryKind::kHull2d, 1, 2, flat);
  flat.Expect("position2d");
}

TEST(BoxOracle, DirectionalFootprintsOnTheGrid2d) {
  for (size_t i = 1; i < k2d.size(); ++i) {
    Tally tally;
    CompareDirectional(Grid2d(), kDirs2d, k2d[i], k2d[(i + 1) % 5], 1, 2,
                       tally);
    tally.Expect(ToString(k2d[i]));
  }
}

// ---- on
// ----------------------------------------------------------------------

// (gap, scale) pairs: zero gap, the default gap, a gap of a grid step, and
// a flatter projection.
const std::vector<std::pair<double, double>> kGapScales = {
    {0.0, 1.0}, {0.02, 1.0}, {1.0, 1.0}, {1.0, 0.5}};

TEST(BoxOracle, OnOnTheGrid) {
  const std::vector<Subject> points = GridPoints(false);
  Tally tally;
  long literal_differs = 0;
  std::string literal_example;
  for (const AxisTurn& turn : kTurns) {
    const PosedBox object = TurnedObject(turn);
    const GeometrySet oset = SetOf(object);
    for (size_t k = 0; k < k3d.size(); ++k) {
      const GeometryKind sk = k3d[k];
      const size_t stride =
          testing::ScaledStride(sk == GeometryKind::kBody ? 5 : 1);
      const Operand oo{&oset, k3d[(k + 2) % 5], "object"};
      const std::vector<Subject>& subjects = IsPosition(sk) ? points : Grid3d();
      for (const auto& gap_scale : kGapScales) {
        const double gap = gap_scale.first;
        const double scale = gap_scale.second;
        TestParams tp;
        tp.gap = gap;
        tp.scale = scale;
        for (size_t i = 0; i < subjects.size(); i += stride) {
          const Subject& s = subjects[i];
          const Box& sb = IsPosition(sk) ? s.point : s.box;
          const Operand so{&s.set, sk, "subject"};
          const oracle::OnAnswer want =
              oracle::On(sb, s.box, object, gap, scale, false);
          const TestOutcome got = Evaluate(TestKind::kOn, tp, so, oo);
          auto describe = [&] {
            return std::string("on ") + ToString(sk) + " subject " + Text(sb) +
                   " object " + Text(oracle::WorldBox(object)) + " gap " +
                   std::to_string(gap) + " scale " + std::to_string(scale) +
                   ": oracle " + std::to_string(want.holds) + " gap " +
                   std::to_string(want.gap) + ", code " +
                   std::to_string(got.holds);
          };
          tally.Compare(want.holds, got.holds, describe);
          tally.Compare(std::optional<double>(want.gap), got.value, describe);
          const bool literal =
              oracle::On(sb, s.box, object, gap, scale, true).holds;
          if (literal != want.holds && ++literal_differs == 1) {
            literal_example = describe();
          }
        }
      }
    }
  }
  tally.Expect("on");
  // DESIGN's `on` = strict `above` word for word bounds the subject's
  // height by the projection's; the code (and its docs) make the projection
  // tall enough for the subject. Record how often that matters (the grid
  // must hold such tall subjects for the comparison to cover them).
  std::printf(
      "on: %ld configurations where a word-for-word reading of "
      "DESIGN differs (tall subjects), e.g. %s\n",
      literal_differs, literal_example.c_str());
  EXPECT_GT(literal_differs, 0);
}

// ---- RCC8, RCC5 and cardinal on the grid ------------------------------------

std::string Label(TestKind kind, const Subject& a, GeometryKind ka,
                  const Subject& b, GeometryKind kb) {
  return Evaluate(kind, {}, Operand{&a.set, ka, "a"}, Operand{&b.set, kb, "b"})
      .label;
}

void CompareCalculus(const std::vector<Subject>& boxes, GeometryKind ka,
                     GeometryKind kb, int dims, size_t stride, Tally& tally) {
  for (size_t i = 0; i < boxes.size(); i += stride) {
    const Subject& a = boxes[i];
    const Box& ab = IsPosition(ka) ? a.point : a.box;
    for (const Subject& b : boxes) {
      const Box& bb = IsPosition(kb) ? b.point : b.box;
      const std::string want = oracle::Rcc8(ab, bb, dims);
      const std::string got = Label(TestKind::kRcc8, a, ka, b, kb);
      auto describe = [&] {
        return std::string("rcc8 ") + ToString(ka) + " " + Text(ab) + " / " +
               ToString(kb) + " " + Text(bb) + ": oracle " + want + ", code " +
               got;
      };
      tally.Compare(want, got, describe);
      if (i % (7 * stride) == 0) {
        tally.Compare(oracle::Rcc5(want), Label(TestKind::kRcc5, a, ka, b, kb),
                      describe);
      }
    }
  }
}

const std::vector<Subject>& Rcc2dGrid() {
  static const std::vector<Subject> grid =
      GridSubjects({{{0, 4}, {0, 4}, {0, 1}}});
  return grid;
}

const std::vector<Subject>& Rcc3dGrid() {
  static const std::vector<Subject> grid =
      GridSubjects({{{0, 3}, {0, 3}, {0, 3}}});
  return grid;
}

TEST(BoxOracle, Rcc8BoxesOnTheGrid2d) {
  for (GeometryKind ka : k2d) {
    for (GeometryKind kb : k2d) {
      Tally tally;
      const bool slow =
          ka == GeometryKind::kFootprint2d || kb == GeometryKind::kFootprint2d;
      CompareCalculus(Rcc2dGrid(), ka, kb, 2, slow ? 3 : 1, tally);
      tally.Expect(
          (std::string("rcc8 ") + ToString(ka) + "/" + ToString(kb)).c_str());
    }
  }
}

TEST(BoxOracle, Rcc8BoxesOnTheGrid3d) {
  const std::vector<GeometryKind> kinds = {
      GeometryKind::kAabb3d, GeometryKind::kObb3d, GeometryKind::kHull3d,
      GeometryKind::kPosition3d};
  for (GeometryKind ka : kinds) {
    for (GeometryKind kb : kinds) {
      Tally tally;
      const bool cheap = IsAabb(ka) && IsAabb(kb);
      CompareCalculus(Rcc3dGrid(), ka, kb, 3, cheap ? 1 : 4, tally);
      tally.Expect(
          (std::string("rcc8 ") + ToString(ka) + "/" + ToString(kb)).c_str());
    }
  }
}

TEST(BoxOracle, CardinalOnTheGrid) {
  Tally tally;
  for (const Subject& a : Rcc2dGrid()) {
    for (const Subject& b : Rcc2dGrid()) {
      const std::string want = oracle::Cardinal(a.box, b.box);
      const std::string got =
          Label(TestKind::kCardinal, a, GeometryKind::kAabb2d, b,
                GeometryKind::kAabb2d);
      tally.Compare(want, got, [&] {
        return "cardinal " + Text(a.box) + " / " + Text(b.box) + ": oracle " +
               want + ", code " + got;
      });
    }
  }
  tally.Expect("cardinal");
}

// ---- Discrepancies between the code and the definitions ---------------------

// docs/qsr.md: "a point on a border is tpp, strictly inside ntpp" (and the
// semap extensions "reuse the same boundary conventions"), as for aabb2d of
// a zero-size box; through DE-9IM a point on the boundary has no interior
// in common with the box, which alone would read ec.
TEST(BoxOracle, Rcc8OfAPointOnABoxBoundaryIsTpp) {
  const Subject point = MakeSubject(Box{{0.25, 0.75, 0}, {0.75, 1.25, 0.5}});
  const Subject box = MakeSubject(Box{{0, 0, 0}, {1, 1, 1}});
  // The point (0.5, 1, 0) lies on the box's edge y = 1 (and on its floor).
  EXPECT_EQ(Label(TestKind::kRcc8, point, GeometryKind::kPosition2d, box,
                  GeometryKind::kAabb2d),
            "tpp");
  EXPECT_EQ(Label(TestKind::kRcc8, point, GeometryKind::kPosition3d, box,
                  GeometryKind::kAabb3d),
            "tpp");
  EXPECT_EQ(Label(TestKind::kRcc8, box, GeometryKind::kHull2d, point,
                  GeometryKind::kPosition2d),
            "tppi");
}

// A relaxed directional test of a closed body against the region of an
// object turned by a quarter turn sees a contact on the region's boundary,
// as the box and hull subjects do (the turned region's faces lie a few ulps
// off the grid; the body test once asked for an exact zero distance).
TEST(BoxOracle, BodyTouchingATurnedRegionMeetsIt) {
  const PosedBox object = TurnedObject(kTurns[1]);  // yaw 90: front is +y
  const GeometrySet oset = SetOf(object);
  // The half-space region in front is x [-1, 5], y [2, 4], z [-1, 4]; the
  // subject lies against its face y = 2.
  const Subject s = MakeSubject(Box{{-1, -1, -1}, {0, 2, 3}});
  TestParams p;
  p.model = DirectionModel::kHalfSpace;
  p.mode = Mode::kRelaxed;
  for (GeometryKind k :
       {GeometryKind::kAabb3d, GeometryKind::kHull3d, GeometryKind::kBody}) {
    EXPECT_TRUE(Evaluate(TestKind::kInFrontOf, p, Operand{&s.set, k, "s"},
                         Operand{&oset, GeometryKind::kAabb3d, "o"})
                    .holds)
        << ToString(k);
  }
}

// `on` of an upside-down object (intrinsic frame): its top face faces the
// floor, so nothing is on it; the gap is measured along its own up axis (a
// box hanging under it once was `on` it with a negative world-z gap).
TEST(BoxOracle, OnNeverHoldsWithANegativeGap) {
  const PosedBox object = TurnedObject(kTurns[3]);  // roll 180
  const GeometrySet oset = SetOf(object);
  const Subject s = MakeSubject(Box{{1.5, 1.25, 0.5}, {2.5, 1.75, 1}});
  const TestOutcome on =
      Evaluate(TestKind::kOn, {}, Operand{&s.set, GeometryKind::kAabb3d, "s"},
               Operand{&oset, GeometryKind::kAabb3d, "o"});
  EXPECT_FALSE(on.holds) << "on holds with gap " << *on.value;
  ASSERT_TRUE(on.value.has_value());
  EXPECT_DOUBLE_EQ(*on.value, 0.0);  // it hangs against the (down) top face
}

// ---- Random yawed boxes
// -------------------------------------------------------

constexpr double kMargin = 1e-7;

struct Yawed {
  P3 origin;  // middle of the bottom face
  P3 half;
  double yaw;
  GeometrySet set;
  oracle::Prism prism;
};

// Half extents (times a size) from a pool of 16 random ones, so that the
// body sets are computed once per shape.
P3 RandomHalf(std::mt19937& rng, double size) {
  static const std::vector<P3> pool = [] {
    std::mt19937 r(16);
    std::uniform_real_distribution<double> u(0.1, 1.1);
    std::vector<P3> out;
    for (int i = 0; i < 16; ++i) out.push_back({u(r), u(r), u(r)});
    return out;
  }();
  const P3& h = pool[std::uniform_int_distribution<size_t>(0, 15)(rng)];
  return {size * h[0], size * h[1], size * h[2]};
}

Yawed RandomYawed(std::mt19937& rng, double reach, double size) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Yawed y;
  y.origin = {reach * u(rng), reach * u(rng), 0.5 * (u(rng) + 1)};
  y.half = RandomHalf(rng, size);
  y.yaw = 3.2 * u(rng);
  const Box body = {{-y.half[0], -y.half[1], 0},
                    {y.half[0], y.half[1], 2 * y.half[2]}};
  y.set = SetOf(body, MakeTransformRpy(V(y.origin), {0, 0, y.yaw}));
  y.prism = oracle::YawedBox(
      {y.origin[0], y.origin[1], y.origin[2] + y.half[2]}, y.half, y.yaw);
  return y;
}

// The subject as the oracle sees a kind: its point, its world box, or the
// yawed box itself.
oracle::Prism PrismOf(const Yawed& y, GeometryKind k) {
  if (IsPosition(k)) {
    return oracle::Prism{
        {{y.origin[0], y.origin[1]}}, y.origin[2], y.origin[2]};
  }
  if (IsAabb(k)) return oracle::FromBox(oracle::Bounds(y.prism));
  return y.prism;
}

// A 2D test ignores z.
oracle::Prism Flat(oracle::Prism p) {
  p.planar = true;
  return p;
}

std::optional<bool> RandomDirectional(const Yawed& s, GeometryKind sk,
                                      const Yawed& o, Dir d,
                                      const DirParams& p) {
  const bool flat = Is2d(sk);
  oracle::Prism subject = PrismOf(s, sk);
  Box region;
  if (p.extrinsic) {
    region = oracle::DirectionalRegion(
        PosedBox{oracle::Bounds(o.prism), {}, {0, 0, 0}}, d, p);
  } else {
    const Box body = {{-o.half[0], -o.half[1], 0},
                      {o.half[0], o.half[1], 2 * o.half[2]}};
    region = oracle::DirectionalRegion(PosedBox{body, {}, {0, 0, 0}}, d, p);
    subject = oracle::ToFrame(subject, o.origin, o.yaw);
  }
  oracle::Prism r = oracle::FromBox(region);
  if (flat) {
    subject = Flat(subject);
    r = Flat(r);
  }
  return p.strict ? oracle::Inside(subject, r, kMargin)
                  : oracle::Meet(subject, r, kMargin);
}

TEST(BoxOracle, DirectionalRandomYawedBoxes) {
  std::mt19937 rng(20261217);
  Tally tally;
  long undecided = 0;
  for (int n = 0; n < 4000; ++n) {
    const Yawed o = RandomYawed(rng, 1.0, 0.8);
    const Yawed s = RandomYawed(rng, 4.0, 0.4);
    const DirParams p{n % 2 == 0, n % 3 != 0, n % 5 == 0 ? 2.0 : 1.0,
                      n % 7 == 0};
    const bool flat = n % 4 == 3;
    const GeometryKind sk = (flat ? k2d : k3d)[n % 5];
    const GeometryKind ok = (flat ? k2d : k3d)[(n / 5) % 5];
    for (Dir d : flat ? kDirs2d : kDirs3d) {
      const std::optional<bool> want = RandomDirectional(s, sk, o, d, p);
      if (!want) {
        ++undecided;
        continue;
      }
      const bool got =
          Evaluate(KindOf(d), ParamsOf(p), Operand{&s.set, sk, "s"},
                   Operand{&o.set, ok, "o"})
              .holds;
      tally.Compare(*want, got, [&] {
        return std::string(ToString(KindOf(d))) + " " + ToString(sk) +
               " random case " + std::to_string(n) + " " + Text(p) +
               ": oracle " + std::to_string(*want);
      });
    }
  }
  tally.Expect("directional random");
  EXPECT_LT(undecided, tally.checked() / 100);
}

TEST(BoxOracle, Rcc8AndCardinalRandomYawedBoxes) {
  std::mt19937 rng(17122026);
  Tally rcc, cardinal;
  const std::vector<GeometryKind> kinds = {
      GeometryKind::kObb2d, GeometryKind::kHull2d, GeometryKind::kAabb2d,
      GeometryKind::kObb3d, GeometryKind::kHull3d, GeometryKind::kAabb3d};
  for (int n = 0; n < 6000; ++n) {
    const Yawed a = RandomYawed(rng, 1.5, n % 2 ? 0.3 : 1.0);
    const Yawed b = RandomYawed(rng, 1.5, n % 3 ? 1.0 : 0.3);
    const GeometryKind k = kinds[n % kinds.size()];
    const Operand oa{&a.set, k, "a"}, ob{&b.set, k, "b"};
    oracle::Prism pa = PrismOf(a, k), pb = PrismOf(b, k);
    if (Is2d(k)) {
      pa = Flat(pa);
      pb = Flat(pb);
    }
    if (const auto want = oracle::Rcc8General(pa, pb, kMargin)) {
      const std::string got = Evaluate(TestKind::kRcc8, {}, oa, ob).label;
      rcc.Compare(*want, got, [&] {
        return std::string("rcc8 ") + ToString(k) + " random case " +
               std::to_string(n) + ": oracle " + *want + ", code " + got;
      });
    }
    const Box ba = oracle::Bounds(a.prism), bb = oracle::Bounds(b.prism);
    if (const auto want = oracle::CardinalGeneral(ba, bb, kMargin)) {
      const std::string got =
          Evaluate(TestKind::kCardinal, {},
                   Operand{&a.set, GeometryKind::kAabb2d, "a"},
                   Operand{&b.set, GeometryKind::kAabb2d, "b"})
              .label;
      cardinal.Compare(*want, got, [&] {
        return "cardinal random case " + std::to_string(n) + ": oracle " +
               *want + ", code " + got;
      });
    }
  }
  rcc.Expect("rcc8 random");
  cardinal.Expect("cardinal random");
}

}  // namespace
}  // namespace semap
