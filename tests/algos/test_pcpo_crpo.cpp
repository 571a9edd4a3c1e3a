// PCPO's projection and CRPO's switching on synthetic batches, against their definitions: the
// projected step lies on the linearised constraint's boundary and differs from the reward step
// along H^-1 b only; a CRPO step is TRPO's step on the advantage its rule picks.

#include <gtest/gtest.h>

#include <cmath>

#include <saferl/algos/algorithm.hpp>

#include "../synthetic_batch.hpp"

namespace saferl {
namespace {

struct Model {
  Eigen::VectorXd theta_k, g, b, hg, hb;
};

Model model_of(SyntheticBatch& batch, const TrustRegionOptions& options) {
  TrustRegion tr(batch.policy, batch.input, options);
  Model m;
  m.theta_k = tr.theta_k();
  m.g = tr.surrogate_gradient(batch.input.reward_advantages);
  m.b = batch.input.mean_episode_length * tr.surrogate_gradient(batch.input.cost_advantages.col(0));
  m.hg = tr.solve(m.g);
  m.hb = tr.solve(m.b);
  return m;
}

AlgorithmContext context(const std::string& key = "", double value = 0.0) {
  AlgorithmContext c;
  if (!key.empty()) c.parameters[key] = value;
  return c;
}

// Tests the projection where the reward step would break the linearised constraint: the step
// lands on its boundary, c + b'x = 0, and x - x_R is a non-positive multiple of H^-1 b; where the
// reward step keeps it, the step is the reward step itself.
TEST(Pcpo, ProjectsTheRewardStepOntoTheLinearisedConstraint) {
  for (const double c : {0.3, -50.0}) {
    SyntheticBatch batch(3000, 8);
    batch.set_cost(1.0, c, 9);
    const AlgorithmContext ctx = context();
    const Model m = model_of(batch, ctx.trust_region);
    const Eigen::VectorXd x_r = std::sqrt(2 * ctx.trust_region.target_kl / m.g.dot(m.hg)) * m.hg;
    make_algorithm("pcpo", ctx)->update(batch.policy, batch.input);
    const Eigen::VectorXd x = batch.policy.parameters() - m.theta_k;
    if (c > 0) {
      ASSERT_GT(c + m.b.dot(x_r), 0.0) << "the reward step must violate the linear model here";
      EXPECT_NEAR(c + m.b.dot(x), 0.0, 1e-9 * (std::abs(c) + std::abs(m.b.dot(x_r))));
      const Eigen::VectorXd d = x - x_r;
      const double along = d.dot(m.hb) / m.hb.squaredNorm();
      EXPECT_LT(along, 0.0);
      EXPECT_LT((d - along * m.hb).norm(), 1e-9 * d.norm()) << "the correction is along H^-1 b only";
    } else {
      EXPECT_LT(c + m.b.dot(x_r), 0.0);
      EXPECT_LT((x - x_r).norm(), 1e-12 * x_r.norm());
    }
  }
}

// Tests CRPO's rule: above limit + tolerance the step is TRPO's on the cost's negated advantages
// (and the cost surrogate falls); within the tolerance, or under the limit, TRPO's on the reward.
TEST(Crpo, StepsOnTheCostWhenViolatedAndOnTheRewardOtherwise) {
  struct Case {
    double c, tolerance;
    bool cost_step;
  };
  for (const Case k : {Case{2.0, 0.0, true}, Case{0.5, 1.0, false}, Case{-1.0, 0.0, false}}) {
    SyntheticBatch batch(3000, 21), twin(3000, 21);
    batch.set_cost(1.0, k.c, 4);
    twin.set_cost(1.0, k.c, 4);
    const AlgorithmContext ctx = context("crpo_tolerance", k.tolerance);
    const UpdateStats stats = make_algorithm("crpo", ctx)->update(batch.policy, batch.input);
    const Eigen::VectorXd lower_cost = -twin.input.cost_advantages.col(0);
    trpo_step(twin.policy, twin.input, k.cost_step ? lower_cost : twin.input.reward_advantages, ctx.trust_region);
    EXPECT_EQ(batch.policy.parameters(), twin.policy.parameters()) << "c = " << k.c;
    EXPECT_EQ(stats.nu(0), k.cost_step ? 1.0 : 0.0);
    ASSERT_TRUE(stats.accepted);
  }
}

}  // namespace
}  // namespace saferl
