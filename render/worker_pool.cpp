#include "render/worker_pool.h"

#include <algorithm>

namespace superz {

WorkerPool::WorkerPool(int threads) {
  for (int i = 1; i < std::max(1, threads); ++i) threads_.emplace_back([this, i] { Work(i); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void WorkerPool::Work(int index) {
  std::uint64_t seen = 0;
  for (;;) {
    const std::function<void(int)>* job;
    {
      std::unique_lock lock(mutex_);
      start_.wait(lock, [&] { return stop_ || round_ != seen; });
      if (stop_) return;
      seen = round_;
      if (index >= workers_) continue;
      job = job_;
    }
    (*job)(index);
    std::lock_guard lock(mutex_);
    if (--pending_ == 0) done_.notify_one();
  }
}

void WorkerPool::Run(int n, const std::function<void(int)>& job) {
  n = std::clamp(n, 1, size());
  std::lock_guard turn(run_mutex_);
  if (n > 1) {
    {
      std::lock_guard lock(mutex_);
      job_ = &job;
      workers_ = n;
      pending_ = n - 1;
      ++round_;
    }
    start_.notify_all();
  }
  job(0);
  if (n > 1) {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return pending_ == 0; });
  }
}

WorkerPool& WorkerPool::Shared() {
  static WorkerPool pool(int(std::max(4u, std::thread::hardware_concurrency())));
  return pool;
}

}  // namespace superz
