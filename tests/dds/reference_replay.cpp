// SPDX-License-Identifier: Apache-2.0
// semap-dds-reference: the in-process reference for the DDS tests. Applies
// an update stream to a SemanticMap (spatial and derived facts) exactly as
// semapd does without coalescing
// (one batch per update line) and prints the change stream (seq 0 = the
// initial grounding), or with --facts the fact set that folding that change
// stream gives (what the RelationFact topic holds), as `+` lines, seq 0.
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>

#include "core/common/error.h"
#include "core/query/relation_spec.h"
#include "core/scene/scene.h"
#include "incremental/engine.h"
#include "rules/semantic_map.h"
#include "incremental/update_batch.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s SCENE STREAM [--facts]\n", argv[0]);
    return 2;
  }
  const bool facts = argc > 3 && std::string(argv[3]) == "--facts";
  try {
    const semap::SceneDescription scene = semap::LoadScene(argv[1]);
    semap::rules::SemanticMap engine(scene);
    std::ifstream in(argv[2]);
    std::stringstream ss;
    ss << in.rdbuf();
    auto parsed = semap::incremental::ParseUpdateStream(ss.str());
    if (!parsed) throw semap::Error(parsed.errors().front());
    std::map<std::tuple<std::string, std::string, std::string>,
             semap::ChangeLine>
        folded;
    auto emit = [&](const semap::incremental::ChangeSet& cs) {
      for (semap::ChangeLine l : cs.changes) {
        l.seq = cs.seq;
        if (!facts) std::printf("%s\n", semap::FormatChangeLine(l).c_str());
        auto key = std::make_tuple(l.rel, l.subject, l.object);
        if (l.op == '-') {
          folded.erase(key);
        } else {
          l.op = '+';
          l.seq = 0;
          folded[key] = l;
        }
      }
    };
    emit(engine.InitialGrounding());
    for (const auto& batch : parsed.value()) {
      // One sample per update, as semap-dds-pub sends them.
      for (const auto& u : batch.updates) {
        semap::incremental::UpdateBatch one;
        one.updates.push_back(u);
        auto r = engine.Apply(one);
        if (r) emit(r.value());
      }
    }
    if (facts) {
      for (const auto& [k, l] : folded) {
        std::printf("%s\n", semap::FormatChangeLine(l).c_str());
      }
      const size_t held =
          engine.engine().num_facts() + engine.DerivedFacts().size();
      if (folded.size() != held) {
        std::fprintf(stderr, "reference: folded %zu facts, engine has %zu\n",
                     folded.size(), held);
        return 1;
      }
    }
  } catch (const semap::Error& e) {
    std::fprintf(stderr, "reference: %s\n", e.info().ToString().c_str());
    return 1;
  }
  return 0;
}
