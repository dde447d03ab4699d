// SPDX-License-Identifier: Apache-2.0
// `semap navmap`: checks the options, reads the update stream and the scene,
// applies every batch through the incremental engine (each must be
// accepted), rasterises every level and writes its map_server pair into
// --out. Nothing is written unless all of it succeeded; every failure is one
// line on stderr and exit status 2.
#include "apps/semap/navmap_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "apps/semap/check_command.h"
#include "apps/semap/navmap_flags.h"
#include "apps/semap/replay_command.h"
#include "core/common/error.h"
#include "incremental/engine.h"
#include "incremental/update_batch.h"
#include "maps/live_nav_map.h"
#include "maps/map_files.h"
#include "maps/nav_map_options.h"

namespace semap::apps {
namespace {

struct NavmapArgs {
  std::string scene;
  std::string updates;
  std::string out;
  NavMapFlags map;
  bool json = false;
  InputOptions input;
};


// --out must be a directory or a path that can become one.
void CheckOutDir(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw Error(ErrorCode::kBadValue, "--out " + dir,
                "exists and is not a directory");
  }
}

struct CellCounts {
  size_t occupied = 0, free = 0, unknown = 0;
};

CellCounts Count(const maps::OccupancyGrid& grid) {
  CellCounts n;
  for (int8_t v : grid.data) {
    if (v == maps::kOccupied) ++n.occupied;
    else if (v == maps::kFree) ++n.free;
    else ++n.unknown;
  }
  return n;
}

void PrintSummary(const std::vector<maps::OccupancyGrid>& grids,
                  const std::vector<std::string>& files, bool json) {
  nlohmann::ordered_json levels = nlohmann::ordered_json::array();
  for (size_t i = 0; i < grids.size(); ++i) {
    const maps::OccupancyGrid& g = grids[i];
    const CellCounts n = Count(g);
    const std::string& pgm = files[2 * i];
    const std::string& yaml = files[2 * i + 1];
    if (json) {
      levels.push_back({{"level", g.level},
                        {"floor_z", g.origin_z},
                        {"resolution", g.resolution},
                        {"origin", {g.origin_x, g.origin_y, 0.0}},
                        {"width", g.width},
                        {"height", g.height},
                        {"occupied", n.occupied},
                        {"free", n.free},
                        {"unknown", n.unknown},
                        {"image", pgm},
                        {"yaml", yaml}});
      continue;
    }
    std::printf(
        "level %s: %ux%u cells of %g m, origin [%g, %g], floor z %g: "
        "%zu occupied, %zu free, %zu unknown -> %s\n",
        g.level.empty() ? "(one)" : g.level.c_str(), g.width, g.height,
        g.resolution, g.origin_x, g.origin_y, g.origin_z, n.occupied, n.free,
        n.unknown, yaml.c_str());
  }
  if (json) std::printf("%s\n", nlohmann::ordered_json{{"levels", levels}}.dump().c_str());
  FlushStdout("summary");
}

int RunNavmap(const NavmapArgs& args) {
  Progress progress("navmap");
  return RunReportingErrors("navmap", args.scene, &progress, [&] {
    const maps::NavMapOptions options = args.map.Get();
    CheckOutDir(args.out);
    const std::vector<incremental::UpdateBatch> batches =
        ReadBatches(args.updates);
    LoadedInput input = LoadInput(args.scene, args.input, &progress);
    // No relation specs: the engine only validates and applies the batches.
    incremental::Engine engine(std::move(input.world), {});
    ApplyBatches(engine, batches, args.updates, progress);
    progress.Phase("rasterising");
    const std::vector<maps::OccupancyGrid> grids =
        maps::RasteriseWorld(engine.world(), options);
    progress.Clear();
    std::error_code ec;
    std::filesystem::create_directories(args.out, ec);
    if (ec) {
      throw Error(ErrorCode::kFileNotFound, "--out " + args.out,
                  "cannot create the directory: " + ec.message());
    }
    PrintSummary(grids, maps::WriteMapFiles(grids, args.out), args.json);
    return kExitOk;
  });
}

}  // namespace

void AddNavmapCommand(CLI::App& app) {
  auto args = std::make_shared<NavmapArgs>();
  CLI::App* cmd = app.add_subcommand(
      "navmap",
      "Write the navigation map of each level (nav2 map_server map.pgm + "
      "map.yaml, docs/navmap.md), optionally after an update stream");
  cmd->add_option("SCENE", args->scene, "Scene file")->required();
  cmd->add_option("UPDATES", args->updates,
                  "Update stream (JSON Lines) applied first");
  cmd->add_option("--out", args->out, "Output directory (created if missing)")
      ->type_name("DIR")
      ->required();
  args->map.Add(*cmd);
  cmd->add_flag("--json", args->json, "Print the summary as JSON");
  AddInputOptions(*cmd, &args->input);
  cmd->callback([args] {
    const int status = RunNavmap(*args);
    if (status != kExitOk) throw CLI::RuntimeError(status);
  });
}

}  // namespace semap::apps
