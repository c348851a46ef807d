#include "pipeline/thread_pool.hpp"

namespace tessera::pipeline {

ThreadPool::ThreadPool(int threads) {
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this, i] { workerLoop(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::runItems(int worker) {
  for (;;) {
    uint32_t i;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (next_ >= jobSize_) return;
      i = next_++;
    }
    (*job_)(i, worker);
  }
}

void ThreadPool::workerLoop(int worker) {
  uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      ++busy_;
    }
    runItems(worker);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
    }
    done_.notify_all();
  }
}

void ThreadPool::parallelFor(uint32_t n, const std::function<void(uint32_t, int)>& fn) {
  if (workers_.empty() || n <= 1) {
    for (uint32_t i = 0; i < n; ++i) fn(i, 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    jobSize_ = n;
    next_ = 0;
    ++generation_;
  }
  wake_.notify_all();
  runItems(0);
  std::unique_lock<std::mutex> lock(mutex_);
  // Every item has been handed out; wait for the workers still running one.
  // A worker that wakes late finds no items left and leaves at once.
  done_.wait(lock, [&] { return busy_ == 0; });
  job_ = nullptr;
}

}  // namespace tessera::pipeline
