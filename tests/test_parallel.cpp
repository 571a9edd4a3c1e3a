// The shared parallel pieces: even shares of any n, and parallel_for and ThreadPool running every
// item exactly once on any thread count and passing a thread's exception on.

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include <saferl/core/parallel.hpp>

namespace saferl {
namespace {

TEST(EvenShare, PartsAreContiguousAndDifferByAtMostOne) {
  for (Eigen::Index n : {0, 1, 7, 8, 1001, 50000})
    for (Eigen::Index parts : {1, 2, 3, 8}) {
      EXPECT_EQ(even_share_start(n, parts, 0), 0);
      EXPECT_EQ(even_share_start(n, parts, parts), n);
      for (Eigen::Index i = 0; i < parts; ++i) {
        const Eigen::Index size = even_share_start(n, parts, i + 1) - even_share_start(n, parts, i);
        EXPECT_TRUE(size == n / parts || size == n / parts + 1) << n << " " << parts << " " << i;
      }
    }
}

TEST(ParallelFor, RunsEveryItemOnceOnAnyThreadCount) {
  for (int threads : {1, 2, 3, 16}) {
    std::vector<std::atomic<int>> runs(37);
    std::atomic<std::size_t> max_worker{0};
    parallel_for(runs.size(), threads, [&](std::size_t i, std::size_t worker) {
      ++runs[i];
      std::size_t seen = max_worker.load();
      while (worker > seen && !max_worker.compare_exchange_weak(seen, worker)) {
      }
    });
    for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
    EXPECT_LT(max_worker.load(), static_cast<std::size_t>(threads));
  }
}

TEST(ParallelFor, PassesAnExceptionOn) {
  for (int threads : {1, 2}) {
    EXPECT_THROW(parallel_for(10, threads,
                              [](std::size_t i, std::size_t) {
                                if (i == 5) throw std::runtime_error("item 5");
                              }),
                 std::runtime_error);
  }
}

// Tests the kept threads over many passes (as many steps of a vector environment): every item once
// per pass, worker indices below the thread count, a pass after a pass's exception whole again.
TEST(ThreadPool, RunsEveryItemOncePerPassAndSurvivesAnException) {
  for (int threads : {1, 2, 3, 8}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (std::size_t count : {0u, 1u, 2u, 5u, 37u}) {
      for (int pass = 0; pass < 200; ++pass) {
        std::vector<std::atomic<int>> runs(count);
        std::atomic<bool> worker_in_range{true};
        pool.run(count, [&](std::size_t i, std::size_t worker) {
          ++runs[i];
          if (worker >= static_cast<std::size_t>(threads)) worker_in_range = false;
        });
        for (const auto& r : runs) ASSERT_EQ(r.load(), 1) << threads << " " << count << " " << pass;
        ASSERT_TRUE(worker_in_range.load());
      }
    }
    EXPECT_THROW(pool.run(10, [](std::size_t i, std::size_t) { if (i == 5) throw std::runtime_error("item 5"); }),
                 std::runtime_error);
    std::atomic<int> after{0};
    pool.run(10, [&](std::size_t, std::size_t) { ++after; });
    EXPECT_EQ(after.load(), 10);
  }
}

}  // namespace
}  // namespace saferl
