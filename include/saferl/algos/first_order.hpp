#pragma once
// The first-order policy update of PPO (Schulman, Wolski, Dhariwal, Radford, Klimov 2017) that
// PPO and the Lagrangian PPO methods share: epochs of Adam steps on minibatches of the clipped
// surrogate (eq. 7), L = mean_j min(r_j A_j, clip(r_j, 1 - eps, 1 + eps) A_j), with
// r_j = pi_theta(a_j|s_j) / pi_k(a_j|s_j); the gradient's global norm clipped; an epoch ends the
// update early when the batch's mean KL(pi_k || pi_theta) exceeds a target afterwards; the
// learning rate falls linearly to 0 over the run (or stays). The settings default to the
// most-used peer's published ones (40 epochs of minibatches of 64, eps 0.2, Adam 3e-4, norm 40,
// KL 0.02, linear decay).
//
// The minibatches are drawn from the whole batch (a permutation of its columns seeded by the
// iteration), so a data-parallel update is the same as one process's: each rank forms the
// gradient of the minibatch columns it holds and the ranks sum them.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "saferl/algos/algorithm.hpp"
#include "saferl/nn/adam.hpp"

namespace saferl {

struct ClippedSurrogateOptions {
  double clip = 0.2;
  int epochs = 40;
  int minibatch = 64;
  double learning_rate = 3e-4;
  double target_kl = 0.02;      // an epoch after which the mean KL exceeds this is the last
  double max_grad_norm = 40.0;  // <= 0: no clipping
  bool linear_decay = true;     // the rate falls linearly from learning_rate to 0 over `iterations`
  int iterations = 1;           // the run's length, for the decay
  std::uint64_t seed = 0;       // with the update's count, seeds its minibatch order
  int threads = 1;
};

// the ppo_* keys, for the registry entries of the algorithms that use this update
std::vector<AlgorithmParameter> clipped_surrogate_parameters();
// their values in a context (with its trust region's threads)
ClippedSurrogateOptions clipped_surrogate_options(const AlgorithmContext& context);

// the clipped surrogate's gradient weights: the objective's gradient is (1/B) sum_j w_j
// grad log pi(a_j|s_j), w_j = r_j A_j where the unclipped term is the smaller (or the ratio is
// inside the clip range), 0 where the clipped one is (it is constant in theta)
double clipped_surrogate_weights(const Eigen::Ref<const Eigen::ArrayXd>& ratios,
                                 const Eigen::Ref<const Eigen::ArrayXd>& advantages, double clip,
                                 Eigen::Ref<Eigen::ArrayXd> weights);

class ClippedSurrogateUpdate {
 public:
  ClippedSurrogateUpdate(Eigen::Index parameter_count, const ClippedSurrogateOptions& options);
  // the update on the given advantages (one per sample of this share); the policy ends at the
  // last step's parameters. UpdateStats: kl, entropy, line_search_steps = epochs done,
  // step_fraction = the learning rate used, surrogate_improvement = the clipped surrogate's rise.
  UpdateStats update(GaussianPolicy& policy, const UpdateInput& input, const Eigen::VectorXd& advantages);
  // Adam's state and the number of updates done, for checkpoints
  Eigen::VectorXd state() const;
  void set_state(const Eigen::VectorXd& state);
  const ClippedSurrogateOptions& options() const { return options_; }

 private:
  ClippedSurrogateOptions options_;
  Adam adam_;
  std::int64_t updates_ = 0;
};

}  // namespace saferl
