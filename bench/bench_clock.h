// SPDX-License-Identifier: Apache-2.0
// The clocks the benchmarks time their baselines and counters with.
#pragma once

#include <time.h>

namespace semap::bench {

/** CPU time of the calling thread, in nanoseconds. */
inline double ThreadCpuNs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
}

/** CPU time of the whole process (every thread), in nanoseconds. */
inline double ProcessCpuNs() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
}

/** Monotonic wall time, in nanoseconds. */
inline double WallNs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
}

}  // namespace semap::bench
