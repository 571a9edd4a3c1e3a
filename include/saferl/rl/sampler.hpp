#pragma once
// Sampling a batch of environment steps with the current policy, on several environment copies
// stepped in parallel.
//
// Each copy is independent: its episodes restart at every iteration from a seed derived from
// (run seed, iteration, copy index), and its action noise comes from its own stream seeded the
// same way. Threads take whole copies and run each copy's steps on their own, so the batch is
// bit-for-bit the same for any number of threads, whichever thread runs a copy (and needs no
// state carried between iterations, which keeps checkpoints small and resumption exact). The
// policy is evaluated one observation at a time for the same reason: the result of a batched
// product may depend on how many columns it has.

#include <Eigen/Core>
#include <functional>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "saferl/core/seeds.hpp"
#include "saferl/envs/env.hpp"
#include "saferl/nn/gaussian_policy.hpp"
#include "saferl/rl/normalizer.hpp"

namespace saferl {

// One iteration's transitions, laid out copy after copy; each copy's steps are consecutive and
// its episodes follow one another.
struct Batch {
  Eigen::MatrixXd observations;     // raw observations, obs_size x N
  Eigen::MatrixXd actions;          // act_size x N
  Eigen::VectorXd log_likelihoods;  // log pi_k(a|s), N
  Eigen::VectorXd rewards;          // N
  Eigen::MatrixXd costs;            // m x N (true costs)
  std::vector<std::uint8_t> terminal;  // the step ended the episode in a terminal state
  std::vector<std::uint8_t> cut;       // the episode stopped after this step without a terminal
                                       // state: the time limit, or the end of the copy's share
  std::vector<std::uint8_t> ended;     // the episode really ended here (terminal or time limit):
                                       // it is one of the completed episodes
  std::vector<Eigen::Index> bootstrap_index;  // for each cut step, its column in bootstrap_observations
  Eigen::MatrixXd bootstrap_observations;     // the observation after each cut step
  std::vector<Eigen::Index> episode_start;    // column where each episode begins (completed or not)
  // statistics of the episodes completed within the batch (true, undiscounted)
  std::vector<double> episode_returns;
  std::vector<Eigen::VectorXd> episode_costs;
  std::vector<int> episode_lengths;
  Eigen::Index size() const { return rewards.size(); }
};

// The copies a sampler steps, out of all the copies of a (possibly distributed) batch: under MPI
// each rank takes a contiguous range, so the ranks' batches put together are exactly the batch a
// single process with every copy would sample.
struct CopyRange {
  int first = 0;   // global index of the first copy stepped here
  int count = 1;   // copies stepped here
  int total = 1;   // copies in the whole batch
  // the range of `rank` out of `ranks` when `total` copies are dealt out as evenly as possible
  static CopyRange share(int total, int rank, int ranks);
};

class Sampler {
 public:
  Sampler(const std::string& env_name, int copies, int threads);
  Sampler(const std::string& env_name, CopyRange range, int threads);
  // copies made by `make` (an environment with a wrapper, such as Saute's)
  Sampler(const std::function<std::unique_ptr<Env>()>& make, CopyRange range, int threads);
  ~Sampler();

  const EnvSpec& spec() const;
  int copies() const { return static_cast<int>(envs_.size()); }
  const CopyRange& range() const { return range_; }
  // of a whole batch of `steps` steps: the first column of this sampler's share, and its size
  Eigen::Index share_offset(Eigen::Index steps) const;
  Eigen::Index share_size(Eigen::Index steps) const;
  // whether sample() hands the environment the action clipped to its box (the default) or the
  // Gaussian sample itself (the most-used peer's; the simulator still clamps its controls, but a
  // reward's control cost sees the sample)
  void set_clip_actions(bool clip) { clip_actions_ = clip; }

  // samples this sampler's share of a batch of `steps` transitions (all of it when it steps
  // every copy) with the policy applied to normalised observations
  void sample(const GaussianPolicy& policy, const ObservationNormalizer& normalizer,
              std::uint64_t seed, std::int64_t iteration, Eigen::Index steps, Batch& batch);

  // runs whole episodes for evaluation: deterministic uses the policy mean
  struct EvaluationResult {
    std::vector<double> returns;
    std::vector<Eigen::VectorXd> costs;
    std::vector<int> lengths;
  };
  EvaluationResult evaluate(const GaussianPolicy& policy, const ObservationNormalizer& normalizer,
                            std::uint64_t seed, int episodes, bool deterministic);

 private:
  std::vector<std::unique_ptr<Env>> envs_;
  CopyRange range_;
  int threads_;
  bool clip_actions_ = true;
};

}  // namespace saferl
