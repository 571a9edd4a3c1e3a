#pragma once
// `saferl train` and `saferl eval`.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <saferl/config/config.hpp>
#include <saferl/core/communicator.hpp>

namespace saferl::cli {

// Flags hold their text as given: they go through the config's key table like --set, so that a
// flag and its key are checked and written alike (numbers exactly, ranges named by the flag).
struct TrainOptions {
  std::optional<std::string> env;  // unset: the config file's, else PointCircle
  std::optional<std::string> algo;
  std::optional<std::string> seed;
  std::optional<std::string> iterations;
  std::optional<std::string> batch_size;
  std::vector<std::string> cost_limit;
  std::optional<std::string> threads;
  std::string out;
  std::string config_file;
  std::vector<std::string> set;
  std::string resume;
  bool quiet = false;
};
// what `train` resolves its config from (the --config file read, the flags, --set); not for --resume
ConfigSources train_config_sources(const TrainOptions& options);
// under MPI every rank runs it; rank 0 prints and writes the run directory
int run_train(const TrainOptions& options, const Communicator& communicator);

struct EvalOptions {
  std::string run;
  int episodes = 10;
  bool deterministic = false;
  std::uint64_t seed = 12345;
};
int run_eval(const EvalOptions& options);
// saferl export: the policy of `run` as a header (saferl/tools/export.hpp), written whole or not at all
int run_export(const std::string& run, const std::string& out, const std::string& name);

}  // namespace saferl::cli
