// SPDX-License-Identifier: Apache-2.0
// Navigation maps (docs/navmap.md): a full rasterisation of the office
// (300 objects) and of a 100 k-object office written by semap-office-gen,
// and the live map's cost per batch when one object moves, beside a full
// re-rasterisation of the same world in the same run (counter `ratio`).
// The maps' correctness is tests/maps/'s job; here only the time.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench_clock.h"
#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "maps/live_nav_map.h"

namespace semap::maps {
namespace {

namespace fs = std::filesystem;

std::string ScenePath(int n) {
  if (n == 300) return SEMAP_OFFICE_YAML;
  const fs::path path = fs::path(SEMAP_BENCH_SCENE_DIR) /
                        ("engine_bench_office_" + std::to_string(n) + ".json");
  std::error_code ec;
  if (fs::exists(path, ec) && fs::file_size(path, ec) > 0) return path;
  const fs::path tmp = path.string() + ".navmap.tmp";
  const std::string cmd = std::string("\"") + SEMAP_OFFICE_GEN +
                          "\" --seed 1 --objects " + std::to_string(n) +
                          " --format json --no-progress -o \"" +
                          tmp.string() + "\"";
  std::fprintf(stderr, "navmap_bench: %s\n", cmd.c_str());
  if (std::system(cmd.c_str()) != 0) std::abort();
  fs::rename(tmp, path);
  return path;
}

World LoadWorld(int n) { return BuildWorld(LoadScene(ScenePath(n))); }

Transform At(double x, double y) {
  Transform X = Transform::Identity();
  X.translation() = Vec3(x, y, 0.0);
  return X;
}

void BM_FullRasterise(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  World world = LoadWorld(n);
  RasteriseWorld(world, NavMapOptions{});  // fill the geometry caches
  size_t cells = 0;
  for (auto _ : state) {
    const std::vector<OccupancyGrid> grids =
        RasteriseWorld(world, NavMapOptions{});
    cells = grids.front().data.size();
    benchmark::DoNotOptimize(grids.data());
  }
  state.counters["instances"] = static_cast<double>(world.num_instances());
  state.counters["cells"] = static_cast<double>(cells);
}
BENCHMARK(BM_FullRasterise)
    ->ArgName("n")
    ->Arg(300)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

// One chair moves back and forth between two places; each iteration is one
// World::SetPose plus LiveNavMap::Update (the geometry refresh included).
void BM_LiveOneObjectMoves(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  World world = LoadWorld(n);
  LiveNavMap live(world, NavMapOptions{});
  InstanceId mover;
  for (InstanceId id : world.instances()) {
    if (world.IsA(id, "Chair")) {
      mover = id;
      break;
    }
  }
  const Vec3 home = world.world_pose(mover).translation();
  const Transform X[2] = {At(home.x() + 0.37, home.y() + 0.21),
                          At(home.x(), home.y())};
  std::vector<double> wall;
  wall.reserve(1 << 16);
  size_t i = 0;
  for (auto _ : state) {
    const double t0 = bench::WallNs();
    (void)world.SetWorldPose(mover, X[i++ & 1]);
    benchmark::DoNotOptimize(live.Update(world, {mover}));
    wall.push_back(bench::WallNs() - t0);
  }
  // Baseline: the full rasterisation of the same world.
  double full_ns = 1e300;
  for (int k = 0; k < 5; ++k) {
    const double t0 = bench::WallNs();
    benchmark::DoNotOptimize(
        RasteriseWorld(world, live.options(), live.levels()));
    full_ns = std::min(full_ns, bench::WallNs() - t0);
  }
  std::sort(wall.begin(), wall.end());
  const double p50 = wall.empty() ? 0.0 : wall[wall.size() / 2];
  const double p99 = wall.empty() ? 0.0 : wall[wall.size() * 99 / 100];
  state.counters["p50_us"] = p50 / 1e3;
  state.counters["p99_us"] = p99 / 1e3;
  state.counters["full_ms"] = full_ns / 1e6;
  state.counters["ratio"] = p50 > 0 ? full_ns / p50 : 0.0;
}
BENCHMARK(BM_LiveOneObjectMoves)
    ->ArgName("n")
    ->Arg(300)
    ->Arg(100000)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace semap::maps

BENCHMARK_MAIN();
