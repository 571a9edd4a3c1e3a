// PPO's clipped-surrogate update (first_order.hpp): its gradient against finite differences of the
// clipped objective, the early stop, and the update's rise of the surrogate.

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <cmath>
#include <random>

#include <saferl/algos/first_order.hpp>

#include "../synthetic_batch.hpp"

namespace saferl {
namespace {

// the clipped objective mean_j min(r_j A_j, clip(r_j) A_j) at the policy's current parameters
double clipped_objective(const SyntheticBatch& b, double clip) {
  PolicyWorkspace ws;
  Eigen::VectorXd ll;
  b.policy.log_likelihood(b.observations, b.actions, ws, ll);
  double sum = 0.0;
  for (Eigen::Index j = 0; j < ll.size(); ++j) {
    const double r = std::exp(ll(j) - b.log_likelihoods(j)), a = b.input.reward_advantages(j);
    sum += std::min(r * a, std::clamp(r, 1 - clip, 1 + clip) * a);
  }
  return sum / static_cast<double>(ll.size());
}

// Tests the weights (1/B) sum_j w_j grad log pi against central differences of the clipped
// objective away from theta_k, where a share of the ratios lies outside the clip range (there
// the clipped term is flat and contributes nothing).
TEST(ClippedSurrogate, GradientMatchesFiniteDifferences) {
  SyntheticBatch b(300, 11);
  const double clip = 0.05;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  Eigen::VectorXd theta = b.policy.parameters();
  for (Eigen::Index i = 0; i < theta.size(); ++i) theta(i) += 0.02 * normal(rng);
  b.policy.set_parameters(theta);
  PolicyWorkspace ws;
  Eigen::VectorXd ll;
  b.policy.log_likelihood(b.observations, b.actions, ws, ll);
  const Eigen::ArrayXd ratios = (ll - b.log_likelihoods).array().exp();
  Eigen::ArrayXd w(ratios.size());
  const double sum = clipped_surrogate_weights(ratios, b.input.reward_advantages.array(), clip, w);
  EXPECT_NEAR(sum / 300.0, clipped_objective(b, clip), 1e-12);
  const Eigen::Index outside = ((ratios < 1 - clip) || (ratios > 1 + clip)).count();
  const Eigen::Index zero = (w == 0.0).count();
  ASSERT_GT(outside, 30) << "the test needs ratios outside the range";
  ASSERT_GT(zero, 10) << "and some of them clipped";
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(theta.size());
  b.policy.weighted_log_likelihood_gradient(b.observations, b.actions, w.matrix(), ws, gradient);
  gradient /= 300.0;
  // the objective has kinks where a ratio crosses the range's ends: a step small enough that
  // none does on the probed directions
  const double h = 1e-6;
  int checked = 0;
  for (Eigen::Index i = 0; i < theta.size(); i += 97) {
    Eigen::VectorXd plus = theta, minus = theta;
    plus(i) += h;
    minus(i) -= h;
    b.policy.set_parameters(plus);
    const double fp = clipped_objective(b, clip);
    b.policy.set_parameters(minus);
    const double fm = clipped_objective(b, clip);
    EXPECT_NEAR(gradient(i), (fp - fm) / (2 * h), 1e-6 * (1 + std::abs(gradient(i)))) << "parameter " << i;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

// Tests that the update raises the clipped surrogate, stops after the epoch in which the KL passed
// its target, and that a second update (its state restored in a fresh object) continues exactly.
TEST(ClippedSurrogate, UpdateRisesStopsEarlyAndResumesExactly) {
  SyntheticBatch b(2000, 4);
  MinibatchOptions o;
  o.epochs = 50;
  o.minibatch = 64;
  o.target_kl = 0.01;
  o.iterations = 10;
  MinibatchPolicyUpdate update(b.policy.parameter_count(), o);
  const UpdateStats stats = update.update(b.policy, b.input, b.input.reward_advantages, clipped_surrogate(0.2));
  EXPECT_GT(stats.surrogate_improvement, 0.0);
  EXPECT_GT(stats.kl, o.target_kl) << "stopped by the KL";
  EXPECT_LT(stats.line_search_steps, o.epochs);
  EXPECT_GE(stats.line_search_steps, 1);
  EXPECT_DOUBLE_EQ(stats.step_fraction, o.learning_rate);  // the first update's rate, before the decay

  // the next update from a copy of the state equals the original's next update
  MinibatchPolicyUpdate copy(b.policy.parameter_count(), o);
  copy.set_state(update.state());
  GaussianPolicy twin = b.policy;
  const UpdateStats a = update.update(b.policy, b.input, b.input.reward_advantages, clipped_surrogate(0.2));
  const UpdateStats c = copy.update(twin, b.input, b.input.reward_advantages, clipped_surrogate(0.2));
  EXPECT_EQ(b.policy.parameters(), twin.parameters());
  EXPECT_DOUBLE_EQ(a.step_fraction, o.learning_rate * 0.9);  // linear decay: 1 - 1/10
  EXPECT_EQ(a.line_search_steps, c.line_search_steps);
  EXPECT_THROW(copy.set_state(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

// Tests policy_shuffle = epoch: the first epoch's order is the per-update one (one epoch gives the
// same parameters bit for bit), and later epochs take new orders (three epochs differ).
TEST(ClippedSurrogate, ReshufflingEachEpochChangesOnlyTheLaterEpochs) {
  const auto trained = [](int epochs, bool reshuffle) {
    SyntheticBatch b(1000, 6);
    MinibatchOptions o;
    o.epochs = epochs;
    o.target_kl = 0.0;  // every epoch runs
    o.reshuffle_each_epoch = reshuffle;
    MinibatchPolicyUpdate update(b.policy.parameter_count(), o);
    update.update(b.policy, b.input, b.input.reward_advantages, clipped_surrogate(0.2));
    return Eigen::VectorXd(b.policy.parameters());
  };
  EXPECT_EQ(trained(1, false), trained(1, true));
  EXPECT_NE(trained(3, false), trained(3, true));
}

// Tests the minibatch hook (the critics' steps inside the policy's loop): it sees every minibatch
// of every epoch run, in order, each epoch covering the batch once, and no more once the KL stop
// ends the epochs.
TEST(ClippedSurrogate, MinibatchHookSeesEveryMinibatchOfTheEpochsRun) {
  SyntheticBatch b(1000, 8);
  MinibatchOptions o;
  o.epochs = 50;
  o.minibatch = 64;
  o.target_kl = 0.01;
  o.reshuffle_each_epoch = true;
  std::vector<std::vector<Eigen::Index>> seen;  // the columns of each call
  b.input.minibatch_hook = [&](const std::vector<Eigen::Index>& order, Eigen::Index start, Eigen::Index size) {
    seen.emplace_back(order.begin() + start, order.begin() + start + size);
  };
  MinibatchPolicyUpdate update(b.policy.parameter_count(), o);
  const UpdateStats stats = update.update(b.policy, b.input, b.input.reward_advantages, clipped_surrogate(0.2));
  ASSERT_LT(stats.line_search_steps, o.epochs) << "the KL stop should end the epochs";
  const std::size_t per_epoch = (1000 + 63) / 64;
  ASSERT_EQ(seen.size(), per_epoch * static_cast<std::size_t>(stats.line_search_steps));
  for (int e = 0; e < stats.line_search_steps; ++e) {
    std::vector<Eigen::Index> all;
    for (std::size_t j = 0; j < per_epoch; ++j) {
      const auto& mb = seen[static_cast<std::size_t>(e) * per_epoch + j];
      EXPECT_EQ(mb.size(), j + 1 < per_epoch ? 64u : 1000u - 64u * (per_epoch - 1));
      all.insert(all.end(), mb.begin(), mb.end());
    }
    std::sort(all.begin(), all.end());
    for (Eigen::Index k = 0; k < 1000; ++k) EXPECT_EQ(all[static_cast<std::size_t>(k)], k) << "epoch " << e;
  }
}

}  // namespace
}  // namespace saferl
