#pragma once
// `saferl train` and `saferl eval`.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <saferl/config/config.hpp>
#include <saferl/core/communicator.hpp>

namespace saferl::cli {

// train's named flags: each sets one config key, its help the key's (config_key_help), and goes
// through the key table like --set, so that a flag and its key are checked and written alike
// (numbers exactly, ranges named by the flag)
struct NamedFlag {
  const char* flag;
  const char* key;
  bool list;       // several values (--cost-limit 5 10), one per cost
  bool on_resume;  // may come with --resume (a run's target and thread count may change)
  const char* note;  // added to the key's help
};
inline constexpr NamedFlag kTrainFlags[] = {
    {"--env", "env", false, false, " (default PointCircle)"},
    {"--algo", "algo", false, false, " (default cpo)"},
    {"--seed", "seed", false, false, ""},
    {"--iterations", "iterations", false, true, ""},
    {"--batch-size", "batch_size", false, false, ""},
    {"--cost-limit", "cost_limit", true, false, " (one per constrained cost)"},
    {"--threads", "threads", false, true, ""},
};

struct TrainOptions {
  std::map<std::string, std::vector<std::string>> flags;  // by key: the values given (none: unset)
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
