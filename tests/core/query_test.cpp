// SPDX-License-Identifier: Apache-2.0
// Tests of the one-shot queries (core/query/query.h): on randomized worlds of
// boxes, cylinders, non-convex prisms, inline meshes and multi-link objects
// with random poses, RunQuery must give exactly GroundBruteForce's facts
// (then the value range, sort and limit, applied here independently) for
// every test kind and geometry kind combination the tests define, whole and
// per link; Nearest and WithinRangeOf must equal a brute-force scan; and the
// office example scene answers some of the paper's questions.
#include "core/query/query.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "core/common/error.h"
#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "core/spatial/metric.h"
#include "tests/common/builders.h"
#include "tests/common/dump.h"

namespace semap {
namespace {

using test::BoxShape;
using test::CylinderShape;
using test::DumpFacts;
using test::MakeLink;
using test::MakeModel;

// Seeds of the randomized tests: CI's fixed list, or its first N with
// SEMAP_QUERY_SEEDS=N (the sanitizer build runs one: its brute force is ten
// times slower there).
std::vector<uint32_t> Seeds() {
  std::vector<uint32_t> seeds = {1, 2, 3};
  if (const char* n = std::getenv("SEMAP_QUERY_SEEDS")) {
    const size_t k = static_cast<size_t>(std::max(1, std::atoi(n)));
    if (k < seeds.size()) seeds.resize(k);
  }
  return seeds;
}

Transform Pose(const Vec3& xyz, double yaw) {
  return MakeTransformRpy(xyz, {0.0, 0.0, yaw});
}

Joint FixedJoint(const std::string& name, int parent, int child,
                 const Transform& origin) {
  Joint j;
  j.name = name;
  j.type = JointType::kFixed;
  j.parent_link = parent;
  j.child_link = child;
  j.origin = origin;
  return j;
}

// An L-shaped prism: non-convex, so body, hull and footprint differ.
Model EllModel() {
  Shape s;
  s.kind = ShapeKind::kPolygon;
  s.polygon = {{0, 0}, {0.5, 0}, {0.5, 0.15}, {0.15, 0.15}, {0.15, 0.4},
               {0, 0.4}};
  s.height = 0.25;
  s.origin = Pose(Vec3(-0.2, -0.15, 0), 0);
  return MakeModel("ell", "Ell", {MakeLink("base", {s})});
}

// A closed, outward-wound tetrahedron given as an inline mesh.
Model TetModel() {
  Shape s;
  s.kind = ShapeKind::kMesh;
  s.mesh.vertices = {{0, 0, 0}, {0.3, 0, 0}, {0, 0.25, 0}, {0.05, 0.05, 0.35}};
  s.mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  return MakeModel("tet", "Tet", {MakeLink("base", {s})});
}

// Top and four legs, each its own link (offsets keep the legs off the top's
// face planes).
Model TableModel() {
  std::vector<Link> links;
  links.push_back(MakeLink(
      "top", {BoxShape(Vec3(1.2, 0.8, 0.04), Pose(Vec3(0, 0, 0.73), 0))}));
  std::vector<Joint> joints;
  const double xs[] = {0.53, -0.54, 0.52, -0.51};
  const double ys[] = {0.33, 0.32, -0.34, -0.33};
  for (int i = 0; i < 4; ++i) {
    const std::string name = "leg_" + std::to_string(i + 1);
    links.push_back(MakeLink(
        name, {BoxShape(Vec3(0.05, 0.05, 0.7), Pose(Vec3(0, 0, 0.35), 0))}));
    joints.push_back(
        FixedJoint(name + "_joint", 0, i + 1, Pose(Vec3(xs[i], ys[i], 0), 0)));
  }
  return MakeModel("table", "Table", std::move(links), std::move(joints));
}

// A base and an arm on a revolute joint, posed by the instance's joints.
Model ArmModel() {
  std::vector<Link> links;
  links.push_back(MakeLink(
      "base", {CylinderShape(0.15, 0.3, Pose(Vec3(0, 0, 0.15), 0))}));
  links.push_back(MakeLink(
      "arm", {BoxShape(Vec3(0.6, 0.08, 0.08), Pose(Vec3(0.3, 0, 0.04), 0))}));
  Joint j;
  j.name = "shoulder";
  j.type = JointType::kRevolute;
  j.parent_link = 0;
  j.child_link = 1;
  j.origin = Pose(Vec3(0, 0, 0.33), 0);
  j.axis = Vec3::UnitY();
  j.lower = -1.5;
  j.upper = 1.5;
  j.has_limits = true;
  return MakeModel("arm", "Arm", std::move(links), {j});
}

struct RandomWorld {
  World world;
  std::vector<std::string> names;
};

// Two halls (big boxes to be inside of), tables with things on top, arms
// with a random joint position, small things scattered around (some upright
// with a random yaw, some in a random orientation), and two twins.
RandomWorld MakeRandomWorld(uint32_t seed, int num_things) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  RandomWorld rw;
  World& w = rw.world;
  Taxonomy& tax = w.taxonomy();
  EXPECT_TRUE(tax.AddClass("Thing").has_value());
  EXPECT_TRUE(tax.AddClass("Small", "Thing").has_value());
  for (const char* c : {"Crate", "Can", "Ell", "Tet"}) {
    EXPECT_TRUE(tax.AddClass(c, "Small").has_value());
  }
  for (const char* c : {"Table", "Arm", "Hall"}) {
    EXPECT_TRUE(tax.AddClass(c, "Thing").has_value());
  }
  std::vector<ModelId> smalls;
  smalls.push_back(*w.AddModel(MakeModel(
      "crate", "Crate",
      {MakeLink("base",
                {BoxShape(Vec3(0.3, 0.2, 0.2), Pose(Vec3(0, 0, 0.1), 0))})})));
  smalls.push_back(*w.AddModel(MakeModel(
      "can", "Can",
      {MakeLink("base",
                {CylinderShape(0.06, 0.2, Pose(Vec3(0, 0, 0.1), 0))})})));
  smalls.push_back(*w.AddModel(EllModel()));
  smalls.push_back(*w.AddModel(TetModel()));
  const ModelId table = *w.AddModel(TableModel());
  const ModelId arm = *w.AddModel(ArmModel());
  const ModelId hall = *w.AddModel(MakeModel(
      "hall", "Hall",
      {MakeLink("base",
                {BoxShape(Vec3(3.0, 2.5, 2.0), Pose(Vec3(0, 0, 1.0), 0))})}));

  const FrameId map = w.frame_tree().root();
  auto add = [&](const std::string& name, ModelId model, FrameId parent,
                 const Transform& X, const JointValues& joints = {}) {
    const Expected<InstanceId> id = w.AddInstance(name, model, parent, X, joints);
    EXPECT_TRUE(id.has_value()) << name;
    rw.names.push_back(name);
    return *id;
  };
  for (int h = 0; h < 2; ++h) {
    add("hall_" + std::to_string(h), hall, map,
        Pose(Vec3(2.5 * u(rng), 2.5 * u(rng), 0), 0.5 * u(rng)));
  }
  std::vector<InstanceId> tables;
  for (int t = 0; t < 3; ++t) {
    tables.push_back(add("table_" + std::to_string(t), table, map,
                         Pose(Vec3(3 * u(rng), 3 * u(rng), 0), 3 * u(rng))));
  }
  add("arm_0", arm, map, Pose(Vec3(3 * u(rng), 3 * u(rng), 0), 3 * u(rng)),
      {{"shoulder", 1.2 * u(rng)}});
  add("arm_1", arm, map, Pose(Vec3(3 * u(rng), 3 * u(rng), 0), 3 * u(rng)),
      {{"shoulder", 1.2 * u(rng)}});
  for (int i = 0; i < num_things; ++i) {
    const ModelId model = smalls[static_cast<size_t>(i) % smalls.size()];
    const std::string name = "thing_" + std::to_string(i);
    const double kind = u01(rng);
    if (kind < 0.3) {
      // On a table top (exactly, slightly above, or hovering), in the
      // table's frame.
      const InstanceId t = tables[static_cast<size_t>(i) % tables.size()];
      const double lift = kind < 0.15 ? 0.0 : (kind < 0.22 ? 0.01 : 0.3);
      add(name, model, w.instance(t).frame(),
          Pose(Vec3(0.4 * u(rng), 0.25 * u(rng), 0.75 + lift), 3 * u(rng)));
    } else if (kind < 0.75) {
      add(name, model, map,
          Pose(Vec3(3.5 * u(rng), 3.5 * u(rng), 1.0 * u01(rng)), 3 * u(rng)));
    } else {
      Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
      if (q.norm() < 1e-3) q = Eigen::Quaterniond::Identity();
      q.normalize();
      add(name, model, map,
          MakeTransform(Vec3(3.5 * u(rng), 3.5 * u(rng), 0.2 + u01(rng)),
                        q.toRotationMatrix()));
    }
  }
  // Two crates in the same place: equals holds for them.
  const Transform twin_pose =
      Pose(Vec3(3 * u(rng), 3 * u(rng), 0.5 * u01(rng)), 3 * u(rng));
  add("twin_a", smalls[0], map, twin_pose);
  add("twin_b", smalls[0], map, twin_pose);
  return rw;
}

bool SameFacts(const std::vector<PairFact>& a, const std::vector<PairFact>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].subject != b[i].subject || a[i].object != b[i].object ||
        a[i].value != b[i].value || a[i].label != b[i].label) {
      return false;
    }
  }
  return true;
}

// The oracle: every pair by brute force, then value range, sort and limit.
std::vector<PairFact> Reference(const World& world, const Query& q) {
  std::vector<PairFact> facts = GroundBruteForce(world, ToSpec(q));
  std::vector<PairFact> kept;
  for (const PairFact& f : facts) {
    if (q.min_value && !(f.value && *f.value >= *q.min_value)) continue;
    if (q.max_value && !(f.value && *f.value <= *q.max_value)) continue;
    kept.push_back(f);
  }
  auto name_key = [&](const PairFact& f) {
    return std::make_pair(PartyName(world, f.subject),
                          PartyName(world, f.object));
  };
  if (q.sort != SortOrder::kNone) {
    const bool asc = q.sort == SortOrder::kAscending;
    std::sort(kept.begin(), kept.end(), [&](const PairFact& a, const PairFact& b) {
      const double va = *a.value;
      const double vb = *b.value;
      if (va != vb) return asc ? va < vb : va > vb;
      return name_key(a) < name_key(b);
    });
  }
  if (q.limit && kept.size() > *q.limit) kept.resize(*q.limit);
  return kept;
}

Selector ByClass(const std::string& cls, GeometryKind kind,
                 bool per_link = false) {
  Selector s;
  s.class_name = cls;
  s.geometry = kind;
  s.per_link = per_link;
  return s;
}

Query MakeQuery(TestKind test, const Selector& subject, const Selector& object,
                TestParams params = {}) {
  Query q;
  q.test = test;
  q.params = params;
  q.subject = subject;
  q.object = object;
  return q;
}

std::string Label(const Query& q) {
  std::ostringstream os;
  os << ToString(q.test) << " " << ToString(q.subject.geometry) << " -> "
     << ToString(q.object.geometry) << (q.subject.per_link ? " per_link" : "")
     << " mode " << ToString(q.params.mode) << " model "
     << ToString(q.params.model) << " frame " << ToString(q.params.frame)
     << " scale " << q.params.scale;
  if (q.params.range) os << " range " << *q.params.range;
  if (q.min_value) os << " min " << *q.min_value;
  if (q.max_value) os << " max " << *q.max_value;
  os << " sort " << ToString(q.sort);
  if (q.limit) os << " limit " << *q.limit;
  return os.str();
}

// Runs one query both ways; returns whether the oracle accepted it (false:
// the combination is not defined, e.g. rcc8 on body).
bool CheckQuery(const World& world, const Query& q, size_t* num_facts = nullptr,
                size_t* num_culled = nullptr) {
  SCOPED_TRACE(Label(q));
  std::vector<PairFact> want;
  try {
    want = Reference(world, q);
  } catch (const Error&) {
    return false;
  }
  QueryStats stats;
  std::vector<PairFact> got;
  try {
    got = RunQuery(world, q, &stats);
  } catch (const Error& e) {
    ADD_FAILURE() << "RunQuery threw: " << e.what();
    return true;
  }
  EXPECT_TRUE(SameFacts(got, want)) << "RunQuery:\n"
                                    << DumpFacts(world, got) << "brute force:\n"
                                    << DumpFacts(world, want);
  EXPECT_LE(stats.candidates, stats.all_pairs);
  EXPECT_LE(stats.narrow_tests, stats.candidates);
  EXPECT_EQ(stats.results, got.size());
  if (num_facts != nullptr) *num_facts += want.size();
  if (num_culled != nullptr) *num_culled += stats.all_pairs - stats.candidates;
  return true;
}

const GeometryKind k2d[] = {GeometryKind::kPosition2d, GeometryKind::kAabb2d,
                            GeometryKind::kObb2d, GeometryKind::kHull2d,
                            GeometryKind::kFootprint2d};
const GeometryKind k3d[] = {GeometryKind::kPosition3d, GeometryKind::kAabb3d,
                            GeometryKind::kObb3d, GeometryKind::kHull3d,
                            GeometryKind::kBody};

// Every test with the parameter variants that change its culling.
std::vector<std::pair<TestKind, TestParams>> TestVariants() {
  std::vector<std::pair<TestKind, TestParams>> v;
  TestParams p;
  v.push_back({TestKind::kMinDistance, p});
  TestParams ranged;
  ranged.range = 0.4;
  v.push_back({TestKind::kMinDistance, ranged});
  v.push_back({TestKind::kMaxDistance, ranged});
  v.push_back({TestKind::kWithinRange, ranged});
  TestParams zero;
  zero.range = 0.0;
  v.push_back({TestKind::kWithinRange, zero});
  TestParams wide;
  wide.range = 1.5;
  v.push_back({TestKind::kFullyWithinRange, wide});
  v.push_back({TestKind::kShortestLine, ranged});
  for (Mode m : {Mode::kStrict, Mode::kRelaxed}) {
    TestParams pm;
    pm.mode = m;
    v.push_back({TestKind::kInside, pm});
    v.push_back({TestKind::kContains, pm});
    v.push_back({TestKind::kIn, pm});
  }
  v.push_back({TestKind::kIntersects, p});
  v.push_back({TestKind::kTouches, p});
  v.push_back({TestKind::kEquals, p});
  for (TestKind d : {TestKind::kInFrontOf, TestKind::kBehind, TestKind::kLeftOf,
                     TestKind::kRightOf, TestKind::kAbove, TestKind::kBelow}) {
    TestParams a;
    a.mode = Mode::kRelaxed;
    v.push_back({d, a});
    TestParams b;
    b.mode = Mode::kStrict;
    b.model = DirectionModel::kHalfSpace;
    b.scale = 1.5;
    v.push_back({d, b});
    TestParams c;
    c.mode = Mode::kStrict;
    c.frame = FrameMode::kExtrinsic;
    v.push_back({d, c});
  }
  TestParams on;
  v.push_back({TestKind::kOn, on});
  TestParams on_ext;
  on_ext.frame = FrameMode::kExtrinsic;
  on_ext.gap = 0.05;
  v.push_back({TestKind::kOn, on_ext});
  v.push_back({TestKind::kRcc8, p});
  v.push_back({TestKind::kRcc5, p});
  v.push_back({TestKind::kCardinal, p});
  v.push_back({TestKind::kRectangle, p});
  return v;
}

// Kind pairs: every kind against itself, plus each kind against the cheapest
// and the most exact kind of the other side.
std::vector<std::pair<GeometryKind, GeometryKind>> KindPairs(
    const GeometryKind (&kinds)[5]) {
  std::vector<std::pair<GeometryKind, GeometryKind>> out;
  for (GeometryKind a : kinds) {
    for (GeometryKind b : kinds) {
      if (a == b || b == kinds[1] || b == kinds[4] || a == kinds[3]) {
        out.push_back({a, b});
      }
    }
  }
  return out;
}

TEST(RunQuery, EqualsBruteForceForEveryTestAndKind) {
  for (uint32_t seed : Seeds()) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    RandomWorld rw = MakeRandomWorld(seed, 20);
    const World& w = rw.world;
    size_t facts = 0;
    size_t culled = 0;
    size_t defined = 0;
    std::map<TestKind, size_t> facts_of;
    for (const auto& [test, params] : TestVariants()) {
      for (bool flat : {true, false}) {
        const bool vertical = test == TestKind::kAbove ||
                              test == TestKind::kBelow || test == TestKind::kOn;
        if (flat && vertical) continue;
        for (const auto& [ks, ko] : KindPairs(flat ? k2d : k3d)) {
          const Query q = MakeQuery(test, ByClass("Thing", ks),
                                    ByClass("Thing", ko), params);
          if (CheckQuery(w, q, &facts_of[test], &culled)) ++defined;
        }
      }
    }
    // Every test holds somewhere, so no answer is trivially empty.
    for (const auto& [test, n] : facts_of) {
      EXPECT_GT(n, 0u) << ToString(test);
      facts += n;
    }
    EXPECT_GT(defined, 600u);
    EXPECT_GT(facts, 1000u);
    EXPECT_GT(culled, 0u);
  }
}

TEST(RunQuery, EqualsBruteForcePerLink) {
  for (uint32_t seed : Seeds()) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    RandomWorld rw = MakeRandomWorld(seed + 100, 16);
    const World& w = rw.world;
    size_t facts = 0;
    for (const auto& [test, params] : TestVariants()) {
      if (IsCalculus(test)) continue;
      for (bool flat : {true, false}) {
        const bool vertical = test == TestKind::kAbove ||
                              test == TestKind::kBelow || test == TestKind::kOn;
        if (flat && vertical) continue;
        const GeometryKind(&kinds)[5] = flat ? k2d : k3d;
        for (GeometryKind k : {kinds[1], kinds[2], kinds[4]}) {
          // Per link on both sides, and per link on one side only.
          for (int which = 0; which < 3; ++which) {
            Query q = MakeQuery(test, ByClass("Thing", k, which != 2),
                                ByClass("Thing", k, which != 1), params);
            CheckQuery(w, q, &facts);
          }
        }
      }
    }
    EXPECT_GT(facts, 500u);
  }
}

TEST(RunQuery, ValueRangeSortAndLimitEqualBruteForce) {
  for (uint32_t seed : Seeds()) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    RandomWorld rw = MakeRandomWorld(seed + 200, 24);
    const World& w = rw.world;
    for (GeometryKind k : {GeometryKind::kPosition2d, GeometryKind::kHull2d,
                           GeometryKind::kAabb3d, GeometryKind::kBody}) {
      for (TestKind test : {TestKind::kMinDistance, TestKind::kMaxDistance,
                            TestKind::kShortestLine}) {
        for (SortOrder sort :
             {SortOrder::kNone, SortOrder::kAscending, SortOrder::kDescending}) {
          Query q = MakeQuery(test, ByClass("Small", k), ByClass("Thing", k));
          q.sort = sort;
          CheckQuery(w, q);
          q.max_value = 0.8;
          CheckQuery(w, q);
          q.min_value = 0.2;
          CheckQuery(w, q);
          q.limit = 5;
          CheckQuery(w, q);
          q.max_value.reset();
          q.limit = 0;
          CheckQuery(w, q);
          q.limit = 1000;
          CheckQuery(w, q);
        }
      }
    }
    // `on` measures the gap.
    for (SortOrder sort : {SortOrder::kAscending, SortOrder::kDescending}) {
      Query q = MakeQuery(TestKind::kOn, ByClass("Small", GeometryKind::kAabb3d),
                          ByClass("Table", GeometryKind::kAabb3d));
      q.sort = sort;
      q.max_value = 0.005;
      q.limit = 3;
      CheckQuery(w, q);
      q.params.gap = 0.5;
      q.max_value.reset();
      q.min_value = 0.005;
      CheckQuery(w, q);
    }
  }
}

TEST(RunQuery, SelectsByNamesAndIgnoresTheirOrder) {
  RandomWorld rw = MakeRandomWorld(7, 12);
  const World& w = rw.world;
  Selector subjects;
  subjects.names = {"thing_5", "thing_1", "arm_0", "thing_3"};
  subjects.geometry = GeometryKind::kHull3d;
  Selector objects;
  objects.names = {"table_2", "hall_0", "table_0", "thing_1"};
  objects.geometry = GeometryKind::kHull3d;
  TestParams p;
  p.range = 2.0;
  const Query q = MakeQuery(TestKind::kWithinRange, subjects, objects, p);
  CheckQuery(w, q);
  for (const PairFact& f : RunQuery(w, q)) {
    EXPECT_NE(f.subject.instance, f.object.instance);
  }
}

TEST(RunQuery, RejectsBadInputWithClearErrors) {
  RandomWorld rw = MakeRandomWorld(3, 4);
  const World& w = rw.world;
  auto expect_error = [&](const Query& q, ErrorCode code,
                          const std::string& part) {
    try {
      RunQuery(w, q);
      ADD_FAILURE() << "no error, expected " << part;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), code) << e.what();
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
          << e.what();
    }
  };
  const Selector thing = ByClass("Thing", GeometryKind::kAabb3d);
  expect_error(MakeQuery(TestKind::kInside, ByClass("Nope", GeometryKind::kAabb3d),
                         thing),
               ErrorCode::kUnknownClass, "Nope");
  Selector named;
  named.names = {"thing_0", "ghost"};
  expect_error(MakeQuery(TestKind::kInside, thing, named),
               ErrorCode::kUnknownInstance, "ghost");
  expect_error(MakeQuery(TestKind::kWithinRange, thing, thing),
               ErrorCode::kBadValue, "range");
  expect_error(MakeQuery(TestKind::kInside, thing,
                         ByClass("Thing", GeometryKind::kHull2d)),
               ErrorCode::kBadValue, "both be 2D or both 3D");
  expect_error(MakeQuery(TestKind::kOn, ByClass("Thing", GeometryKind::kAabb2d),
                         ByClass("Thing", GeometryKind::kAabb2d)),
               ErrorCode::kBadValue, "needs 3D");
  Query sorted = MakeQuery(TestKind::kInside, thing, thing);
  sorted.sort = SortOrder::kAscending;
  expect_error(sorted, ErrorCode::kBadValue, "has none");
  Query ranged = MakeQuery(TestKind::kMinDistance, thing, thing);
  ranged.min_value = 2;
  ranged.max_value = 1;
  expect_error(ranged, ErrorCode::kBadValue, "larger than max");
  TestParams neg;
  neg.scale = -1;
  expect_error(MakeQuery(TestKind::kLeftOf, thing, thing, neg),
               ErrorCode::kBadValue, "scale");
}

// ---------------------------------------------------------------------------
// Point queries against a brute-force scan.

std::vector<Neighbor> ScanNeighbors(const World& world, const Selector& sel,
                                    const Vec3& p, GeometryKind kind,
                                    std::optional<InstanceId> exclude) {
  Selector s = sel;
  s.geometry = kind;
  std::sort(s.names.begin(), s.names.end());
  GeometrySet point;
  point.position = p;
  const Operand anchor{&point,
                       Is2d(kind) ? GeometryKind::kPosition2d
                                  : GeometryKind::kPosition3d,
                       "anchor"};
  std::vector<std::tuple<double, std::string, Party>> all;
  for (const Party& party : SideParties(world, s)) {
    if (exclude && party.instance == *exclude) continue;
    const double d = MinDistance(MakeOperand(world, party, s), anchor);
    all.emplace_back(d, PartyName(world, party), party);
  }
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    return std::tie(std::get<0>(a), std::get<1>(a)) <
           std::tie(std::get<0>(b), std::get<1>(b));
  });
  std::vector<Neighbor> out;
  for (const auto& [d, name, party] : all) out.push_back({party, d});
  return out;
}

TEST(Nearest, EqualsBruteForceScan) {
  for (uint32_t seed : Seeds()) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    RandomWorld rw = MakeRandomWorld(seed + 300, 40);
    const World& w = rw.world;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-4.0, 4.0);
    for (int trial = 0; trial < 6; ++trial) {
      const Vec3 p(u(rng), u(rng), 0.25 * (u(rng) + 4));
      for (GeometryKind kind :
           {GeometryKind::kPosition3d, GeometryKind::kAabb3d,
            GeometryKind::kObb3d, GeometryKind::kHull3d, GeometryKind::kBody,
            GeometryKind::kPosition2d, GeometryKind::kObb2d,
            GeometryKind::kHull2d, GeometryKind::kFootprint2d}) {
        for (bool per_link : {false, true}) {
          SCOPED_TRACE(std::string(ToString(kind)) +
                       (per_link ? " per_link" : ""));
          const Selector sel = ByClass("Thing", kind, per_link);
          const std::vector<Neighbor> all =
              ScanNeighbors(w, sel, p, kind, std::nullopt);
          for (size_t k : {size_t{1}, size_t{3}, size_t{10}, all.size() + 2}) {
            std::vector<Neighbor> want(
                all.begin(), all.begin() + std::min(k, all.size()));
            EXPECT_EQ(Nearest(w, sel, p, k), want) << "k " << k;
          }
          for (double r : {0.0, 0.3, 1.0, 3.0}) {
            std::vector<Neighbor> want;
            for (const Neighbor& n : all) {
              if (n.distance <= r) want.push_back(n);
            }
            EXPECT_EQ(WithinRangeOf(w, sel, p, r), want) << "radius " << r;
          }
        }
      }
    }
    // Anchored at a frame: the frame's own instance is no candidate.
    const InstanceId arm = *w.FindInstance("arm_0");
    const FrameId f = w.instance(arm).frame();
    const Vec3 p = w.frame_tree().world_pose(f).translation();
    const Selector sel = ByClass("Thing", GeometryKind::kHull3d);
    const std::vector<Neighbor> all =
        ScanNeighbors(w, sel, p, GeometryKind::kHull3d, arm);
    EXPECT_EQ(Nearest(w, sel, f, 4),
              std::vector<Neighbor>(all.begin(), all.begin() + 4));
    std::vector<Neighbor> within;
    for (const Neighbor& n : all) {
      if (n.distance <= 1.5) within.push_back(n);
    }
    EXPECT_EQ(WithinRangeOf(w, sel, f, 1.5), within);
  }
}

TEST(Nearest, RejectsBadInput) {
  RandomWorld rw = MakeRandomWorld(3, 4);
  const World& w = rw.world;
  const Selector sel = ByClass("Thing", GeometryKind::kAabb3d);
  EXPECT_THROW(WithinRangeOf(w, sel, Vec3(0, 0, 0), -1.0), Error);
  EXPECT_THROW(Nearest(w, sel, Vec3(NAN, 0, 0), 2), Error);
  EXPECT_THROW(Nearest(w, ByClass("Nope", GeometryKind::kAabb3d),
                       Vec3(0, 0, 0), 2),
               Error);
  EXPECT_TRUE(Nearest(w, sel, Vec3(0, 0, 0), 0).empty());
}

// ---------------------------------------------------------------------------
// The office example scene: some of the paper's questions.

class OfficeSceneTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ = new World(BuildWorld(
        LoadScene(std::string(SEMAP_SOURCE_DIR) + "/examples/office/office.yaml")));
  }
  static void TearDownTestSuite() {
    delete world_;
    world_ = nullptr;
  }
  static const World& world() { return *world_; }

  static Selector Names(std::vector<std::string> names, GeometryKind kind,
                        bool per_link = false) {
    Selector s;
    s.names = std::move(names);
    s.geometry = kind;
    s.per_link = per_link;
    return s;
  }

  static bool Holds(const Query& q) {
    EXPECT_TRUE(CheckQuery(world(), q)) << Label(q);
    return !RunQuery(world(), q).empty();
  }

  static World* world_;
};

World* OfficeSceneTest::world_ = nullptr;

TEST_F(OfficeSceneTest, MugsWithinOneMetreOfOfficeChairs) {
  TestParams p;
  p.range = 1.0;
  Query q = MakeQuery(TestKind::kWithinRange,
                      ByClass("Mug", GeometryKind::kHull3d),
                      ByClass("OfficeChair", GeometryKind::kHull3d), p);
  size_t facts = 0;
  EXPECT_TRUE(CheckQuery(world(), q, &facts));
  EXPECT_GT(facts, 0u);
  q.sort = SortOrder::kAscending;
  q.limit = 3;
  EXPECT_TRUE(CheckQuery(world(), q));
  // Which mug is closest to chair_under_desk's frame?
  const InstanceId chair = *world().FindInstance("chair_under_desk");
  const std::vector<Neighbor> nearest =
      Nearest(world(), ByClass("Mug", GeometryKind::kHull3d),
              world().instance(chair).frame(), 1);
  ASSERT_EQ(nearest.size(), 1u);
  EXPECT_EQ(ScanNeighbors(world(), ByClass("Mug", GeometryKind::kHull3d),
                          world().world_pose(chair).translation(),
                          GeometryKind::kHull3d, chair)
                .front(),
            nearest.front());
}

TEST_F(OfficeSceneTest, ObjectsInRooms) {
  TestParams strict;
  size_t facts = 0;
  for (GeometryKind k : {GeometryKind::kPosition2d, GeometryKind::kAabb2d,
                         GeometryKind::kHull2d}) {
    const Query q =
        MakeQuery(TestKind::kIn, ByClass("Object", k),
                  ByClass("Room", k == GeometryKind::kPosition2d
                                      ? GeometryKind::kAabb2d
                                      : k),
                  strict);
    EXPECT_TRUE(CheckQuery(world(), q, &facts));
  }
  EXPECT_GT(facts, 700u);
  // 3D containment in the room bodies.
  EXPECT_TRUE(CheckQuery(world(), MakeQuery(TestKind::kInside,
                                            ByClass("Object", GeometryKind::kAabb3d),
                                            ByClass("Room", GeometryKind::kBody))));
  // Straddlers are in no room, but intersect two.
  const Query straddle = MakeQuery(
      TestKind::kIntersects,
      Names({"plant_straddle", "bin_straddle", "shelf_straddle"},
            GeometryKind::kObb3d),
      ByClass("Room", GeometryKind::kBody));
  size_t n = 0;
  EXPECT_TRUE(CheckQuery(world(), straddle, &n));
  EXPECT_EQ(n, 6u);
}

TEST_F(OfficeSceneTest, HoveringTeapotIsAboveButNotOnTheTable) {
  TestParams above;
  above.mode = Mode::kStrict;
  EXPECT_TRUE(Holds(MakeQuery(
      TestKind::kAbove, Names({"teapot_hover"}, GeometryKind::kAabb3d),
      Names({"conference_table_fig8"}, GeometryKind::kAabb3d), above)));
  EXPECT_FALSE(Holds(MakeQuery(
      TestKind::kOn, Names({"teapot_hover"}, GeometryKind::kAabb3d),
      Names({"conference_table_fig8"}, GeometryKind::kAabb3d))));
  EXPECT_TRUE(Holds(MakeQuery(TestKind::kOn,
                              Names({"teapot_on_desk"}, GeometryKind::kAabb3d),
                              Names({"desk_fig11"}, GeometryKind::kAabb3d))));
  // Teapot572 of Fig. 11: in the desk's hull2d, not in its aabb3d.
  EXPECT_TRUE(Holds(MakeQuery(TestKind::kIn,
                              Names({"teapot_on_desk"}, GeometryKind::kHull2d),
                              Names({"desk_fig11"}, GeometryKind::kHull2d))));
  EXPECT_FALSE(Holds(MakeQuery(TestKind::kIn,
                               Names({"teapot_on_desk"}, GeometryKind::kAabb3d),
                               Names({"desk_fig11"}, GeometryKind::kAabb3d))));
  // All things on tables, checked against brute force.
  EXPECT_TRUE(CheckQuery(world(), MakeQuery(TestKind::kOn,
                                            ByClass("Object", GeometryKind::kAabb3d),
                                            ByClass("Table", GeometryKind::kAabb3d))));
}

TEST_F(OfficeSceneTest, ChairUnderDeskIntersectsByBoxesNotPerLink) {
  const Selector chair = Names({"chair_under_desk"}, GeometryKind::kObb3d);
  const Selector desk = Names({"desk_fig11"}, GeometryKind::kObb3d);
  EXPECT_TRUE(Holds(MakeQuery(TestKind::kIntersects, chair, desk)));
  EXPECT_FALSE(Holds(MakeQuery(
      TestKind::kIntersects, Names({"chair_under_desk"}, GeometryKind::kObb3d, true),
      Names({"desk_fig11"}, GeometryKind::kObb3d, true))));
  // Fig. 11 (f): the bodies do not intersect either.
  EXPECT_FALSE(Holds(MakeQuery(TestKind::kIntersects,
                               Names({"chair_under_desk"}, GeometryKind::kBody),
                               Names({"desk_fig11"}, GeometryKind::kBody))));
  // Every chair against every table, whole and per link.
  for (bool per_link : {false, true}) {
    EXPECT_TRUE(CheckQuery(
        world(), MakeQuery(TestKind::kIntersects,
                           ByClass("Chair", GeometryKind::kObb3d, per_link),
                           ByClass("Table", GeometryKind::kObb3d, per_link))));
  }
}

}  // namespace
}  // namespace semap
