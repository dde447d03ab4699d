// SPDX-License-Identifier: Apache-2.0
// `semap why SCENE [UPDATES.jsonl] FACT`: explains a fact after the
// updates are applied — the rule derivation down to the spatial facts with
// their tests, geometry kinds and values — or says that it does not hold
// and, for a rule head, which body atom fails first.
#pragma once

namespace CLI {
class App;
}  // namespace CLI

namespace semap::apps {

/** Registers `semap why`. */
void AddWhyCommand(CLI::App& app);

}  // namespace semap::apps
