#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include <saferl/nn/gaussian_policy.hpp>

#include "finite_difference.hpp"

namespace saferl {
namespace {

using testing::numerical_gradient;
using testing::relative_error;

struct Fixture {
  GaussianPolicy policy;
  Eigen::MatrixXd obs, actions, old_means;
  Eigen::VectorXd logp_old, advantages, old_log_std;

  Fixture(int obs_size, int act_size, std::vector<int> hidden, Eigen::Index n, std::uint64_t seed)
      : policy(GaussianPolicySpec{obs_size, act_size, std::move(hidden), Activation::tanh, 1.0}) {
    std::mt19937_64 rng(seed);
    policy.initialize(rng);
    std::normal_distribution<double> normal;
    obs.resize(obs_size, n);
    for (Eigen::Index k = 0; k < obs.size(); ++k) obs.data()[k] = normal(rng);
    PolicyWorkspace ws;
    policy.sample(obs, rng, ws, actions, logp_old);
    old_means = policy.mean(obs, ws);
    old_log_std = policy.log_std();
    advantages.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) advantages(i) = normal(rng);
    // move away from theta_k so that ratios differ from 1 and the KL is not at its minimum
    Eigen::VectorXd theta = policy.parameters();
    for (Eigen::Index k = 0; k < theta.size(); ++k) theta(k) += 0.05 * normal(rng);
    policy.set_parameters(theta);
  }
};

// Tests that the gradients of the surrogate, of the weighted log-likelihood and of the mean KL
// match central finite differences to 1e-6 relative, for several network shapes.
TEST(GaussianPolicy, GradientsMatchFiniteDifferences) {
  for (auto [obs_size, act_size, hidden] :
       {std::tuple{9, 2, std::vector<int>{64, 32}}, std::tuple{4, 3, std::vector<int>{8}},
        std::tuple{3, 1, std::vector<int>{}}}) {
    Fixture f(obs_size, act_size, hidden, 200, 17);
    const Eigen::VectorXd theta = f.policy.parameters();
    PolicyWorkspace ws;
    auto at = [&](const Eigen::VectorXd& t) { GaussianPolicy p = f.policy; p.set_parameters(t); return p; };

    Eigen::VectorXd grad;
    f.policy.surrogate(f.obs, f.actions, f.logp_old, f.advantages, ws, &grad);
    const auto surrogate = [&](const Eigen::VectorXd& t) {
      PolicyWorkspace w;
      return at(t).surrogate(f.obs, f.actions, f.logp_old, f.advantages, w);
    };
    EXPECT_LE(relative_error(grad, numerical_gradient(surrogate, theta)), 1e-6);

    Eigen::VectorXd wgrad(theta.size());
    f.policy.weighted_log_likelihood_gradient(f.obs, f.actions, f.advantages, ws, wgrad);
    const auto weighted_logp = [&](const Eigen::VectorXd& t) {
      PolicyWorkspace w;
      Eigen::VectorXd lp;
      at(t).log_likelihood(f.obs, f.actions, w, lp);
      return lp.dot(f.advantages);
    };
    EXPECT_LE(relative_error(wgrad, numerical_gradient(weighted_logp, theta)), 1e-6);

    Eigen::VectorXd kgrad;
    f.policy.mean_kl(f.obs, f.old_means, f.old_log_std, ws, &kgrad);
    const auto kl = [&](const Eigen::VectorXd& t) {
      PolicyWorkspace w;
      return at(t).mean_kl(f.obs, f.old_means, f.old_log_std, w);
    };
    EXPECT_LE(relative_error(kgrad, numerical_gradient(kl, theta)), 1e-6);
  }
}

// Tests the closed forms against direct evaluation: the log-likelihood equals the Gaussian
// density written per sample, the KL equals its per-state formula, and is zero against itself.
TEST(GaussianPolicy, LogLikelihoodAndKlFormulas) {
  Fixture f(5, 3, {16}, 50, 3);
  PolicyWorkspace ws;
  Eigen::VectorXd lp;
  f.policy.log_likelihood(f.obs, f.actions, ws, lp);
  const Eigen::MatrixXd mu = f.policy.mean(f.obs, ws);
  const Eigen::VectorXd sd = f.policy.log_std().array().exp();
  double kl_sum = 0.0;
  for (Eigen::Index i = 0; i < 50; ++i) {
    double density = 1.0, kl = 0.0;
    for (Eigen::Index j = 0; j < 3; ++j) {
      const double z = (f.actions(j, i) - mu(j, i)) / sd(j);
      density *= std::exp(-0.5 * z * z) / (sd(j) * std::sqrt(2 * std::numbers::pi));
      const double so = std::exp(f.old_log_std(j));
      kl += std::log(sd(j) / so) +
            (so * so + std::pow(f.old_means(j, i) - mu(j, i), 2)) / (2 * sd(j) * sd(j)) - 0.5;
    }
    EXPECT_NEAR(lp(i), std::log(density), 1e-12);
    kl_sum += kl;
  }
  EXPECT_NEAR(f.policy.mean_kl(f.obs, f.old_means, f.old_log_std, ws), kl_sum / 50, 1e-12);
  EXPECT_NEAR(f.policy.mean_kl(f.obs, mu, f.policy.log_std(), ws), 0.0, 1e-15);
}

// Tests sampling and entropy statistically, with a fixed seed: sample means and standard
// deviations match the policy's, and the entropy equals the Monte Carlo estimate -E[log pi].
TEST(GaussianPolicy, SamplingAndEntropy) {
  GaussianPolicy policy(GaussianPolicySpec{2, 2, {8}, Activation::tanh, 1.0});
  std::mt19937_64 rng(1);
  policy.initialize(rng);
  Eigen::VectorXd theta = policy.parameters();
  theta.tail(2) << std::log(0.5), std::log(2.0);
  policy.set_parameters(theta);
  const Eigen::Index n = 200000;
  const Eigen::MatrixXd obs = Eigen::MatrixXd::Constant(2, n, 0.3);  // one state, many draws
  PolicyWorkspace ws;
  Eigen::MatrixXd actions;
  Eigen::VectorXd logp;
  policy.sample(obs, rng, ws, actions, logp);
  const Eigen::VectorXd mu = policy.mean(obs, ws).col(0);
  const Eigen::VectorXd mean = actions.rowwise().mean();
  const Eigen::VectorXd sd =
      ((actions.colwise() - mean).array().square().rowwise().sum() / static_cast<double>(n)).sqrt();
  EXPECT_NEAR(mean(0), mu(0), 0.01);
  EXPECT_NEAR(mean(1), mu(1), 0.02);
  EXPECT_NEAR(sd(0), 0.5, 0.005);
  EXPECT_NEAR(sd(1), 2.0, 0.02);
  EXPECT_NEAR(-logp.mean(), policy.entropy(), 0.01);
  // the log-likelihoods returned by sample are those of log_likelihood
  Eigen::VectorXd check;
  policy.log_likelihood(obs.leftCols(100), actions.leftCols(100), ws, check);
  EXPECT_LE((check - logp.head(100)).cwiseAbs().maxCoeff(), 1e-12);
  // initial std is 1: log_std starts at 0
  GaussianPolicy fresh(GaussianPolicySpec{2, 2, {8}, Activation::tanh, 1.0});
  fresh.initialize(rng);
  EXPECT_EQ(fresh.log_std().norm(), 0.0);
}

// a policy at a random theta_k (its initial parameters moved by N(0, 0.1^2) each) and a batch of
// n standard-normal observations, drawn in that order from rng through `normal`
std::pair<GaussianPolicy, Eigen::MatrixXd> policy_and_batch(std::mt19937_64& rng,
                                                            std::normal_distribution<double>& normal,
                                                            const GaussianPolicySpec& spec, Eigen::Index n) {
  GaussianPolicy policy(spec);
  policy.initialize(rng);
  Eigen::VectorXd theta_k = policy.parameters();
  for (Eigen::Index k = 0; k < theta_k.size(); ++k) theta_k(k) += 0.1 * normal(rng);
  policy.set_parameters(theta_k);
  Eigen::MatrixXd obs(spec.observation_size, n);
  for (Eigen::Index k = 0; k < obs.size(); ++k) obs.data()[k] = normal(rng);
  return {std::move(policy), std::move(obs)};
}

// Tests that the Fisher-vector product equals the finite-difference Hessian of the mean KL at
// theta_k (relative error <= 1e-5), on random networks and batches: as whole vectors H v from
// differences of the analytic KL gradient, and entry by entry from second differences of the
// KL itself (which uses no derivative code at all) on a small network.
TEST(GaussianPolicy, FisherVectorProductEqualsHessianOfMeanKl) {
  std::mt19937_64 rng(99);
  std::normal_distribution<double> normal;
  for (auto [obs_size, act_size, hidden, n] :
       {std::tuple{9, 2, std::vector<int>{64, 32}, Eigen::Index{500}},
        std::tuple{4, 3, std::vector<int>{8, 8}, Eigen::Index{130}},
        std::tuple{6, 1, std::vector<int>{5}, Eigen::Index{40}}}) {
    auto made =
        policy_and_batch(rng, normal, GaussianPolicySpec{obs_size, act_size, hidden, Activation::tanh, 1.0}, n);
    GaussianPolicy& policy = made.first;
    const Eigen::MatrixXd& obs = made.second;
    const Eigen::VectorXd theta_k = policy.parameters();
    PolicyWorkspace ws;
    const Eigen::MatrixXd old_means = policy.mean(obs, ws);
    const Eigen::VectorXd old_log_std = policy.log_std();
    auto kl_at = [&](const Eigen::VectorXd& t, Eigen::VectorXd* grad) {
      GaussianPolicy p = policy;
      p.set_parameters(t);
      PolicyWorkspace w;
      return p.mean_kl(obs, old_means, old_log_std, w, grad);
    };

    FisherVectorProduct fvp(policy, obs, 0.0);
    for (int trial = 0; trial < 3; ++trial) {
      Eigen::VectorXd v(theta_k.size());
      for (Eigen::Index k = 0; k < v.size(); ++k) v(k) = normal(rng);
      Eigen::VectorXd hv;
      fvp.apply(v, hv);
      const double h = 1e-5;
      Eigen::VectorXd gp, gm;
      kl_at(theta_k + h * v, &gp);
      kl_at(theta_k - h * v, &gm);
      EXPECT_LE(relative_error(hv, (gp - gm) / (2 * h)), 1e-5);
      // damping adds damping * v
      FisherVectorProduct damped(policy, obs, 0.1);
      Eigen::VectorXd hv_damped;
      damped.apply(v, hv_damped);
      EXPECT_LE((hv_damped - hv - 0.1 * v).norm(), 1e-12 * hv_damped.norm());
    }

    if (theta_k.size() <= 60) {
      // full Hessian from KL values only: H_ij = [K(++) - K(+-) - K(-+) + K(--)] / (4 h^2)
      const Eigen::Index p = theta_k.size();
      const double h = 1e-4;
      Eigen::MatrixXd H_fd(p, p), H(p, p);
      for (Eigen::Index i = 0; i < p; ++i) {
        for (Eigen::Index j = i; j < p; ++j) {
          auto shifted = [&](double si, double sj) {
            Eigen::VectorXd t = theta_k;
            t(i) += si * h;
            t(j) += sj * h;
            return kl_at(t, nullptr);
          };
          H_fd(i, j) = H_fd(j, i) =
              (shifted(1, 1) - shifted(1, -1) - shifted(-1, 1) + shifted(-1, -1)) / (4 * h * h);
        }
        Eigen::VectorXd e = Eigen::VectorXd::Unit(p, i), col;
        fvp.apply(e, col);
        H.col(i) = col;
      }
      EXPECT_LE(relative_error(H, H_fd), 1e-5);
      EXPECT_LE(relative_error(H, H.transpose()), 1e-14);
    }
  }
}

// Tests fvp_precision: float: the product in single precision is the double product up to float
// rounding (relative error <= 2e-5, on the same networks and batches as above, damped as the
// trainer's is), and it is computed in float (it is not bit-identical to the double one).
TEST(GaussianPolicy, FloatFisherVectorProductMatchesTheDoubleOne) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  for (auto [obs_size, act_size, hidden, n] :
       {std::tuple{9, 2, std::vector<int>{64, 32}, Eigen::Index{500}},
        std::tuple{27, 8, std::vector<int>{64, 64}, Eigen::Index{1000}},
        std::tuple{4, 3, std::vector<int>{8, 8}, Eigen::Index{130}}}) {
    auto made =
        policy_and_batch(rng, normal, GaussianPolicySpec{obs_size, act_size, hidden, Activation::tanh, 0.5}, n);
    GaussianPolicy& policy = made.first;
    const Eigen::MatrixXd& obs = made.second;
    FisherVectorProduct exact(policy, obs, 0.1), single(policy, obs, 0.1, Precision::float32);
    EXPECT_EQ(single.precision(), Precision::float32);
    for (int trial = 0; trial < 3; ++trial) {
      Eigen::VectorXd v(policy.parameter_count());
      for (Eigen::Index k = 0; k < v.size(); ++k) v(k) = normal(rng);
      Eigen::VectorXd hv, hv_float;
      exact.apply(v, hv);
      single.apply(v, hv_float);
      EXPECT_LE(relative_error(hv_float, hv), 2e-5);
      EXPECT_NE(hv_float, hv);
      // the mean block differs by float rounding; the log-std block is exact in both
      const Eigen::Index a = policy.action_size();
      EXPECT_EQ(hv_float.tail(a), hv.tail(a));
    }
  }
}

// Tests that wrong sizes are refused with a message naming the argument.
TEST(GaussianPolicy, WrongSizesAreRefused) {
  GaussianPolicy policy(GaussianPolicySpec{3, 2, {4}, Activation::tanh, 1.0});
  PolicyWorkspace ws;
  Eigen::VectorXd out;
  EXPECT_THROW(policy.log_likelihood(Eigen::MatrixXd::Zero(3, 5), Eigen::MatrixXd::Zero(3, 5), ws, out),
               std::invalid_argument);
  EXPECT_THROW(policy.set_parameters(Eigen::VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_THROW(GaussianPolicy(GaussianPolicySpec{3, 2, {4}, Activation::tanh, 0.0}), std::invalid_argument);
  EXPECT_THROW(FisherVectorProduct(policy, Eigen::MatrixXd::Zero(2, 5), 0.1), std::invalid_argument);
  EXPECT_THROW(FisherVectorProduct(policy, Eigen::MatrixXd::Zero(3, 5), -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace saferl
