#include "pipeline/thread_pool.hpp"

#include <chrono>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace tessera::pipeline {

namespace {
// Longer than the serial steps between a draw's loops, short against a frame.
constexpr auto kSpinTime = std::chrono::microseconds(200);

void relax() {
#if defined(__SSE2__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}
}  // namespace

ThreadPool::ThreadPool(int threads) {
  spin_ = unsigned(threads) <= std::thread::hardware_concurrency();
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

template <class Waiting> bool ThreadPool::spinWhile(Waiting&& waiting) const {
  if (!spin_) return !waiting();
  const auto end = std::chrono::steady_clock::now() + kSpinTime;
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (!waiting()) return true;
      relax();
    }
    if (std::chrono::steady_clock::now() >= end) return !waiting();
  }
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
    spinWhile([&] { return generation_.load(std::memory_order_acquire) == seen && !stop_.load(); });
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (generation_ == seen && !stop_) {
        ++sleepers_;
        wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
        --sleepers_;
      }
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
  bool sleeping;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    jobSize_ = n;
    next_ = 0;
    ++generation_;
    // A worker counts itself asleep under the lock after seeing no new job,
    // so one that is not counted here sees this job before it waits.
    sleeping = sleepers_ > 0;
  }
  if (sleeping) wake_.notify_all();
  runItems(0);
  // Every item has been handed out; wait for the workers still running one.
  // A worker that wakes late finds no items left and leaves at once.
  spinWhile([&] { return busy_.load(std::memory_order_acquire) != 0; });
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return busy_ == 0; });
  job_ = nullptr;
}

}  // namespace tessera::pipeline
