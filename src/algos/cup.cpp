// Constrained Update Projection (Yang, Ji, Yang, Li, Li, Pan 2022), Algorithm 1: the multipliers'
// dual step with J_C(pi_k) (the peer's Adam step, lagrangian.hpp), then two stages by minibatch
// steps (first_order.hpp):
//   1. policy improvement: PPO's clipped surrogate on the reward advantages, to pi_(k+1/2);
//   2. projection: min_theta mean_j [ KL(pi_theta || pi_(k+1/2))[s_j]
//                                     + coef sum_i nu_i r_j A_Cij ],   r_j = pi_theta / pi_k,
//      coef = (1 - gamma_C lambda_C) / (1 - gamma_C), the GAE correction of their bound (eq. 13).
// The second stage shares the first's optimiser, learning rate and minibatch order. kl in
// progress.csv is KL(pi_k || pi_(k+1)) over both stages; line_search_steps counts both stages'
// epochs.
#include <limits>

#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/first_order.hpp"
#include "saferl/algos/lagrangian.hpp"

namespace saferl {
namespace {

class Cup final : public Algorithm {
 public:
  explicit Cup(const AlgorithmContext& c)
      : update_(c.policy_parameters, minibatch_options(c)),
        // no cap unless cup_nu_max > 0 (the most-used peer caps CUP's multiplier at 2)
        nu_(c.cost_count, c.number("lagrangian_init"), c.number("lagrangian_lr"),
            c.number("cup_nu_max") > 0 ? c.number("cup_nu_max") : kAnyFinite),
        clip_(clip_of(c)),
        // (1 - gamma lambda) / (1 - gamma); at gamma = 1 (the undiscounted cost channel) its limit
        // for lambda = 1, which is 1 (with lambda < 1 there it has none: 1 is kept)
        coefficient_(c.cost_gamma < 1.0 ? (1.0 - c.cost_gamma * c.cost_gae_lambda) / (1.0 - c.cost_gamma) : 1.0) {}
  std::string name() const override { return "cup"; }
  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    const Eigen::VectorXd nu = nu_.update(in.episode_costs, in.cost_limits);
    PolicyWorkspace ws;
    const Eigen::MatrixXd old_means = policy.mean(*in.observations, ws);
    const Eigen::VectorXd old_log_std = policy.log_std();
    const UpdateStats improve = update_.update(policy, in, in.reward_advantages, clipped_surrogate(clip_));
    const Eigen::VectorXd projected = -coefficient_ * (in.cost_advantages * nu);
    UpdateStats stats = update_.update(policy, in, projected,
                                       kl_regularised_surrogate(1.0, std::numeric_limits<double>::infinity()), false);
    const Eigen::Index n = in.observations->cols();
    const double local = n > 0 ? policy.mean_kl_of_means(policy.mean(*in.observations, ws), old_means, old_log_std, ws) *
                                     static_cast<double>(n) / static_cast<double>(in.total())
                               : 0.0;
    stats.kl = in.comm().distributed() ? in.comm().sum(local) : local;
    stats.line_search_steps += improve.line_search_steps;
    stats.surrogate_improvement = improve.surrogate_improvement;
    stats.nu = nu;
    return stats;
  }
  Eigen::VectorXd state() const override { return joined_state(update_, nu_); }
  void set_state(const Eigen::VectorXd& s) override { set_joined_state(update_, nu_, s, "cup"); }

 private:
  MinibatchPolicyUpdate update_;
  LagrangeMultiplier nu_;
  double clip_, coefficient_;
};

}  // namespace

AlgorithmEntry cup_algorithm() {
  std::vector<AlgorithmParameter> p = minibatch_parameters();
  // The most-used peer's CUP stops both stages at a mean KL of 0.01 (its PPO at 0.02). At 0.02
  // CUP's unclipped projection ran away on SafetyHalfCheetahVelocity-v1 (KL 40 in one update,
  // return -225); at 0.01 it held (largest KL 5.3, return 3005, C-return 28.0 at limit 25):
  // docs/RESULTS.md, experiments/ablation-cup-half-cheetah.yaml.
  for (AlgorithmParameter& q : p)
    if (q.key == "policy_target_kl") q.value = 0.01;
  p.push_back(clip_parameter());
  for (AlgorithmParameter& q : LagrangeMultiplier::parameters()) p.push_back(std::move(q));
  p.push_back(number_parameter("cup_nu_max", 0.0, 0.0, kAnyFinite, "CUP: the multipliers' upper bound (0: none)"));
  return {"cup", "Constrained update projection (PPO step, then a KL projection)", "Yang, Ji, Yang, Li, Li, Pan 2022",
          true, p, [](const AlgorithmContext& c) { return std::make_unique<Cup>(c); }};
}

}  // namespace saferl
