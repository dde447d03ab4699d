// SPDX-License-Identifier: Apache-2.0
// The central test of docs/incremental.md: random scenes (boxes, cylinders,
// rooms, composite and articulated models, classes in a small taxonomy),
// random specs over every test kind and geometry kind where the test is
// defined (per_link, hysteresis, thresholds, bind), and random update
// streams (poses of leaves and of parents, joints, adds, removes, reparents
// in both keep modes, spec adds and removes, bad updates). After every batch
// the engine's facts equal the brute-force oracle (with the same hysteresis
// rule given the previous facts), a rejected batch changes nothing, and the
// change stream replayed from the initial grounding gives the current facts.
// Every seed must add, remove and change facts (a run that changes nothing
// proves nothing), and the specs pair every subject kind with every object
// kind of its dimension for every test.
//
// CI runs kCiSeeds (kCiBatches each, 10,080 batches, in kCiShards tests that
// ctest runs in parallel); SEMAP_DIFF_SEEDS=N runs N more random seeds (or a
// comma separated list of seeds), SEMAP_DIFF_BATCHES sets the batches per
// seed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "core/query/relation_spec.h"
#include "core/spatial/test_catalogue.h"
#include "incremental/engine.h"
#include "incremental/fact_store.h"
#include "tests/common/builders.h"
#include "tests/common/dump.h"

namespace semap::incremental {
namespace {

using test::BoxShape;
using test::CylinderShape;
using test::DumpFacts;
using test::DumpWorld;
using test::MakeLink;

using Rng = std::mt19937;

/** Values of the engine and of the oracle agree to this (metres). */
constexpr double kValueTolerance = 1e-9;

constexpr int kCiSeeds = 48;  // seeds 1 .. 48
constexpr int kCiBatches = 210;
constexpr int kCiShards = 4;

double U(Rng& r, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(r);
}
int I(Rng& r, int a, int b) { return std::uniform_int_distribution<int>(a, b)(r); }
bool P(Rng& r, double p) { return U(r, 0.0, 1.0) < p; }

// The map's geodetic origin, and degrees of latitude / longitude a metre
// there (close enough: fixes only need to land near the origin).
const GeodeticOrigin kOrigin{47.0, 8.0, 400.0};
constexpr double kDegreesPerMetreNorth = 1.0 / 111200.0;
constexpr double kDegreesPerMetreEast = 1.0 / 75900.0;
template <class T>
const T& Pick(Rng& r, const std::vector<T>& v) {
  return v[I(r, 0, static_cast<int>(v.size()) - 1)];
}

// ---- Scene ----------------------------------------------------------------

Joint MakeJoint(const std::string& name, JointType type, int parent, int child,
                const Vec3& at, const Vec3& axis, double lower, double upper) {
  Joint j;
  j.name = name;
  j.type = type;
  j.parent_link = parent;
  j.child_link = child;
  j.origin = MakeTransform(at, Mat3::Identity());
  j.axis = axis;
  j.lower = lower;
  j.upper = upper;
  j.has_limits = type == JointType::kRevolute || type == JointType::kPrismatic;
  return j;
}

void AddModel(World& w, const std::string& name, const std::string& cls,
              std::vector<Link> links, std::vector<Joint> joints = {}) {
  auto id = w.AddModel(
      test::MakeModel(name, cls, std::move(links), std::move(joints)));
  ASSERT_TRUE(id.has_value()) << id.errors().front().ToString();
}

struct ModelInfo {
  std::string name;
  double height = 0.0;  // top of the body above the frame
};

World MakeWorld(Rng& r, std::vector<ModelInfo>* models) {
  World w;
  Taxonomy& t = w.taxonomy();
  for (const auto& [c, p] : std::vector<std::pair<std::string, std::string>>{
           {"Thing", ""},
           {"Object", "Thing"},
           {"Room", "Thing"},
           {"Furniture", "Object"},
           {"Table", "Furniture"},
           {"DeskTable", "Table"},
           {"Chair", "Furniture"},
           {"Shelf", "Furniture"},
           {"Container", "Object"},
           {"Mug", "Container"},
           {"Robot", "Object"}}) {
    EXPECT_TRUE(t.AddClass(c, p).has_value());
  }
  const double th = U(r, 0.4, 0.8);
  const Vec3 table(U(r, 0.6, 1.6), U(r, 0.5, 1.0), th);
  AddModel(w, "table", P(r, 0.5) ? "DeskTable" : "Table",
           {MakeLink("top", {BoxShape(table, Vec3(0, 0, th / 2))})});
  models->push_back({"table", th});
  const double ml = U(r, 0.06, 0.2);
  AddModel(w, "mug", "Mug",
           {MakeLink("body", {CylinderShape(U(r, 0.03, 0.1), ml,
                                            Vec3(0, 0, ml / 2))})});
  models->push_back({"mug", ml});
  const double ch = U(r, 0.4, 1.0);
  AddModel(w, "chair", "Chair",
           {MakeLink("seat", {BoxShape(Vec3(0.45, 0.45, ch),
                                       Vec3(0, 0, ch / 2)),
                              BoxShape(Vec3(0.05, 0.45, 0.4),
                                       Vec3(-0.2, 0, ch + 0.2))})});
  models->push_back({"chair", ch + 0.4});
  // Composite: two boards on fixed joints.
  AddModel(w, "shelf", "Shelf",
           {MakeLink("base", {BoxShape(Vec3(0.8, 0.3, 0.05),
                                       Vec3(0, 0, 0.025))}),
            MakeLink("board", {BoxShape(Vec3(0.8, 0.3, 0.04),
                                        Vec3(0, 0, 0.02))}),
            MakeLink("back", {BoxShape(Vec3(0.8, 0.02, 0.9),
                                       Vec3(0, -0.14, 0.45))})},
           {MakeJoint("board_fix", JointType::kFixed, 0, 1, Vec3(0, 0, 0.45),
                      Vec3::UnitX(), 0, 0),
            MakeJoint("back_fix", JointType::kFixed, 0, 2, Vec3(0, 0, 0),
                      Vec3::UnitX(), 0, 0)});
  models->push_back({"shelf", 0.9});
  // Articulated: a revolute shoulder and a prismatic slide.
  AddModel(w, "arm", "Robot",
           {MakeLink("base", {BoxShape(Vec3(0.3, 0.3, 0.2),
                                       Vec3(0, 0, 0.1))}),
            MakeLink("upper", {BoxShape(Vec3(0.6, 0.08, 0.08),
                                        Vec3(0.3, 0, 0))}),
            MakeLink("tool", {CylinderShape(0.04, 0.15, Vec3(0, 0, 0))})},
           {MakeJoint("shoulder", JointType::kRevolute, 0, 1,
                      Vec3(0, 0, 0.25), Vec3::UnitZ(), -1.5, 1.5),
            MakeJoint("slide", JointType::kPrismatic, 1, 2, Vec3(0.5, 0, 0),
                      Vec3::UnitX(), 0.0, 0.3)});
  models->push_back({"arm", 0.3});
  // A lid on a hinge about y: per-link parties tilt.
  AddModel(w, "box", "Container",
           {MakeLink("tray", {BoxShape(Vec3(0.4, 0.3, 0.15),
                                       Vec3(0, 0, 0.075))}),
            MakeLink("lid", {BoxShape(Vec3(0.4, 0.3, 0.02),
                                      Vec3(0.2, 0, 0.01))})},
           {MakeJoint("hinge", JointType::kRevolute, 0, 1,
                      Vec3(-0.2, 0, 0.15), Vec3::UnitY(), -1.2, 0.0)});
  models->push_back({"box", 0.17});
  // Root link without geometry, child with.
  AddModel(w, "cart", "Container",
           {MakeLink("frame", {}),
            MakeLink("bin", {BoxShape(Vec3(0.5, 0.4, 0.3), Vec3(0, 0, 0.15))})},
           {MakeJoint("bin_fix", JointType::kFixed, 0, 1, Vec3(0, 0, 0.1),
                      Vec3::UnitX(), 0, 0)});
  models->push_back({"cart", 0.4});
  // No geometry at all.
  AddModel(w, "marker", "Object", {MakeLink("point", {})});
  models->push_back({"marker", 0.0});
  // A room: an extruded quadrilateral.
  Shape room;
  room.kind = ShapeKind::kPolygon;
  room.polygon = {Vec2(-2.5, -2.0), Vec2(2.0 + U(r, 0, 0.5), -2.2),
                  Vec2(2.3, 2.0), Vec2(-2.0, 2.5)};
  room.height = 2.5;
  AddModel(w, "room", "Room", {MakeLink("floor", {room})});
  models->push_back({"room", 2.5});
  return w;
}

std::array<double, 3> RandomRpy(Rng& r) {
  const double k = U(r, 0, 1);
  if (k < 0.2) return {0, 0, 0};
  if (k < 0.75) return {0, 0, U(r, -3.2, 3.2)};
  return {U(r, -3.2, 3.2), U(r, -1.5, 1.5), U(r, -3.2, 3.2)};
}

PoseValue RandomPose(Rng& r, double zlo, double zhi, double spread) {
  PoseValue p;
  p.xyz = {U(r, -spread, spread), U(r, -spread, spread), U(r, zlo, zhi)};
  const auto rpy = RandomRpy(r);
  if (P(r, 0.5)) {
    p.rpy = rpy;
  } else {
    const Eigen::Quaterniond q(RotationFromRpy(rpy[0], rpy[1], rpy[2]));
    p.quat = std::array<double, 4>{q.x(), q.y(), q.z(), q.w()};
  }
  return p;
}

JointValues RandomJoints(Rng& r, const Model& m) {
  JointValues q;
  for (const Joint& j : m.joints) {
    if (!j.is_movable() || P(r, 0.3)) continue;
    q[j.name] = U(r, j.lower, j.upper);
  }
  return q;
}

// ---- Specs -----------------------------------------------------------------

const std::vector<GeometryKind> k2d = {
    GeometryKind::kPosition2d, GeometryKind::kAabb2d, GeometryKind::kObb2d,
    GeometryKind::kHull2d, GeometryKind::kFootprint2d};
const std::vector<GeometryKind> k3d = {
    GeometryKind::kPosition3d, GeometryKind::kAabb3d, GeometryKind::kObb3d,
    GeometryKind::kHull3d, GeometryKind::kBody};

struct Combo {
  std::string test;
  GeometryKind subject;
  GeometryKind object;
};

// Whether Evaluate accepts the kinds (on a unit box).
bool Defined(const std::string& test, GeometryKind s, GeometryKind o) {
  static const GeometrySet probe = [] {
    Shape b = BoxShape(Vec3(1, 1, 1), Vec3::Zero());
    return ComputeGeometrySet(
        std::make_shared<const TriangleMesh>(Tessellate(b)));
  }();
  TestParams p;
  p.range = 1.0;
  try {
    Evaluate(*ParseTestKind(test), p, Operand{&probe, s, ""},
             Operand{&probe, o, ""});
  } catch (const Error&) {
    return false;
  }
  return true;
}

// Every test with every (subject kind, object kind) pair of each dimension
// where it is defined.
const std::vector<Combo>& AllCombos() {
  static const std::vector<Combo> combos = [] {
    std::vector<Combo> out;
    for (const TestInfo& info : TestCatalogue()) {
      const std::string test = info.name;
      for (const auto* kinds : {&k2d, &k3d}) {
        for (size_t i = 0; i < kinds->size(); ++i) {
          for (size_t shift = 0; shift < kinds->size(); ++shift) {
            const GeometryKind s = (*kinds)[i];
            const GeometryKind o = (*kinds)[(i + shift) % kinds->size()];
            if (!CheckKinds(info.kind, s, o)) {
              EXPECT_TRUE(Defined(test, s, o)) << test << " on " << ToString(s);
              out.push_back({test, s, o});
            }
          }
        }
      }
    }
    return out;
  }();
  return combos;
}

const std::vector<std::string> kClasses = {
    "Thing", "Object", "Furniture", "Table", "DeskTable", "Chair",
    "Shelf", "Container", "Mug", "Robot", "Room"};

SelectorDesc RandomSelector(Rng& r, const World& w, GeometryKind kind) {
  SelectorDesc s;
  s.geometry = kind;
  if (P(r, 0.8)) {
    s.class_name = Pick(r, kClasses);
    return s;
  }
  std::set<std::string> names;
  std::vector<std::string> all;
  for (InstanceId id : w.instances()) all.push_back(w.instance(id).name());
  const int n = I(r, 1, 4);
  for (int i = 0; i < n; ++i) {
    if (P(r, 0.25) || all.empty()) {
      names.insert("n" + std::to_string(I(r, 0, 30)));
    } else {
      names.insert(Pick(r, all));
    }
  }
  s.names.assign(names.begin(), names.end());
  return s;
}

RelationSpecDesc RandomSpec(Rng& r, const World& w, const Combo& c,
                            const std::string& name) {
  RelationSpecDesc d;
  d.name = name;
  d.test = c.test;
  d.subject = RandomSelector(r, w, c.subject);
  d.object = RandomSelector(r, w, c.object);
  const TestInfo& info = *FindTest(c.test);
  auto takes = [&](Param p) { return (info.takes & ParamBit(p)) != 0; };
  auto required = [&](Param p) { return (info.required & ParamBit(p)) != 0; };
  if (takes(Param::kRange) && (required(Param::kRange) || P(r, 0.5))) {
    d.range = U(r, 0.05, info.kind == TestKind::kFullyWithinRange ? 3.0 : 1.5);
  }
  if (takes(Param::kGap) && P(r, 0.7)) d.gap = U(r, 0.0, 0.12);
  if (takes(Param::kMode) && P(r, 0.7)) {
    d.mode = P(r, 0.5) ? Mode::kStrict : Mode::kRelaxed;
  }
  if (takes(Param::kModel) && P(r, 0.6)) {
    d.model = P(r, 0.5) ? DirectionModel::kProjection : DirectionModel::kHalfSpace;
  }
  if (takes(Param::kScale) && P(r, 0.5)) {
    d.scale = Pick(r, std::vector<double>{0.5, 1.0, 2.0});
  }
  if (takes(Param::kFrame) && P(r, 0.4)) {
    d.frame = P(r, 0.5) ? FrameMode::kIntrinsic : FrameMode::kExtrinsic;
  }
  if (takes(Param::kHysteresis) && P(r, 0.35)) {
    d.hysteresis_enter = P(r, 0.3) ? 0.0 : U(r, 0.0, 0.15);
    d.hysteresis_exit = P(r, 0.3) ? 0.0 : U(r, 0.0, 0.15);
  }
  if (takes(Param::kThreshold) && P(r, 0.35)) {
    d.threshold = P(r, 0.2) ? 0.0 : U(r, 0.0, 0.2);
  }
  if (P(r, 0.3)) d.per_link = true;
  const bool bindable = info.kind == TestKind::kOn || info.kind == TestKind::kInside ||
                        info.kind == TestKind::kContains || info.kind == TestKind::kIn ||
                        info.kind == TestKind::kWithinRange;
  if (bindable && P(r, 0.15)) d.bind = true;
  return d;
}

// ---- The world as the test sees it (an independent overlay) --------------

struct SimFrame {
  std::string parent;
  std::string owner;  // instance owning it, empty for plain frames
  bool is_instance = false;
};

struct Sim {
  std::map<std::string, SimFrame> frames;
  std::map<std::string, std::string> model_of;  // instance -> model

  explicit Sim(const World& w) {
    const FrameTree& tree = w.frame_tree();
    for (FrameId f : tree.frames()) {
      SimFrame s;
      const FrameId p = tree.parent(f);
      if (p.is_valid()) s.parent = tree.name(p);
      if (auto owner = w.instance_of(f)) {
        const Instance& inst = w.instance(*owner);
        s.owner = inst.name();
        s.is_instance = inst.frame() == f;
        if (s.is_instance) {
          model_of[inst.name()] = w.model(inst.model()).name;
        }
      }
      frames[tree.name(f)] = s;
    }
  }

  bool exists(const std::string& f) const { return frames.count(f) != 0; }
  bool is_instance(const std::string& f) const {
    auto it = frames.find(f);
    return it != frames.end() && it->second.is_instance;
  }
  bool is_link(const std::string& f) const {
    auto it = frames.find(f);
    return it != frames.end() && !it->second.owner.empty() &&
           !it->second.is_instance;
  }
  // a is f or above it.
  bool above(const std::string& a, std::string f) const {
    while (!f.empty()) {
      if (f == a) return true;
      f = frames.at(f).parent;
    }
    return false;
  }
  std::vector<std::string> instances() const {
    std::vector<std::string> out;
    for (const auto& [n, m] : model_of) out.push_back(n);
    return out;
  }
  std::vector<std::string> all_frames() const {
    std::vector<std::string> out;
    for (const auto& [n, f] : frames) out.push_back(n);
    return out;
  }
  void Add(const std::string& name, const Model& m, const std::string& parent) {
    frames[name] = {parent, name, true};
    for (size_t l = 0; l < m.links.size(); ++l) {
      if (static_cast<int>(l) == m.root_link) continue;
      frames[name + "/" + m.links[l].name] = {name, name, false};
    }
    model_of[name] = m.name;
  }
  void Remove(const std::string& name) {
    const std::string parent = frames.at(name).parent;
    for (auto& [n, f] : frames) {
      if (f.owner == name) continue;
      auto p = frames.find(f.parent);
      if (p != frames.end() && p->second.owner == name) f.parent = parent;
    }
    for (auto it = frames.begin(); it != frames.end();) {
      it = it->second.owner == name ? frames.erase(it) : std::next(it);
    }
    model_of.erase(name);
  }
};

// ---- Checks ----------------------------------------------------------------

using Key = std::tuple<std::string, std::string, std::string>;
struct Replayed {
  std::optional<double> value;
  std::string label;
};

class Differential {
 public:
  Differential(uint32_t seed, int slice, int num_slices)
      : rng_(seed), slice_(slice), num_slices_(num_slices) {}

  void Run(int num_batches) {
    std::vector<ModelInfo> models;
    World world = MakeWorld(rng_, &models);
    models_ = models;
    // Instances: a room, tables with mugs on them, and the rest.
    auto add = [&](const std::string& name, const std::string& model,
                   const std::string& parent, const Transform& X,
                   const JointValues& q = {}) {
      auto id = world.AddInstance(name, *world.FindModel(model),
                                  *world.frame_tree().Find(parent), X, q);
      ASSERT_TRUE(id.has_value()) << id.errors().front().ToString();
    };
    // GNSS fixes place instances directly under map (AddGoodUpdate).
    world.set_geodetic_origin(kOrigin);
    add("room1", "room", "map", Transform::Identity());
    const int tables = I(rng_, 1, 3);
    for (int i = 0; i < tables; ++i) {
      const std::string t = "table" + std::to_string(i);
      add(t, "table", "map",
          MakeTransformRpy(Vec3(U(rng_, -1.5, 1.5), U(rng_, -1.5, 1.5), 0),
                           {0, 0, U(rng_, -3, 3)}));
      const double top = models[0].height;
      for (int k = I(rng_, 0, 2); k > 0; --k) {
        add(t + "_mug" + std::to_string(k), "mug", P(rng_, 0.5) ? t : "map",
            MakeTransformRpy(Vec3(U(rng_, -0.3, 0.3), U(rng_, -0.3, 0.3),
                                  P(rng_, 0.5) ? top : top + U(rng_, 0, 0.05)),
                             {0, 0, U(rng_, -3, 3)}));
      }
    }
    // One of most other models.
    for (const std::string m : {"chair", "shelf", "arm", "box", "cart",
                                 "marker", "mug"}) {
      if (P(rng_, 0.25)) continue;
      const Model& model = world.model(*world.FindModel(m));
      add(m + "1", m, "map",
          MakeTransformRpy(Vec3(U(rng_, -1.8, 1.8), U(rng_, -1.8, 1.8),
                                P(rng_, 0.7) ? 0.0 : U(rng_, 0, 1)),
                           RandomRpy(rng_)),
          RandomJoints(rng_, model));
    }
    if (world.frame_tree().Find("shelf1/board") && P(rng_, 0.7)) {
      add("mug_on_shelf", "mug", "shelf1/board",
          MakeTransformRpy(Vec3(0.1, 0, 0.04), {0, 0, 0}));
    }
    // Specs: this seed's slice of every (test, kinds) combination, plus
    // random ones.
    std::vector<RelationSpecDesc> specs;
    const auto& combos = AllCombos();
    for (size_t j = slice_; j < combos.size(); j += num_slices_) {
      specs.push_back(RandomSpec(rng_, world, combos[j],
                                 "s" + std::to_string(next_spec_++)));
    }
    for (int k = 0; k < 2; ++k) {
      specs.push_back(RandomSpec(rng_, world, Pick(rng_, combos),
                                 "s" + std::to_string(next_spec_++)));
    }
    Engine engine(std::move(world), specs);
    for (const std::string& n : engine.spec_names()) {
      oracle_prev_[n] = GroundBruteForce(engine.world(),
                                         *engine.FindSpec(n),
                                         std::vector<PairFact>{});
    }
    CheckFacts(engine);
    for (const ChangeLine& l : engine.InitialGrounding().changes) {
      ASSERT_EQ(l.seq, 0u);
      ASSERT_EQ(l.op, '+');
      replay_[{l.rel, l.subject, l.object}] = {l.value, l.label};
    }
    CheckReplay(engine);
    for (int b = 0; b < num_batches; ++b) {
      SCOPED_TRACE("batch " + std::to_string(b + 1));
      Step(engine);
      if (::testing::Test::HasFailure()) return;
    }
  }

  int accepted() const { return accepted_; }
  int rejected() const { return rejected_; }
  /** GNSS fixes among the batches' good updates. */
  int gnss() const { return gnss_; }
  int64_t changes() const { return changes_; }
  /** Change lines of the batches (not the initial grounding) by op. */
  int64_t lines(char op) const {
    auto it = lines_.find(op);
    return it == lines_.end() ? 0 : it->second;
  }

 private:
  void Step(Engine& engine) {
    added_this_batch_.clear();
    const World& w = engine.world();
    Sim sim(w);
    UpdateBatch batch;
    std::set<std::string> used;     // names a batch update refers to
    std::set<std::string> removed;  // removed in this batch
    std::set<std::string> spec_names;
    for (const std::string& n : engine.spec_names()) spec_names.insert(n);
    std::optional<ErrorCode> bad;
    const int n = I(rng_, 1, 4);
    const int bad_at = P(rng_, 0.12) ? I(rng_, 0, n - 1) : -1;
    for (int i = 0; i < n; ++i) {
      if (i == bad_at) {
        bad = AddBadUpdate(engine, sim, spec_names, &batch);
        continue;
      }
      AddGoodUpdate(engine, sim, used, removed, spec_names, &batch);
    }
    const std::string world_before = DumpWorld(w);
    std::map<std::string, std::vector<PairFact>> facts_before;
    for (const std::string& s : engine.spec_names()) {
      facts_before[s] = engine.Facts(s).value();
    }
    const uint64_t seq_before = engine.seq();
    std::optional<Expected<ChangeSet>> applied;
    try {
      applied.emplace(engine.Apply(batch));
    } catch (const std::exception& e) {
      std::string which;
      for (const std::string& n : engine.spec_names()) {
        const RelationSpec& sp = *engine.FindSpec(n);
        const World& ww = engine.world();
        for (const Party& a : SideParties(ww, sp.subject)) {
          for (const Party& o : SideParties(ww, sp.object)) {
            if (a.instance == o.instance) continue;
            try {
              EvaluateFact(sp, MakeOperand(ww, a, sp.subject),
                           MakeOperand(ww, o, sp.object), false);
              EvaluateFact(sp, MakeOperand(ww, a, sp.subject),
                           MakeOperand(ww, o, sp.object), true);
            } catch (const std::exception& e2) {
              which += n + " " + ToString(sp.test) + " " +
                       ToString(sp.subject.geometry) + "/" +
                       ToString(sp.object.geometry) + " " +
                       PartyName(ww, a) + " " + PartyName(ww, o) + ": " +
                       e2.what() + "\n";
              std::ostringstream os;
              os.precision(17);
              os << ww.model(ww.instance(a.instance).model()).name << " "
                 << ww.world_pose(a.instance).matrix() << "\n";
              which += os.str();
            }
          }
        }
      }
      FAIL() << "Apply threw: " << e.what() << "\n" << which;
    }
    auto& result = *applied;
    if (bad) {
      ASSERT_FALSE(result.has_value()) << "a bad update was accepted";
      ++rejected_;
      bool found = false;
      for (const ErrorInfo& e : result.errors()) {
        found = found || e.code == *bad;
        EXPECT_EQ(e.location.rfind("update ", 0), 0u) << e.ToString();
      }
      EXPECT_TRUE(found) << "expected code " << ToString(*bad) << ", got "
                         << result.errors().front().ToString();
      ASSERT_EQ(engine.seq(), seq_before);
      ASSERT_EQ(DumpWorld(engine.world()), world_before);
      std::vector<std::string> names = engine.spec_names();
      ASSERT_EQ(names.size(), facts_before.size());
      for (const std::string& s : names) {
        ASSERT_EQ(DumpFacts(engine.world(), engine.Facts(s).value()),
                  DumpFacts(engine.world(), facts_before[s]))
            << s;
      }
      // Values and labels too, against the oracle and the change stream.
      CheckFacts(engine);
      CheckReplay(engine);
      return;
    }
    ASSERT_TRUE(result.has_value())
        << "a good batch was rejected: " << result.errors().front().ToString();
    ++accepted_;
    ASSERT_EQ(result->seq, seq_before + 1);
    // Oracle with hysteresis given its own previous facts.
    std::map<std::string, std::vector<PairFact>> next;
    for (const std::string& s : engine.spec_names()) {
      auto it = oracle_prev_.find(s);
      const std::vector<PairFact> empty;
      // A spec removed and re-added under the same name starts afresh.
      const bool fresh = added_this_batch_.count(s) != 0;
      try {
        next[s] = GroundBruteForce(
            engine.world(), *engine.FindSpec(s),
            (it == oracle_prev_.end() || fresh) ? empty : it->second);
      } catch (const std::exception& e) {
        FAIL() << "the oracle threw on spec " << s << " ("
               << ToString(engine.FindSpec(s)->test) << " "
               << ToString(engine.FindSpec(s)->subject.geometry) << "/"
               << ToString(engine.FindSpec(s)->object.geometry)
               << "): " << e.what();
      }
    }
    oracle_prev_ = std::move(next);
    CheckFacts(engine);
    // Changes: sorted, one line per key, replayable.
    const auto& changes = result->changes;
    changes_ += static_cast<int64_t>(changes.size());
    for (const ChangeLine& l : changes) ++lines_[l.op];
    std::set<Key> keys;
    for (size_t k = 0; k < changes.size(); ++k) {
      const ChangeLine& l = changes[k];
      ASSERT_EQ(l.seq, result->seq);
      if (k > 0) {
        ASSERT_FALSE(ChangeLineLess(l, changes[k - 1]));
      }
      const Key key{l.rel, l.subject, l.object};
      ASSERT_TRUE(keys.insert(key).second)
          << "two lines for one fact: " << FormatChangeLine(l);
      auto it = replay_.find(key);
      if (l.op == '+') {
        ASSERT_TRUE(it == replay_.end()) << FormatChangeLine(l);
        replay_[key] = {l.value, l.label};
      } else if (l.op == '-') {
        ASSERT_TRUE(it != replay_.end()) << FormatChangeLine(l);
        replay_.erase(it);
      } else {
        ASSERT_EQ(l.op, '~');
        ASSERT_TRUE(it != replay_.end()) << FormatChangeLine(l);
        it->second = {l.value, l.label};
      }
    }
    CheckReplay(engine);
  }

  void CheckFacts(const Engine& engine) {
    for (const std::string& s : engine.spec_names()) {
      SCOPED_TRACE("spec " + s + " (" +
                   std::string(ToString(engine.FindSpec(s)->test)) + " " +
                   ToString(engine.FindSpec(s)->subject.geometry) + "/" +
                   ToString(engine.FindSpec(s)->object.geometry) + ")");
      const std::vector<PairFact> got = engine.Facts(s).value();
      const std::vector<PairFact>& want = oracle_prev_[s];
      const World& w = engine.world();
      auto describe = [&](const PairFact& f) {
        return PartyName(w, f.subject) + " / " + PartyName(w, f.object);
      };
      size_t i = 0, j = 0;
      bool ok = true;
      std::string diff;
      while (i < got.size() || j < want.size()) {
        if (i < got.size() && j < want.size() &&
            got[i].subject == want[j].subject &&
            got[i].object == want[j].object) {
          if (got[i].label != want[j].label ||
              got[i].value.has_value() != want[j].value.has_value() ||
              (got[i].value &&
               std::abs(*got[i].value - *want[j].value) > kValueTolerance)) {
            ok = false;
            diff += "value/label differs: " + describe(got[i]) + "\n";
          }
          ++i;
          ++j;
          continue;
        }
        ok = false;
        // Which side is missing: compare by names.
        const bool take_got =
            j >= want.size() ||
            (i < got.size() &&
             std::make_pair(PartyName(w, got[i].subject),
                            PartyName(w, got[i].object)) <
                 std::make_pair(PartyName(w, want[j].subject),
                                PartyName(w, want[j].object)));
        if (take_got) {
          diff += "extra in engine: " + describe(got[i++]) + "\n";
        } else {
          diff += "missing in engine: " + describe(want[j++]) + "\n";
        }
      }
      ASSERT_TRUE(ok) << diff;
    }
  }

  void CheckReplay(const Engine& engine) {
    std::map<Key, Replayed> now;
    for (const std::string& s : engine.spec_names()) {
      const std::vector<PairFact> facts = engine.Facts(s).value();
      for (const PairFact& f : facts) {
        now[{s, PartyName(engine.world(), f.subject),
             PartyName(engine.world(), f.object)}] = {f.value, f.label};
      }
    }
    ASSERT_EQ(now.size(), replay_.size());
    for (const auto& [key, v] : now) {
      auto it = replay_.find(key);
      ASSERT_TRUE(it != replay_.end())
          << std::get<0>(key) << " " << std::get<1>(key) << " "
          << std::get<2>(key);
      ASSERT_EQ(it->second.label, v.label);
      const RelationSpec* spec = engine.FindSpec(std::get<0>(key));
      if (spec->threshold && v.value && it->second.value) {
        // What was reported lags the value by less than the threshold.
        const double lag = std::abs(*v.value - *it->second.value);
        ASSERT_TRUE(lag == 0.0 || lag < *spec->threshold)
            << std::get<0>(key) << " " << std::get<1>(key) << " "
            << std::get<2>(key) << " lag " << lag;
      }
    }
  }

  std::string NewName() { return "n" + std::to_string(next_name_++); }

  void AddGoodUpdate(Engine& engine, Sim& sim, std::set<std::string>& used,
                     std::set<std::string>& removed,
                     std::set<std::string>& spec_names, UpdateBatch* batch) {
    const World& w = engine.world();
    std::vector<std::string> insts;
    for (const std::string& s : sim.instances()) {
      if (!removed.count(s)) insts.push_back(s);
    }
    const double k = U(rng_, 0, 1);
    std::vector<std::string> under_map;
    for (const std::string& s : insts) {
      if (sim.frames.at(s).parent == "map") under_map.push_back(s);
    }
    if (k < 0.07 && !under_map.empty()) {
      // A GNSS fix within 2 m of the map's origin, any heading.
      const std::string f = Pick(rng_, under_map);
      used.insert(f);
      GnssFix fix;
      fix.lat = kOrigin.lat + U(rng_, -2, 2) * kDegreesPerMetreNorth;
      fix.lon = kOrigin.lon + U(rng_, -2, 2) * kDegreesPerMetreEast;
      fix.alt = kOrigin.alt + (P(rng_, 0.6) ? 0.0 : U(rng_, 0, 1));
      fix.heading = U(rng_, -360, 360);
      if (P(rng_, 0.3)) fix.heading.reset();  // keeps its orientation
      batch->Gnss(f, fix);
      ++gnss_;
    } else if (k < 0.55 && !insts.empty()) {
      // Pose: jitter, a jump, or the same pose again.
      const std::string f = Pick(rng_, insts);
      used.insert(f);
      PoseValue p;
      if (auto id = w.FindInstance(f); id && P(rng_, 0.15)) {
        p = PoseValue::FromTransform(
            w.frame_tree().relative_pose(w.instance(*id).frame()));
      } else if (auto id2 = w.FindInstance(f); id2 && P(rng_, 0.6)) {
        const Transform X =
            w.frame_tree().relative_pose(w.instance(*id2).frame());
        p = PoseValue::FromTransform(X);
        for (int a = 0; a < 2; ++a) p.xyz[a] += U(rng_, -0.15, 0.15);
        p.xyz[2] += P(rng_, 0.7) ? 0.0 : U(rng_, -0.05, 0.05);
        if (P(rng_, 0.3)) {
          const auto rpy = RandomRpy(rng_);
          const Eigen::Quaterniond q(
              RotationFromRpy(rpy[0], rpy[1], rpy[2]));
          p.quat = std::array<double, 4>{q.x(), q.y(), q.z(), q.w()};
        }
      } else {
        p = RandomPose(rng_, 0.0, P(rng_, 0.5) ? 0.0 : 1.2, 2.0);
      }
      batch->Pose(f, p);
    } else if (k < 0.68) {
      std::vector<std::string> articulated;
      for (const std::string& s : insts) {
        const std::string& m = sim.model_of.at(s);
        if (m == "arm" || m == "box") articulated.push_back(s);
      }
      if (articulated.empty()) return;
      const std::string inst = Pick(rng_, articulated);
      used.insert(inst);
      const Model& model = w.model(*w.FindModel(sim.model_of.at(inst)));
      JointValues q = RandomJoints(rng_, model);
      if (q.empty()) q[model.joints[0].name] = model.joints[0].lower;
      batch->Joints(inst, q);
    } else if (k < 0.76) {
      if (sim.model_of.size() > 22) return;
      const ModelInfo& m = Pick(rng_, models_);
      std::vector<std::string> parents;
      for (const std::string& f : sim.all_frames()) {
        const auto& sf = sim.frames.at(f);
        if (!removed.count(sf.owner)) parents.push_back(f);
      }
      const std::string parent = P(rng_, 0.5) ? "map" : Pick(rng_, parents);
      const std::string name = NewName();
      const Model& model = w.model(*w.FindModel(m.name));
      used.insert(parent);
      used.insert(sim.frames.at(parent).owner);
      used.insert(name);
      batch->Add(name, m.name, parent,
                 MakeTransformRpy(Vec3(U(rng_, -1, 1), U(rng_, -1, 1),
                                       U(rng_, 0, 0.8)),
                                  RandomRpy(rng_)),
                 RandomJoints(rng_, model));
      batch->updates.back().line = 0;
      sim.Add(name, model, parent);
    } else if (k < 0.83) {
      // Remove an instance the batch does not otherwise use.
      std::vector<std::string> candidates;
      for (const std::string& s : insts) {
        if (!used.count(s)) candidates.push_back(s);
      }
      if (candidates.empty() || insts.size() < 4) return;
      const std::string victim = Pick(rng_, candidates);
      used.insert(victim);
      removed.insert(victim);
      batch->Remove(victim);
      sim.Remove(victim);
    } else if (k < 0.92) {
      if (insts.empty()) return;
      const std::string f = Pick(rng_, insts);
      std::vector<std::string> parents;
      for (const std::string& p : sim.all_frames()) {
        if (!sim.above(f, p) && !removed.count(sim.frames.at(p).owner)) {
          parents.push_back(p);
        }
      }
      if (parents.empty()) return;
      const std::string p = P(rng_, 0.3) ? "map" : Pick(rng_, parents);
      used.insert(f);
      used.insert(p);
      used.insert(sim.frames.at(p).owner);
      batch->Reparent(f, p,
                      P(rng_, 0.5) ? KeepPose::kWorld : KeepPose::kRelative);
      sim.frames[f].parent = p;
    } else if (k < 0.96) {
      const std::string name = "s" + std::to_string(next_spec_++);
      batch->AddRelation(
          RandomSpec(rng_, w, Pick(rng_, AllCombos()), name));
      spec_names.insert(name);
      added_this_batch_.insert(name);
    } else {
      if (spec_names.size() < 3) return;
      std::vector<std::string> names(spec_names.begin(), spec_names.end());
      const std::string name = Pick(rng_, names);
      batch->RemoveRelation(name);
      spec_names.erase(name);
      // Re-add under the same name now and then.
      if (P(rng_, 0.3)) {
        batch->AddRelation(
            RandomSpec(rng_, w, Pick(rng_, AllCombos()), name));
        spec_names.insert(name);
        added_this_batch_.insert(name);
      }
    }
  }

  ErrorCode AddBadUpdate(Engine& engine, Sim& sim,
                         const std::set<std::string>& spec_names,
                         UpdateBatch* batch) {
    const World& w = engine.world();
    const std::vector<std::string> insts = sim.instances();
    const std::string some = insts.empty() ? "map" : Pick(rng_, insts);
    switch (I(rng_, 0, 12)) {
      case 12: {
        // A latitude off the Earth, whatever the frame.
        GnssFix fix{P(rng_, 0.5) ? 90.5 : -91, kOrigin.lon, kOrigin.alt, 0};
        batch->Gnss(some, fix);
        return ErrorCode::kBadValue;
      }
      case 0: {
        PoseValue p;
        p.xyz = {std::nan(""), 0, 0};
        batch->Pose(some, p);
        return ErrorCode::kNotANumber;
      }
      case 1: {
        PoseValue p;
        p.quat = std::array<double, 4>{0.42, 0, 0, 0};
        batch->Pose(some, p);
        return ErrorCode::kBadQuaternion;
      }
      case 2:
        batch->Pose("no_such_frame", PoseValue());
        return ErrorCode::kUnknownFrame;
      case 3:
        batch->Joints(some, {{"no_such_joint", 0.1}});
        return sim.is_instance(some) ? ErrorCode::kUnknownJoint
                                     : ErrorCode::kUnknownInstance;
      case 4: {
        for (const std::string& s : insts) {
          if (sim.model_of.at(s) == "arm") {
            batch->Joints(s, {{"shoulder", 2.5}});
            return ErrorCode::kBadValue;
          }
        }
        batch->Remove("no_such_instance");
        return ErrorCode::kUnknownInstance;
      }
      case 5: {
        for (const auto& [f, sf] : sim.frames) {
          if (sim.is_link(f)) {
            batch->Pose(f, PoseValue());
            return ErrorCode::kInvalidState;
          }
        }
        batch->Pose("map", PoseValue());
        return ErrorCode::kInvalidState;
      }
      case 6: {
        // Reparent a frame under itself or below it.
        for (const auto& [f, sf] : sim.frames) {
          if (sf.parent.empty() || !sim.is_instance(sf.parent)) continue;
          if (sim.is_link(f)) continue;
          batch->Reparent(sf.parent, f, KeepPose::kWorld);
          return ErrorCode::kCycle;
        }
        batch->Reparent(some, some, KeepPose::kRelative);
        return some == "map" ? ErrorCode::kInvalidState : ErrorCode::kCycle;
      }
      case 7:
        batch->Add(some, "mug", "map", Transform::Identity());
        return ErrorCode::kDuplicateName;
      case 8:
        batch->Add(NewName(), "no_such_model", "map", Transform::Identity());
        return ErrorCode::kUnknownModel;
      case 9:
        batch->Remove("no_such_instance");
        return ErrorCode::kUnknownInstance;
      case 10: {
        RelationSpecDesc d =
            RandomSpec(rng_, w, Pick(rng_, AllCombos()), "bad");
        d.subject = SelectorDesc();
        d.subject.class_name = "NoSuchClass";
        batch->AddRelation(d);
        return ErrorCode::kUnknownClass;
      }
      default: {
        if (spec_names.empty()) {
          batch->Remove("no_such_instance");
          return ErrorCode::kUnknownInstance;
        }
        RelationSpecDesc d = RandomSpec(rng_, w, Pick(rng_, AllCombos()),
                                        *spec_names.begin());
        batch->AddRelation(d);
        return ErrorCode::kDuplicateName;
      }
    }
  }

  Rng rng_;
  int slice_;
  int num_slices_;
  std::vector<ModelInfo> models_;
  int next_name_ = 0;
  int next_spec_ = 0;
  int accepted_ = 0;
  int rejected_ = 0;
  int gnss_ = 0;
  int64_t changes_ = 0;
  std::map<char, int64_t> lines_;
  std::map<std::string, std::vector<PairFact>> oracle_prev_;
  std::map<Key, Replayed> replay_;
  std::set<std::string> added_this_batch_;
};

std::vector<uint32_t> LongRunSeeds() {
  const char* env = std::getenv("SEMAP_DIFF_SEEDS");
  std::vector<uint32_t> seeds;
  if (env == nullptr) return seeds;
  const std::string s(env);
  if (s.find(',') != std::string::npos) {
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, ',')) seeds.push_back(std::stoul(item));
    return seeds;
  }
  const int n = std::atoi(env);
  std::random_device rd;
  const uint32_t base = rd();
  for (int i = 0; i < n; ++i) seeds.push_back(base + i);
  return seeds;
}

int BatchesPerSeed() {
  const char* env = std::getenv("SEMAP_DIFF_BATCHES");
  return env != nullptr ? std::atoi(env) : kCiBatches;
}

struct RunTotals {
  int accepted = 0;
  int rejected = 0;
  int gnss = 0;
};

// Runs one seed; with `require_every_op`, its batches must have added,
// removed and changed facts.
void RunSeed(uint32_t seed, int slice, int num_slices, int batches,
             bool require_every_op, RunTotals* totals) {
  SCOPED_TRACE("seed " + std::to_string(seed) +
               " (rerun: SEMAP_DIFF_SEEDS=" + std::to_string(seed) + ",)");
  Differential d(seed, slice, num_slices);
  d.Run(batches);
  totals->accepted += d.accepted();
  totals->rejected += d.rejected();
  totals->gnss += d.gnss();
  if (!require_every_op || ::testing::Test::HasFailure()) return;
  EXPECT_GT(d.lines('+'), 0) << "no fact was added";
  EXPECT_GT(d.lines('-'), 0) << "no fact was removed";
  EXPECT_GT(d.lines('~'), 0) << "no fact changed its value or label";
  EXPECT_GT(d.rejected(), 0) << "no batch was rejected";
}

TEST(EngineDifferential, CombosCoverEveryTest) {
  std::set<std::string> tests;
  std::set<GeometryKind> subjects;
  for (const Combo& c : AllCombos()) {
    tests.insert(c.test);
    subjects.insert(c.subject);
  }
  EXPECT_EQ(tests.size(), TestCatalogue().size());
  EXPECT_EQ(subjects.size(), 10u);
}

TEST(EngineDifferential, CombosPairEverySubjectKindWithEveryObjectKind) {
  std::set<std::tuple<std::string, GeometryKind, GeometryKind>> combos;
  for (const Combo& c : AllCombos()) combos.insert({c.test, c.subject, c.object});
  EXPECT_EQ(combos.size(), AllCombos().size()) << "a combination twice";
  int defined = 0;
  for (const TestInfo& info : TestCatalogue()) {
    for (int s = 0; s <= static_cast<int>(GeometryKind::kFootprint2d); ++s) {
      for (int o = 0; o <= static_cast<int>(GeometryKind::kFootprint2d); ++o) {
        const auto sk = static_cast<GeometryKind>(s);
        const auto ok = static_cast<GeometryKind>(o);
        if (CheckKinds(info.kind, sk, ok)) continue;
        ++defined;
        EXPECT_TRUE(combos.count({info.name, sk, ok}))
            << info.name << " " << ToString(sk) << "/" << ToString(ok);
      }
    }
  }
  EXPECT_EQ(defined, static_cast<int>(AllCombos().size()));
  // The CI seeds' slices hold every combination (seed i takes the
  // combinations j with j % kCiSeeds == i).
  EXPECT_GE(AllCombos().size(), static_cast<size_t>(kCiSeeds));
}

// CI: seeds 1 .. kCiSeeds, shard k running the seeds i with i % kCiShards
// == k (kCiSeeds * kCiBatches batches in all).
class EngineDifferentialShard : public ::testing::TestWithParam<int> {};

TEST_P(EngineDifferentialShard, FactsEqualBruteForceAfterEveryBatch) {
  RunTotals totals;
  int seeds = 0;
  for (int i = GetParam(); i < kCiSeeds; i += kCiShards) {
    RunSeed(static_cast<uint32_t>(i + 1), i, kCiSeeds, BatchesPerSeed(),
            BatchesPerSeed() >= kCiBatches, &totals);
    ++seeds;
    if (HasFailure()) return;
  }
  EXPECT_EQ(totals.accepted + totals.rejected, seeds * BatchesPerSeed());
  EXPECT_GT(totals.gnss, 0) << "no GNSS fix was drawn";
  std::printf("differential shard %d: %d seeds, %d batches accepted, %d "
              "rejected (%d GNSS fixes), %zu (test, kind, kind) combinations "
              "in all\n",
              GetParam(), seeds, totals.accepted, totals.rejected,
              totals.gnss, AllCombos().size());
}

INSTANTIATE_TEST_SUITE_P(Ci, EngineDifferentialShard,
                         ::testing::Range(0, kCiShards));

TEST(EngineDifferential, LongRun) {
  const std::vector<uint32_t> seeds = LongRunSeeds();
  if (seeds.empty()) GTEST_SKIP() << "set SEMAP_DIFF_SEEDS to run";
  RunTotals totals;
  for (uint32_t seed : seeds) {
    RunSeed(seed, static_cast<int>(seed % kCiSeeds), kCiSeeds,
            BatchesPerSeed(), false, &totals);
    if (HasFailure()) return;
  }
  std::printf("differential long run: %zu seeds, %d accepted, %d rejected\n",
              seeds.size(), totals.accepted, totals.rejected);
}

}  // namespace
}  // namespace semap::incremental
