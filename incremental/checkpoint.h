// SPDX-License-Identifier: Apache-2.0
// Checkpoint: the whole state of a running map as data, so that a process
// that stopped can be resumed bit for bit (the store's snapshots): the
// instances as they are now (model, parent, relative pose, joints), the
// live specs, the instance frames whose world pose is not the composition
// of relative poses (a reparent that kept the world pose keeps it exactly),
// and the engine's resume point (seq, facts with their reported values).
// The scene's taxonomy, models and rules are not part of it: a checkpoint
// is read back against the scene it was taken from.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/common/pose.h"
#include "core/scene/scene.h"
#include "core/world/world.h"
#include "incremental/engine.h"

namespace semap::incremental {

/** Copyable value type. */
struct Checkpoint {
  /** The base scene with `instances` and `relations` as they are now. */
  SceneDescription scene;
  /** Instance frames whose world pose must be restored exactly, parents
   * before children. */
  std::vector<std::pair<std::string, Transform>> world_poses;
  ResumePoint resume;
};

/** The engine's state over `base` (the scene it was built from).
 * @pre no batch is open. */
Checkpoint TakeCheckpoint(const SceneDescription& base, const Engine& engine);

/** The world of a checkpoint: built from its scene, then the exact world
 * poses. @throws Error as BuildWorld, kUnknownFrame for a pose of no
 * instance. */
World RestoreWorld(const Checkpoint& checkpoint);

/**
 * A checkpoint without its base as one JSON document (numbers round-trip
 * exactly; a pose is its 3x4 matrix, row-major).
 */
std::string CheckpointToJson(const Checkpoint& checkpoint);

/**
 * Reads CheckpointToJson's document against `base`.
 * @throws Error kParse (not such a document, located `where`), and the
 * relation errors of ParseRelationJson.
 */
Checkpoint CheckpointFromJson(const std::string& json,
                              const SceneDescription& base,
                              const std::string& where);

}  // namespace semap::incremental
