// SPDX-License-Identifier: Apache-2.0
// One object moves, then its neighbours are found: the broad-phase step of
// every incremental re-grounding (DESIGN §6, "one object moves, 10 k
// objects"). n office-sized boxes (half-sizes 5-50 cm) lie on a 50 x 50 x 3 m
// floor, the scene of the DESIGN anchors; each iteration moves one random box
// by a random step of up to 2 cm per axis and collects every box meeting the
// moved box grown by 1 m. Compared in the same run: semap's DynamicBvh (in
// several configurations), FCL's DynamicAABBTreeCollisionManager (update the
// object, then collide() a query box with a collecting callback), and no
// culling (scan all n boxes). Counters x_vs_fcl and x_vs_scan give the
// baseline's CPU time over ours, so > 1 means ours is faster.
#include <cmath>
#include <cstdint>
#include <ctime>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/bench_clock.h"
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision_object.h>

#include "incremental/dynamic_bvh.h"

namespace semap::incremental {
namespace {

constexpr double kFloorSide = 50.0;      // m, square floor
constexpr double kFloorHeight = 3.0;     // m
constexpr double kMinHalfSize = 0.05;    // m
constexpr double kMaxHalfSize = 0.5;     // m
constexpr double kMaxStep = 0.02;        // m per axis per move
constexpr double kNeighbourRange = 1.0;  // m, query box = moved box grown
constexpr size_t kNumSteps = size_t{1} << 16;
// Second argument: how many consecutive steps move the same object. 1 picks
// a new random object every step (cold caches; at 100 k an object rarely
// moves far enough to leave its fat box); 16 is a carried mug (warm caches,
// about 9 % of moves leave the fat box at every n).
constexpr uint32_t kSceneSeed = 20240601;

struct Step {
  uint32_t index;
  Vec3 delta;
};

// The k-th move. Odd passes over the step table walk back, so objects
// oscillate around their start instead of drifting off the floor.
void ApplyStep(const std::vector<Step>& steps, size_t k, Aabb3* boxes,
               uint32_t* index) {
  const Step& s = steps[k & (kNumSteps - 1)];
  const Vec3 d = ((k / kNumSteps) & 1) ? Vec3(-s.delta) : s.delta;
  boxes[s.index].min += d;
  boxes[s.index].max += d;
  *index = s.index;
}

struct Scene {
  std::vector<Aabb3> boxes;
  std::vector<Step> steps;  // cycled through by every method
};

// The benchmark arguments: n, run length, floor (0: the anchors' 50 m floor;
// 1: a floor whose area grows with n, keeping 10 k's density of 4 boxes/m²).
using Args = std::tuple<int64_t, int64_t, int64_t>;
Args ArgsOf(const benchmark::State& state) {
  return {state.range(0), state.range(1), state.range(2)};
}

const Scene& GetScene(const Args& args) {
  static std::map<Args, std::unique_ptr<Scene>> cache;
  std::unique_ptr<Scene>& scene = cache[args];
  if (scene) return *scene;
  const auto [n, run_length, scaled] = args;
  const double side = scaled
                          ? kFloorSide * std::sqrt(static_cast<double>(n) / 1e4)
                          : kFloorSide;
  scene = std::make_unique<Scene>();
  std::mt19937 rng(kSceneSeed + static_cast<uint32_t>(n));
  std::uniform_real_distribution<double> x(0.0, side);
  std::uniform_real_distribution<double> z(0.0, kFloorHeight);
  std::uniform_real_distribution<double> half(kMinHalfSize, kMaxHalfSize);
  std::uniform_real_distribution<double> step(-kMaxStep, kMaxStep);
  std::uniform_int_distribution<uint32_t> pick(0, static_cast<uint32_t>(n) - 1);
  scene->boxes.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Vec3 c(x(rng), x(rng), z(rng));
    const Vec3 h(half(rng), half(rng), half(rng));
    Aabb3 b;
    b.min = c - h;
    b.max = c + h;
    scene->boxes.push_back(b);
  }
  scene->steps.reserve(kNumSteps);
  uint32_t moving = 0;
  for (size_t k = 0; k < kNumSteps; ++k) {
    if (k % static_cast<size_t>(run_length) == 0) moving = pick(rng);
    scene->steps.push_back({moving, Vec3(step(rng), step(rng), step(rng))});
  }
  return *scene;
}

Aabb3 Grown(const Aabb3& b, double by) {
  Aabb3 g;
  g.min = b.min - Vec3::Constant(by);
  g.max = b.max + Vec3::Constant(by);
  return g;
}

using bench::ThreadCpuNs;

// CPU ns per iteration of each baseline, by (name, n, run length).
using BaselineKey = std::tuple<std::string, Args>;
std::map<BaselineKey, double>& BaselineNs() {
  static std::map<BaselineKey, double> ns;
  return ns;
}

void SetRatio(benchmark::State& state, const char* counter,
              const std::string& baseline, double ours_ns) {
  const auto it = BaselineNs().find({baseline, ArgsOf(state)});
  if (it != BaselineNs().end() && ours_ns > 0.0) {
    state.counters[counter] = it->second / ours_ns;
  }
}

// ---- FCL's dynamic AABB tree manager. ----

struct FclWorld {
  std::vector<Aabb3> boxes;
  std::vector<uint32_t> ids;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> queries;  // grown boxes
  fcl::DynamicAABBTreeCollisionManagerd manager;
  size_t next_step = 0;
};

bool CollectFcl(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2,
                void* data) {
  auto* out = static_cast<std::vector<uint32_t>*>(data);
  void* id =
      o1->getUserData() != nullptr ? o1->getUserData() : o2->getUserData();
  out->push_back(*static_cast<const uint32_t*>(id));
  return false;  // go on
}

// One world at a time: benchmark runs every argument pair in turn.
FclWorld& GetFclWorld(const Args& args) {
  static Args key;
  static std::unique_ptr<FclWorld> w;
  if (w && key == args) return *w;
  key = args;
  w.reset();
  const Scene& scene = GetScene(args);
  const int n = static_cast<int>(scene.boxes.size());
  w = std::make_unique<FclWorld>();
  w->boxes = scene.boxes;
  w->ids.resize(static_cast<size_t>(n));
  std::vector<fcl::CollisionObjectd*> raw;
  for (int i = 0; i < n; ++i) {
    const Aabb3& b = scene.boxes[i];
    const Vec3 size = b.size();
    const Vec3 grown = size + Vec3::Constant(2.0 * kNeighbourRange);
    fcl::Transform3d X = fcl::Transform3d::Identity();
    X.translation() = b.center();
    w->ids[i] = static_cast<uint32_t>(i);
    w->objects.push_back(std::make_unique<fcl::CollisionObjectd>(
        std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z()), X));
    w->objects.back()->setUserData(&w->ids[i]);
    w->queries.push_back(std::make_unique<fcl::CollisionObjectd>(
        std::make_shared<fcl::Boxd>(grown.x(), grown.y(), grown.z()), X));
    raw.push_back(w->objects.back().get());
  }
  w->manager.registerObjects(raw);
  w->manager.setup();
  return *w;
}

void BM_Fcl(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Scene& scene = GetScene(ArgsOf(state));
  FclWorld& w = GetFclWorld(ArgsOf(state));
  std::vector<uint32_t> neighbours;
  neighbours.reserve(static_cast<size_t>(n));
  size_t found = 0;
  double update_ns = 0.0;
  const double t0 = ThreadCpuNs();
  for (auto _ : state) {
    uint32_t i;
    ApplyStep(scene.steps, w.next_step++, w.boxes.data(), &i);
    const Aabb3& b = w.boxes[i];
    fcl::CollisionObjectd& obj = *w.objects[i];
    obj.setTranslation(b.center());
    obj.computeAABB();
    const double u0 = ThreadCpuNs();
    w.manager.update(&obj);  // calls setup(), which rebalances the tree
    update_ns += ThreadCpuNs() - u0;
    fcl::CollisionObjectd& q = *w.queries[i];
    q.setTranslation(b.center());
    q.computeAABB();
    neighbours.clear();
    w.manager.collide(&q, &neighbours, CollectFcl);
    found += neighbours.size();
    benchmark::DoNotOptimize(neighbours.data());
    benchmark::ClobberMemory();
  }
  const double ns =
      (ThreadCpuNs() - t0) / static_cast<double>(state.iterations());
  BaselineNs()[{"fcl", ArgsOf(state)}] = ns;
  // CPU µs of manager.update() per iteration, inside the total.
  state.counters["update_us"] =
      1e-3 * update_ns / static_cast<double>(state.iterations());
  state.counters["neighbours"] =
      static_cast<double>(found) / static_cast<double>(state.iterations());
}

// ---- No culling: scan every box. ----

void BM_Scan(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Scene& scene = GetScene(ArgsOf(state));
  static std::map<Args, std::pair<std::vector<Aabb3>, size_t>> worlds;
  auto& [boxes, next_step] = worlds[ArgsOf(state)];
  if (boxes.empty()) boxes = scene.boxes;
  std::vector<uint32_t> neighbours;
  neighbours.reserve(static_cast<size_t>(n));
  size_t found = 0;
  const double t0 = ThreadCpuNs();
  for (auto _ : state) {
    uint32_t i;
    ApplyStep(scene.steps, next_step++, boxes.data(), &i);
    const Aabb3 q = Grown(boxes[i], kNeighbourRange);
    neighbours.clear();
    for (size_t j = 0; j < boxes.size(); ++j) {
      if (internal::Overlaps(boxes[j], q)) {
        neighbours.push_back(static_cast<uint32_t>(j));
      }
    }
    found += neighbours.size();
    benchmark::DoNotOptimize(neighbours.data());
    benchmark::ClobberMemory();
  }
  const double ns =
      (ThreadCpuNs() - t0) / static_cast<double>(state.iterations());
  BaselineNs()[{"scan", ArgsOf(state)}] = ns;
  state.counters["neighbours"] =
      static_cast<double>(found) / static_cast<double>(state.iterations());
}

// ---- semap's DynamicBvh. ----

enum class Visit {
  kTemplate,     // lambda visitor, inlined
  kStdFunction,  // the same lambda behind a std::function
  kExact,        // lambda that also drops leaves whose tight box misses
};

struct OursConfig {
  const char* key;  // names the cached world
  DynamicBvhOptions options;
  bool rebuild = false;  // top-down Rebuild() after the bulk insert
  Visit visit = Visit::kTemplate;
};

struct OursWorld {
  std::vector<Aabb3> boxes;
  std::vector<BvhLeafId> leaves;
  DynamicBvh bvh;
  size_t next_step = 0;
};

// One world at a time, as for FCL.
OursWorld& GetOursWorld(const OursConfig& config, const Args& args) {
  static std::tuple<std::string, Args> key;
  static std::unique_ptr<OursWorld> w;
  if (w && key == std::tuple{std::string(config.key), args}) return *w;
  key = {config.key, args};
  w.reset();
  const Scene& scene = GetScene(args);
  const int n = static_cast<int>(scene.boxes.size());
  w = std::make_unique<OursWorld>(
      OursWorld{scene.boxes, {}, DynamicBvh(config.options), 0});
  w->leaves.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    w->leaves.push_back(
        w->bvh.Insert(scene.boxes[i], static_cast<uint32_t>(i)));
  }
  if (config.rebuild) w->bvh.Rebuild();
  return *w;
}

void BM_Ours(benchmark::State& state, OursConfig config) {
  const int n = static_cast<int>(state.range(0));
  const Scene& scene = GetScene(ArgsOf(state));
  OursWorld& w = GetOursWorld(config, ArgsOf(state));
  std::vector<uint32_t> neighbours;
  neighbours.reserve(static_cast<size_t>(n));
  const std::vector<Aabb3>& boxes = w.boxes;
  Aabb3 q;
  auto collect = [&](uint32_t id) { neighbours.push_back(id); };
  auto collect_exact = [&](uint32_t id) {
    if (internal::Overlaps(boxes[id], q)) neighbours.push_back(id);
  };
  const std::function<void(uint32_t)> collect_fn = collect;
  const uint64_t moves0 = w.bvh.counters().moves;
  const uint64_t reinserts0 = w.bvh.counters().reinsertions;
  size_t found = 0;
  size_t visited = 0;
  const double t0 = ThreadCpuNs();
  for (auto _ : state) {
    uint32_t i;
    ApplyStep(scene.steps, w.next_step++, w.boxes.data(), &i);
    const Aabb3& b = w.boxes[i];
    w.bvh.Move(w.leaves[i], b);
    q = Grown(b, kNeighbourRange);
    neighbours.clear();
    BvhQueryStats stats;
    switch (config.visit) {
      case Visit::kTemplate:
        stats = w.bvh.Query(q, collect);
        break;
      case Visit::kStdFunction:
        stats = w.bvh.Query(q, collect_fn);
        break;
      case Visit::kExact:
        stats = w.bvh.Query(q, collect_exact);
        break;
    }
    visited += static_cast<size_t>(stats.nodes_visited);
    found += neighbours.size();
    benchmark::DoNotOptimize(neighbours.data());
    benchmark::ClobberMemory();
  }
  const double ns =
      (ThreadCpuNs() - t0) / static_cast<double>(state.iterations());
  const double iters = static_cast<double>(state.iterations());
  SetRatio(state, "x_vs_fcl", "fcl", ns);
  SetRatio(state, "x_vs_scan", "scan", ns);
  state.counters["neighbours"] = static_cast<double>(found) / iters;
  state.counters["nodes_visited"] = static_cast<double>(visited) / iters;
  state.counters["reinsert_rate"] =
      static_cast<double>(w.bvh.counters().reinsertions - reinserts0) /
      static_cast<double>(w.bvh.counters().moves - moves0);
  state.counters["height"] = w.bvh.height();
  state.counters["area_ratio"] = w.bvh.AreaRatio();
}

const std::vector<int64_t> kSizes = {1000, 10000, 100000};
const std::vector<int64_t> kRunLengths = {1, 16};
const std::vector<std::string> kArgNames = {"n", "run", "scaled"};
const std::vector<std::vector<int64_t>> kAllArgs = {
    kSizes, kRunLengths, {0, 1}};
const std::vector<std::vector<int64_t>> kFixedFloor = {
    kSizes, kRunLengths, {0}};

// Baselines first: the ratios of the DynamicBvh runs read their times.
BENCHMARK(BM_Fcl)->ArgsProduct(kAllArgs)->ArgNames(kArgNames)->Unit(
    benchmark::kMicrosecond);
BENCHMARK(BM_Scan)->ArgsProduct(kAllArgs)->ArgNames(kArgNames)->Unit(
    benchmark::kMicrosecond);

constexpr DynamicBvhOptions kDefault{};  // surface-area rotations, 5 cm
constexpr DynamicBvhOptions kAvl{kDefaultBvhMargin, BvhRotation::kHeight};
constexpr DynamicBvhOptions kNoRotation{kDefaultBvhMargin, BvhRotation::kNone};
constexpr DynamicBvhOptions kMargin0{0.0, BvhRotation::kSurfaceArea};

BENCHMARK_CAPTURE(BM_Ours, default, OursConfig{"default", kDefault})
    ->ArgsProduct(kAllArgs)
    ->ArgNames(kArgNames)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Ours, exact,
                  OursConfig{"exact", kDefault, false, Visit::kExact})
    ->ArgsProduct(kFixedFloor)
    ->ArgNames(kArgNames)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Ours, std_function,
                  OursConfig{"std_function", kDefault, false,
                             Visit::kStdFunction})
    ->ArgsProduct(kFixedFloor)
    ->ArgNames(kArgNames)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Ours, avl_rotation, OursConfig{"avl", kAvl})
    ->ArgsProduct(kFixedFloor)
    ->ArgNames(kArgNames)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Ours, no_rotation, OursConfig{"none", kNoRotation})
    ->ArgsProduct(kFixedFloor)
    ->ArgNames(kArgNames)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Ours, rebuilt, OursConfig{"rebuilt", kDefault, true})
    ->ArgsProduct(kFixedFloor)
    ->ArgNames(kArgNames)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Ours, margin0, OursConfig{"margin0", kMargin0})
    ->ArgsProduct(kFixedFloor)
    ->ArgNames(kArgNames)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace semap::incremental

BENCHMARK_MAIN();
