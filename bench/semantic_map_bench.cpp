// SPDX-License-Identifier: Apache-2.0
// What the rules add to a batch on the office scene (examples/office,
// 300 objects, 17 specs, 10 rules): the same moves applied to a SemanticMap
// (engine + rules) and to the bare Engine in the same run, the difference of
// the medians printed as rules_us, beside the rules re-evaluated from scratch
// over the current facts after the batch (the baseline) and the ratio.
//   BM_MugNudged: mug_fig11 moves by 1 mm on its desk (spatial values move,
//     no fact and no derived fact changes).
//   BM_MugCarried: mug_fig11 leaves the desk and comes back, alternately
//     (object_on_table flips, in_room(mug_fig11, room_1) stays through
//     object_in_room: derived facts are re-checked; the rule that reads
//     object_on_table changes its support).
//   BM_PcAddedAndRemoved: a PC appears in room_5 and goes (in_room(pc, room_5)
//     starts and stops: one derived change per batch).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "core/common/pose.h"
#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "incremental/engine.h"
#include "rules/semantic_map.h"

#ifndef SEMAP_OFFICE_YAML
#define SEMAP_OFFICE_YAML "examples/office/office.yaml"
#endif

namespace semap {
namespace {

using incremental::Engine;
using incremental::UpdateBatch;

const SceneDescription& Office() {
  static const SceneDescription kScene = LoadScene(SEMAP_OFFICE_YAML);
  return kScene;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Microseconds of one call.
template <class F>
double Time(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0)
      .count();
}

// The rules from scratch over the map's current facts (the baseline).
void EvaluateFromScratch(const rules::SemanticMap& map) {
  rules::Evaluator ev(map.evaluator().program());
  rules::AddInstances(map.engine().world(), ev);
  for (const ChangeLine& l : map.engine().InitialGrounding().changes) {
    ev.Apply(rules::ToBaseChange(l));
  }
  benchmark::DoNotOptimize(ev.Commit());
}

// Runs batch(i) on both, times each, and reports the medians.
template <class MakeBatch>
void RunBoth(benchmark::State& state, MakeBatch&& make) {
  rules::SemanticMap map(Office());
  Engine engine(BuildWorld(Office()), Office().relations);
  std::vector<double> with_rules, without, scratch;
  size_t derived_changes = 0;
  int i = 0;
  for (auto _ : state) {
    const UpdateBatch batch = make(i++);
    state.PauseTiming();
    without.push_back(Time([&] { benchmark::DoNotOptimize(engine.Apply(batch)); }));
    state.ResumeTiming();
    double t = 0.0;
    t = Time([&] {
      auto r = map.Apply(batch);
      for (const ChangeLine& l : r->changes) {
        derived_changes += map.evaluator().program().IsDerived(l.rel) ? 1 : 0;
      }
    });
    with_rules.push_back(t);
    if (i % 16 == 0) {
      state.PauseTiming();
      scratch.push_back(Time([&] { EvaluateFromScratch(map); }));
      state.ResumeTiming();
    }
  }
  if (scratch.empty()) scratch.push_back(Time([&] { EvaluateFromScratch(map); }));
  const double p50 = Median(with_rules), base = Median(without);
  const double rules_us = std::max(0.0, p50 - base);
  state.counters["p50_us"] = p50;
  state.counters["engine_p50_us"] = base;
  state.counters["rules_us"] = rules_us;
  state.counters["scratch_us"] = Median(scratch);
  state.counters["x_vs_scratch"] = Median(scratch) / std::max(rules_us, 0.05);
  state.counters["derived_per_batch"] =
      static_cast<double>(derived_changes) / std::max(1, i);
}

Transform At(double x, double y, double z) { return MakeTransform(Vec3(x, y, z), Mat3::Identity()); }

void BM_MugNudged(benchmark::State& state) {
  RunBoth(state, [](int i) {
    UpdateBatch b;
    b.Pose("mug_fig11", At(1.2174 + 0.001 * (i % 2), 1.4598, 0.75));
    return b;
  });
}

void BM_MugCarried(benchmark::State& state) {
  RunBoth(state, [](int i) {
    UpdateBatch b;
    b.Pose("mug_fig11", At(1.2174, 1.4598, i % 2 == 0 ? 1.2 : 0.75));
    return b;
  });
}

void BM_PcAddedAndRemoved(benchmark::State& state) {
  RunBoth(state, [](int i) {
    UpdateBatch b;
    if (i % 2 == 0) {
      b.Add("pc_bench", "pc", "map", At(28.0, 3.0, 0.0));  // room_5
    } else {
      b.Remove("pc_bench");
    }
    return b;
  });
}

BENCHMARK(BM_MugNudged)->Unit(benchmark::kMicrosecond)->Iterations(400);
BENCHMARK(BM_MugCarried)->Unit(benchmark::kMicrosecond)->Iterations(400);
BENCHMARK(BM_PcAddedAndRemoved)->Unit(benchmark::kMicrosecond)->Iterations(400);

}  // namespace
}  // namespace semap

BENCHMARK_MAIN();
