// First-Order Constrained Optimization in Policy Space (Zhang, Vuong, Ross 2020), Algorithm 1:
// the multipliers first, nu <- clip(nu + step (J_C - d), 0, nu_max) (here the peer's Adam step on
// the dual, lagrangian.hpp, capped at focops_nu_max), then epochs of minibatch steps on the
// loss of their eq. (9)-(10),
//   L(theta) = mean_j [ KL(pi_theta || pi_k)[s_j] - (1/lambda) r_j A_j ] 1{ KL(pi_theta || pi_k)[s_j] <= eta },
// with r_j = pi_theta(a_j|s_j) / pi_k(a_j|s_j), A_j the penalised advantage
// (A_R - nu A_C) / (1 + nu) (the peer's form of the paper's A - nu A_C), and the indicator on the
// per-state KL taken as a constant. lambda (focops_lam) sets how far the step goes toward the
// optimal update policy pi* of their eq. (5); eta (focops_eta) drops the states the policy has
// already moved far on.
#include <cmath>
#include <numbers>

#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/first_order.hpp"
#include "saferl/algos/lagrangian.hpp"

namespace saferl {

// FOCOPS's minibatch objective, -L above (maximised); declared for its tests
MinibatchObjective focops_objective(double lambda, double eta);

MinibatchObjective focops_objective(double lambda, double eta) {
  return [lambda, eta](const GaussianPolicy& policy, const Minibatch& b, PolicyWorkspace& ws,
                       Eigen::Ref<Eigen::VectorXd> gradient) {
    const Eigen::Index k = b.observations.cols(), act = policy.action_size();
    const Eigen::Index net = policy.mean_network().parameter_count();
    const Eigen::MatrixXd mu = policy.mean(b.observations, ws);  // (the forward pass backward() needs)
    const Eigen::ArrayXd log_std = policy.log_std().array(), old_log_std = b.old_log_std.array();
    const Eigen::ArrayXd var = (2 * log_std).exp(), old_var = (2 * old_log_std).exp(), inv_std = (-log_std).exp();
    Eigen::MatrixXd out(act, k);  // d(objective)/d(mean), per sample
    Eigen::VectorXd log_std_gradient = Eigen::VectorXd::Zero(act);
    for (Eigen::Index j = 0; j < k; ++j) {
      const Eigen::ArrayXd diff = (mu.col(j) - b.old_means.col(j)).array();
      const double kl = (old_log_std - log_std + (var + diff.square()) / (2 * old_var) - 0.5).sum();
      if (!(kl <= eta)) {
        out.col(j).setZero();
        continue;
      }
      const Eigen::ArrayXd z = (b.actions.col(j) - mu.col(j)).array() * inv_std;
      const double log_ratio = -0.5 * z.square().sum() - log_std.sum() -
                               0.5 * static_cast<double>(act) * std::log(2 * std::numbers::pi) - b.old_log_likelihoods(j);
      const double w = std::exp(log_ratio) * b.advantages(j) / lambda;  // d(r A / lambda) = w grad log pi
      out.col(j) = (w * z * inv_std - diff / old_var).matrix();
      log_std_gradient += (w * (z.square() - 1.0) - (var / old_var - 1.0)).matrix();
    }
    Eigen::VectorXd g(policy.parameter_count());
    policy.mean_network().backward(b.observations, ws.network, out, g.head(net));
    g.tail(act) = log_std_gradient;
    gradient += g / static_cast<double>(b.whole_size);
  };
}

AlgorithmEntry focops_algorithm() {
  using Update = PenalisedPpo<LagrangeMultiplier>;
  std::vector<AlgorithmParameter> p = minibatch_parameters();
  for (AlgorithmParameter& q : LagrangeMultiplier::parameters()) p.push_back(std::move(q));
  p.push_back(number_parameter("focops_lam", 1.5, 1e-6, kAnyFinite, "FOCOPS: the temperature lambda of its eq. (5)"));
  p.push_back(number_parameter("focops_eta", 0.02, 0.0, kAnyFinite,
                               "FOCOPS: states whose KL(pi_theta || pi_k) exceeds it leave the loss"));
  p.push_back(number_parameter("focops_nu_max", 2.0, 0.0, kAnyFinite, "FOCOPS: the multipliers' upper bound"));
  return {"focops", "First-order constrained optimisation in policy space", "Zhang, Vuong, Ross 2020", true, p,
          [](const AlgorithmContext& c) {
            LagrangeMultiplier nu(c.cost_count, c.number("lagrangian_init"), c.number("lagrangian_lr"),
                                  c.number("focops_nu_max"));
            return std::make_unique<Update>("focops", c, focops_objective(c.number("focops_lam"), c.number("focops_eta")),
                                            std::move(nu));
          }};
}

}  // namespace saferl
