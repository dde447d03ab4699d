// SPDX-License-Identifier: Apache-2.0
// What the office's tables and storage carry (paper 4.2, Figs. 14-15: 0.94 s
// for the spatial query against 0.0025 s for the frame-tree walk): on
// examples/office/office_bind.yaml, after the grounding has bound what
// stands on or is stored in furniture under it, BM_SpatialQuery answers
// "what is on or in this table, transitively" with one-shot queries of the
// bind specs (SupportedClosure, the baseline) and BM_Inventory with the
// frame subtree (Inventory). Both run over every Table and Storage instance
// per iteration; their answers are compared once and a difference aborts.
// BM_Inventory's counter `x_vs_query` is the baseline's CPU time over its
// own, from the same run.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/bench_clock.h"
#include "core/query/inventory.h"
#include "core/scene/scene.h"
#include "rules/semantic_map.h"

namespace semap {
namespace {

#ifndef SEMAP_OFFICE_BIND_YAML
#define SEMAP_OFFICE_BIND_YAML "examples/office/office_bind.yaml"
#endif

struct Office {
  std::unique_ptr<rules::SemanticMap> map;
  std::vector<InstanceId> carriers;  // every Table and Storage instance
  std::vector<Query> bind_queries;
};

const Office& GetOffice() {
  static const std::unique_ptr<Office> office = [] {
    auto o = std::make_unique<Office>();
    const SceneDescription scene = LoadScene(SEMAP_OFFICE_BIND_YAML);
    o->map = std::make_unique<rules::SemanticMap>(scene);
    const World& world = o->map->engine().world();
    for (const RelationSpecDesc& d : scene.relations) {
      if (d.bind.value_or(false)) {
        o->bind_queries.push_back(SpecQuery(CompileSpec(d, world)));
      }
    }
    for (InstanceId id : world.instances()) {
      if (world.IsA(id, "Table") || world.IsA(id, "Storage")) {
        o->carriers.push_back(id);
      }
    }
    return o;
  }();
  return *office;
}

size_t SpatialAnswer(const Office& o, std::vector<std::vector<InstanceId>>* out) {
  const World& world = o.map->engine().world();
  size_t n = 0;
  for (InstanceId c : o.carriers) {
    std::vector<InstanceId> found = SupportedClosure(world, c, o.bind_queries);
    n += found.size();
    if (out) out->push_back(std::move(found));
  }
  return n;
}

size_t InventoryAnswer(const Office& o, std::vector<std::vector<InstanceId>>* out) {
  const World& world = o.map->engine().world();
  size_t n = 0;
  for (InstanceId c : o.carriers) {
    std::vector<InstanceId> found =
        CarriedInstances(world, Inventory(world, world.instance(c).frame()));
    n += found.size();
    if (out) out->push_back(std::move(found));
  }
  return n;
}

double g_query_ns = 0.0;  // CPU ns per iteration of the baseline

void CompareOnce(const Office& o) {
  static bool done = false;
  if (done) return;
  done = true;
  std::vector<std::vector<InstanceId>> a, b;
  SpatialAnswer(o, &a);
  InventoryAnswer(o, &b);
  if (a != b) {
    std::fprintf(stderr, "inventory_bench: the inventory differs from the "
                         "spatial query\n");
    std::abort();
  }
}

// Runs `answer` over every carrier per iteration; returns the CPU ns of one
// iteration and sets the counters.
template <class Answer>
double Measure(benchmark::State& state, const Office& o, Answer answer) {
  CompareOnce(o);
  size_t carried = 0;
  const double start = bench::ThreadCpuNs();
  for (auto _ : state) benchmark::DoNotOptimize(carried = answer(o, nullptr));
  state.counters["carriers"] = static_cast<double>(o.carriers.size());
  state.counters["carried"] = static_cast<double>(carried);
  return (bench::ThreadCpuNs() - start) / static_cast<double>(state.iterations());
}

void BM_SpatialQuery(benchmark::State& state) {
  g_query_ns = Measure(state, GetOffice(), SpatialAnswer);
}

void BM_Inventory(benchmark::State& state) {
  const Office& o = GetOffice();
  const double ns = Measure(state, o, InventoryAnswer);
  if (g_query_ns == 0.0) {  // the baseline was filtered out: time it once
    const double t0 = bench::ThreadCpuNs();
    SpatialAnswer(o, nullptr);
    g_query_ns = bench::ThreadCpuNs() - t0;
  }
  state.counters["x_vs_query"] = g_query_ns / ns;
}

BENCHMARK(BM_SpatialQuery)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Inventory)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace semap

BENCHMARK_MAIN();
