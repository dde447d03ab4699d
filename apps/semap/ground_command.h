// SPDX-License-Identifier: Apache-2.0
// `semap ground SCENE`: every fact of the scene's relation specs, printed as
// the initial change-stream batch (seq 0, all `+`) of DESIGN section 5.
#pragma once

#include <string>
#include <vector>

#include "core/query/relation_spec.h"
#include "core/world/world.h"

namespace CLI {
class App;
}  // namespace CLI

namespace semap::apps {

/**
 * Every fact of one spec in a world, from scratch. The one place that picks
 * the grounding algorithm (today the brute-force oracle, GroundBruteForce).
 */
std::vector<PairFact> GroundSpec(const World& world, const RelationSpec& spec);

/**
 * The facts of `specs` as seq-0 `+` lines, sorted by ChangeLineLess
 * (op, rel, subject, object).
 */
std::vector<ChangeLine> InitialChangeLines(
    const World& world, const std::vector<const RelationSpec*>& specs);

/** Registers `semap ground`. */
void AddGroundCommand(CLI::App& app);

}  // namespace semap::apps
