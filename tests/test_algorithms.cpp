// The policy updates on synthetic batches, where the problem CPO solves can be set up exactly:
// the feasibility case, how g and b are aligned, and what the line search must accept.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <saferl/algos/algorithm.hpp>
#include <saferl/core/cpo_dual.hpp>

#include "synthetic_batch.hpp"

namespace saferl {
namespace {

// Tests that in case 1 (pi_k infeasible, a feasible step exists) the line search enforces the
// constraints only, as Algorithm 1 does: with g and b strongly aligned the optimum of (11) lowers
// the reward on its way back to feasibility, and that step is taken, not rejected at every fraction.
TEST(CpoUpdate, CaseOneAcceptsAStepThatLowersTheReward) {
  SyntheticBatch batch(4000, 3);
  AlgorithmContext options;
  const double reach = std::sqrt(2.0 * options.trust_region.target_kl * [&] {
    batch.set_cost(0.1, 0.0, 4);
    return batch.s(options.trust_region);
  }());
  batch.set_cost(0.1, 0.3 * reach, 4);  // infeasible by 30% of what the trust region can undo
  const Eigen::VectorXd theta_k = batch.policy.parameters();
  const UpdateStats stats = make_algorithm("cpo", options)->update(batch.policy, batch.input);
  EXPECT_EQ(stats.cpo_case, static_cast<int>(CpoCase::infeasible_point_feasible_step));
  ASSERT_TRUE(stats.accepted) << "the case-1 step was rejected at every fraction";
  EXPECT_LT(stats.surrogate_improvement, 0.0) << "the set-up should make the reward fall";
  EXPECT_LE(stats.cost_change_surrogate(0), 0.0);  // the cost surrogate did not rise
  EXPECT_LE(stats.kl, options.trust_region.target_kl);
  EXPECT_NE(batch.policy.parameters(), theta_k);
}


// Tests cost_margin against its definition by another route: CPO with k standard errors of margin
// on a batch whose J_C has standard error e takes exactly the step of the paper's CPO on the same
// batch with J_C raised by k e (same c, same parameters after the update).
TEST(CpoUpdate, MarginIsThePapersStepOnTheRaisedCost) {
  SyntheticBatch batch(3000, 5);
  batch.set_cost(0.5, -0.02, 6);
  batch.input.episode_cost_errors = Eigen::VectorXd::Constant(1, 0.015);
  const GaussianPolicy start = batch.policy;
  AlgorithmContext margin;
  margin.parameters["cost_margin"] = 2.0;
  const UpdateStats with = make_algorithm("cpo", margin)->update(batch.policy, batch.input);
  const Eigen::VectorXd after_margin = batch.policy.parameters();

  batch.policy = start;
  batch.input.episode_costs(0) += 2.0 * 0.015;
  const UpdateStats paper = make_algorithm("cpo", AlgorithmContext{})->update(batch.policy, batch.input);
  EXPECT_DOUBLE_EQ(with.c(0), -0.02 + 0.03);
  EXPECT_DOUBLE_EQ(paper.c(0), with.c(0));
  EXPECT_EQ(paper.cpo_case, with.cpo_case);
  EXPECT_EQ(batch.policy.parameters(), after_margin);
  EXPECT_GT(with.c(0), 0.0);  // the margin made this feasible point an infeasible one
}

// Tests cost_integral against its recurrence written out by hand: I_k = clamp(I_k-1 + e_k, 0,
// d / K), c_k = e_k + K I_k with e_k = J_C - d; the sum survives a checkpoint through state().
TEST(CpoUpdate, IntegralFollowsItsRecurrenceAndItsState) {
  SyntheticBatch batch(2000, 7);
  batch.set_cost(0.5, 0.0, 8);
  const double d = 1.0, K = 0.5;
  batch.input.cost_limits(0) = d;
  AlgorithmContext context;
  context.parameters["cost_integral"] = K;
  auto cpo = make_algorithm("cpo", context);
  ASSERT_EQ(cpo->state().size(), 1);
  const GaussianPolicy start = batch.policy;
  // violations: up, up past the cap (d / K = 2), down below zero, up again
  const std::vector<double> e = {0.4, 0.9, 1.5, -3.0, 0.2};
  double integral = 0.0;
  for (std::size_t k = 0; k < e.size(); ++k) {
    batch.policy = start;
    batch.input.episode_costs(0) = d + e[k];
    const UpdateStats stats = cpo->update(batch.policy, batch.input);
    integral = std::min(std::max(integral + e[k], 0.0), d / K);
    EXPECT_NEAR(stats.c(0), e[k] + K * integral, 1e-12) << "iteration " << k;
    EXPECT_NEAR(cpo->state()(0), integral, 1e-12);
  }
  // a new CPO given the state continues the same sequence
  auto resumed = make_algorithm("cpo", context);
  resumed->set_state(cpo->state());
  batch.policy = start;
  batch.input.episode_costs(0) = d + 0.7;
  EXPECT_NEAR(resumed->update(batch.policy, batch.input).c(0), 0.7 + K * std::min(integral + 0.7, d / K), 1e-12);
  EXPECT_THROW(resumed->set_state(Eigen::VectorXd::Zero(2)), std::invalid_argument);
  // the paper's CPO carries no state, so that its checkpoints are as before
  EXPECT_EQ(make_algorithm("cpo", AlgorithmContext{})->state().size(), 0);
}

// Tests recovery_fraction against its definition: on a batch where no step reaches feasibility,
// kappa = 1 is the paper's recovery (14); kappa < 1 is still the infeasible case, predicts exactly
// kappa of the recovery's cost decrease, uses the whole trust region, and predicts a larger gain
// of the reward objective than the recovery step.
TEST(CpoUpdate, SofterRecoveryKeepsItsShareOfTheDecrease) {
  SyntheticBatch batch(3000, 11);
  batch.set_cost(1.0, 0.0, 12);
  AlgorithmContext paper;
  const double reach = std::sqrt(2.0 * paper.trust_region.target_kl * batch.s(paper.trust_region));
  batch.set_cost(1.0, 3.0 * reach, 12);  // three times what the trust region can undo
  const GaussianPolicy start = batch.policy;
  const UpdateStats full = make_algorithm("cpo", paper)->update(batch.policy, batch.input);
  ASSERT_EQ(full.cpo_case, static_cast<int>(CpoCase::infeasible_recovery));
  const double decrease = full.c(0) - full.model_constraints(0);
  EXPECT_NEAR(decrease, reach, 1e-6 * reach);
  EXPECT_NEAR(full.model_trust_region, paper.trust_region.target_kl, 1e-9);

  batch.policy = start;
  AlgorithmContext soft;
  soft.parameters["recovery_fraction"] = 0.6;
  const UpdateStats part = make_algorithm("cpo", soft)->update(batch.policy, batch.input);
  EXPECT_EQ(part.cpo_case, static_cast<int>(CpoCase::infeasible_recovery));
  EXPECT_NEAR(part.c(0) - part.model_constraints(0), 0.6 * decrease, 1e-6 * reach);
  EXPECT_NEAR(part.model_trust_region, soft.trust_region.target_kl, 1e-6 * soft.trust_region.target_kl);
  EXPECT_GT(part.model_objective, full.model_objective + 1e-6);
  // the objective a step of 0.8 of the trust region's radius along g alone would gain bounds it:
  // sqrt(1 - 0.6^2) = 0.8 of the radius is left for the reward once 0.6 of the cost direction is used
  EXPECT_LE(part.model_objective, full.model_objective * 0.6 + 0.8 * std::sqrt(2.0 * 0.01 * part.q) + 1e-9);
}

// Tests kl_mean_over_actions by its equivalence (docs/algorithms.md): a trust region measured
// by the KL averaged over k action dimensions, with delta and damping d, is the summed-KL trust
// region with k delta and damping k d: the same TRPO step, up to rounding.
TEST(TrustRegionUpdate, KlAveragedOverActionsIsTheWiderSummedRegion) {
  SyntheticBatch batch(3000, 13);
  const GaussianPolicy start = batch.policy;
  const double k = batch.policy.action_size();
  AlgorithmContext mean;
  mean.trust_region.kl_scale = 1.0 / k;
  mean.trust_region.damping = 0.1;
  const UpdateStats a = make_algorithm("trpo", mean)->update(batch.policy, batch.input);
  const Eigen::VectorXd after_mean = batch.policy.parameters();
  batch.policy = start;
  AlgorithmContext summed;
  summed.trust_region.target_kl = k * 0.01;
  summed.trust_region.damping = k * 0.1;
  const UpdateStats b = make_algorithm("trpo", summed)->update(batch.policy, batch.input);
  ASSERT_TRUE(a.accepted && b.accepted);
  EXPECT_EQ(a.line_search_steps, b.line_search_steps);
  EXPECT_LT((after_mean - batch.policy.parameters()).norm(), 1e-8 * (after_mean - start.parameters()).norm());
  EXPECT_NEAR(a.kl * k, b.kl, 1e-10);  // the reported KL is the trust region's own
  EXPECT_GT(b.kl, 0.01);               // wider than the summed region of 0.01
}

// Tests cost_gradient = step: b_i is the per-step surrogate's gradient, so s = b'H^-1 b is L^2
// times smaller than with b per episode, and r L times, on the same batch.
TEST(CpoUpdate, PerStepCostGradientIsTheEpisodesOverL) {
  SyntheticBatch batch(2000, 17);
  batch.set_cost(0.5, -0.5, 18);
  batch.input.mean_episode_length = 50.0;
  const GaussianPolicy start = batch.policy;
  const UpdateStats episode = make_algorithm("cpo", AlgorithmContext{})->update(batch.policy, batch.input);
  batch.policy = start;
  AlgorithmContext step;
  step.parameters["cost_gradient"] = 1;  // the index of "step"
  const UpdateStats per_step = make_algorithm("cpo", step)->update(batch.policy, batch.input);
  EXPECT_NEAR(per_step.s(0) * 2500.0, episode.s(0), 1e-9 * episode.s(0));
  EXPECT_NEAR(per_step.r(0) * 50.0, episode.r(0), 1e-9 * std::abs(episode.r(0)));
  EXPECT_EQ(per_step.c(0), episode.c(0));
}

// Tests Proposition 2's two terms against their formulas computed here from the policy after the
// step: the discounted surrogate mean over episodes of sum_t gamma^t (ratio_t - 1) A_t and the
// worst case sqrt(2 KL) gamma max|ratio A| / (1 - gamma)^2.
TEST(CpoUpdate, PropositionTwoTermsAreTheirFormulas) {
  SyntheticBatch batch(2000, 19);
  batch.set_cost(0.5, -0.3, 20);
  const double gamma = 0.99;
  batch.input.cost_gamma = gamma;
  batch.input.episodes_begun = 4;  // four episodes of 500 steps
  batch.input.cost_discounts.resize(2000);
  for (Eigen::Index j = 0; j < 2000; ++j) batch.input.cost_discounts(j) = std::pow(gamma, static_cast<double>(j % 500));
  const GaussianPolicy start = batch.policy;
  const UpdateStats stats = make_algorithm("cpo", AlgorithmContext{})->update(batch.policy, batch.input);
  ASSERT_TRUE(stats.accepted);
  PolicyWorkspace ws;
  Eigen::VectorXd ll;
  batch.policy.log_likelihood(batch.observations, batch.actions, ws, ll);
  const Eigen::ArrayXd ratio = (ll - batch.log_likelihoods).array().exp();
  const Eigen::ArrayXd a = batch.input.raw_cost_advantages.col(0).array();
  const double change = ((ratio - 1.0) * batch.input.cost_discounts.array() * a).sum() / 4.0;
  const double penalty = std::sqrt(2.0 * stats.kl) * gamma * (ratio * a).abs().maxCoeff() / ((1 - gamma) * (1 - gamma));
  ASSERT_EQ(stats.cost_change_discounted.size(), 1);
  EXPECT_NEAR(stats.cost_change_discounted(0), change, 1e-9 * (1 + std::abs(change)));
  EXPECT_NEAR(stats.cost_bound_penalty(0), penalty, 1e-9 * penalty);
  EXPECT_GT(penalty, 0.0);
}

}  // namespace
}  // namespace saferl
