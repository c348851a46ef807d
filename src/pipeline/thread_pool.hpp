// A fixed set of worker threads that run parallel loops. The calling thread
// takes part as worker 0, so a pool of N threads starts N - 1 of its own.
//
// A draw runs many short parallel loops (a million-triangle draw has hundreds
// of set-up windows and tile batches, each a few hundred microseconds), with
// short serial steps between them. Waking a sleeping thread costs tens of
// microseconds (more in a virtual machine), long enough for the caller to run
// a whole loop alone. So a worker that finishes a loop first spins a while on
// the job counter before it sleeps, and the caller spins a while for the last
// items before it sleeps; neither spins when the pool has more threads than
// the machine has cores (a spinning thread would then take a core from one
// with work).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tessera::pipeline {

class ThreadPool {
 public:
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threadCount() const { return int(workers_.size()) + 1; }

  // Calls fn(i, worker) for every i in [0, n), spread over the threads (worker
  // in [0, threadCount())), and returns when all calls have returned. Which
  // worker runs which i varies from run to run; callers make results
  // independent of it. Not reentrant.
  void parallelFor(uint32_t n, const std::function<void(uint32_t, int)>& fn);

 private:
  void workerLoop(int worker);
  void runItems(int worker);
  // Spins for up to the spin time while `waiting()` holds; whether it stopped holding.
  template <class Waiting> bool spinWhile(Waiting&& waiting) const;

  std::vector<std::thread> workers_;
  bool spin_ = false;  // the threads fit the machine's cores
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(uint32_t, int)>* job_ = nullptr;
  uint32_t jobSize_ = 0;
  uint32_t next_ = 0;  // next item to hand out (under mutex_)
  int sleepers_ = 0;   // workers waiting on wake_ (under mutex_)
  // Counts jobs, so a worker runs each job once; written under mutex_, read
  // without it by spinning workers.
  std::atomic<uint64_t> generation_{0};
  std::atomic<int> busy_{0};  // workers inside the current job
  std::atomic<bool> stop_{false};
};

}  // namespace tessera::pipeline
