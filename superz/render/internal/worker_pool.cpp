#include "superz/render/internal/worker_pool.h"

#include <algorithm>
#include <chrono>

namespace superz {
namespace {

// How long the caller spins for the other workers of a round before it sleeps: about the length
// of a short round, far less than a frame.
constexpr auto kCallerSpin = std::chrono::microseconds(100);

}  // namespace

WorkerPool::WorkerPool(int threads) {
  for (int i = 1; i < std::max(1, threads); ++i)
    start_.push_back(std::make_unique<std::binary_semaphore>(0));
  for (int i = 1; i < std::max(1, threads); ++i) threads_.emplace_back([this, i] { Work(i); });
}

WorkerPool::~WorkerPool() {
  stop_ = true;  // published to each worker by the release of its semaphore
  for (auto& s : start_) s->release();
  for (std::thread& t : threads_) t.join();
}

void WorkerPool::Work(int index) {
  for (;;) {
    start_[index - 1]->acquire();
    if (stop_) return;
    (*job_)(index);
    // The last one out wakes the caller if it sleeps. The notify holds no state, so one that comes
    // late, after the caller saw 0 and went on to another round, only wakes it to check again.
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) pending_.notify_one();
  }
}

void WorkerPool::Run(int n, const std::function<void(int)>& job) {
  n = std::clamp(n, 1, size());
  std::lock_guard turn(run_mutex_);
  if (n == 1) {
    job(0);
    return;
  }
  job_ = &job;
  pending_.store(n - 1, std::memory_order_relaxed);
  for (int i = 1; i < n; ++i) start_[i - 1]->release();
  job(0);
  const auto until = std::chrono::steady_clock::now() + kCallerSpin;
  while (pending_.load(std::memory_order_acquire) != 0 && std::chrono::steady_clock::now() < until)
    std::this_thread::yield();  // to a woken worker the scheduler put on this core
  // Then sleep until the count is 0 (a wait on a value that has already changed returns at once).
  for (int left; (left = pending_.load(std::memory_order_acquire)) != 0;) pending_.wait(left);
}

WorkerPool& WorkerPool::Shared() {
  static WorkerPool pool(int(std::max(4u, std::thread::hardware_concurrency())));
  return pool;
}

}  // namespace superz
