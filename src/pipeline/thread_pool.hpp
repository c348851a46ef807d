// A fixed set of worker threads that run parallel loops. The calling thread
// takes part as worker 0, so a pool of N threads starts N - 1 of its own.
#pragma once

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

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(uint32_t, int)>* job_ = nullptr;
  uint32_t jobSize_ = 0;
  uint32_t next_ = 0;        // next item to hand out (under mutex_)
  int busy_ = 0;             // workers inside the current job
  uint64_t generation_ = 0;  // counts jobs, so a worker runs each job once
  bool stop_ = false;
};

}  // namespace tessera::pipeline
