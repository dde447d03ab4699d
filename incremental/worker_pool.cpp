// SPDX-License-Identifier: Apache-2.0
#include "incremental/worker_pool.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace semap::incremental {

struct WorkerPool::Shared {
  std::mutex mutex;
  std::condition_variable work;  // a new generation, or stop
  std::condition_variable done;  // a worker finished its share
  uint64_t generation = 0;
  bool stop = false;
  int busy = 0;  // workers still in the current generation
  // The current range.
  const std::function<void(size_t, size_t)>* fn = nullptr;
  size_t n = 0;
  size_t grain = 1;
  std::atomic<size_t> next{0};
  std::vector<std::jthread> workers;

  void RunChunks() {
    for (;;) {
      const size_t begin = next.fetch_add(grain, std::memory_order_relaxed);
      if (begin >= n) return;
      (*fn)(begin, std::min(n, begin + grain));
    }
  }

  void Worker() {
    uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex);
        work.wait(lock, [&] { return stop || generation != seen; });
        if (stop) return;
        seen = generation;
      }
      RunChunks();
      std::lock_guard<std::mutex> lock(mutex);
      if (--busy == 0) done.notify_one();
    }
  }
};

WorkerPool::WorkerPool(int threads)
    : threads_(std::max(1, threads)), shared_(std::make_unique<Shared>()) {
  for (int i = 1; i < threads_; ++i) {
    shared_->workers.emplace_back([s = shared_.get()] { s->Worker(); });
  }
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(shared_->mutex);
    shared_->stop = true;
  }
  shared_->work.notify_all();
  shared_->workers.clear();  // joins
}

void WorkerPool::ForEach(size_t n, size_t grain,
                         const std::function<void(size_t, size_t)>& fn) {
  if (n == 0) return;
  grain = std::max<size_t>(1, grain);
  if (threads_ == 1 || n <= grain) {
    fn(0, n);
    return;
  }
  Shared& s = *shared_;
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    s.fn = &fn;
    s.n = n;
    s.grain = grain;
    s.next.store(0, std::memory_order_relaxed);
    s.busy = threads_ - 1;
    ++s.generation;
  }
  s.work.notify_all();
  s.RunChunks();
  std::unique_lock<std::mutex> lock(s.mutex);
  s.done.wait(lock, [&] { return s.busy == 0; });
  s.fn = nullptr;
}

int WorkerPool::DefaultThreads() {
  if (const char* env = std::getenv("SEMAP_THREADS")) {
    char* end = nullptr;
    const long v = std::strtol(env, &end, 10);
    if (end != env && *end == '\0' && v >= 1 && v <= 64) {
      return static_cast<int>(v);
    }
  }
  const unsigned hw = std::thread::hardware_concurrency();
  return static_cast<int>(std::clamp(hw == 0 ? 1u : hw, 1u, 8u));
}

}  // namespace semap::incremental
