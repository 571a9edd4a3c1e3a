// The shared parallel pieces: even shares of any n, and parallel_for running every item exactly
// once on any thread count and passing a thread's exception on.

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

}  // namespace
}  // namespace saferl
