// TRPO-PID against an independent route: over a step in cost its multiplier is the PID
// controller's closed-form response, and its policy step is TRPO's on (A_R - lambda A_C) / (1 +
// lambda) formed here by hand. (test_constrained_training.cpp: it holds PointCircle's limit; the
// registry-wide tests: its keys, two constraints, exact resume.)

#include <gtest/gtest.h>

#include <cmath>

#include <saferl/algos/algorithm.hpp>
#include <saferl/algos/trust_region.hpp>

#include "../synthetic_batch.hpp"

namespace saferl {
namespace {

// Tests five updates of TRPO-PID with the cost held at d + Delta: with K_D = 0 the multiplier is
// K_P Delta (1 - a_p^k) + K_I Delta k (test_lagrangian.cpp derives it), and each update moves
// the policy exactly as trpo_step does on a twin batch given the hand-made penalised advantage.
TEST(TrpoPid, MultiplierIsThePidResponseAndTheStepIsTrposOnItsPenalisedAdvantage) {
  const double limit = 25, delta = 8, kp = 0.3, ki = 0.05, a_p = 0.9;
  AlgorithmContext ctx;
  ctx.parameters = {{"pid_kp", kp}, {"pid_ki", ki}, {"pid_kd", 0.0}, {"pid_p_average", a_p}};
  const auto algo = make_algorithm("trpo_pid", ctx);
  SyntheticBatch batch(3000, 31), twin(3000, 31);
  for (SyntheticBatch* b : {&batch, &twin}) {
    b->set_cost(1.0, limit + delta, 5);
    b->input.cost_limits = Eigen::VectorXd::Constant(1, limit);
  }
  for (int k = 1; k <= 5; ++k) {
    const UpdateStats stats = algo->update(batch.policy, batch.input);
    const double lambda = kp * delta * (1 - std::pow(a_p, k)) + ki * delta * k;
    ASSERT_EQ(stats.nu.size(), 1);
    EXPECT_NEAR(stats.nu(0), lambda, 1e-12) << "k = " << k;
    const Eigen::VectorXd advantage =
        (twin.input.reward_advantages - lambda * twin.input.cost_advantages.col(0)) / (1 + lambda);
    trpo_step(twin.policy, twin.input, advantage, ctx.trust_region);
    EXPECT_LT((batch.policy.parameters() - twin.policy.parameters()).norm(),
              1e-9 * twin.policy.parameters().norm())
        << "k = " << k;
    EXPECT_TRUE(stats.accepted) << "k = " << k;
  }
  EXPECT_GT(algo->state().size(), 0) << "the controller's state is the checkpoint's";
}

}  // namespace
}  // namespace saferl
