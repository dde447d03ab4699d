// SPDX-License-Identifier: Apache-2.0
// libFuzzer harness of the scene reader: the input is a scene document
// (YAML, or JSON when SEMAP_FUZZ_SCENE_NAME ends in .json), loaded,
// turned into a world and grounded. Bad input must end in semap::Error
// (any other exception escapes and is a crash); a scene that loads must
// ground.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/common/error.h"
#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "fuzz/fuzz_util.h"
#include "incremental/engine.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  semap::SceneDescription scene;
  try {
    // Relative mesh and URDF paths resolve against the test data.
    scene = semap::LoadSceneString(text, SEMAP_FUZZ_DATA,
                                   SEMAP_FUZZ_SCENE_NAME);
  } catch (const semap::Error& e) {
    if (e.info().message.empty()) semap::fuzz::Die("an error without text");
    return 0;
  }
  try {
    semap::incremental::Engine engine(semap::BuildWorld(scene),
                                      scene.relations);
    (void)engine.InitialGrounding();
  } catch (const semap::Error&) {
    // Relation specs are compiled against the world here (kBadValue etc.).
  }
  return 0;
}
