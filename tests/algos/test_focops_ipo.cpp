// FOCOPS's loss (a new one: its gradient against finite differences of the loss computed
// independently here) and IPO's barrier penalty against its closed form.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include <saferl/algos/first_order.hpp>

#include "../synthetic_batch.hpp"

namespace saferl {
namespace {

// -mean_j [KL(pi || pi_k)[s_j] - r_j A_j / lambda] 1{KL <= eta}, from the policy's public passes
double focops_value(const GaussianPolicy& policy, const SyntheticBatch& b, const Eigen::MatrixXd& old_means,
                    const Eigen::VectorXd& old_log_std, double lambda, double eta) {
  PolicyWorkspace ws;
  const Eigen::MatrixXd mu = policy.mean(b.observations, ws);
  Eigen::VectorXd ll;
  policy.log_likelihood(b.observations, b.actions, ws, ll);
  double sum = 0;
  for (Eigen::Index j = 0; j < mu.cols(); ++j) {
    double kl = 0;
    for (Eigen::Index d = 0; d < mu.rows(); ++d) {
      const double s = std::exp(policy.log_std()(d)), so = std::exp(old_log_std(d));
      const double diff = mu(d, j) - old_means(d, j);
      kl += std::log(so / s) + (s * s + diff * diff) / (2 * so * so) - 0.5;
    }
    if (kl > eta) continue;
    sum -= kl - std::exp(ll(j) - b.log_likelihoods(j)) * b.input.reward_advantages(j) / lambda;
  }
  return sum / static_cast<double>(mu.cols());
}

// Tests the gradient of FOCOPS's objective at a policy moved away from pi_k (so that the KL term
// is not flat and some states are past eta) against central differences, and the indicator's
// effect: with eta = 0 nothing is left and the gradient is zero.
TEST(Focops, GradientMatchesFiniteDifferences) {
  SyntheticBatch b(400, 17);
  PolicyWorkspace ws;
  const Eigen::MatrixXd old_means = b.policy.mean(b.observations, ws);
  const Eigen::VectorXd old_log_std = b.policy.log_std();
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  Eigen::VectorXd theta = b.policy.parameters();
  for (Eigen::Index i = 0; i < theta.size(); ++i) theta(i) += 0.03 * normal(rng);
  b.policy.set_parameters(theta);
  const double lambda = 1.5, eta = 0.02;
  const auto gradient_of = [&](double e) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(theta.size());
    kl_regularised_surrogate(lambda, e)(b.policy,
                                Minibatch{b.observations, b.actions, b.log_likelihoods, b.input.reward_advantages,
                                          old_means, old_log_std, b.observations.cols(), single_process()},
                                ws, g);
    return g;
  };
  const Eigen::VectorXd g = gradient_of(eta);
  const double h = 1e-6;
  int checked = 0;
  const auto check = [&](Eigen::Index i) {
    Eigen::VectorXd plus = theta, minus = theta;
    plus(i) += h;
    minus(i) -= h;
    b.policy.set_parameters(plus);
    const double fp = focops_value(b.policy, b, old_means, old_log_std, lambda, eta);
    b.policy.set_parameters(minus);
    const double fm = focops_value(b.policy, b, old_means, old_log_std, lambda, eta);
    EXPECT_NEAR(g(i), (fp - fm) / (2 * h), 1e-6 * (1 + std::abs(g(i)))) << "parameter " << i;
    ++checked;
  };
  for (Eigen::Index i = 0; i < theta.size(); i += 61) check(i);
  check(theta.size() - 2);  // the log-stds, the last parameters
  check(theta.size() - 1);
  EXPECT_GT(checked, 20);
  b.policy.set_parameters(theta);
  EXPECT_EQ(gradient_of(0.0).norm(), 0.0) << "eta = 0 leaves no state in the loss";
  EXPECT_GT(g.norm(), 0.0);
}

// Tests IPO's penalty kappa / (d - J_C) (kappa 0.01, limit 25) as the update reports it: the
// closed form where it is under its cap 1, the cap near the limit and past it.
TEST(Ipo, PenaltyIsTheBarriersGradientCapped) {
  for (const auto& [cost, expected] : std::vector<std::pair<double, double>>{{24.0, 0.01}, {24.995, 1.0}, {30.0, 1.0}, {5.0, 0.0005}}) {
    SyntheticBatch b(500, 2);
    b.set_cost(1.0, 0.0, 3);
    b.input.episode_costs = Eigen::VectorXd::Constant(1, cost);
    b.input.cost_limits = Eigen::VectorXd::Constant(1, 25.0);
    AlgorithmContext c;
    c.policy_parameters = b.policy.parameter_count();
    c.parameters["policy_epochs"] = 1;
    const UpdateStats stats = make_algorithm("ipo", c)->update(b.policy, b.input);
    EXPECT_NEAR(stats.nu(0), expected, 1e-12) << "J_C = " << cost;
  }
}

}  // namespace
}  // namespace saferl
