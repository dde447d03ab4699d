// SPDX-License-Identifier: Apache-2.0
// A program built against the installed semap (tests/install/): loads a
// scene, grounds it with its rules, moves one frame and prints the change
// stream, as `semap replay` would for that one-line update stream.
#include <cstdio>
#include <string>

#include "core/common/error.h"
#include "core/scene/scene.h"
#include "incremental/update_batch.h"
#include "rules/semantic_map.h"
#ifdef SEMAP_CONSUMER_DDS
#include "dds/client.h"
#endif

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: semap_consumer SCENE FRAME X Y Z\n");
    return 2;
  }
  try {
    semap::rules::SemanticMap map(semap::LoadScene(argv[1]));
    for (const semap::ChangeLine& c : map.InitialGrounding().changes) {
      std::printf("%s\n", semap::FormatChangeLine(c).c_str());
    }
    semap::incremental::PoseValue pose;
    pose.xyz = {std::stod(argv[3]), std::stod(argv[4]), std::stod(argv[5])};
    pose.quat = {{0.0, 0.0, 0.0, 1.0}};
    auto result = map.Apply(semap::incremental::UpdateBatch().Pose(argv[2], pose));
    if (!result) {
      std::fprintf(stderr, "semap_consumer: %s\n",
                   result.errors().front().ToString().c_str());
      return 2;
    }
    for (const semap::ChangeLine& c : result->changes) {
      std::printf("%s\n", semap::FormatChangeLine(c).c_str());
    }
#ifdef SEMAP_CONSUMER_DDS
    // Links semap::dds (and Cyclone) without starting DDS.
    if (semap::dds::MonotonicNanoseconds() <= 0) return 1;
#endif
  } catch (const semap::Error& e) {
    std::fprintf(stderr, "semap_consumer: %s\n", e.what());
    return 2;
  }
  return 0;
}
