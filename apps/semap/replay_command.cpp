// SPDX-License-Identifier: Apache-2.0
// `semap replay`: the initial grounding as seq 0, then one change batch per
// update batch, on stdout; on stderr the counts and the per-batch latency
// (median and p99). Derived facts of the scene's rules join each batch under
// its seq. The change stream is byte-identical for the same input.
#include "apps/semap/replay_command.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/semap/check_command.h"
#include "core/common/error.h"
#include "core/scene/scene.h"
#include "incremental/engine.h"
#include "rules/semantic_map.h"
#include "incremental/update_batch.h"

namespace semap::apps {
namespace {

struct ReplayOptions {
  std::string scene;
  std::string updates;
  bool quiet = false;
};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(ErrorCode::kFileNotFound, path, "cannot open the update file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void PrintChanges(const incremental::ChangeSet& set, std::string& out) {
  for (const ChangeLine& line : set.changes) {
    out += FormatChangeLine(line);
    out += '\n';
  }
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1,
                            static_cast<size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

int RunReplay(const ReplayOptions& options) {
  const SceneDescription scene = LoadScene(options.scene);
  auto batches = ReadUpdateStream(options.updates);
  if (!batches) {
    for (const ErrorInfo& e : batches.errors()) {
      std::fprintf(stderr, "semap replay: %s: %s\n", options.updates.c_str(),
                   e.ToString().c_str());
    }
    return kExitBadInput;
  }
  rules::SemanticMap map(scene);
  std::string out;
  const incremental::ChangeSet initial = map.InitialGrounding();
  PrintChanges(initial, out);
  std::fwrite(out.data(), 1, out.size(), stdout);
  std::vector<double> latency_us;
  latency_us.reserve(batches->size());
  size_t changes = 0, rejected = 0;
  for (const incremental::UpdateBatch& batch : *batches) {
    const auto start = std::chrono::steady_clock::now();
    auto result = map.Apply(batch);
    const auto stop = std::chrono::steady_clock::now();
    latency_us.push_back(
        std::chrono::duration<double, std::micro>(stop - start).count());
    if (!result) {
      ++rejected;
      for (const ErrorInfo& e : result.errors()) {
        std::fprintf(stderr, "semap replay: %s: rejected: %s\n",
                     options.updates.c_str(), e.ToString().c_str());
      }
      continue;
    }
    changes += result->changes.size();
    out.clear();
    PrintChanges(*result, out);
    std::fwrite(out.data(), 1, out.size(), stdout);
  }
  std::fflush(stdout);
  if (!options.quiet) {
    std::fprintf(stderr,
                 "semap replay: %zu initial facts, %zu batches (%zu rejected), "
                 "%zu changes; per batch: median %.1f us, p99 %.1f us\n",
                 initial.changes.size(), batches->size(), rejected, changes,
                 Percentile(latency_us, 0.5), Percentile(latency_us, 0.99));
  }
  return rejected == 0 ? kExitOk : kExitBadInput;
}

}  // namespace

Expected<std::vector<incremental::UpdateBatch>> ReadUpdateStream(
    const std::string& path) {
  return incremental::ParseUpdateStream(ReadFile(path));
}

void AddReplayCommand(CLI::App& app) {
  auto options = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand(
      "replay", "Run an update stream (JSON Lines) through the engine and "
                "print the change stream");
  cmd->add_option("scene", options->scene, "Scene file (YAML or JSON)")
      ->required();
  cmd->add_option("updates", options->updates, "Update stream (JSON Lines)")
      ->required();
  cmd->add_flag("--quiet", options->quiet, "No summary on stderr");
  cmd->callback([options] {
    int status;
    try {
      status = RunReplay(*options);
    } catch (const Error& e) {
      std::fprintf(stderr, "semap replay: %s\n", e.what());
      status = kExitBadInput;
    }
    if (status != kExitOk) throw CLI::RuntimeError(status);
  });
}

}  // namespace semap::apps
