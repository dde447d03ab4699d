// SPDX-License-Identifier: Apache-2.0
// semap-dds-query: asks semapd one one-shot query over DDS (QueryRequest /
// QueryReply) with the options of `semap query`, and prints the rows as
// `semap query --json` does; with --why FACT it prints the explanation as
// `semap why --json` does (exit 1 when the fact does not hold); with
// --history JSON the fact intervals of a semapd with --store, as `semap
// history --json` prints them. A reply
// with ok=false prints the daemon's message on stderr and exits 3; no reply
// in --timeout-ms exits 4. With --security DIR --identity NAME it joins a
// secured domain as NAME.
// Run it inside scripts/netns.sh.
#include <cstdio>
#include <initializer_list>
#include <string>
#include <utility>

#include <CLI/CLI.hpp>

#include "core/common/error.h"
#include "core/query/query.h"
#include "core/query/query_options.h"
#include "examples/dds/endpoint_flags.h"
#include "dds/client.h"

int main(int argc, char** argv) {
  CLI::App app{"semap-dds-query: one-shot query to semapd over DDS"};
  semap::dds::Endpoint ep;
  semap::QueryOptions q;
  int timeout_ms = 10000;
  int repeat = 1;
  semap::examples::AddEndpointFlags(app, ep);
  // The options of `semap query`, as text: semapd parses them.
  for (auto [flag, field] : std::initializer_list<std::pair<const char*, std::string*>>{
           {"--test", &q.test}, {"--subject", &q.subject}, {"--object", &q.object},
           {"--subject-geometry", &q.subject_geometry},
           {"--object-geometry", &q.object_geometry}, {"--geometry", &q.geometry},
           {"--range", &q.range}, {"--gap", &q.gap}, {"--mode", &q.mode},
           {"--model", &q.model}, {"--scale", &q.scale}, {"--frame", &q.frame},
           {"--sort", &q.sort}, {"--min", &q.min}, {"--max", &q.max},
           {"--limit", &q.limit}, {"--nearest-to", &q.nearest_to}, {"--k", &q.k}}) {
    app.add_option(flag, *field, std::string("as semap query ") + flag);
  }
  app.add_flag("--per-link", q.per_link, "test link by link");
  std::string why;
  app.add_option("--why", why, "explain a fact (as semap why) instead of a query");
  std::string history;
  app.add_option("--history", history,
                 "fact intervals (semapd --store): a JSON object of semap "
                 "history's options, e.g. {\"rel\": \"on\", \"last\": true}");
  app.add_option("--timeout-ms", timeout_ms, "wait for semapd and the reply");
  app.add_option("--repeat", repeat, "ask the same query N times (prints the last)");
  CLI11_PARSE(app, argc, argv);

  try {
    semap::dds::QueryClient client(ep);
    if (!client.WaitForDaemon(timeout_ms)) {
      std::fprintf(stderr, "semap-dds-query: semapd not found\n");
      return 4;
    }
    std::optional<semap::dds::QueryAnswer> a;
    for (int i = 0; i < std::max(repeat, 1); ++i) {
      a = !history.empty() ? client.History(history, timeout_ms)
          : why.empty()    ? client.Ask(q, timeout_ms)
                           : client.Why(why, timeout_ms);
      if (!a) {
        std::fprintf(stderr, "semap-dds-query: no reply in %d ms\n", timeout_ms);
        return 4;
      }
    }
    if (!a->ok) {
      std::fprintf(stderr, "semap-dds-query: error: %s\n", a->error.c_str());
      return 3;
    }
    std::string out;
    if (!why.empty()) out = a->explanation + "\n";
    if (!history.empty()) out = a->intervals;
    for (const auto& r : a->rows) {
      out += q.nearest_to.empty()
                 ? semap::FormatQueryLine(q.test, r.subject, r.object, r.value,
                                          r.label)
                 : semap::FormatNeighborLine(r.subject, r.value.value_or(0.0));
      out += '\n';
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
    if (!why.empty() && !a->holds) return 1;  // as semap why
  } catch (const semap::Error& e) {
    std::fprintf(stderr, "semap-dds-query: %s\n", e.info().ToString().c_str());
    return 1;
  }
  return 0;
}
