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
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "apps/semap/check_command.h"
#include "core/common/error.h"
#include "core/scene/scene.h"
#include "incremental/engine.h"
#include "rules/semantic_map.h"
#include "incremental/update_batch.h"
#include "apps/semap/store_flags.h"
#include "store/store.h"
#include <optional>

namespace semap::apps {

namespace {

struct ReplayOptions {
  std::string scene;
  std::string updates;
  bool quiet = false;
  bool counters = false;
  std::string store;
  StoreFlags store_flags;
};

void PrintChanges(const incremental::ChangeSet& set, std::string& out) {
  for (const ChangeLine& line : set.changes) {
    out += FormatChangeLine(line);
    out += '\n';
  }
}

// One JSON line of the engine's counters of the batch that got `seq`
// (incremental/engine.h, BatchCounters), for --counters.
std::string CountersLine(uint64_t seq, const incremental::BatchCounters& c) {
  const std::pair<const char*, int> fields[] = {
      {"updates", c.updates},
      {"frames_touched", c.frames_touched},
      {"instances_touched", c.instances_touched},
      {"parties_refreshed", c.parties_refreshed},
      {"bvh_queries", c.bvh_queries},
      {"candidate_pairs", c.candidate_pairs},
      {"narrow_phase_tests", c.narrow_phase_tests},
      {"parallel_tests", c.parallel_tests},
      {"facts_added", c.facts_added},
      {"facts_removed", c.facts_removed},
      {"facts_changed", c.facts_changed},
      {"rebinds", c.rebinds}};
  std::string line = "{\"seq\":" + std::to_string(seq);
  for (const auto& [name, value] : fields) {
    line += ",\"" + std::string(name) + "\":" + std::to_string(value);
  }
  return line + "}\n";
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1,
                            static_cast<size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

// "update line N: " (or lines N-M) for an error not located in the stream
// (the store's), so that every rejection names what was rejected.
std::string LinesOf(const incremental::UpdateBatch& batch,
                    const ErrorInfo& e) {
  if (batch.empty() || e.location.rfind("update line", 0) == 0) return {};
  const int first = batch.updates.front().line;
  const int last = batch.updates.back().line;
  return first == last ? "update line " + std::to_string(first) + ": "
                       : "update lines " + std::to_string(first) + "-" +
                             std::to_string(last) + ": ";
}

int RunReplay(const ReplayOptions& options) {
  auto batches = ReadUpdateStream(options.updates);
  if (!batches) {
    for (const ErrorInfo& e : batches.errors()) {
      std::fprintf(stderr, "semap replay: %s: %s\n", options.updates.c_str(),
                   e.ToString().c_str());
    }
    return kExitBadInput;
  }
  std::optional<store::Opened> stored;
  if (!options.store.empty()) {
    stored.emplace(
        store::CreateStore(options.store, options.scene, options.store_flags.Get()));
  }
  std::optional<rules::SemanticMap> plain;
  if (!stored) plain.emplace(LoadScene(options.scene));
  rules::SemanticMap& map = stored ? stored->map : *plain;
  std::string out;
  const incremental::ChangeSet initial = map.InitialGrounding();
  PrintChanges(initial, out);
  std::fwrite(out.data(), 1, out.size(), stdout);
  std::vector<double> latency_us;
  latency_us.reserve(batches->size());
  size_t changes = 0, rejected = 0;
  for (const incremental::UpdateBatch& batch : *batches) {
    const auto start = std::chrono::steady_clock::now();
    incremental::RecordedApply extra;
    auto result = stored ? incremental::ApplyRecorded(map, batch, stored->store,
                                                      stored->store.base(), &extra)
                         : map.Apply(batch);
    if (extra.checkpoint_error) {
      std::fprintf(stderr, "semap replay: %s\n",
                   extra.checkpoint_error->ToString().c_str());
    }
    const auto stop = std::chrono::steady_clock::now();
    latency_us.push_back(
        std::chrono::duration<double, std::micro>(stop - start).count());
    if (!result) {
      ++rejected;
      for (const ErrorInfo& e : result.errors()) {
        std::fprintf(stderr, "semap replay: %s: rejected: %s%s\n",
                     options.updates.c_str(), LinesOf(batch, e).c_str(),
                     e.ToString().c_str());
      }
      continue;
    }
    changes += result->changes.size();
    if (options.counters) {
      const std::string line =
          CountersLine(result->seq, map.engine().last_counters());
      std::fputs(line.c_str(), stderr);
    }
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

std::vector<incremental::UpdateBatch> ReadBatches(const std::string& updates) {
  if (updates.empty()) return {};
  auto parsed = ReadUpdateStream(updates);
  if (!parsed) throw FirstBatchError(parsed.errors(), updates);
  return std::move(*parsed);
}

rules::SemanticMap LoadAndApply(const std::string& scene,
                                const std::string& updates,
                                const InputOptions& input,
                                Progress& progress) {
  const std::vector<incremental::UpdateBatch> batches = ReadBatches(updates);
  LoadedInput loaded = LoadInput(scene, input, &progress);
  progress.Phase("grounding");
  rules::SemanticMap map(std::move(loaded.world), loaded.scene);
  ApplyBatches(map, batches, updates, progress);
  return map;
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
  cmd->add_flag("--counters", options->counters,
                "After each accepted batch, the engine's counters (frames "
                "and parties re-computed, broad- and narrow-phase work) as "
                "one JSON line on stderr");
  cmd->add_option("--store", options->store,
                  "Create this store and record every accepted batch in it "
                  "before printing its changes");
  options->store_flags.Add(*cmd);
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
