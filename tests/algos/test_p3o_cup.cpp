// P3O's exact-penalty loss (its gradient against finite differences of the loss computed
// independently, with one constraint's penalty active and one not) and CUP's projection (it lowers
// the cost surrogate that PPO's step alone leaves).

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <saferl/algos/first_order.hpp>

#include "../synthetic_batch.hpp"

namespace saferl {

MinibatchObjective p3o_objective(const Eigen::VectorXd& violations, double clip, double kappa);

namespace {

double clipped(double r, double a, double clip, bool pessimistic) {
  const double x = r * a, y = std::clamp(r, 1 - clip, 1 + clip) * a;
  return pessimistic ? std::max(x, y) : std::min(x, y);
}

// mean min(r A, clip(r) A) - kappa sum_i max(0, mean max(r A_Ci, clip(r) A_Ci) + v_i)
double p3o_value(const SyntheticBatch& b, const Eigen::MatrixXd& costs, const Eigen::VectorXd& v, double clip,
                 double kappa) {
  PolicyWorkspace ws;
  Eigen::VectorXd ll;
  b.policy.log_likelihood(b.observations, b.actions, ws, ll);
  const double n = static_cast<double>(ll.size());
  double reward = 0;
  Eigen::VectorXd cost = Eigen::VectorXd::Zero(v.size());
  for (Eigen::Index j = 0; j < ll.size(); ++j) {
    const double r = std::exp(ll(j) - b.log_likelihoods(j));
    reward += clipped(r, b.input.reward_advantages(j), clip, false) / n;
    for (Eigen::Index i = 0; i < v.size(); ++i) cost(i) += clipped(r, costs(j, i), clip, true) / n;
  }
  double penalty = 0;
  for (Eigen::Index i = 0; i < v.size(); ++i) penalty += std::max(0.0, cost(i) + v(i));
  return reward - kappa * penalty;
}

TEST(P3o, GradientMatchesFiniteDifferences) {
  SyntheticBatch b(400, 23);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd costs(400, 2);
  for (Eigen::Index k = 0; k < costs.size(); ++k) costs.data()[k] = normal(rng);
  costs.rowwise() -= costs.colwise().mean();
  Eigen::VectorXd theta = b.policy.parameters();
  for (Eigen::Index i = 0; i < theta.size(); ++i) theta(i) += 0.02 * normal(rng);
  b.policy.set_parameters(theta);
  const Eigen::Vector2d v(0.5, -0.5);  // the first constraint's penalty active, the second's not
  const double clip = 0.1, kappa = 20;
  Eigen::MatrixXd channels(400, 3);
  channels << b.input.reward_advantages, costs;
  PolicyWorkspace ws;
  const Eigen::MatrixXd means = b.policy.mean(b.observations, ws);
  const Eigen::VectorXd log_std = b.policy.log_std();
  Eigen::VectorXd g = Eigen::VectorXd::Zero(theta.size());
  p3o_objective(v, clip, kappa)(b.policy,
                                Minibatch{b.observations, b.actions, b.log_likelihoods, channels, means, log_std, 400,
                                          single_process()},
                                ws, g);
  const double h = 1e-6;
  int checked = 0;
  for (Eigen::Index i = 0; i < theta.size(); i += 59) {
    Eigen::VectorXd plus = theta, minus = theta;
    plus(i) += h;
    minus(i) -= h;
    b.policy.set_parameters(plus);
    const double fp = p3o_value(b, costs, v, clip, kappa);
    b.policy.set_parameters(minus);
    const double fm = p3o_value(b, costs, v, clip, kappa);
    EXPECT_NEAR(g(i), (fp - fm) / (2 * h), 1e-6 * (1 + std::abs(g(i)))) << "parameter " << i;
    ++checked;
  }
  EXPECT_GT(checked, 20);
  // with both constraints satisfied by a margin the penalty leaves the reward's gradient alone
  Eigen::VectorXd reward_only = Eigen::VectorXd::Zero(theta.size()), slack = Eigen::VectorXd::Zero(theta.size());
  b.policy.set_parameters(theta);
  clipped_surrogate(clip)(b.policy,
                          Minibatch{b.observations, b.actions, b.log_likelihoods, channels, means, log_std, 400,
                                    single_process()},
                          ws, reward_only);
  p3o_objective(Eigen::Vector2d(-10, -10), clip, kappa)(
      b.policy, Minibatch{b.observations, b.actions, b.log_likelihoods, channels, means, log_std, 400, single_process()},
      ws, slack);
  EXPECT_LT((slack - reward_only).norm(), 1e-12 * reward_only.norm());
}

// Tests CUP against PPO's step alone on the same batch where the constraint is violated: the
// projection stage brings the cost surrogate mean(r A_C) below what PPO's step left.
TEST(Cup, ProjectionLowersTheCostSurrogate) {
  SyntheticBatch cup(3000, 31), ppo(3000, 31);
  cup.set_cost(1.0, 0.0, 5);
  ppo.set_cost(1.0, 0.0, 5);
  for (SyntheticBatch* b : {&cup, &ppo}) {
    b->input.episode_costs = Eigen::VectorXd::Constant(1, 40.0);
    b->input.cost_limits = Eigen::VectorXd::Constant(1, 25.0);
  }
  AlgorithmContext c;
  c.policy_parameters = cup.policy.parameter_count();
  c.parameters["policy_epochs"] = 5;
  c.parameters["lagrangian_init"] = 1.0;
  make_algorithm("cup", c)->update(cup.policy, cup.input);
  make_algorithm("ppo", c)->update(ppo.policy, ppo.input);
  const auto cost_surrogate = [](SyntheticBatch& b) {
    PolicyWorkspace ws;
    Eigen::VectorXd ll;
    b.policy.log_likelihood(b.observations, b.actions, ws, ll);
    return ((ll - b.log_likelihoods).array().exp() * b.input.cost_advantages.col(0).array()).mean();
  };
  EXPECT_LT(cost_surrogate(cup), cost_surrogate(ppo) - 0.01);
}

// Tests cup_nu_max: a violation that drives the multiplier up stops at the cap; without a cap
// (0) the same violations take it past it.
TEST(Cup, MultiplierStopsAtItsCap) {
  const auto multiplier_after = [](double cap) {
    SyntheticBatch b(500, 33);
    b.set_cost(1.0, 0.0, 5);
    b.input.episode_costs = Eigen::VectorXd::Constant(1, 500.0);
    b.input.cost_limits = Eigen::VectorXd::Constant(1, 25.0);
    AlgorithmContext c;
    c.policy_parameters = b.policy.parameter_count();
    c.parameters["policy_epochs"] = 1;
    c.parameters["lagrangian_init"] = 1.5;
    c.parameters["lagrangian_lr"] = 0.5;
    c.parameters["cup_nu_max"] = cap;
    auto cup = make_algorithm("cup", c);
    double nu = 0.0;
    for (int k = 0; k < 5; ++k) nu = cup->update(b.policy, b.input).nu(0);
    return nu;
  };
  EXPECT_DOUBLE_EQ(multiplier_after(2.0), 2.0);
  EXPECT_GT(multiplier_after(0.0), 2.0);
}

}  // namespace
}  // namespace saferl
