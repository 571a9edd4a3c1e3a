#pragma once
// The training loop: sample -> shape costs -> values -> advantages -> policy update -> value fit ->
// log -> checkpoint, in a run directory holding config.yaml (resolved), progress.csv and
// checkpoint.bin.

#include <iosfwd>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "saferl/algos/algorithm.hpp"
#include "saferl/nn/gaussian_policy.hpp"
#include "saferl/rl/failure_predictor.hpp"
#include "saferl/rl/normalizer.hpp"
#include "saferl/rl/sampler.hpp"
#include "saferl/rl/value_function.hpp"
#include "saferl/train/config.hpp"

namespace saferl {

class Trainer {
 public:
  // a new run in run_dir (created; refused if it already holds a run)
  Trainer(TrainConfig config, std::string run_dir);
  // continues the run in run_dir from its checkpoint; `iterations` > 0 replaces the target
  static std::unique_ptr<Trainer> resume(const std::string& run_dir, int iterations, int threads);
  ~Trainer();

  // trains until config().iterations, printing one line per iteration to `log` when non-null
  void run(std::ostream* log);
  // one iteration (sample, update, log, checkpoint when due)
  void iterate(std::ostream* log);

  const TrainConfig& config() const { return config_; }
  int iteration() const { return iteration_; }
  const GaussianPolicy& policy() const { return *policy_; }
  const ObservationNormalizer& normalizer() const { return normalizer_; }
  const std::string& run_dir() const { return run_dir_; }
  void save_checkpoint() const;

 private:
  struct ResumeTag {};
  Trainer(TrainConfig config, std::string run_dir, ResumeTag);
  void build();
  void load_checkpoint();
  void write_progress_header();

  TrainConfig config_;
  std::string run_dir_;
  EnvSpec spec_;
  std::unique_ptr<Sampler> sampler_;
  std::unique_ptr<GaussianPolicy> policy_;
  std::unique_ptr<ValueFunction> reward_value_;
  std::vector<std::unique_ptr<ValueFunction>> cost_values_;
  std::vector<std::unique_ptr<FailurePredictor>> predictors_;
  std::unique_ptr<Algorithm> algorithm_;
  ObservationNormalizer normalizer_;
  Batch batch_;
  int iteration_ = 0;
  std::int64_t env_steps_ = 0;
};

// a trained policy and its observation normaliser, read from a run directory's checkpoint
struct TrainedPolicy {
  TrainConfig config;
  std::unique_ptr<GaussianPolicy> policy;
  ObservationNormalizer normalizer;
  int iteration = 0;
};
TrainedPolicy load_trained_policy(const std::string& run_dir);

// reads and validates a run directory's config.yaml
TrainConfig read_run_config(const std::string& run_dir);

}  // namespace saferl
