// SPDX-License-Identifier: Apache-2.0
// `semap export SCENE [UPDATES.jsonl] --format turtle|ntriples [--out FILE]`:
// the semantic map (taxonomy, instances, facts) as RDF in the vocabulary of
// docs/rdf.md, optionally after running an update stream through the engine.
#pragma once

namespace CLI {
class App;
}  // namespace CLI

namespace semap::apps {

/** Registers `semap export`. */
void AddExportCommand(CLI::App& app);

}  // namespace semap::apps
