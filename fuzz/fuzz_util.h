// SPDX-License-Identifier: Apache-2.0
// Shared by the libFuzzer harnesses: a private temp file per process for the
// readers that take paths, the small world of fuzz/fuzz_world.yaml, and the
// check every harness makes after a batch was refused: the engine's facts
// and seq are exactly as before (DESIGN section 4). A failed check aborts, so
// libFuzzer keeps the input as a crash.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/query/relation_spec.h"
#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "incremental/engine.h"
#include "incremental/update_batch.h"

namespace semap::fuzz {

/** Writes the input to `name` in a directory of this process's own and
 * returns its path (the same path for every input). */
inline std::string WriteTemp(const std::string& name, const uint8_t* data,
                             size_t size) {
  namespace fs = std::filesystem;
  static const fs::path dir = [] {
    const fs::path shm = "/dev/shm";
    fs::path d = (fs::is_directory(shm) ? shm : fs::temp_directory_path()) /
                 ("semap_fuzz_" + std::to_string(getpid()));
    fs::create_directories(d);
    return d;
  }();
  const std::string path = (dir / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data),
            static_cast<std::streamsize>(size));
  return path;
}

/** fuzz/fuzz_world.yaml (SEMAP_FUZZ_WORLD), loaded once. */
inline const SceneDescription& FuzzScene() {
  static const SceneDescription scene = LoadScene(SEMAP_FUZZ_WORLD);
  return scene;
}

/**
 * One engine on FuzzScene() for the whole process. Building it costs tens of
 * seconds of CPU under the sanitizers (CGAL's optimal oriented bounding box
 * of every model), so inputs share it and the world drifts from input to
 * input: a crash may need the inputs before it (libFuzzer keeps them in its
 * corpus); the refused-batch check below holds whatever the state.
 */
inline incremental::Engine& SharedEngine() {
  static incremental::Engine engine(BuildWorld(FuzzScene()),
                                    FuzzScene().relations);
  return engine;
}

inline std::vector<std::string> CurrentFacts(
    const incremental::Engine& engine) {
  std::vector<std::string> lines;
  for (const ChangeLine& line : engine.InitialGrounding().changes) {
    lines.push_back(FormatChangeLine(line));
  }
  return lines;
}

[[noreturn]] inline void Die(const std::string& what) {
  std::fprintf(stderr, "semap fuzz check failed: %s\n", what.c_str());
  std::abort();
}

/** Applies the batch; when it is refused, the facts and seq must not have
 * moved and there must be at least one error. */
inline void ApplyAndCheck(incremental::Engine& engine,
                          const incremental::UpdateBatch& batch) {
  const uint64_t seq = engine.seq();
  const std::vector<std::string> before = CurrentFacts(engine);
  const auto result = engine.Apply(batch);
  if (result.has_value()) {
    if (engine.seq() != seq + 1) Die("seq did not rise by one");
    return;
  }
  if (result.errors().empty()) Die("a refused batch has no error");
  for (const ErrorInfo& e : result.errors()) {
    if (e.message.empty()) Die("an error without a message");
  }
  if (engine.seq() != seq) Die("a refused batch moved seq");
  if (CurrentFacts(engine) != before) Die("a refused batch changed the facts");
}

}  // namespace semap::fuzz
