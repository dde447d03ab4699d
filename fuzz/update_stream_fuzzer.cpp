// SPDX-License-Identifier: Apache-2.0
// libFuzzer harness of the update-stream parser (incremental/update_batch):
// the input is a JSON Lines update stream, parsed as a whole and applied
// batch by batch to the shared engine on fuzz/fuzz_world.yaml. Parsing returns
// errors, never throws; a refused batch changes nothing (fuzz_util.h).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_util.h"
#include "incremental/engine.h"
#include "incremental/update_batch.h"

// The shared engine is built before the first input, outside its timeout.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)semap::fuzz::SharedEngine();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto batches = semap::incremental::ParseUpdateStream(text);
  if (!batches.has_value()) {
    if (batches.errors().empty()) semap::fuzz::Die("refused without error");
    return 0;
  }
  semap::incremental::Engine& engine = semap::fuzz::SharedEngine();
  for (const auto& batch : *batches) semap::fuzz::ApplyAndCheck(engine, batch);
  return 0;
}
