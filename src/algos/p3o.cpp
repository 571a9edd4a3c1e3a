// Penalized Proximal Policy Optimization (Zhang, Shi, Song, Wang, Zhu, Pan 2022), eq. (10): the
// exact penalty of the clipped surrogates,
//   L(theta) = -mean_j min(r_j A_j, clip(r_j) A_j)
//              + kappa sum_i max{0, mean_j max(r_j A_Cij, clip(r_j) A_Cij) + (J_Ci(pi_k) - d_i) / L},
// minimised by PPO's minibatch steps (first_order.hpp). The cost term is the pessimistic (max)
// clipped surrogate, and the paper's (1 - gamma)(J_C - d) is written with the mean episode length
// L for 1 / (1 - gamma): the per-step units of the cost advantages (as CPO's b_i is the per-step
// gradient times L). The max{0, .} is evaluated on each minibatch (its mean summed over ranks).
#include <cmath>

#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/first_order.hpp"

namespace saferl {

MinibatchObjective p3o_objective(const Eigen::VectorXd& violations, double clip, double kappa);

// -L above for advantage channels [A_R, A_C1, ..., A_Cm] and per-step violations
// v_i = (J_Ci - d_i) / L; declared for its tests
MinibatchObjective p3o_objective(const Eigen::VectorXd& violations, double clip, double kappa) {
  return [violations, clip, kappa](const GaussianPolicy& policy, const Minibatch& b, PolicyWorkspace& ws,
                                   Eigen::Ref<Eigen::VectorXd> gradient) {
    const Eigen::Index k = b.observations.cols(), m = violations.size();
    Eigen::ArrayXd ratios = Eigen::ArrayXd::Zero(k), weights = Eigen::ArrayXd::Zero(k), w(k);
    Eigen::VectorXd cost_sums = Eigen::VectorXd::Zero(m);  // sum_j max(r A_C, clip(r) A_C), per cost
    std::vector<Eigen::ArrayXd> cost_weights(static_cast<std::size_t>(m));
    if (k > 0) {
      Eigen::VectorXd ll;
      policy.log_likelihood(b.observations, b.actions, ws, ll);
      for (Eigen::Index j = 0; j < k; ++j) ratios(j) = std::exp(ll(j) - b.old_log_likelihoods(j));
      clipped_surrogate_weights(ratios, b.advantages.col(0).array(), clip, weights);
      for (Eigen::Index i = 0; i < m; ++i) {
        // max(r A, clip(r) A) = -min(r (-A), clip(r) (-A)), and so for its gradient's weights
        const Eigen::ArrayXd negated = -b.advantages.col(1 + i).array();
        cost_sums(i) = -clipped_surrogate_weights(ratios, negated, clip, w);
        cost_weights[static_cast<std::size_t>(i)] = -w;
      }
    }
    if (b.communicator.distributed()) b.communicator.sum(cost_sums);
    for (Eigen::Index i = 0; i < m; ++i)
      if (k > 0 && cost_sums(i) / static_cast<double>(b.whole_size) + violations(i) > 0.0)
        weights -= kappa * cost_weights[static_cast<std::size_t>(i)];
    if (k == 0) return;
    Eigen::VectorXd g = Eigen::VectorXd::Zero(gradient.size());
    policy.weighted_log_likelihood_gradient(b.observations, b.actions, weights.matrix(), ws, g);
    gradient += g / static_cast<double>(b.whole_size);
  };
}

namespace {

class P3o final : public Algorithm {
 public:
  explicit P3o(const AlgorithmContext& c)
      : update_(c.policy_parameters, minibatch_options(c)), clip_(clip_of(c)), kappa_(c.number("p3o_kappa")) {}
  std::string name() const override { return "p3o"; }
  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    const Eigen::VectorXd violations = (in.episode_costs - in.cost_limits) / in.mean_episode_length;
    Eigen::MatrixXd channels(in.reward_advantages.size(), 1 + in.cost_advantages.cols());
    channels << in.reward_advantages, in.cost_advantages;
    UpdateStats stats = update_.update(policy, in, channels, p3o_objective(violations, clip_, kappa_));
    stats.nu = Eigen::VectorXd::Constant(violations.size(), kappa_).cwiseProduct(
        (violations.array() > 0).cast<double>().matrix());  // the penalty where the constraint was violated
    return stats;
  }
  Eigen::VectorXd state() const override { return update_.state(); }
  void set_state(const Eigen::VectorXd& s) override { update_.set_state(s); }

 private:
  MinibatchPolicyUpdate update_;
  double clip_, kappa_;
};

}  // namespace

AlgorithmEntry p3o_algorithm() {
  std::vector<AlgorithmParameter> p = minibatch_parameters();
  p.push_back(clip_parameter());
  p.push_back(number_parameter("p3o_kappa", 20.0, 0.0, kAnyFinite, "P3O: the exact penalty's weight kappa"));
  return {"p3o", "Penalized PPO (exact penalty of the clipped surrogates)", "Zhang, Shi, Song, Wang, Zhu, Pan 2022",
          true, p, [](const AlgorithmContext& c) { return std::make_unique<P3o>(c); }};
}

}  // namespace saferl
