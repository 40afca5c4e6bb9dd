#pragma once
// Threads kept waiting for work, so that a parallel re-composite of a fraction of a millisecond
// does not pay for starting threads (tens of microseconds each on a loaded machine).

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace superz {

class WorkerPool {
 public:
  /** Keeps threads − 1 threads waiting; the caller of Run is the first worker. */
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return int(threads_.size()) + 1; }

  /** Runs job(i) for every i in [0, n) with n clamped to [1, size()], job(0) on the calling
   * thread, and returns when all have returned. `job` must not throw. Concurrent Runs take turns.
   */
  void Run(int n, const std::function<void(int)>& job);

  /** The process's pool, made on first use: as many threads as the hardware has, and at least 4
   * (idle ones cost nothing), so that a caller asking for a few workers gets them anywhere. */
  static WorkerPool& Shared();

 private:
  void Work(int index);

  std::mutex run_mutex_;  // one Run at a time
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* job_ = nullptr;
  int workers_ = 0;          // of this round, the caller included
  int pending_ = 0;          // workers of this round still running
  std::uint64_t round_ = 0;  // counts Runs, so that a worker runs each round once
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace superz
