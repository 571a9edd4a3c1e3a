#pragma once
// The two pieces every parallel pass in saferl shares: dealing n items out into contiguous parts
// as evenly as possible, and running independent work items on a few threads.

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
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

}  // namespace saferl
