// SPDX-License-Identifier: Apache-2.0
// Building a World from a SceneDescription: the taxonomy, the model library
// and the instances (parents before children, whatever the file's order).
#pragma once

#include "core/scene/scene.h"
#include "core/world/world.h"

namespace semap {

/**
 * Fills an empty world with the scene's taxonomy, models and instances.
 * @throws Error with the scene's location when the world refuses an entry
 * (e.g. a joint value outside its limits); the scene loader has already
 * checked names and references, so this is rare.
 */
World BuildWorld(const SceneDescription& scene);

/** Adds the scene's taxonomy, models and instances to `world`. */
void PopulateWorld(const SceneDescription& scene, World& world);

}  // namespace semap
