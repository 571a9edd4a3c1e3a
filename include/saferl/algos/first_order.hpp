#pragma once
// The first-order policy update that PPO (Schulman, Wolski, Dhariwal, Radford, Klimov 2017) and
// the methods built on it share: epochs of Adam steps on minibatches of an objective (PPO's
// clipped surrogate, eq. 7: L = mean_j min(r_j A_j, clip(r_j, 1 - eps, 1 + eps) A_j), with
// r_j = pi_theta(a_j|s_j) / pi_k(a_j|s_j); or an algorithm's own, such as FOCOPS's); the
// gradient's global norm clipped; an epoch ends the update early when the batch's mean
// KL(pi_k || pi_theta) exceeds a target afterwards; the learning rate falls linearly to 0 over the
// run (or stays). The settings default to the most-used peer's published ones (40 epochs of
// minibatches of 64, Adam 3e-4, norm 40, KL 0.02, linear decay; PPO's eps 0.2).
//
// The minibatches are drawn from the whole batch (a permutation of its columns seeded by the
// iteration), so a data-parallel update is the same as one process's: each rank forms the
// gradient of the minibatch columns it holds and the ranks sum them.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "saferl/algos/algorithm.hpp"
#include "saferl/nn/adam.hpp"

namespace saferl {

struct MinibatchOptions {
  int epochs = 40;
  int minibatch = 64;
  double learning_rate = 3e-4;
  double target_kl = 0.02;      // an epoch after which the mean KL exceeds this is the last
  double max_grad_norm = 40.0;  // <= 0: no clipping
  bool linear_decay = true;     // the rate falls linearly from learning_rate to 0 over `iterations`
  int iterations = 1;           // the run's length, for the decay
  std::uint64_t seed = 0;       // with the update's count, seeds its minibatch order
  int threads = 1;
  bool reshuffle_each_epoch = false;  // a new minibatch order each epoch, else one per update
};

// the policy_* keys (epochs, minibatch, lr, target_kl, max_grad_norm, lr_decay) of the
// algorithms that use this update, and their values in a context
std::vector<AlgorithmParameter> minibatch_parameters();
MinibatchOptions minibatch_options(const AlgorithmContext& context);
// PPO's ppo_clip key and its value
AlgorithmParameter clip_parameter();
double clip_of(const AlgorithmContext& context);

// One minibatch of this share's columns, with what pi_k gave them.
struct Minibatch {
  Eigen::Ref<const Eigen::MatrixXd> observations, actions;
  Eigen::Ref<const Eigen::VectorXd> old_log_likelihoods;
  Eigen::Ref<const Eigen::MatrixXd> advantages;  // one row per column, the update's advantage channels
  Eigen::Ref<const Eigen::MatrixXd> old_means;  // pi_k's means (its log std: the update's)
  const Eigen::VectorXd& old_log_std;
  Eigen::Index whole_size;  // the minibatch's columns over every rank (the mean's divisor)
  const Communicator& communicator;  // an objective that needs a whole-minibatch mean sums over it
};
// Adds to `gradient` the gradient of this share's part of a minibatch objective to maximise,
// sum_j l_j / whole_size, at the policy's parameters. Called on every rank for every minibatch,
// also where this share holds none of its columns (so that its collectives match).
using MinibatchObjective = std::function<void(const GaussianPolicy& policy, const Minibatch& batch,
                                              PolicyWorkspace& workspace, Eigen::Ref<Eigen::VectorXd> gradient)>;
// PPO's clipped surrogate as a minibatch objective
MinibatchObjective clipped_surrogate(double clip);
// -mean_j [KL(pi || pi_old)[s_j] - r_j A_j / lambda] 1{KL(pi || pi_old)[s_j] <= eta}, pi_old the
// update's starting policy (Minibatch::old_means), r_j against the batch's pi_k: FOCOPS's loss
// (Zhang et al. 2020, eq. 9-10) and, with lambda 1 and eta infinite, CUP's projection
MinibatchObjective kl_regularised_surrogate(double lambda, double eta);

// the clipped surrogate's gradient weights: the objective's gradient is (1/B) sum_j w_j
// grad log pi(a_j|s_j), w_j = r_j A_j where the unclipped term is the smaller (or the ratio is
// inside the clip range), 0 where the clipped one is (it is constant in theta)
double clipped_surrogate_weights(const Eigen::Ref<const Eigen::ArrayXd>& ratios,
                                 const Eigen::Ref<const Eigen::ArrayXd>& advantages, double clip,
                                 Eigen::Ref<Eigen::ArrayXd> weights);

class MinibatchPolicyUpdate {
 public:
  MinibatchPolicyUpdate(Eigen::Index parameter_count, const MinibatchOptions& options);
  // the update of `objective` on the given advantages; the policy ends at the last step's
  // parameters. UpdateStats: kl, entropy, line_search_steps = epochs
  // done, step_fraction = the learning rate used, surrogate_improvement = the rise of the plain
  // surrogate mean(r A) - mean(A) on the whole batch.
  // A second update in the same iteration (CUP's projection) passes new_iteration = false: the
  // learning rate and the minibatch order's seed then stay those of the iteration's first.
  // `advantages` has one row per sample of this share and one column per channel the objective
  // reads (PPO: one; P3O: the reward's and each cost's); the first is the reported surrogate's.
  UpdateStats update(GaussianPolicy& policy, const UpdateInput& input, const Eigen::MatrixXd& advantages,
                     const MinibatchObjective& objective, bool new_iteration = true);
  // Adam's state and the number of updates done, for checkpoints
  Eigen::VectorXd state() const;
  void set_state(const Eigen::VectorXd& state);
  const MinibatchOptions& options() const { return options_; }

 private:
  MinibatchOptions options_;
  Adam adam_;
  std::int64_t updates_ = 0;
};

}  // namespace saferl
