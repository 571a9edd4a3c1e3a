#pragma once
// A synthetic batch for the policy-update tests (test_algorithms.cpp, algos/).

#include <cmath>
#include <cstdint>
#include <random>

#include <saferl/algos/algorithm.hpp>

namespace saferl {

// A point-robot-sized policy and a batch drawn from it: what an update sees of an iteration.
struct SyntheticBatch {
  GaussianPolicy policy{GaussianPolicySpec{9, 2, {64, 32}, Activation::tanh, 1.0}};
  Eigen::MatrixXd observations, actions;
  Eigen::VectorXd log_likelihoods;
  UpdateInput input;

  SyntheticBatch(Eigen::Index n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    policy.initialize(rng);
    std::normal_distribution<double> normal;
    observations.resize(9, n);
    for (Eigen::Index k = 0; k < observations.size(); ++k) observations.data()[k] = normal(rng);
    PolicyWorkspace ws;
    policy.sample(observations, rng, ws, actions, log_likelihoods);
    input.observations = &observations;
    input.actions = &actions;
    input.log_likelihoods = &log_likelihoods;
    // reward favours a large first action, normalised as the trainer does
    Eigen::VectorXd a = actions.row(0).transpose() + 0.1 * observations.row(0).transpose();
    a.array() -= a.mean();
    a /= std::sqrt(a.squaredNorm() / static_cast<double>(n));
    input.reward_advantages = a;
    input.raw_reward_advantages = a;
    input.mean_episode_length = 1.0;
  }

  // one cost whose advantages are the reward's with a share `noise` of independent noise
  // (centred, as the trainer does): the closer to 0, the more parallel g and b
  void set_cost(double noise, double c, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal;
    Eigen::VectorXd a = input.reward_advantages;
    for (Eigen::Index k = 0; k < a.size(); ++k) a(k) += noise * normal(rng);
    a.array() -= a.mean();
    input.cost_advantages = a;
    input.raw_cost_advantages = a;
    input.cost_limits = Eigen::VectorXd::Zero(1);
    input.episode_costs = Eigen::VectorXd::Constant(1, c);
  }

  // s = b'H^-1 b of the batch as CPO computes it
  double s(const TrustRegionOptions& options) {
    TrustRegion tr(policy, input, options);
    const Eigen::VectorXd b = input.mean_episode_length * tr.surrogate_gradient(input.cost_advantages.col(0));
    return b.dot(tr.solve(b));
  }
};

}  // namespace saferl
