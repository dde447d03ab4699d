// SPDX-License-Identifier: Apache-2.0
// semap-dds-sub: prints semapd's change stream as JSON lines (the format of
// `semap replay`), or with --facts the current fact set a late joiner
// receives (transient-local), as `+` lines with seq 0. Stops on SIGINT /
// SIGTERM, after --idle-ms without data, or once the daemon's Status reached
// --until-seq (and --until-rejected) and the stream went quiet. The final
// Status goes to stderr. With --security DIR --identity NAME it joins a
// secured domain as NAME. Run it inside scripts/netns.sh.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/common/error.h"
#include "core/query/relation_spec.h"
#include "examples/dds/endpoint_flags.h"
#include "dds/client.h"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"semap-dds-sub: prints semapd's relation changes"};
  semap::dds::Endpoint ep;
  bool facts = false;
  int64_t idle_ms = 0;
  int64_t until_seq = -1;
  int64_t until_rejected = -1;
  int wait_ms = 10000;
  semap::examples::AddEndpointFlags(app, ep);
  app.add_flag("--facts", facts, "print the current fact set and exit");
  app.add_option("--idle-ms", idle_ms, "exit after this long without data");
  app.add_option("--until-seq", until_seq, "exit once Status.seq reached N");
  app.add_option("--until-rejected", until_rejected,
                 "... and Status.rejected reached R");
  app.add_option("--wait-ms", wait_ms, "how long to wait for semapd");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);

  try {
    if (facts) {
      semap::dds::FactSubscriber sub(ep);
      const int64_t quiet = idle_ms > 0 ? idle_ms : 500;
      const int64_t start = NowMs();
      int64_t last = NowMs();
      bool any = false;
      while (!g_stop.load()) {
        if (sub.Update(20000) > 0) {
          any = true;
          last = NowMs();
        }
        if (any && NowMs() - last > quiet) break;
        if (!any && NowMs() - start > wait_ms) break;
      }
      for (const auto& [key, line] : sub.facts()) {
        semap::ChangeLine l = line;
        l.seq = 0;
        std::printf("%s\n", semap::FormatChangeLine(l).c_str());
      }
      return 0;
    }
    semap::dds::ChangeSubscriber sub(ep);
    int64_t last = NowMs();
    int64_t reached_at = -1;
    while (!g_stop.load()) {
      std::vector<semap::ChangeLine> lines = sub.Take(20000);
      for (const semap::ChangeLine& l : lines) {
        std::printf("%s\n", semap::FormatChangeLine(l).c_str());
      }
      if (!lines.empty()) {
        std::fflush(stdout);
        last = NowMs();
      }
      if (until_seq >= 0 && reached_at < 0) {
        const auto st = sub.Status();
        if (st && static_cast<int64_t>(st->seq) >= until_seq &&
            static_cast<int64_t>(st->rejected) >= until_rejected) {
          reached_at = NowMs();
        }
      }
      // Changes and Status travel on different writers: drain a little
      // after the Status said we are done.
      if (reached_at >= 0 && NowMs() - std::max(reached_at, last) > 200) break;
      if (idle_ms > 0 && NowMs() - last > idle_ms) break;
    }
    if (const auto st = sub.Status()) {
      std::fprintf(stderr,
                   "{\"status\": {\"seq\": %llu, \"applied\": %llu, "
                   "\"rejected\": %llu, \"ignored\": %llu}}\n",
                   static_cast<unsigned long long>(st->seq),
                   static_cast<unsigned long long>(st->applied),
                   static_cast<unsigned long long>(st->rejected),
                   static_cast<unsigned long long>(st->ignored));
      if (!st->last_error.empty()) {
        std::fprintf(stderr, "last_error: %s\n", st->last_error.c_str());
      }
    }
  } catch (const semap::Error& e) {
    std::fprintf(stderr, "semap-dds-sub: %s\n", e.info().ToString().c_str());
    return 1;
  }
  return 0;
}
