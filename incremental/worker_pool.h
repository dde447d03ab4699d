// SPDX-License-Identifier: Apache-2.0
// WorkerPool: a fixed set of threads that run one index range at a time
// (ForEach), the caller's thread taking part. The engine's narrow phase uses
// it for large passes (the initial grounding, a spec added, a batch that
// moves many objects); small batches stay on the caller's thread.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>

namespace semap::incremental {

/**
 * Threads for ForEach. Not copyable; ForEach is not reentrant and is called
 * from one thread at a time.
 */
class WorkerPool {
 public:
  /** `threads` in all, the caller's included: 1 runs everything inline. */
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return threads_; }

  /**
   * Calls fn(begin, end) over disjoint chunks of [0, n) of at most `grain`
   * indices, on every thread, and returns when all are done. fn must not
   * throw (catch inside and report through your own state).
   */
  void ForEach(size_t n, size_t grain,
               const std::function<void(size_t, size_t)>& fn);

  /** SEMAP_THREADS when set (1 to 64), else the hardware's threads (at most
   * 8). */
  static int DefaultThreads();

 private:
  struct Shared;
  int threads_;
  std::unique_ptr<Shared> shared_;
};

}  // namespace semap::incremental
