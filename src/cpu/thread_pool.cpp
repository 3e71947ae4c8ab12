// ThreadPool implementation.
#include "cpu/thread_pool.hpp"

#include <algorithm>
#include <string>
#include <system_error>

#include "volren/error.hpp"

namespace volren::cpu {

ThreadPool::ThreadPool(int threads, const ThreadStarter& start) {
  int n = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  n = std::max(n, 1);
  workers_.reserve(static_cast<std::size_t>(n - 1));
  for (int i = 1; i < n; ++i) {
    try {
      if (start) {
        workers_.push_back(start([this] { worker_loop(); }));
      } else {
        workers_.emplace_back([this] { worker_loop(); });
      }
    } catch (const std::system_error& e) {
      // The constructor does not finish, so the destructor will not run: the workers started
      // so far wait on wake_ and must be stopped here, or destroying wake_ would wait for them
      // forever (and destroying a joinable std::thread aborts).
      stop_workers();
      throw Error(ErrorCategory::out_of_host_memory, "threads",
                  "cannot start worker thread " + std::to_string(i + 1) + " of " +
                      std::to_string(n) + " (" + e.code().message() +
                      "); the system has no resources for more threads, ask for fewer");
    }
  }
}

ThreadPool::~ThreadPool() { stop_workers(); }

void ThreadPool::stop_workers() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
  workers_.clear();
}

void ThreadPool::run_chunk() {
  for (;;) {
    const std::size_t i = next_.fetch_add(1, std::memory_order_relaxed);
    if (i >= job_size_) return;
    try {
      (*job_)(i);
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (!error_) error_ = std::current_exception();
      next_.store(job_size_);  // stop handing out work
    }
  }
}

void ThreadPool::worker_loop() {
  std::uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    run_chunk();
    {
      std::lock_guard lock(mutex_);
      ++finished_;
    }
    done_.notify_all();
  }
}

void ThreadPool::parallel_for(std::size_t n, const std::function<void(std::size_t)>& fn) {
  if (n == 0) return;
  {
    std::lock_guard lock(mutex_);
    job_ = &fn;
    job_size_ = n;
    next_.store(0);
    error_ = nullptr;
    finished_ = 0;
    ++generation_;
  }
  wake_.notify_all();
  run_chunk();
  {
    std::unique_lock lock(mutex_);
    // Every worker takes part in every generation, so none can still be
    // reading job_ when the next parallel_for replaces it.
    done_.wait(lock, [&] { return finished_ == workers_.size(); });
    job_ = nullptr;
  }
  if (error_) std::rethrow_exception(error_);
}

}  // namespace volren::cpu
