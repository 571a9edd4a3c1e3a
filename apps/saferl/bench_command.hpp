#pragma once

#include <string>
#include <vector>

#include <saferl/core/communicator.hpp>

namespace saferl::cli {

struct BenchOptions {
  std::string env = "PointCircle";
  std::string algo = "cpo";
  std::vector<int> threads;  // empty: 1..hardware threads
  double seconds = 1.0;      // per speed measurement
  int iterations = 2;        // training iterations measured per thread count (after one warm-up)
  long long batch_size = 0;  // 0: the environment's default
  std::vector<std::string> set;
  std::string out;           // CSV of the results, if given
};

// under MPI every rank runs it: (a)-(c) are the ranks' rates summed, (d) a distributed iteration
int run_bench(const BenchOptions& options, const Communicator& communicator);

}  // namespace saferl::cli
