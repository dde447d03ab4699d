// SPDX-License-Identifier: Apache-2.0
// The incremental engine's benchmarks (DESIGN section 6): one object moves
// and Engine::Apply returns the change set (a mug carried off its desk, a
// chair pulled out from under its desk, a printer-sized box driving along the
// corridor into a room and back), one mug inserted on a desk and removed
// again, and the full grounding (BuildWorld + Engine construction +
// InitialGrounding) with its memory per object. Scenes: the office scene
// (examples/office/office.yaml, n = 300, 17 specs) and office scenes of 1 k,
// 10 k and 100 k instances written by semap-office-gen into the build
// directory on first use (1 M only when SEMAP_BENCH_1M=1).
//
// Every move and insert iteration is timed on its own (CLOCK_MONOTONIC around
// Apply, plus the thread's CPU clock), and the median and p99 are reported as
// counters: p50_us / p99_us (wall) and p50_cpu_us / p99_cpu_us. The baselines
// run in the same binary, registered before the benchmarks that use them:
// BM_BruteAllSpecs (GroundBruteForce of every spec on the current world, the
// plain full recomputation) and BM_FullGrounding (a fresh Engine from the
// scene). Their times give the counters x_vs_brute and x_vs_reground
// (baseline / our median). When the filter leaves a baseline out it is timed
// once inline, where feasible: brute force up to SEMAP_BENCH_BRUTE_MAX
// instances (default 1000: at 10 k it takes ≈ 50 s, so it is opt-in there),
// from-scratch grounding up to 10 k (BM_FullGrounding times it beyond).
// BM_FullGrounding times wall clock per step (total_ms; the narrow phase runs
// on SEMAP_THREADS threads, default all) and the CPU of every thread
// (cpu_ms, the baseline of x_vs_reground), and reports where the memory
// goes, in heap bytes per object (heap_world_B, heap_geometry_B,
// heap_engine_B; MeasureMemorySplit).
#include <malloc.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/bench_clock.h"

#include "core/query/relation_spec.h"
#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "core/world/world.h"
#include "incremental/engine.h"
#include "incremental/update_batch.h"
#include "incremental/worker_pool.h"

namespace semap {
namespace {

namespace fs = std::filesystem;
using incremental::ChangeSet;
using incremental::Engine;
using incremental::UpdateBatch;

#ifndef SEMAP_OFFICE_YAML
#define SEMAP_OFFICE_YAML "examples/office/office.yaml"
#endif
#ifndef SEMAP_OFFICE_GEN
#define SEMAP_OFFICE_GEN "semap-office-gen"
#endif
#ifndef SEMAP_BENCH_SCENE_DIR
#define SEMAP_BENCH_SCENE_DIR "."
#endif

constexpr int kOfficeN = 300;  // the office scene itself

using bench::WallNs;
double CpuNs() { return bench::ThreadCpuNs(); }

// VmRSS of this process in bytes (0 when /proc is unreadable).
double RssBytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) {
      return 1024.0 * std::strtod(line.c_str() + 6, nullptr);
    }
  }
  return 0.0;
}

// Nearest-rank percentile of the samples (sorts them).
double Percentile(std::vector<double>& v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t k = static_cast<size_t>(
      std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
}

// Per-iteration latencies of one timed loop.
struct Samples {
  std::vector<double> wall_ns, cpu_ns;
  void Reserve(size_t n) {
    wall_ns.reserve(n);
    cpu_ns.reserve(n);
  }
  void Report(benchmark::State& state, const std::string& prefix) {
    state.counters[prefix + "p50_us"] = Percentile(wall_ns, 50) / 1e3;
    state.counters[prefix + "p99_us"] = Percentile(wall_ns, 99) / 1e3;
    state.counters[prefix + "max_us"] =
        wall_ns.empty() ? 0.0 : wall_ns.back() / 1e3;
    state.counters[prefix + "p50_cpu_us"] = Percentile(cpu_ns, 50) / 1e3;
    state.counters[prefix + "p99_cpu_us"] = Percentile(cpu_ns, 99) / 1e3;
  }
};

// ---- Scenes, one size at a time. ----

std::string ScenePath(int n) {
  if (n == kOfficeN) {
    const char* env = std::getenv("SEMAP_OFFICE_SCENE");
    return env != nullptr ? env : SEMAP_OFFICE_YAML;
  }
  const fs::path dir = SEMAP_BENCH_SCENE_DIR;
  const fs::path path = dir / ("engine_bench_office_" + std::to_string(n) +
                               ".json");
  std::error_code ec;
  if (fs::exists(path, ec) && fs::file_size(path, ec) > 0) return path;
  const fs::path tmp = path.string() + ".tmp";
  const std::string cmd = std::string("\"") + SEMAP_OFFICE_GEN +
                          "\" --seed 1 --objects " + std::to_string(n) +
                          " --format json --no-progress -o \"" +
                          tmp.string() + "\"";
  std::fprintf(stderr, "engine_bench: %s\n", cmd.c_str());
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "engine_bench: generator failed\n");
    std::abort();
  }
  fs::rename(tmp, path);
  return path;
}

// A printer-sized box that drives around floor 0 (the "robot").
constexpr const char* kRobot = "bench_robot";
constexpr const char* kRobotModel = "printer";
constexpr const char* kInserted = "bench_mug";

struct SizeData {
  int n = 0;
  SceneDescription scene;  // with the robot added
  std::unique_ptr<Engine> engine;
  double load_s = 0.0;
  // Baselines measured for this size (ns; 0 = not yet).
  double brute_ns = 0.0;
  double reground_ns = 0.0;
};

std::unique_ptr<SizeData>& CurrentSlot() {
  static std::unique_ptr<SizeData> current;
  return current;
}

// The scene and a grounded engine of size n; the previous size is dropped.
SizeData& GetSize(int n) {
  auto& slot = CurrentSlot();
  if (slot && slot->n == n) return *slot;
  slot.reset();
  malloc_trim(0);
  auto d = std::make_unique<SizeData>();
  d->n = n;
  const double t0 = WallNs();
  d->scene = LoadScene(ScenePath(n));
  d->load_s = (WallNs() - t0) / 1e9;
  InstanceDesc robot;
  robot.name = kRobot;
  robot.model = kRobotModel;
  robot.pose = Transform::Identity();
  robot.pose.translation() = Vec3(2.0, 8.5, 0.0);  // corridor, floor 0
  d->scene.instances.push_back(robot);
  d->engine = std::make_unique<Engine>(BuildWorld(d->scene), d->scene.relations);
  slot = std::move(d);
  return *slot;
}

const InstanceDesc& FindDesc(const SceneDescription& scene,
                             const std::string& name) {
  const auto i = scene.FindInstance(name);
  if (!i) {
    std::fprintf(stderr, "engine_bench: no instance %s\n", name.c_str());
    std::abort();
  }
  return scene.instances[*i];
}

Transform Shifted(const Transform& X, const Vec3& d, double dyaw = 0.0) {
  Transform Y = X;
  Y.linear() = Eigen::AngleAxisd(dyaw, Vec3::UnitZ()).toRotationMatrix() *
               X.linear();
  Y.translation() += d;
  return Y;
}

// Ping-pong trajectories: forward then back, so the world stays bounded.
std::vector<Transform> PingPong(std::vector<Transform> fwd) {
  std::vector<Transform> all = fwd;
  for (size_t i = fwd.size(); i-- > 1;) all.push_back(fwd[i - 1]);
  return all;
}

enum class Mover { kMug, kChair, kRobot };
const char* MoverName(Mover m) {
  switch (m) {
    case Mover::kMug: return "mug";
    case Mover::kChair: return "chair";
    case Mover::kRobot: return "robot";
  }
  return "?";
}

// One pose per step, in the instance's parent frame (map: generated scenes
// without --bind).
std::pair<std::string, std::vector<Transform>> Trajectory(
    const SceneDescription& scene, Mover m) {
  std::vector<Transform> fwd;
  if (m == Mover::kMug) {
    // Lifted 20 cm off desk_fig11, carried 1.4 m past the chair, ~9 mm/step.
    const Transform X0 = FindDesc(scene, "mug_fig11").pose;
    const int steps = 200;
    for (int i = 0; i <= steps; ++i) {
      const double s = static_cast<double>(i) / steps;
      const double lift = 0.2 * std::min(1.0, s / 0.1);
      const double carry = std::max(0.0, (s - 0.1) / 0.9);
      fwd.push_back(Shifted(X0, Vec3(1.0 * carry, 1.0 * carry, lift),
                            0.5 * carry));
    }
    return {"mug_fig11", PingPong(fwd)};
  }
  if (m == Mover::kChair) {
    // Pulled 0.8 m out from under desk_fig11 (backwards along its +x) with
    // a slight turn, 5 mm/step.
    const Transform X0 = FindDesc(scene, "chair_under_desk").pose;
    const Vec3 back = -X0.linear().col(0);
    const int steps = 160;
    for (int i = 0; i <= steps; ++i) {
      const double s = static_cast<double>(i) / steps;
      fwd.push_back(Shifted(X0, 0.8 * s * back, 0.3 * s));
    }
    return {"chair_under_desk", PingPong(fwd)};
  }
  // The robot: corridor (y 8.5) from x 2 to 20, into room_4 (y 5), back out
  // and on to x 46; 4 cm/step, turning at the corners.
  const std::vector<Vec3> way = {{2.0, 8.5, 0}, {20.0, 8.5, 0},
                                 {20.0, 5.0, 0}, {20.0, 8.5, 0},
                                 {46.0, 8.5, 0}};
  for (size_t k = 0; k + 1 < way.size(); ++k) {
    const Vec3 d = way[k + 1] - way[k];
    const double yaw = std::atan2(d.y(), d.x());
    const int steps = static_cast<int>(d.norm() / 0.04);
    for (int i = 0; i < steps; ++i) {
      Transform X = Transform::Identity();
      X.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
      X.translation() = way[k] + d * (static_cast<double>(i) / steps);
      fwd.push_back(X);
    }
  }
  return {kRobot, PingPong(fwd)};
}

// ---- Baselines. ----

double TimeBruteAllSpecs(const Engine& e, size_t* facts = nullptr) {
  const double t0 = CpuNs();
  size_t total = 0;
  for (const std::string& name : e.spec_names()) {
    auto f = GroundBruteForce(e.world(), *e.FindSpec(name));
    total += f.size();
    benchmark::DoNotOptimize(f.data());
  }
  if (facts != nullptr) *facts = total;
  return CpuNs() - t0;
}

int BruteMax() {
  const char* env = std::getenv("SEMAP_BENCH_BRUTE_MAX");
  return env != nullptr ? std::atoi(env) : 1000;
}

// Full recomputation of every spec by GroundBruteForce on the current world.
void BM_BruteAllSpecs(benchmark::State& state, int n) {
  SizeData& d = GetSize(n);
  size_t facts = 0;
  double total = 0.0;
  for (auto _ : state) total += TimeBruteAllSpecs(*d.engine, &facts);
  d.brute_ns = total / static_cast<double>(state.iterations());
  state.counters["facts"] = static_cast<double>(facts);
  state.counters["instances"] =
      static_cast<double>(d.engine->world().num_instances());
}

// Heap bytes in use (glibc's mallinfo2: allocated and not freed).
double HeapBytes() { return static_cast<double>(mallinfo2().uordblks); }

// Where the memory of a grounded scene goes, in heap bytes per object,
// measured once outside the timed loop: the world (instances, frames,
// names, models' shared geometry), then its world-frame geometry caches
// (every instance's and link's geometry read once, as the engine reads
// them), then the engine on top (parties, BVHs, facts, by-instance indexes).
struct MemorySplit {
  double world = 0, geometry = 0, engine = 0;
};

MemorySplit MeasureMemorySplit(const SceneDescription& scene) {
  malloc_trim(0);
  const double h0 = HeapBytes();
  World world = BuildWorld(scene);
  const double h1 = HeapBytes();
  for (InstanceId id : world.instances()) {
    benchmark::DoNotOptimize(world.geometry(id));
    const int links = static_cast<int>(world.model(world.instance(id).model()).links.size());
    for (int l = 0; links > 1 && l < links; ++l) {
      benchmark::DoNotOptimize(world.link_geometry(id, l));
    }
  }
  const double h2 = HeapBytes();
  auto e = std::make_unique<Engine>(std::move(world), scene.relations);
  const double h3 = HeapBytes();
  const double n = static_cast<double>(scene.instances.size());
  return {(h1 - h0) / n, (h2 - h1) / n, (h3 - h2) / n};
}

// BuildWorld + Engine construction (grounds every spec) + InitialGrounding.
void BM_FullGrounding(benchmark::State& state, int n) {
  SizeData& d = GetSize(n);
  const size_t objects = d.scene.instances.size();
  // Wall time per step (the engine's narrow phase runs on every thread,
  // SEMAP_THREADS), and the CPU time of all threads in all.
  double world_ns = 0, engine_ns = 0, initial_ns = 0, cpu_ns = 0;
  double rss_delta = 0;
  size_t facts = 0;
  for (auto _ : state) {
    state.PauseTiming();
    malloc_trim(0);
    const double rss0 = RssBytes();
    state.ResumeTiming();
    const double c0 = bench::ProcessCpuNs();
    const double t0 = bench::WallNs();
    World world = BuildWorld(d.scene);
    const double t1 = bench::WallNs();
    auto e = std::make_unique<Engine>(std::move(world), d.scene.relations);
    const double t2 = bench::WallNs();
    const double rss1 = RssBytes();
    ChangeSet cs = e->InitialGrounding();
    const double t3 = bench::WallNs();
    cpu_ns += bench::ProcessCpuNs() - c0;
    benchmark::DoNotOptimize(cs.changes.data());
    world_ns += t1 - t0;
    engine_ns += t2 - t1;
    initial_ns += t3 - t2;
    rss_delta = rss1 - rss0;
    facts = e->num_facts();
    state.PauseTiming();
    e.reset();
    cs = ChangeSet();
    state.ResumeTiming();
  }
  const double it = static_cast<double>(state.iterations());
  d.reground_ns = cpu_ns / it;
  state.counters["build_world_ms"] = world_ns / it / 1e6;
  state.counters["engine_ms"] = engine_ns / it / 1e6;
  state.counters["initial_grounding_ms"] = initial_ns / it / 1e6;
  state.counters["total_ms"] = (world_ns + engine_ns + initial_ns) / it / 1e6;
  state.counters["cpu_ms"] = cpu_ns / it / 1e6;
  state.counters["threads"] = incremental::WorkerPool::DefaultThreads();
  state.counters["facts"] = static_cast<double>(facts);
  state.counters["instances"] = static_cast<double>(objects);
  state.counters["rss_MB"] = rss_delta / 1e6;
  state.counters["bytes_per_object"] = rss_delta / static_cast<double>(objects);
  state.counters["scene_load_s"] = d.load_s;
  const MemorySplit split = MeasureMemorySplit(d.scene);
  state.counters["heap_world_B"] = split.world;
  state.counters["heap_geometry_B"] = split.geometry;
  state.counters["heap_engine_B"] = split.engine;
  if (n > BruteMax() && d.brute_ns == 0.0) {
    state.counters["brute_skipped"] = 1;
  }
}

// The baselines for the ratio counters, timed inline when not run before.
void Ratios(benchmark::State& state, SizeData& d, double ours_ns) {
  if (d.brute_ns == 0.0 && d.n <= BruteMax()) {
    d.brute_ns = TimeBruteAllSpecs(*d.engine);
  }
  if (d.reground_ns == 0.0 && d.n <= 10000) {
    const double t0 = CpuNs();
    Engine e(BuildWorld(d.scene), d.scene.relations);
    benchmark::DoNotOptimize(e.InitialGrounding().changes.data());
    d.reground_ns = CpuNs() - t0;
  }
  if (ours_ns <= 0.0) return;
  if (d.brute_ns > 0.0) {
    state.counters["brute_ms"] = d.brute_ns / 1e6;
    state.counters["x_vs_brute"] = d.brute_ns / ours_ns;
  }
  if (d.reground_ns > 0.0) {
    state.counters["reground_ms"] = d.reground_ns / 1e6;
    state.counters["x_vs_reground"] = d.reground_ns / ours_ns;
  }
}

// Facts equal brute force after the run (small scenes only; aborts if not).
void CheckAgainstBrute(const Engine& e) {
  for (const std::string& name : e.spec_names()) {
    const auto want = GroundBruteForce(e.world(), *e.FindSpec(name));
    const auto got = e.Facts(name).value();
    bool same = want.size() == got.size();
    for (size_t i = 0; same && i < want.size(); ++i) {
      same = want[i].subject == got[i].subject &&
             want[i].object == got[i].object;
    }
    if (!same) {
      std::fprintf(stderr, "engine_bench: %s differs from brute force\n",
                   name.c_str());
      std::abort();
    }
  }
}

// ---- One object moves. ----

void BM_Move(benchmark::State& state, int n, Mover m) {
  SizeData& d = GetSize(n);
  Engine& e = *d.engine;
  const auto [frame, poses] = Trajectory(d.scene, m);
  std::vector<UpdateBatch> batches(poses.size());
  for (size_t i = 0; i < poses.size(); ++i) batches[i].Pose(frame, poses[i]);
  Samples s;
  s.Reserve(static_cast<size_t>(state.max_iterations));
  size_t step = 0;
  double changes = 0, candidates = 0, narrow = 0, parties = 0;
  for (auto _ : state) {
    const UpdateBatch& b = batches[step];
    step = step + 1 == batches.size() ? 0 : step + 1;
    const double c0 = CpuNs();
    const double w0 = WallNs();
    auto cs = e.Apply(b);
    const double w1 = WallNs();
    const double c1 = CpuNs();
    if (!cs) {
      state.SkipWithError(cs.errors().front().message.c_str());
      break;
    }
    s.wall_ns.push_back(w1 - w0);
    s.cpu_ns.push_back(c1 - c0);
    changes += static_cast<double>(cs->changes.size());
    candidates += cs->counters.candidate_pairs;
    narrow += cs->counters.narrow_phase_tests;
    parties += cs->counters.parties_refreshed;
  }
  // Bring the mover home, so the next benchmark starts from the scene.
  while (step != 0) {
    (void)e.Apply(batches[step]);
    step = step + 1 == batches.size() ? 0 : step + 1;
  }
  (void)e.Apply(batches[0]);
  const double it = static_cast<double>(std::max<size_t>(1, s.wall_ns.size()));
  state.counters["changes"] = changes / it;
  state.counters["candidates"] = candidates / it;
  state.counters["narrow"] = narrow / it;
  state.counters["parties"] = parties / it;
  state.counters["steps"] = static_cast<double>(batches.size());
  s.Report(state, "");
  std::vector<double> c = s.cpu_ns;
  Ratios(state, d, Percentile(c, 50));
  if (n <= 1000) CheckAgainstBrute(e);
}

// ---- Insert one mug on desk_fig11 and remove it again. ----

void BM_InsertRemove(benchmark::State& state, int n) {
  SizeData& d = GetSize(n);
  Engine& e = *d.engine;
  // 12 cm beside mug_fig11 along the desk's x axis, on the top (z = 0.75).
  const Transform desk = FindDesc(d.scene, "desk_fig11").pose;
  const Transform X = Shifted(FindDesc(d.scene, "mug_fig11").pose,
                              0.12 * desk.linear().col(0));
  UpdateBatch add, remove;
  add.Add(kInserted, "mug", kMapFrame, X);
  remove.Remove(kInserted);
  {  // Sanity: the mug lands on the desk.
    auto cs = e.Apply(add);
    bool on = false;
    if (cs) {
      for (const auto& l : cs->changes) {
        on |= l.op == '+' && l.rel == "mug_on_table" && l.object == "desk_fig11";
      }
    }
    if (!cs || !on || !e.Apply(remove)) {
      state.SkipWithError("inserted mug is not on desk_fig11");
      return;
    }
  }
  Samples sa, sr;
  sa.Reserve(static_cast<size_t>(state.max_iterations));
  sr.Reserve(static_cast<size_t>(state.max_iterations));
  double changes = 0;
  for (auto _ : state) {
    double c0 = CpuNs(), w0 = WallNs();
    auto ca = e.Apply(add);
    double w1 = WallNs(), c1 = CpuNs();
    sa.wall_ns.push_back(w1 - w0);
    sa.cpu_ns.push_back(c1 - c0);
    c0 = CpuNs();
    w0 = WallNs();
    auto cr = e.Apply(remove);
    w1 = WallNs();
    c1 = CpuNs();
    sr.wall_ns.push_back(w1 - w0);
    sr.cpu_ns.push_back(c1 - c0);
    if (!ca || !cr) {
      state.SkipWithError("insert/remove failed");
      break;
    }
    changes += static_cast<double>(ca->changes.size());
  }
  state.counters["add_changes"] =
      changes / static_cast<double>(std::max<size_t>(1, sa.wall_ns.size()));
  sa.Report(state, "add_");
  sr.Report(state, "remove_");
  std::vector<double> c = sa.cpu_ns;
  Ratios(state, d, Percentile(c, 50));
  if (n <= 1000) CheckAgainstBrute(e);
}

int RegisterAll() {
  std::vector<int> sizes = {kOfficeN, 1000, 10000, 100000};
  const char* big = std::getenv("SEMAP_BENCH_1M");
  if (big != nullptr && std::string(big) == "1") sizes.push_back(1000000);
  for (int n : sizes) {
    const std::string tag = "/n:" + std::to_string(n);
    // Baselines first, so the ratio counters come from this run.
    benchmark::RegisterBenchmark(("BM_FullGrounding" + tag).c_str(),
                                 BM_FullGrounding, n)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(n <= 1000 ? 3 : 1);
    if (n <= BruteMax()) {
      benchmark::RegisterBenchmark(("BM_BruteAllSpecs" + tag).c_str(),
                                   BM_BruteAllSpecs, n)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(n <= 1000 ? 3 : 1);
    }
    for (Mover m : {Mover::kMug, Mover::kChair, Mover::kRobot}) {
      benchmark::RegisterBenchmark(
          ("BM_Move" + tag + "/mover:" + MoverName(m)).c_str(), BM_Move, n, m)
          ->Unit(benchmark::kMicrosecond);
    }
    benchmark::RegisterBenchmark(("BM_InsertRemove" + tag + "/mug").c_str(),
                                 BM_InsertRemove, n)
        ->Unit(benchmark::kMicrosecond);
  }
  return 0;
}

const int kRegistered = RegisterAll();

}  // namespace
}  // namespace semap

BENCHMARK_MAIN();
