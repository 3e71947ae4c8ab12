// A fixed pool of worker threads running index-parallel loops.
//
// parallel_for(n, fn) calls fn(i) once for every i in [0, n), spread over the
// workers and the calling thread, and returns when all calls are done. Which
// thread runs which index varies, so callers must make each fn(i) independent
// (the renderer writes disjoint pixels); the result then does not depend on the
// thread count.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace volren::cpu {

class ThreadPool {
 public:
  /// Starts a thread running its argument; the default constructs a std::thread. Tests pass one
  /// that fails, as pthread_create does when the process runs out of threads or memory.
  using ThreadStarter = std::function<std::thread(std::function<void()>)>;

  /// `threads` = total threads including the caller; 0 = hardware concurrency. A worker that
  /// cannot be started throws Error(out_of_host_memory, "threads") after the workers already
  /// started have been stopped and joined.
  explicit ThreadPool(int threads, const ThreadStarter& start = {});
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }
  void parallel_for(std::size_t n, const std::function<void(std::size_t)>& fn);

 private:
  void worker_loop();
  void run_chunk();
  /// Wakes every worker to return and joins it.
  void stop_workers();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t job_size_ = 0;
  std::atomic<std::size_t> next_{0};
  std::uint64_t generation_ = 0;
  std::size_t finished_ = 0;  ///< workers done with the current generation
  bool stop_ = false;
  std::exception_ptr error_;
  // Last, so it is destroyed first: the condition variables above must outlive every worker
  // waiting on them.
  std::vector<std::thread> workers_;
};

}  // namespace volren::cpu
