// SPDX-License-Identifier: Apache-2.0
// semap-dds-bench: end-to-end figures of semapd (DESIGN section 6), against
// a running daemon on the office scene (bench/dds/run_dds_bench.sh starts
// it in a private network namespace):
//   latency     pose published -> its relation change received (p50/p99),
//               beside a plain DDS ping-pong of a same-size PoseUpdate
//               through the daemon's echo, in the same run;
//   throughput  pose updates/s sustained through semapd until its Status
//               counts them applied, and the samples lost.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/common/error.h"
#include "dds/client.h"

namespace {

using semap::dds::MonotonicNanoseconds;

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(p * v.size()));
  return v[i];
}

void Report(const char* what, const std::vector<double>& us, int timeouts) {
  std::printf("%-34s n=%zu p50=%.1f us p99=%.1f us max=%.1f us timeouts=%d\n",
              what, us.size(), Percentile(us, 0.5), Percentile(us, 0.99),
              us.empty() ? NAN : *std::max_element(us.begin(), us.end()),
              timeouts);
}

const std::array<double, 4> kMugQuat{0, 0, -0.408337, 0.912831};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"semap-dds-bench: semapd end-to-end latency and throughput"};
  semap::dds::Endpoint ep;
  std::string mode = "latency";
  int n = 2000;
  app.add_option("--topic-prefix", ep.topic_prefix, "prefix of semap's topics");
  app.add_option("--mode", mode, "latency | throughput");
  app.add_option("-n", n, "samples");
  CLI11_PARSE(app, argc, argv);
  try {
    semap::dds::UpdatePublisher pub(ep);
    semap::dds::ChangeSubscriber sub(ep);
    if (!pub.WaitForDaemon(10000) || !sub.WaitForDaemon(10000)) {
      std::fprintf(stderr, "semap-dds-bench: semapd not found\n");
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    sub.Take(0);
    if (mode == "latency") {
      semap::dds::Pinger ping(ep);
      if (!ping.WaitForDaemon(10000)) return 1;
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      std::vector<double> rtt, e2e;
      int rtt_to = 0, e2e_to = 0;
      const int warm = 200;
      for (int i = 0; i < n + warm; ++i) {
        auto r = ping.RoundTrip(1000000);
        if (!r) ++rtt_to;
        else if (i >= warm) rtt.push_back(*r);
      }
      // The mug goes up (mug_on_table stops) and down (starts) in turn:
      // every pose gives changes; time to the first one of its batch.
      for (int i = 0; i < n + warm; ++i) {
        const double z = (i % 2 == 0) ? 1.05 : 0.75;
        const int64_t t0 = MonotonicNanoseconds();
        pub.PublishPose("mug_fig11", {1.2174, 1.4598, z}, kMugQuat);
        bool got = false;
        while (!got && MonotonicNanoseconds() - t0 < 1000000000) {
          got = !sub.Take(100000).empty();
        }
        const double us = (MonotonicNanoseconds() - t0) / 1e3;
        if (!got) ++e2e_to;
        else if (i >= warm) e2e.push_back(us);
        // Drain the rest of this batch's lines.
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        sub.Take(0);
      }
      Report("ping-pong RTT (PoseUpdate echo)", rtt, rtt_to);
      Report("pose -> change received", e2e, e2e_to);
      std::printf("ratio e2e/rtt p50 = %.2f\n",
                  Percentile(e2e, 0.5) / Percentile(rtt, 0.5));
    } else {
      std::optional<semap::dds::DaemonStatus> st0;
      for (int k = 0; k < 100 && !st0; ++k) {
        sub.Take(10000);
        st0 = sub.Status();
      }
      const uint64_t applied0 = st0 ? st0->applied : 0;
      const int64_t t0 = MonotonicNanoseconds();
      // Small moves of the mug on the desk: engine work without changes.
      for (int i = 0; i < n; ++i) {
        const double dx = 0.001 * (i % 10);
        pub.PublishPose("mug_fig11", {1.2174 + dx, 1.4598, 0.75}, kMugQuat);
      }
      const int64_t t_written = MonotonicNanoseconds();
      uint64_t applied = applied0;
      int64_t t_done = t_written;
      while (MonotonicNanoseconds() - t_written < 30000000000LL) {
        sub.Take(1000);
        if (auto st = sub.Status()) {
          applied = st->applied;
          if (applied - applied0 >= static_cast<uint64_t>(n)) {
            t_done = MonotonicNanoseconds();
            break;
          }
        }
        t_done = MonotonicNanoseconds();
      }
      const uint64_t got = applied - applied0;
      std::printf("throughput: %d poses written in %.3f s (%.0f/s), applied "
                  "%llu in %.3f s: %.0f poses/s, lost %lld\n",
                  n, (t_written - t0) / 1e9, n / ((t_written - t0) / 1e9),
                  static_cast<unsigned long long>(got), (t_done - t0) / 1e9,
                  got / ((t_done - t0) / 1e9),
                  static_cast<long long>(n) - static_cast<long long>(got));
    }
  } catch (const semap::Error& e) {
    std::fprintf(stderr, "semap-dds-bench: %s\n", e.info().ToString().c_str());
    return 1;
  }
  return 0;
}
