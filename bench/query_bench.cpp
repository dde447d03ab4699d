// SPDX-License-Identifier: Apache-2.0
// One-shot queries on the office scene (examples/office/office.yaml): the
// paper's Table 4 (strict containment, 2D and 3D, Room x All and All x All,
// on positions, boxes, hulls and footprints) and Table 5 (the same 3D
// containment, which SEMAP ran with a 2D pre-query; RunQuery always culls
// with its BVH), then the metric queries of DESIGN section 6 (chairs x mugs
// minimum distance on meshes and boxes), objects on tables, within-range
// pair queries and the point queries WithinRangeOf and Nearest.
//
// Every query runs twice in the same binary: BM_Brute is the baseline
// (GroundBruteForce: every ordered pair, no culling; for point queries a scan
// of every candidate) and BM_Query is RunQuery (or the point query). Brute is
// registered first, so BM_Query's counter `x_vs_brute` (brute CPU time /
// ours) comes from the same run; when the filter leaves Brute out, the
// baseline is timed once inline. Counters: `pairs` (ordered pairs of distinct
// instances, the paper's "Num. Tests"), `results` ("Num. Pairs"),
// `candidates` and `narrow` (pairs left after the BVH and Evaluate() calls,
// ours only), `per_pair` (CPU time per pair of `pairs`). Both answers are
// compared once per query; a difference aborts the program.
//
// The scene path is SEMAP_OFFICE_SCENE (environment), else the path compiled
// in (SEMAP_OFFICE_YAML).
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/bench_clock.h"

#include "core/query/query.h"
#include "core/query/relation_spec.h"
#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "core/spatial/metric.h"
#include "core/spatial/relation_test.h"
#include "core/world/world.h"

namespace semap {
namespace {

#ifndef SEMAP_OFFICE_YAML
#define SEMAP_OFFICE_YAML "examples/office/office.yaml"
#endif

using bench::ThreadCpuNs;

// The office world, loaded once, with every instance's world geometry
// cached (the caches are what a running engine holds; filling them is not
// part of a query).
struct Office {
  World world;
  std::vector<std::string> all_names;
  Vec3 anchor = Vec3::Zero();
};

const Office& GetOffice() {
  static std::unique_ptr<Office> office = [] {
    const char* env = std::getenv("SEMAP_OFFICE_SCENE");
    const std::string path = env != nullptr ? env : SEMAP_OFFICE_YAML;
    auto o = std::make_unique<Office>();
    o->world = BuildWorld(LoadScene(path));
    for (InstanceId id : o->world.instances()) {
      o->all_names.push_back(o->world.instance(id).name());
      o->world.geometry(id);
      const Model& m = o->world.model(o->world.instance(id).model());
      for (size_t l = 0; l < m.links.size(); ++l) {
        o->world.link_geometry(id, static_cast<int>(l));
      }
    }
    std::sort(o->all_names.begin(), o->all_names.end());
    // The "robot" of the point queries: 1 m above the conference table.
    if (auto id = o->world.FindInstance("conference_table_fig8")) {
      o->anchor = o->world.geometry(*id)->position + Vec3(0.0, 0.0, 1.0);
    }
    return o;
  }();
  return *office;
}

// ---- The queries. ----

Selector All(const Office& o, GeometryKind kind) {
  Selector s;
  s.names = o.all_names;
  s.geometry = kind;
  return s;
}

Selector Class(const std::string& name, GeometryKind kind) {
  Selector s;
  s.class_name = name;
  s.geometry = kind;
  return s;
}

// A pair query: name, as the README and the PostGIS comparison use it.
struct PairCase {
  std::string name;
  std::function<Query(const Office&)> make;
};

Query Contain(Selector subject, Selector object) {
  Query q;
  q.test = TestKind::kIn;  // subject inside object, strict (ST_Within)
  q.params.mode = Mode::kStrict;
  q.subject = std::move(subject);
  q.object = std::move(object);
  return q;
}

Query Metric(TestKind test, Selector subject, Selector object,
             std::optional<double> range = std::nullopt) {
  Query q;
  q.test = test;
  q.params.range = range;
  q.subject = std::move(subject);
  q.object = std::move(object);
  return q;
}

using K = GeometryKind;

const std::vector<PairCase>& PairCases() {
  static const std::vector<PairCase> cases = {
      // Table 4, 2D: Room (reference) contains All (target).
      {"t4_room_aabb2d_all_pos2d",
       [](const Office& o) {
         return Contain(All(o, K::kPosition2d), Class("Room", K::kAabb2d));
       }},
      {"t4_room_hull2d_all_pos2d",
       [](const Office& o) {
         return Contain(All(o, K::kPosition2d), Class("Room", K::kHull2d));
       }},
      {"t4_room_aabb2d_all_aabb2d",
       [](const Office& o) {
         return Contain(All(o, K::kAabb2d), Class("Room", K::kAabb2d));
       }},
      {"t4_room_hull2d_all_hull2d",
       [](const Office& o) {
         return Contain(All(o, K::kHull2d), Class("Room", K::kHull2d));
       }},
      {"t4_room_fp2d_all_fp2d",
       [](const Office& o) {
         return Contain(All(o, K::kFootprint2d),
                        Class("Room", K::kFootprint2d));
       }},
      {"t4_all_aabb2d_all_pos2d",
       [](const Office& o) {
         return Contain(All(o, K::kPosition2d), All(o, K::kAabb2d));
       }},
      {"t4_all_hull2d_all_pos2d",
       [](const Office& o) {
         return Contain(All(o, K::kPosition2d), All(o, K::kHull2d));
       }},
      {"t4_all_aabb2d_all_aabb2d",
       [](const Office& o) {
         return Contain(All(o, K::kAabb2d), All(o, K::kAabb2d));
       }},
      {"t4_all_hull2d_all_hull2d",
       [](const Office& o) {
         return Contain(All(o, K::kHull2d), All(o, K::kHull2d));
       }},
      {"t4_all_fp2d_all_fp2d",
       [](const Office& o) {
         return Contain(All(o, K::kFootprint2d), All(o, K::kFootprint2d));
       }},
      // Table 4 / Table 5, 3D (Table 5 is the same question with SEMAP's
      // 2D pre-query; RunQuery's BVH is that pre-query, always on).
      {"t4_room_aabb3d_all_aabb3d",
       [](const Office& o) {
         return Contain(All(o, K::kAabb3d), Class("Room", K::kAabb3d));
       }},
      {"t4_room_aabb3d_all_pos3d",
       [](const Office& o) {
         return Contain(All(o, K::kPosition3d), Class("Room", K::kAabb3d));
       }},
      {"t4_all_aabb3d_all_aabb3d",
       [](const Office& o) {
         return Contain(All(o, K::kAabb3d), All(o, K::kAabb3d));
       }},
      {"t4_all_aabb3d_all_pos3d",
       [](const Office& o) {
         return Contain(All(o, K::kPosition3d), All(o, K::kAabb3d));
       }},
      {"room_body_all_aabb3d",
       [](const Office& o) {
         return Contain(All(o, K::kAabb3d), Class("Room", K::kBody));
       }},
      // DESIGN section 6: chairs x mugs minimum distance.
      {"chair_mug_dist_body",
       [](const Office&) {
         return Metric(TestKind::kMinDistance, Class("Chair", K::kBody),
                       Class("Mug", K::kBody));
       }},
      {"chair_mug_dist_aabb3d",
       [](const Office&) {
         return Metric(TestKind::kMinDistance, Class("Chair", K::kAabb3d),
                       Class("Mug", K::kAabb3d));
       }},
      {"chair_mug_dist_obb3d",
       [](const Office&) {
         return Metric(TestKind::kMinDistance, Class("Chair", K::kObb3d),
                       Class("Mug", K::kObb3d));
       }},
      {"chair_mug_dist_hull3d",
       [](const Office&) {
         return Metric(TestKind::kMinDistance, Class("Chair", K::kHull3d),
                       Class("Mug", K::kHull3d));
       }},
      // Objects on tables (Fig. 15).
      {"object_on_table",
       [](const Office&) {
         Query q;
         q.test = TestKind::kOn;
         q.params.gap = kDefaultOnGap;
         q.subject = Class("Object", K::kAabb3d);
         q.object = Class("Table", K::kAabb3d);
         return q;
       }},
      // Within-range pair queries (the scene's chair_near_table and
      // mug_near_office_chair specs, Fig. 6).
      {"chair_near_table_2d",
       [](const Office&) {
         return Metric(TestKind::kWithinRange, Class("Chair", K::kPosition2d),
                       Class("Table", K::kHull2d), 1.0);
       }},
      {"mug_near_chair_hull3d",
       [](const Office&) {
         return Metric(TestKind::kWithinRange, Class("Mug", K::kHull3d),
                       Class("OfficeChair", K::kHull3d), 1.0);
       }},
      {"object_within_1m_of_table_body",
       [](const Office&) {
         return Metric(TestKind::kWithinRange, Class("Object", K::kBody),
                       Class("Table", K::kBody), 1.0);
       }},
  };
  return cases;
}

// Baseline CPU ns per iteration, by case name.
std::map<std::string, double>& BaselineNs() {
  static std::map<std::string, double> ns;
  return ns;
}

bool SameFacts(const World& w, const std::vector<PairFact>& a,
               const std::vector<PairFact>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!(a[i].subject == b[i].subject) || !(a[i].object == b[i].object)) {
      std::fprintf(stderr, "pair %zu differs: %s %s vs %s %s\n", i,
                   PartyName(w, a[i].subject).c_str(),
                   PartyName(w, a[i].object).c_str(),
                   PartyName(w, b[i].subject).c_str(),
                   PartyName(w, b[i].object).c_str());
      return false;
    }
    if (a[i].value.has_value() != b[i].value.has_value()) return false;
    if (a[i].value && std::abs(*a[i].value - *b[i].value) > 1e-9) return false;
  }
  return true;
}

void CheckSame(const std::string& name, const World& w,
               const std::vector<PairFact>& ours,
               const std::vector<PairFact>& brute) {
  if (!SameFacts(w, ours, brute)) {
    std::fprintf(stderr, "%s: RunQuery and GroundBruteForce differ (%zu vs %zu)\n",
                 name.c_str(), ours.size(), brute.size());
    std::abort();
  }
}

double TimeBruteOnceNs(const World& w, const RelationSpec& spec) {
  const double t0 = ThreadCpuNs();
  auto facts = GroundBruteForce(w, spec);
  benchmark::DoNotOptimize(facts);
  return ThreadCpuNs() - t0;
}

void BM_Brute(benchmark::State& state, const PairCase* c) {
  const Office& o = GetOffice();
  const Query q = c->make(o);
  const RelationSpec spec = ToSpec(q);
  QueryStats st;
  RunQuery(o.world, q, &st);
  size_t results = 0;
  const double t0 = ThreadCpuNs();
  for (auto _ : state) {
    std::vector<PairFact> facts = GroundBruteForce(o.world, spec);
    results = facts.size();
    benchmark::DoNotOptimize(facts);
  }
  BaselineNs()[c->name] =
      (ThreadCpuNs() - t0) / static_cast<double>(state.iterations());
  state.counters["pairs"] = static_cast<double>(st.all_pairs);
  state.counters["results"] = static_cast<double>(results);
  state.counters["per_pair"] =
      benchmark::Counter(static_cast<double>(st.all_pairs),
                         benchmark::Counter::kIsIterationInvariantRate |
                             benchmark::Counter::kInvert);
}

void BM_Query(benchmark::State& state, const PairCase* c) {
  const Office& o = GetOffice();
  const Query q = c->make(o);
  const RelationSpec spec = ToSpec(q);
  // Outside the timed loop: the answers must be the brute force's.
  QueryStats st;
  CheckSame(c->name, o.world, RunQuery(o.world, q, &st),
            GroundBruteForce(o.world, spec));
  const double t0 = ThreadCpuNs();
  for (auto _ : state) {
    std::vector<PairFact> facts = RunQuery(o.world, q);
    benchmark::DoNotOptimize(facts);
  }
  const double ours_ns =
      (ThreadCpuNs() - t0) / static_cast<double>(state.iterations());
  auto it = BaselineNs().find(c->name);
  const double brute_ns = it != BaselineNs().end()
                              ? it->second
                              : TimeBruteOnceNs(o.world, spec);
  state.counters["pairs"] = static_cast<double>(st.all_pairs);
  state.counters["candidates"] = static_cast<double>(st.candidates);
  state.counters["narrow"] = static_cast<double>(st.narrow_tests);
  state.counters["results"] = static_cast<double>(st.results);
  state.counters["per_pair"] =
      benchmark::Counter(static_cast<double>(st.all_pairs),
                         benchmark::Counter::kIsIterationInvariantRate |
                             benchmark::Counter::kInvert);
  if (ours_ns > 0.0) state.counters["x_vs_brute"] = brute_ns / ours_ns;
}

// ---- Point queries: which objects lie within r of the robot, which k
// mugs are nearest. The baseline measures every candidate. ----

struct PointCase {
  std::string name;
  Selector candidates;
  std::optional<double> radius;  // WithinRangeOf; else Nearest
  size_t k = 0;
};

const std::vector<PointCase>& PointCases() {
  static const std::vector<PointCase> cases = {
      {"within_2m_of_robot_aabb3d", Class("Object", K::kAabb3d), 2.0, 0},
      {"within_2m_of_robot_body", Class("Object", K::kBody), 2.0, 0},
      {"nearest_5_mugs_hull3d", Class("Mug", K::kHull3d), std::nullopt, 5},
  };
  return cases;
}

std::vector<Neighbor> ScanPoint(const World& w, const PointCase& c,
                                const Vec3& p) {
  GeometrySet point;
  point.position = p;
  const Operand anchor{&point, K::kPosition3d, "robot"};
  std::vector<std::pair<std::string, Neighbor>> all;
  for (const Party& party : SideParties(w, c.candidates)) {
    const Operand op = MakeOperand(w, party, c.candidates);
    const double d = MinDistance(op, anchor);
    if (c.radius && d > *c.radius) continue;
    all.push_back({PartyName(w, party), Neighbor{party, d}});
  }
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    return a.second.distance < b.second.distance ||
           (a.second.distance == b.second.distance && a.first < b.first);
  });
  if (!c.radius && all.size() > c.k) all.resize(c.k);
  std::vector<Neighbor> out;
  for (auto& [name, n] : all) out.push_back(n);
  return out;
}

std::vector<Neighbor> RunPoint(const World& w, const PointCase& c,
                               const Vec3& p) {
  if (c.radius) return WithinRangeOf(w, c.candidates, p, *c.radius);
  return Nearest(w, c.candidates, p, c.k);
}

void BM_PointBrute(benchmark::State& state, const PointCase* c) {
  const Office& o = GetOffice();
  const size_t n = SideParties(o.world, c->candidates).size();
  size_t results = 0;
  const double t0 = ThreadCpuNs();
  for (auto _ : state) {
    auto found = ScanPoint(o.world, *c, o.anchor);
    results = found.size();
    benchmark::DoNotOptimize(found);
  }
  BaselineNs()[c->name] =
      (ThreadCpuNs() - t0) / static_cast<double>(state.iterations());
  state.counters["pairs"] = static_cast<double>(n);
  state.counters["results"] = static_cast<double>(results);
}

void BM_Point(benchmark::State& state, const PointCase* c) {
  const Office& o = GetOffice();
  const size_t n = SideParties(o.world, c->candidates).size();
  const auto ours = RunPoint(o.world, *c, o.anchor);
  const auto scan = ScanPoint(o.world, *c, o.anchor);
  bool same = ours.size() == scan.size();
  for (size_t i = 0; same && i < ours.size(); ++i) {
    same = ours[i].party == scan[i].party &&
           std::abs(ours[i].distance - scan[i].distance) <= 1e-9;
  }
  if (!same) {
    std::fprintf(stderr, "%s: point query and scan differ (%zu vs %zu)\n",
                 c->name.c_str(), ours.size(), scan.size());
    std::abort();
  }
  const double t0 = ThreadCpuNs();
  for (auto _ : state) {
    auto found = RunPoint(o.world, *c, o.anchor);
    benchmark::DoNotOptimize(found);
  }
  const double ours_ns =
      (ThreadCpuNs() - t0) / static_cast<double>(state.iterations());
  auto it = BaselineNs().find(c->name);
  double brute_ns = 0.0;
  if (it != BaselineNs().end()) {
    brute_ns = it->second;
  } else {
    const double b0 = ThreadCpuNs();
    benchmark::DoNotOptimize(ScanPoint(o.world, *c, o.anchor));
    brute_ns = ThreadCpuNs() - b0;
  }
  state.counters["pairs"] = static_cast<double>(n);
  state.counters["results"] = static_cast<double>(ours.size());
  if (ours_ns > 0.0) state.counters["x_vs_brute"] = brute_ns / ours_ns;
}

int RegisterAll() {
  for (const PairCase& c : PairCases()) {
    benchmark::RegisterBenchmark(("BM_Brute/" + c.name).c_str(), BM_Brute, &c)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_Query/" + c.name).c_str(), BM_Query, &c)
        ->Unit(benchmark::kMicrosecond);
  }
  for (const PointCase& c : PointCases()) {
    benchmark::RegisterBenchmark(("BM_Brute/" + c.name).c_str(), BM_PointBrute,
                                 &c)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_Query/" + c.name).c_str(), BM_Point, &c)
        ->Unit(benchmark::kMicrosecond);
  }
  return 0;
}

const int kRegistered = RegisterAll();

}  // namespace
}  // namespace semap

BENCHMARK_MAIN();
