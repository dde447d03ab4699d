// SPDX-License-Identifier: Apache-2.0
// The test catalogue: its rows agree with the tests they describe. Every
// row is reachable by name, every kind pair it accepts evaluates, and, over
// randomised pairs of posed boxes for every test and accepted kind pair,
// a pair that the culling condition drops really fails the test (so the
// condition the planner and the engine cull by cannot drift from Evaluate).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/geometry/geometry_set.h"
#include "core/geometry/mesh.h"
#include "core/spatial/relation_test.h"
#include "core/spatial/test_catalogue.h"

namespace semap {
namespace {

constexpr int kLastKind = static_cast<int>(GeometryKind::kFootprint2d);

std::vector<GeometryKind> AllKinds() {
  std::vector<GeometryKind> out;
  for (int k = 0; k <= kLastKind; ++k) out.push_back(static_cast<GeometryKind>(k));
  return out;
}

GeometrySet BoxSet(const Vec3& size, const Transform& X_WB) {
  Shape box;
  box.kind = ShapeKind::kBox;
  box.size = size;
  const GeometrySet local =
      ComputeGeometrySet(std::make_shared<const TriangleMesh>(Tessellate(box)));
  return TransformGeometrySet(local, X_WB);
}

TEST(TestCatalogue, RowsAreInEnumOrderWithUniqueNames) {
  std::set<std::string> names;
  int i = 0;
  for (const TestInfo& t : TestCatalogue()) {
    EXPECT_EQ(static_cast<int>(t.kind), i++) << t.name;
    EXPECT_TRUE(names.insert(t.name).second) << t.name;
    EXPECT_EQ(ParseTestKind(t.name), t.kind);
    EXPECT_STREQ(ToString(t.kind), t.name);
    EXPECT_EQ(t.required & ~t.takes, 0u) << t.name << " requires what it refuses";
    EXPECT_NE(t.kinds & KindBit(t.default_kind), 0u) << t.name;
    EXPECT_EQ(t.has_value, IsMetric(t.kind) || t.kind == TestKind::kOn);
    EXPECT_EQ(t.has_label, IsCalculus(t.kind));
  }
  EXPECT_EQ(names.size(), 22u);
  EXPECT_EQ(FindTest("near"), nullptr);
}

TEST(TestCatalogue, ParamsAreNamedOnce) {
  std::set<std::string> names;
  for (const ParamInfo& p : ParamCatalogue()) {
    EXPECT_EQ(&GetParamInfo(p.param), &p);
    EXPECT_EQ(ParseParam(p.name), p.param);
    EXPECT_TRUE(names.insert(p.name).second);
    EXPECT_EQ(p.type == ParamType::kEnum, !p.choices.empty()) << p.name;
  }
  EXPECT_EQ(names.size(), static_cast<size_t>(kNumParams));
}

TEST(TestCatalogue, AcceptedKindsEvaluateAndRefusedOnesSaySo) {
  const GeometrySet probe = BoxSet(Vec3(1, 1, 1), Transform::Identity());
  for (const TestInfo& t : TestCatalogue()) {
    TestParams p;
    p.range = 1.0;
    for (GeometryKind s : AllKinds()) {
      for (GeometryKind o : AllKinds()) {
        const auto problem = CheckKinds(t.kind, s, o);
        if (problem) {
          EXPECT_FALSE(problem->empty());
          continue;
        }
        EXPECT_NO_THROW(Evaluate(t.kind, p, Operand{&probe, s, "s"},
                                 Operand{&probe, o, "o"}))
            << t.name << " " << ToString(s) << " " << ToString(o);
      }
    }
  }
  // The calculi on boxes only compare footprint boxes: other kinds are
  // refused rather than silently replaced.
  EXPECT_TRUE(CheckKinds(TestKind::kCardinal, GeometryKind::kHull2d,
                         GeometryKind::kAabb2d));
  EXPECT_TRUE(CheckKinds(TestKind::kRectangle, GeometryKind::kAabb2d,
                         GeometryKind::kPosition2d));
  EXPECT_TRUE(CheckKinds(TestKind::kAbove, GeometryKind::kAabb2d,
                         GeometryKind::kAabb2d));
  EXPECT_TRUE(CheckKinds(TestKind::kRcc8, GeometryKind::kBody,
                         GeometryKind::kAabb3d));
  EXPECT_FALSE(CheckKinds(TestKind::kRcc8, GeometryKind::kHull2d,
                          GeometryKind::kFootprint2d));
}

class Rng {
 public:
  explicit Rng(uint32_t seed) : gen_(seed) {}
  double U(double a, double b) { return std::uniform_real_distribution<>(a, b)(gen_); }
  bool P(double p) { return U(0, 1) < p; }
  Transform Pose(double spread, bool tilt) {
    const double yaw = U(-M_PI, M_PI);
    Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
    if (tilt) {
      R = R * Eigen::AngleAxisd(U(-0.4, 0.4), Vec3::UnitX()).toRotationMatrix();
    }
    Transform X = Transform::Identity();
    X.linear() = R;
    // Boxes near each other, often touching or stacked.
    X.translation() = Vec3(U(-spread, spread), U(-spread, spread),
                           P(0.5) ? 0.0 : U(-spread, spread));
    return X;
  }

 private:
  std::mt19937 gen_;
};

TestParams RandomParams(Rng& r, const TestInfo& t) {
  TestParams p;
  if ((t.takes & ParamBit(Param::kRange)) &&
      ((t.required & ParamBit(Param::kRange)) || r.P(0.7))) {
    p.range = r.U(0.0, 1.0);
  }
  if (t.takes & ParamBit(Param::kGap)) p.gap = r.P(0.3) ? 0.0 : r.U(0.0, 0.5);
  if (t.takes & ParamBit(Param::kMode)) {
    p.mode = r.P(0.5) ? Mode::kStrict : Mode::kRelaxed;
  }
  if (t.takes & ParamBit(Param::kModel)) {
    p.model = r.P(0.5) ? DirectionModel::kProjection : DirectionModel::kHalfSpace;
  }
  if (t.takes & ParamBit(Param::kScale)) p.scale = r.P(0.3) ? 1.0 : r.U(0.2, 3.0);
  if (t.takes & ParamBit(Param::kFrame)) {
    p.frame = r.P(0.5) ? FrameMode::kIntrinsic : FrameMode::kExtrinsic;
  }
  return p;
}

// Boxes of a few sizes, their kinds computed once; each trial poses them.
const std::vector<GeometrySet>& LocalBoxes() {
  static const std::vector<GeometrySet> kBoxes = [] {
    std::vector<GeometrySet> out;
    for (const Vec3& size : {Vec3(0.1, 0.1, 0.12), Vec3(0.3, 0.2, 0.4),
                             Vec3(0.8, 0.5, 0.05), Vec3(1.2, 0.7, 0.75),
                             Vec3(2.0, 1.5, 1.0), Vec3(0.05, 0.9, 0.3)}) {
      out.push_back(BoxSet(size, Transform::Identity()));
    }
    return out;
  }();
  return kBoxes;
}

// A subject and an object near each other; some pairs are equal, some
// stacked exactly (touching faces), the rest posed at random.
std::pair<GeometrySet, GeometrySet> RandomPair(Rng& r) {
  const auto& boxes = LocalBoxes();
  auto pick = [&] { return boxes[static_cast<size_t>(r.U(0, 1) * boxes.size()) % boxes.size()]; };
  const Transform X_o = r.Pose(0.5, r.P(0.2));
  GeometrySet o = TransformGeometrySet(pick(), X_o);
  const double u = r.U(0, 1);
  if (u < 0.1) return {o, o};
  if (u < 0.3) {
    Transform X_s = Transform::Identity();
    X_s.linear() = Eigen::AngleAxisd(r.U(-M_PI, M_PI), Vec3::UnitZ()).toRotationMatrix();
    const GeometrySet flat_o = TransformGeometrySet(pick(), X_s);
    GeometrySet s = TransformGeometrySet(pick(), X_s);
    X_s.translation() =
        Vec3(r.U(-0.1, 0.1), r.U(-0.1, 0.1), flat_o.aabb3.max.z() - s.aabb3.min.z());
    X_s.linear().setIdentity();
    return {TransformGeometrySet(s, X_s), flat_o};
  }
  return {TransformGeometrySet(pick(), r.Pose(1.5, r.P(0.3))), o};
}

TEST(TestCatalogue, CulledPairsFailTheirTest) {
  Rng r(20261217);
  for (const TestInfo& t : TestCatalogue()) {
    int culled = 0, held = 0, checked = 0;
    for (GeometryKind sk : AllKinds()) {
      for (GeometryKind ok : AllKinds()) {
        if (CheckKinds(t.kind, sk, ok)) continue;
        for (int i = 0; i < 30; ++i) {
          const auto [s, o] = RandomPair(r);
          const TestParams p = RandomParams(r, t);
          const std::optional<double> bound =
              t.kind == TestKind::kOn ? std::optional<double>(p.gap)
                                      : MetricBound(t.kind, p);
          const Operand so{&s, sk, "s"}, oo{&o, ok, "o"};
          const TestOutcome out = Evaluate(t.kind, p, so, oo);
          ++checked;
          if (out.holds) ++held;
          if (PassesCull(t.kind, p, bound, so, oo)) continue;
          ++culled;
          EXPECT_FALSE(out.holds)
              << t.name << " holds on a culled pair: " << ToString(sk) << " vs "
              << ToString(ok) << " (culling: " << t.cull << ")";
        }
      }
    }
    ASSERT_GT(checked, 0) << t.name;
    const CullCondition c = GetCullCondition(t.kind, TestParams{}, 0.0);
    if (c.relation != BoxRelation::kNone) {
      EXPECT_GT(culled, 0) << t.name << ": no pair was culled (vacuous)";
    } else {
      EXPECT_EQ(culled, 0) << t.name;
    }
    EXPECT_GT(held, 0) << t.name << ": the test never held (vacuous)";
  }
}

}  // namespace
}  // namespace semap
