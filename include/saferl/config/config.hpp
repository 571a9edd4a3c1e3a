#pragma once
// Training configuration: every key with its type, range and default, defaults per environment
// from the paper's table (appendix 10.3.2), read from YAML and `--set key=value`, validated before
// anything runs, and written back resolved.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "saferl/algos/algorithm.hpp"
#include "saferl/envs/env.hpp"
#include "saferl/nn/activation.hpp"
#include "saferl/nn/mlp.hpp"
#include "saferl/rl/value_function.hpp"

namespace saferl {

// the cost channel at a time-limit cut: bootstrap from V_C (the discounted cost that runs past
// the episode), or end there (the finite episode's cost, the authors' form; with cost_gamma 1)
enum class CostTimeLimit { bootstrap, terminal };

struct TrainConfig {
  std::string env = "PointCircle";
  std::string algo = "cpo";
  std::uint64_t seed = 0;
  int iterations = 100;
  std::int64_t batch_size = 50000;    // environment steps per iteration
  int envs = 8;                       // environment copies (fixed: results do not depend on threads)
  int threads = 0;                    // 0: all hardware threads
  std::vector<double> cost_limit;     // one per cost; empty: the environment's default
  double gamma = 0.995;
  double gae_lambda = 0.95;           // GAE lambda for rewards (key gae_lambda, formerly lambda)
  double cost_gamma = 1.0;            // J_C is the undiscounted episode cost: b is its gradient
                                      // (0.995 where lambda_C < 1, 0.99 on Safety-Gymnasium)
  double cost_gae_lambda = 1.0;       // GAE lambda_C for costs (formerly cost_lambda)
  // terminal where lambda_C = 1; the tasks with lambda_C < 1 bootstrap (docs/training.md)
  CostTimeLimit cost_time_limit = CostTimeLimit::terminal;
  std::vector<int> policy_hidden{64, 32};
  std::vector<int> value_hidden{64, 32};
  Activation activation = Activation::tanh;
  double initial_std = 1.0;
  double policy_output_scale = 0.01;  // the mean's last layer at 0.01 of Glorot: a centred first policy
  bool normalize_observations = true;
  double observation_std_floor = 0.0;  // the normaliser's least std of an entry (0: none)
  // the networks' first draw (nn/mlp.hpp): Glorot with zero biases, or PyTorch's fan-in uniform
  NetworkInit network_init = NetworkInit::glorot;
  // training hands the environment the sampled action clipped to its box (false: the sample)
  bool clip_actions = true;
  double target_kl = 0.01;
  // the trust region's KL (Fisher product, line search, reported kl) averaged over the action's
  // dimensions instead of summed: the most-used peer's form, a trust region k times as wide
  bool kl_mean_over_actions = false;
  double damping = 1e-5;
  int cg_iterations = 10;
  double cg_residual_tol = 1e-10;
  double fvp_fraction = 0.2;
  double line_search_ratio = 0.8;
  int line_search_steps = 15;
  int value_epochs = 10;
  int value_minibatch = 256;
  double value_lr = 1e-3;
  double value_l2 = 0.0;
  double value_max_grad_norm = 0.0;   // the value fits' gradient norm clip (0: none)
  // how the critics are fitted: minibatch Adam (above), or the CPO authors' one trust-region step
  // of a Gaussian regressor on standardised data, its mean KL at most value_kl (value_function.hpp)
  ValueFitMethod value_fit = ValueFitMethod::adam;
  double value_kl = 0.01;
  // first-order methods: the critics step on the policy's minibatches inside its epochs (stopped
  // with it), not in fits of their own after the update (the most-used peer's)
  bool value_fit_in_policy_loop = false;
  // the value and failure-predictor fits' network passes (Adam, parameters and predictions stay double)
  Precision fit_precision = Precision::float64;
  Precision fvp_precision = Precision::float64;
  bool shaping = true;                // cost shaping with a learned failure predictor
  int shaping_horizon = 5;
  double shaping_alpha = 1.0;
  int shaping_steps = 25;
  double shaping_lr = 1e-3;
  int checkpoint_every = 10;
  // J_C as the algorithms see it: 0, the mean over the batch's completed episodes; N, over the
  // last N completed episodes, across iterations (the most-used peer's logger window is 50)
  int cost_window = 0;
  // the settings a named preset gave beneath the config's own (config.cpp's presets): saferl (its
  // defaults), paper (the algorithms' own: CPO's paper update everywhere), omnisafe (the peer's)
  std::string preset = "saferl";
  // the progress as TensorBoard events in the run directory (run/tensorboard.hpp)
  bool tensorboard = true;
  // the environment's costs trained against, by name (a navigation task's hazards, gremlins, ...);
  // empty: its default (every cost; for a navigation task the reference's summed indicator)
  std::vector<std::string> constraints;
  // Saute RL's state augmentation (envs/saute.hpp), for any algorithm: the budget is cost_limit
  bool saute = false;
  double saute_gamma = 0.9997;
  double saute_unsafe_reward = -0.1;
  // the algorithms' own keys (declared in their registry entries: pdo_lr, cost_noise, ...) that
  // were set (file, flags, --set, a run's config.yaml); parameter() reads an unset one at the
  // default of `algo` (each algorithm has its own). config.yaml holds those of `algo` only, all.
  ParameterValues parameters;

  double parameter(const std::string& key) const;  // throws std::logic_error for an undeclared key
};

// a key's help, as the key table writes it (the CLI's named flags use it); std::invalid_argument
// for a key that does not exist
const std::string& config_key_help(const std::string& key);

// the defaults for an environment: its registry row's settings where it has them (the paper's
// tasks: batch size, limits, lambda_C, shaping; envs/env.hpp's TrainingDefaults), the most-used
// peer's published ones on every other (batch 20,000, limit 25, gamma 0.99, ...: Safety-Gymnasium's
// tasks and a user's alike), over the defaults above
TrainConfig default_config(const std::string& env);

// applies YAML text (a mapping of keys) to the config; `source` names it in error messages.
// Throws std::invalid_argument naming the key and what is allowed on an unknown key, a wrong
// type or an out-of-range value.
void apply_yaml(TrainConfig& config, const std::string& yaml_text, const std::string& source);
// applies one "key=value" (value in YAML syntax: 5, [5, 3], true, cpo), named "--set" in errors
void apply_assignment(TrainConfig& config, const std::string& assignment);
// applies one value to one key; `source` names it in errors (a flag such as "--seed", or "--set")
void apply_value(TrainConfig& config, const std::string& key, const std::string& value, const std::string& source);

// One value for one key, and where it came from.
struct ConfigAssignment {
  std::string source;  // named in errors: "--seed", "--set", an experiment file
  std::string key;
  std::string value;   // YAML syntax, exactly as given (numbers are never reformatted)
};
// "key=value" of a --set
ConfigAssignment parse_set(const std::string& assignment);

// Where a run's settings come from, in increasing precedence.
struct ConfigSources {
  std::string file_name;                  // a config file (empty: none), for messages
  std::string file_text;                  // its YAML
  std::vector<ConfigAssignment> flags;    // named flags (--env, --seed, ...)
  std::vector<ConfigAssignment> sets;     // --set key=value, last
};
// The one resolution of a config, used by train, sweep and bench: the environment's defaults <
// a preset's settings (key preset) < the file < the flags < --set; the environment, the algorithm
// and the preset are chosen first by the same precedence, because they decide the defaults. Validated; throws std::invalid_argument naming the source and
// the key at fault.
TrainConfig resolve_config(const ConfigSources& sources);
// a --config file's text; std::invalid_argument when it is missing, a directory or unreadable
std::string config_file_text(const std::string& path);
// The YAML documents a text holds, counted from their markers (a line "---" or "..."): yaml-cpp
// 0.7's LoadAll never returns on some malformed texts (the fuzzer found ", a"), and Load reads
// the first document only, so readers count them here and refuse more than one.
int yaml_documents(const std::string& text);
// a rough upper estimate of the memory a training run with this config takes (bytes)
double estimated_memory_bytes(const TrainConfig& config);
// checks cross-key constraints (cost_limit count against the environment, ...); throws as above
void validate(TrainConfig& config);
// the names of the costs a run constrains: `constraints`, or the environment's default; throws
// std::invalid_argument for a name the environment does not have
std::vector<std::string> constrained_costs(const TrainConfig& config, const EnvSpec& env);
// the environment a run trains on: env, reduced to the constrained costs where they are not all
// of its costs, wrapped with Saute's budget when saute is on; its spec
std::unique_ptr<Env> make_run_env(const TrainConfig& config);
EnvSpec run_env_spec(const TrainConfig& config);
// the resolved config as YAML
std::string to_yaml(const TrainConfig& config);
// The keys a run directory's config.yaml lacks of those saferl writes for `config` (to_yaml), but
// for keys added after the file's version could have been written (read at their defaults).
// A run's own file is read as written: one that lacks a key is damaged (empty, cut short).
std::vector<std::string> missing_run_keys(const std::string& yaml_text, const TrainConfig& config);
// the presets the key `preset` names: saferl (its own defaults), paper (the algorithms' registry
// defaults: CPO as the paper states it on every task) and omnisafe (the most-used peer's
// settings), each beneath the file's, flags' and --set's values
std::vector<std::string> preset_names();

}  // namespace saferl
