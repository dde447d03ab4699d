// SPDX-License-Identifier: Apache-2.0
// semap-dds-tf-flood: writes N TFMessages on rt/tf at RATE messages a
// second (0: as fast as it can), as a ROS 2 node's tf2 broadcaster would
// (reliable, volatile, keep-last 100),
// each moving one of the given frames (child of `map`) a little; the last
// message of each frame lifts it to z = 5. Then waits for every
// acknowledgement and prints the count and the rate on stdout.
//   semap-dds-tf-flood N RATE FRAME... (inside scripts/netns.sh)
#include <chrono>
#include <thread>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "dds/client.h"

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: semap-dds-tf-flood N RATE FRAME...\n");
    return 2;
  }
  const long n = std::strtol(argv[1], nullptr, 10);
  const double rate = std::strtod(argv[2], nullptr);
  const std::vector<std::string> frames(argv + 3, argv + argc);
  semap::dds::RosPublisher pub(semap::dds::Endpoint{});
  if (!pub.WaitForSubscribers(20000)) {
    std::fprintf(stderr, "semap-dds-tf-flood: no rt/tf reader\n");
    return 1;
  }
  // Matching is seen by the writer first: give the reader time to learn of
  // this writer, or it drops what comes before (a volatile keep-last writer
  // then cannot resend more than its last 100).
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < n; ++i) {
    const size_t f = static_cast<size_t>(i) % frames.size();
    semap::dds::RosTransform t;
    t.parent = "map";
    t.child = frames[f];
    const bool last = i >= n - static_cast<long>(frames.size());
    t.xyz = {1.0 + 2.0 * static_cast<double>(f), 9.0 + 1e-6 * static_cast<double>(i % 1000),
             last ? 5.0 : 1.5};
    pub.PublishTf({t}, false);
    if (rate > 0) {  // paced against the start: no drift
      std::this_thread::sleep_until(
          start + std::chrono::duration<double>(static_cast<double>(i + 1) / rate));
    }
  }
  const double s = std::chrono::duration<double>(
                       std::chrono::steady_clock::now() - start)
                       .count();
  const bool acked = pub.WaitForAcks(60000);
  std::printf("%ld messages in %.3f s (%.0f/s)%s\n", n, s, static_cast<double>(n) / s,
              acked ? "" : ", not all acknowledged");
  return acked ? 0 : 1;
}
