// The policy updates on synthetic batches, where the problem CPO solves can be set up exactly:
// the feasibility case, how g and b are aligned, and what the line search must accept.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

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

}  // namespace
}  // namespace saferl
