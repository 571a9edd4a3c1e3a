#pragma once
// What a policy update sees of an iteration, what it reports, and the interface every algorithm
// implements (the registry of algorithms: algorithm.hpp).

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "saferl/core/communicator.hpp"
#include "saferl/nn/gaussian_policy.hpp"

namespace saferl {

// What an update sees of an iteration: the batch at theta_k (normalised observations), the
// advantages, and the constraints in per-episode units. Under data-parallel training the batch
// arrays hold this rank's share only; the episode costs, limits and length are the whole batch's.
// The policy's passes over samples a trust-region update made, in columns (samples) of each kind
// of pass; the bench turns them into floating-point operations (tools/bench.hpp)
struct PolicyPasses {
  Eigen::Index forward = 0;   // the mean at each sample
  Eigen::Index gradient = 0;  // the mean and the reverse pass to the parameters
  Eigen::Index fisher = 0;    // a Fisher-vector product's forward-mode and reverse passes
};

struct UpdateInput {
  const Communicator* communicator = nullptr;          // null: this process holds the whole batch
  Eigen::Index batch_offset = 0;                       // this share's first column in the whole batch
  Eigen::Index batch_total = 0;                        // columns of the whole batch (0: this share's)
  const Eigen::MatrixXd* observations = nullptr;       // normalised, obs x N
  const Eigen::MatrixXd* actions = nullptr;            // act x N
  const Eigen::VectorXd* log_likelihoods = nullptr;    // log pi_k(a|s)
  Eigen::VectorXd reward_advantages;                   // normalised (mean 0, std 1)
  Eigen::MatrixXd cost_advantages;                     // N x m, mean-centred
  Eigen::VectorXd raw_reward_advantages;               // before normalisation (for FPO)
  Eigen::MatrixXd raw_cost_advantages;                 // before centring (for FPO)
  Eigen::VectorXd episode_costs;                       // J_Ci(pi_k): mean episode cost (shaped if on)
  Eigen::VectorXd episode_cost_errors;                 // the standard error of each J_Ci's estimate
  Eigen::VectorXd cost_limits;                         // d_i
  double mean_episode_length = 1.0;                    // turns per-step cost gradients into per-episode ones
  // for Proposition 2's bound (CPO): gamma_C^t of each sample, t its step in its episode (every
  // episode of a batch starts in it), the episodes begun in the whole batch, and gamma_C
  Eigen::VectorXd cost_discounts;
  double episodes_begun = 0.0;
  double cost_gamma = 0.99;
  // When set (value_fit_in_policy_loop), a first-order update calls it for each of its first
  // stage's minibatches, before the policy's step: the whole batch's column order, the
  // minibatch's start in it and its size (the trainer steps the critics on it).
  std::function<void(const std::vector<Eigen::Index>& order, Eigen::Index start, Eigen::Index size)> minibatch_hook;
  // when set, a trust-region update adds the passes it makes to it (the first-order ones do not)
  PolicyPasses* passes = nullptr;

  const Communicator& comm() const { return communicator != nullptr ? *communicator : single_process(); }
  Eigen::Index total() const { return batch_total > 0 ? batch_total : observations->cols(); }
  // the mean over the whole batch (every rank's share) of a per-sample vector of this share
  double batch_mean(const Eigen::Ref<const Eigen::VectorXd>& values) const;
};

struct UpdateStats {
  double kl = 0.0;               // mean KL(pi_k || pi_k+1) on the batch
  double entropy = 0.0;
  int cpo_case = -1;             // CPO only: 0..3 as in the authors' code
  double kl_multiplier = 0.0;    // CPO: the trust region's multiplier (Theorem 2's lambda*)
  Eigen::VectorXd nu;            // the constraints' multipliers: CPO's nu*, a Lagrangian method's penalties
  int line_search_steps = 0;     // candidates evaluated
  bool accepted = false;         // false: theta_k kept
  double step_fraction = 0.0;
  double surrogate_improvement = 0.0;
  // CPO: what the update predicted for each J_Ci (episode units) at the step it took:
  // b_i . (theta_k+1 - theta_k) of the linear model, and the sample surrogate's rise
  // L * (mean(ratio * A_Ci) - mean(A_Ci)); the next batch's J_Ci - J_Ci(pi_k) is what happened.
  // Empty for the other algorithms.
  Eigen::VectorXd cost_change_linear, cost_change_surrogate;
  // CPO with cost_noise_estimate: the share of s_i = b_i' H^-1 b_i that is sampling noise,
  // tr(H^-1 Cov(b_i)) / s_i, and the part of cost_change_linear that the noise alone makes the
  // linear model expect (its optimism: the expected difference between the prediction from the
  // sample's b_i and from the true b_i, for this step). Estimated from two half batches.
  Eigen::VectorXd cost_noise_share, cost_change_optimism;
  // CPO: Proposition 2 for the step taken, in the paper's units (the discounted cost return from
  // an episode's start): the surrogate term (1/(1 - gamma)) E_{d, pi_k+1}[A_C], estimated as the
  // mean over the batch's episodes of sum_t gamma^t (ratio_t - 1) A_C,t; the worst-case term
  // sqrt(2 KL) gamma eps / (1 - gamma)^2, with eps estimated by the batch's largest |ratio A_C|
  // and KL the step's (summed over action dimensions); their sum bounds the change of the
  // discounted cost return. Empty where not computed.
  Eigen::VectorXd cost_change_discounted, cost_bound_penalty;
  // CPO: eq. (12)'s coefficients q = g'H^-1 g, r_i = b_i'H^-1 g, s_i = b_i'H^-1 b_i and c, and the
  // model's predictions at the full step (g'x, (1/2) x'Hx, c + B'x), for reports such as the demo
  double q = 0.0;
  Eigen::VectorXd r, s, c;
  double model_objective = 0.0, model_trust_region = 0.0;
  Eigen::VectorXd model_constraints;
};

class Algorithm {
 public:
  virtual ~Algorithm() = default;
  virtual std::string name() const = 0;
  // updates the policy in place (or leaves it at theta_k when the line search rejects every step)
  virtual UpdateStats update(GaussianPolicy& policy, const UpdateInput& input) = 0;
  // state carried from iteration to iteration (PDO's dual variables), for checkpoints
  virtual Eigen::VectorXd state() const { return {}; }
  virtual void set_state(const Eigen::VectorXd&) {}
  // whether UpdateStats::cost_noise_share and cost_change_optimism are filled (progress columns)
  virtual bool reports_cost_noise() const { return false; }
  // whether UpdateStats::cost_change_discounted and cost_bound_penalty are filled (Proposition 2)
  virtual bool reports_cost_bound() const { return false; }
};

}  // namespace saferl
