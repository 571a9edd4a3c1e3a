#pragma once
// The pieces every parallel pass in saferl shares: dealing n items out into contiguous parts as
// evenly as possible, and running independent work items on a few threads: parallel_for starts
// its threads for one call (for passes long beside a thread's start, as a batch's sampling),
// ThreadPool keeps them between calls (for many short passes, as one step of N environments).

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace saferl {

// The first item of part i when n items are dealt into `parts` contiguous parts, the first
// n % parts parts one item larger (part `parts` starts at n). Any n works, not only multiples.
inline Eigen::Index even_share_start(Eigen::Index n, Eigen::Index parts, Eigen::Index i) {
  const Eigen::Index base = n / parts, extra = n % parts;
  return i * base + std::min(i, extra);
}

// Runs work(item, worker) for every item in [0, count) on min(threads, count) threads, items
// taken in turn as threads free up; worker < threads names the thread (for per-thread scratch).
// With one thread it runs inline. The first exception a thread met is rethrown after all joined.
// Results must not depend on which thread runs which item: callers keep items independent.
template <class Work>
void parallel_for(std::size_t count, int threads, Work&& work) {
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), count);
  if (workers <= 1) {
    for (std::size_t i = 0; i < count; ++i) work(i, std::size_t{0});
    return;
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(workers);
  std::vector<std::thread> pool;
  pool.reserve(workers);
  for (std::size_t w = 0; w < workers; ++w)
    pool.emplace_back([&, w] {
      try {
        for (std::size_t i = next++; i < count; i = next++) work(i, w);
      } catch (...) {
        errors[w] = std::current_exception();
        next = count;  // the others stop taking items
      }
    });
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

// Threads kept for many parallel passes: run(count, work) has parallel_for's contract (every item
// once, work(item, worker) with worker < threads(), the caller's thread taking part as worker 0,
// the first exception rethrown after the pass) without starting threads at each call. One pass
// at a time: run() is not to be called from two threads at once, nor from inside work.
class ThreadPool {
 public:
  explicit ThreadPool(int threads) : threads_(std::max(threads, 1)) {
    for (int w = 1; w < threads_; ++w) workers_.emplace_back([this, w] { serve(static_cast<std::size_t>(w)); });
  }
  ~ThreadPool() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
  }
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  int threads() const { return threads_; }

  void run(std::size_t count, const std::function<void(std::size_t, std::size_t)>& work) {
    if (threads_ == 1 || count <= 1) {
      for (std::size_t i = 0; i < count; ++i) work(i, std::size_t{0});
      return;
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      work_ = &work;
      count_ = count;
      next_ = 0;
      error_ = nullptr;
      busy_ = workers_.size();
      ++pass_;
    }
    wake_.notify_all();
    take_items(0);
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return busy_ == 0; });
    work_ = nullptr;
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

 private:
  void serve(std::size_t worker) {
    std::uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stopping_ || pass_ != seen; });
        if (stopping_) return;
        seen = pass_;
      }
      take_items(worker);
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        --busy_;
      }
      done_.notify_one();
    }
  }

  void take_items(std::size_t worker) {
    try {
      for (std::size_t i = next_++; i < count_; i = next_++) (*work_)(i, worker);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
      next_ = count_;  // the others stop taking items
    }
  }

  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t, std::size_t)>* work_ = nullptr;
  std::size_t count_ = 0;
  std::atomic<std::size_t> next_{0};
  std::size_t busy_ = 0;
  std::uint64_t pass_ = 0;
  bool stopping_ = false;
  std::exception_ptr error_;
};

}  // namespace saferl
