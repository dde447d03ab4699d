// SPDX-License-Identifier: Apache-2.0
// The batch path with the store (store/store.h) against the same path with
// no store, in one run, on the office scene:
//   BM_Batch/<store>            one pose update a batch (a mug moving on
//                               its desk): p50_us and p99_us per batch
//   BM_Coalesced/<store>        every free-standing instance moved in one
//                               batch, as a coalescing window delivers
//                               them: updates_per_s
// with <store> none, normal (--sync normal) or full (--sync full, the
// default). The store rows carry x_vs_none (their time over the no-store
// time of the same run: 1.25 means the store costs 20 % of throughput) and
// BM_Reopen/<batches> (20 000 and 200 000) the time to reopen a store holding that many batches
// (snapshots every 1000) beside BM_ReplayAll/<batches>, the same state
// rebuilt from the scene by replaying every batch. Stores live in
// SEMAP_BENCH_DIR (default /tmp).
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/bench_clock.h"
#include "core/scene/scene.h"
#include "incremental/journal.h"
#include "rules/semantic_map.h"
#include "store/store.h"

namespace semap {
namespace {

#ifndef SEMAP_OFFICE_YAML
#define SEMAP_OFFICE_YAML "examples/office/office.yaml"
#endif

namespace fs = std::filesystem;
using incremental::UpdateBatch;

const SceneDescription& Office() {
  static const SceneDescription scene = LoadScene(SEMAP_OFFICE_YAML);
  return scene;
}

std::string BenchPath(const std::string& name) {
  const char* dir = std::getenv("SEMAP_BENCH_DIR");
  const fs::path p = fs::path(dir ? dir : "/tmp") /
                     ("semap_store_bench_" + std::to_string(::getpid()) + "_" + name);
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(p.string() + ext);
  return p.string();
}

// The no-store figure of each kind, for the ratio of the store rows.
std::map<std::string, double>& Baselines() {
  static std::map<std::string, double> b;
  return b;
}

// A map with or without a store (mode 0 none, 1 normal, 2 full).
struct Subject {
  std::optional<store::Opened> stored;
  std::optional<rules::SemanticMap> plain;

  Subject(int mode, const std::string& name) {
    if (mode == 0) {
      plain.emplace(Office());
      return;
    }
    store::StoreOptions o;
    o.sync = mode == 2 ? store::Sync::kFull : store::Sync::kNormal;
    o.snapshot_seconds = 0;  // snapshots by count only: comparable runs
    stored.emplace(store::CreateStore(BenchPath(name), SEMAP_OFFICE_YAML, o));
  }
  bool Apply(const UpdateBatch& b) {
    if (plain) return plain->Apply(b).has_value();
    return incremental::ApplyRecorded(stored->map, b, stored->store,
                                      stored->store.base())
        .has_value();
  }
  const World& world() const {
    return plain ? plain->engine().world() : stored->map.engine().world();
  }
};

const char* kModes[] = {"none", "normal", "full"};

void Ratio(benchmark::State& state, const std::string& kind, double value) {
  const int mode = static_cast<int>(state.range(0));
  if (mode == 0) {
    Baselines()[kind] = value;
  } else if (Baselines().count(kind)) {
    state.counters["x_vs_none"] = value / Baselines()[kind];
  }
}

void BM_Batch(benchmark::State& state) {
  const int mode = static_cast<int>(state.range(0));
  Subject s(mode, std::string("batch_") + kModes[mode]);
  std::vector<double> us;
  int k = 0;
  for (auto _ : state) {
    UpdateBatch b;
    b.Pose("mug_fig11", MakeTransform(Vec3(1.2174 + 0.001 * (k++ % 2), 1.4598, 0.75),
                                      Mat3::Identity()));
    const double t0 = bench::WallNs();
    if (!s.Apply(b)) state.SkipWithError("batch refused");
    us.push_back((bench::WallNs() - t0) / 1e3);
  }
  std::sort(us.begin(), us.end());
  const double p50 = us[us.size() / 2];
  state.counters["p50_us"] = p50;
  state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
  Ratio(state, "batch", p50);
}
BENCHMARK(BM_Batch)->Arg(0)->Arg(1)->Arg(2)->Iterations(2000)->Unit(benchmark::kMicrosecond);

void BM_Coalesced(benchmark::State& state) {
  const int mode = static_cast<int>(state.range(0));
  Subject s(mode, std::string("coalesced_") + kModes[mode]);
  std::vector<std::pair<std::string, Transform>> movers;
  const World& w = s.world();
  for (InstanceId id : w.instances()) {
    const FrameId f = w.instance(id).frame();
    if (w.frame_tree().parent(f) == w.frame_tree().root()) {
      movers.emplace_back(w.instance(id).name(), w.frame_tree().relative_pose(f));
    }
  }
  int k = 0;
  double ns = 0;
  for (auto _ : state) {
    UpdateBatch b;
    const double dx = 0.0005 * (k++ % 2);
    for (const auto& [name, X] : movers) {
      Transform Y = X;
      Y.translation().x() += dx;
      b.Pose(name, Y);
    }
    const double t0 = bench::WallNs();
    if (!s.Apply(b)) state.SkipWithError("batch refused");
    ns += bench::WallNs() - t0;
  }
  const double per_update_ns = ns / static_cast<double>(state.iterations() * movers.size());
  state.counters["updates_per_batch"] = static_cast<double>(movers.size());
  state.counters["updates_per_s"] = 1e9 / per_update_ns;
  Ratio(state, "coalesced", per_update_ns);
}
BENCHMARK(BM_Coalesced)->Arg(0)->Arg(1)->Arg(2)->Iterations(300)->Unit(benchmark::kMillisecond);

// A store with `n` one-pose batches (sync normal, a snapshot every 1000).
std::string StoreWithBatches(int n) {
  static std::map<int, std::string> made;
  if (made.count(n)) return made[n];
  const std::string path = BenchPath("reopen_" + std::to_string(n));
  store::StoreOptions o;
  o.sync = store::Sync::kNormal;
  o.snapshot_batches = 1000;
  o.snapshot_seconds = 0;
  store::Opened s = store::CreateStore(path, SEMAP_OFFICE_YAML, o);
  for (int k = 0; k < n; ++k) {
    UpdateBatch b;
    b.Pose("mug_fig11", MakeTransform(Vec3(1.0 + 0.0001 * k, 1.4598, 0.75), Mat3::Identity()));
    if (!incremental::ApplyRecorded(s.map, b, s.store, s.store.base())) std::abort();
  }
  return made[n] = path;
}

double& ReplayAllMs(int n) {
  static std::map<int, double> ms;
  return ms[n];
}

void BM_ReplayAll(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  double total = 0;
  for (auto _ : state) {
    const double t0 = bench::WallNs();
    rules::SemanticMap map(LoadScene(SEMAP_OFFICE_YAML));
    for (int k = 0; k < n; ++k) {
      UpdateBatch b;
      b.Pose("mug_fig11", MakeTransform(Vec3(1.0 + 0.0001 * k, 1.4598, 0.75), Mat3::Identity()));
      benchmark::DoNotOptimize(map.Apply(b));
    }
    total += bench::WallNs() - t0;
  }
  ReplayAllMs(n) = total / 1e6 / static_cast<double>(state.iterations());
  state.counters["ms"] = ReplayAllMs(n);
}
BENCHMARK(BM_ReplayAll)->Arg(20000)->Arg(200000)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_Reopen(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::string path = StoreWithBatches(n);
  double total = 0;
  uint64_t replayed = 0;
  for (auto _ : state) {
    const double t0 = bench::WallNs();
    store::Opened s = store::OpenStore(path);
    total += bench::WallNs() - t0;
    replayed = s.replayed;
    if (s.map.engine().seq() != static_cast<uint64_t>(n)) state.SkipWithError("wrong seq");
  }
  const double ms = total / 1e6 / static_cast<double>(state.iterations());
  state.counters["ms"] = ms;
  state.counters["replayed"] = static_cast<double>(replayed);
  if (ReplayAllMs(n) > 0) state.counters["x_faster_than_replay_all"] = ReplayAllMs(n) / ms;
}
BENCHMARK(BM_Reopen)->Arg(20000)->Arg(200000)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace semap

BENCHMARK_MAIN();
