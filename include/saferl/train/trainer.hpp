#pragma once
// The training loop: sample -> shape costs -> values -> advantages -> policy update -> value fit ->
// log -> checkpoint, in a run directory holding config.yaml (resolved), progress.csv and
// checkpoint.bin.
//
// Data-parallel training: every rank of a communicator builds the same Trainer; rank r samples its
// range of the environment copies (CopyRange::share), so the ranks' shares together are exactly
// the batch one process would sample, and every sum over samples is summed over ranks. Every rank
// ends each iteration with identical parameters, which the trainer checks (a hash of its whole
// state, compared across ranks: a mismatch is an error). Only rank 0 touches the run directory;
// on resume it reads the files and broadcasts them, so the other ranks need no shared disk.

#include <atomic>
#include <functional>
#include <iosfwd>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "saferl/algos/algorithm.hpp"
#include "saferl/config/config.hpp"
#include "saferl/core/communicator.hpp"
#include "saferl/nn/gaussian_policy.hpp"
#include "saferl/rl/episode_window.hpp"
#include "saferl/rl/failure_predictor.hpp"
#include "saferl/rl/normalizer.hpp"
#include "saferl/rl/sampler.hpp"
#include "saferl/rl/value_function.hpp"
#include "saferl/run/run_directory.hpp"

namespace saferl {

// what one iteration moves around: the networks' sizes and how many of each (for the bench's
// scaling model, scripts/scaling_model.py, and its arithmetic limit)
struct ModelSizes {
  Eigen::Index policy_parameters = 0;
  Eigen::Index value_parameters = 0;      // each value network (1 + constraints of them)
  Eigen::Index predictor_parameters = 0;  // each failure predictor (one per constraint with shaping, else none)
  int constraints = 0;
  int predictors = 0;
  MlpSpec policy_mean, value, predictor;  // their layers (predictor: none without shaping)
};

// wall-clock seconds of the parts of the last iteration (on this rank). With several threads and
// one rank the value fits and the failure predictor's fit run at the same time
// (they are independent), so the parts can add up to more than update().
struct IterationTiming {
  double sample = 0;      // the sampler
  double shaping = 0;     // failure predictor: predictions and fit
  double advantages = 0;  // value predictions, GAE, normalisation
  double policy = 0;      // the algorithm's update
  double value = 0;       // value-function fits, normaliser update
  double update_wall = 0; // everything after sampling
  double update() const { return update_wall; }
  double total() const { return sample + update_wall; }
};

class Trainer {
 public:
  // A new run in run_dir, created whole or not at all (refused if it already holds a run or is
  // a non-empty directory) with its config.yaml, progress.csv header and a checkpoint of
  // iteration 0, and locked for as long as the trainer lives.
  Trainer(TrainConfig config, std::string run_dir, const Communicator& communicator = single_process());
  // Continues the run in run_dir from its checkpoint (locked as above). `changes` may set
  // iterations (the new target, written to config.yaml) and threads (not written); any other key
  // is refused by its source's name.
  static std::unique_ptr<Trainer> resume(const std::string& run_dir, const std::vector<ConfigAssignment>& changes = {},
                                         const Communicator& communicator = single_process());
  ~Trainer();

  // Trains until config().iterations, printing one line per iteration to `log` when non-null.
  // When *stop becomes true (a signal handler may set it) the iteration under way finishes, a
  // checkpoint is written and run returns false; true when the target was reached.
  // after_iteration, when set, is called after each iteration's row is written (a progress bar).
  bool run(std::ostream* log, const std::atomic<bool>* stop = nullptr,
           const std::function<void()>& after_iteration = {});
  // one iteration (sample, update, log, checkpoint when due)
  void iterate(std::ostream* log);

  const TrainConfig& config() const { return config_; }
  int iteration() const { return iteration_; }
  const GaussianPolicy& policy() const { return *policy_; }
  const ObservationNormalizer& normalizer() const { return normalizer_; }
  const std::string& run_dir() const { return run_dir_; }
  const IterationTiming& last_timing() const { return timing_; }
  // the policy's passes of the last iteration's update (a trust-region algorithm's; zero for the
  // first-order ones, which do not count theirs)
  const PolicyPasses& last_policy_passes() const { return passes_; }
  ModelSizes sizes() const;
  // this rank's share of each batch, and the whole batch's size
  Eigen::Index share_size() const { return sampler_->share_size(config_.batch_size); }
  // every parameter and statistic the next iteration depends on: each array's FNV-1a
  // (parameter_hash), mixed in turn by mix_seed
  std::uint64_t state_hash() const;
  void save_checkpoint() const;

 private:
  struct ResumeTag {};
  Trainer(TrainConfig config, std::string run_dir, const Communicator& communicator, ResumeTag,
          const std::string& checkpoint_bytes);
  // the stages of an iteration, in order (trainer.cpp); under MPI every rank enters each stage's
  // collectives in this order
  struct EpisodeStatistics;
  struct Advantage;
  struct IterationRecord;
  struct ProgressColumn;
  void sample_batch();
  Eigen::MatrixXd shaped_costs(const Eigen::MatrixXd& obs);
  EpisodeStatistics episode_statistics(const Eigen::MatrixXd& shaped) const;
  UpdateInput update_input(const Eigen::MatrixXd& obs, const Eigen::MatrixXd& boot, const Eigen::MatrixXd& shaped,
                           const EpisodeStatistics& episodes, Advantage& returns) const;
  void fit(const Eigen::MatrixXd& obs, const Advantage& returns, IterationRecord& record);
  void check_ranks_agree(IterationRecord& record) const;
  void write_progress(const IterationRecord& record) const;
  void write_log_line(const IterationRecord& record, std::ostream& log) const;

  void build();
  void load_checkpoint(const std::string& bytes);
  // progress.csv's columns for this run (one table gives the header and every row)
  static const std::vector<ProgressColumn>& progress_columns();
  bool shows(const ProgressColumn& column) const;
  std::string progress_header() const;  // progress.csv's first line, without the newline
  void create_run();
  void rewrite_progress() const;

  TrainConfig config_;
  std::string run_dir_;
  const Communicator& comm_;
  int threads_ = 1;
  IterationTiming timing_;
  PolicyPasses passes_;
  EnvSpec spec_;
  std::unique_ptr<Sampler> sampler_;
  std::unique_ptr<GaussianPolicy> policy_;
  std::unique_ptr<ValueFunction> reward_value_;
  std::vector<std::unique_ptr<ValueFunction>> cost_values_;
  std::vector<std::unique_ptr<FailurePredictor>> predictors_;
  std::unique_ptr<Algorithm> algorithm_;
  // with cost_window: the last episodes' return, true costs and constrained (shaped) costs
  std::unique_ptr<EpisodeWindow> window_;
  ObservationNormalizer normalizer_;
  Batch batch_;
  int iteration_ = 0;
  std::int64_t env_steps_ = 0;
  std::unique_ptr<DirectoryLock> lock_;  // rank 0's lock on the run directory
};

}  // namespace saferl
