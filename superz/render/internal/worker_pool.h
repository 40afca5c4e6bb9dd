#pragma once
// Threads kept waiting for work, so that a parallel re-composite of a fraction of a millisecond
// does not pay for starting threads (tens of microseconds each on a loaded machine). Each worker
// waits on its own semaphore, so a round wakes only the workers it uses (waking all of them to let
// most go back to sleep cost a round of two threads some 20 to 40 µs on a 2-core machine), and the
// caller, which has its own share to do, spins briefly for the others before it sleeps.

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <semaphore>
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
  // start_[i - 1] lets worker i run job_ once (or return, once stop_ is set).
  std::vector<std::unique_ptr<std::binary_semaphore>> start_;
  // Workers of this round still running; a sleeping caller waits on it.
  std::atomic<int> pending_{0};
  const std::function<void(int)>* job_ = nullptr;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace superz
