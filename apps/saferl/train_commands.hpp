#pragma once
// `saferl train` and `saferl eval`.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <saferl/core/communicator.hpp>

namespace saferl::cli {

struct TrainOptions {
  std::string env;  // empty: the config file's, else PointCircle
  std::string algo;
  std::optional<std::uint64_t> seed;
  std::optional<int> iterations;
  std::optional<std::int64_t> batch_size;
  std::vector<double> cost_limit;
  std::optional<int> threads;
  std::string out;
  std::string config_file;
  std::vector<std::string> set;
  std::string resume;
  bool quiet = false;
};
// under MPI every rank runs it; rank 0 prints and writes the run directory
int run_train(const TrainOptions& options, const Communicator& communicator);

struct EvalOptions {
  std::string run;
  int episodes = 10;
  bool deterministic = false;
  std::uint64_t seed = 12345;
};
int run_eval(const EvalOptions& options);

}  // namespace saferl::cli
