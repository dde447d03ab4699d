// SPDX-License-Identifier: Apache-2.0
// semap-dds-query: asks semapd one one-shot query over DDS (QueryRequest /
// QueryReply) with the options of `semap query` (pair queries), and prints
// the rows as `semap query --json` does. A reply with ok=false prints the
// daemon's message on stderr and exits 3; no reply in --timeout-ms exits 4.
// Run it inside scripts/netns.sh.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "core/common/error.h"
#include "core/query/query.h"
#include "dds/client.h"

int main(int argc, char** argv) {
  CLI::App app{"semap-dds-query: one-shot query to semapd over DDS"};
  semap::dds::Endpoint ep;
  semap::dds::QueryRequestValues q;
  std::string geometry;
  double range = 0, gap = 0, min = 0, max = 0;
  uint64_t limit = 0;
  int timeout_ms = 10000;
  int repeat = 1;
  app.add_option("--domain", ep.domain, "DDS domain id");
  app.add_option("--topic-prefix", ep.topic_prefix, "prefix of semap's topics");
  app.add_option("--test", q.test, "test (as semap query --test)");
  app.add_option("--subject", q.subject, "class, instance, a,b,... or *");
  app.add_option("--object", q.object, "as --subject");
  app.add_option("--subject-geometry", q.subject_geometry, "geometry kind");
  app.add_option("--object-geometry", q.object_geometry, "geometry kind");
  app.add_option("--geometry", geometry, "geometry kind of both sides");
  auto* o_range = app.add_option("--range", range, "range in metres");
  auto* o_gap = app.add_option("--gap", gap, "largest vertical gap of `on`");
  auto* o_min = app.add_option("--min", min, "keep facts with value >= V");
  auto* o_max = app.add_option("--max", max, "keep facts with value <= V");
  app.add_option("--mode", q.mode, "strict or relaxed");
  app.add_flag("--per-link", q.per_link, "test link by link");
  app.add_option("--sort", q.sort, "asc, desc or none");
  auto* o_limit = app.add_option("--limit", limit, "at most N facts");
  app.add_option("--timeout-ms", timeout_ms, "wait for semapd and the reply");
  app.add_option("--repeat", repeat, "ask the same query N times (prints the last)");
  CLI11_PARSE(app, argc, argv);
  if (!geometry.empty()) {
    if (q.subject_geometry.empty()) q.subject_geometry = geometry;
    if (q.object_geometry.empty()) q.object_geometry = geometry;
  }
  if (*o_range) q.range = range;
  if (*o_gap) q.gap = gap;
  if (*o_min) q.min_value = min;
  if (*o_max) q.max_value = max;
  if (*o_limit) q.limit = limit;

  try {
    semap::dds::QueryClient client(ep);
    if (!client.WaitForDaemon(timeout_ms)) {
      std::fprintf(stderr, "semap-dds-query: semapd not found\n");
      return 4;
    }
    std::optional<semap::dds::QueryAnswer> a;
    for (int i = 0; i < std::max(repeat, 1); ++i) {
      a = client.Ask(q, timeout_ms);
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
    for (const auto& r : a->rows) {
      out += semap::FormatQueryLine(q.test, r.subject, r.object, r.value,
                                    r.label);
      out += '\n';
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
  } catch (const semap::Error& e) {
    std::fprintf(stderr, "semap-dds-query: %s\n", e.info().ToString().c_str());
    return 1;
  }
  return 0;
}
