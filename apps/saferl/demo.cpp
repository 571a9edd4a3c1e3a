#include "demo.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <saferl/saferl.hpp>

namespace saferl::cli {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

const char* case_name(int kind) {
  switch (static_cast<CpoCase>(kind)) {
    case CpoCase::infeasible_recovery: return "0 infeasible: recovery (eq. 14)";
    case CpoCase::infeasible_point_feasible_step: return "1 infeasible point, feasible step";
    case CpoCase::constraint_cuts_region: return "2 constraint cuts the trust region";
    case CpoCase::region_all_feasible: return "3 whole trust region feasible (TRPO step)";
  }
  return "?";
}

void print_vector(const char* format, const Eigen::VectorXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i > 0) std::printf(", ");
    std::printf(format, v(i));
  }
}

}  // namespace

// One CPO update, the library's own (make_algorithm("cpo")), on a synthetic batch: the numbers it
// prints are those a training iteration computes.
int run_demo(const DemoOptions& options) {
  if (options.samples < 10) throw std::invalid_argument("--samples must be >= 10");
  if (options.c.empty()) throw std::invalid_argument("--c needs at least one value");
  if (!(options.fvp_fraction > 0.0 && options.fvp_fraction <= 1.0))
    throw std::invalid_argument("--fvp-fraction must be in (0, 1]");
  const auto m = static_cast<Eigen::Index>(options.c.size());
  const Eigen::Index n = options.samples;
  std::mt19937_64 rng(options.seed);

  // a point-robot-sized policy (9 observations, 2 actions) with the paper's (64, 32) network
  GaussianPolicy policy(GaussianPolicySpec{9, 2, {64, 32}, Activation::tanh, 1.0});
  policy.initialize(rng);

  auto t0 = Clock::now();
  std::normal_distribution<double> normal;
  Eigen::MatrixXd obs(9, n), actions;
  for (Eigen::Index k = 0; k < obs.size(); ++k) obs.data()[k] = normal(rng);
  Eigen::VectorXd logp_old;
  PolicyWorkspace ws;
  policy.sample(obs, rng, ws, actions, logp_old);

  // synthetic advantages: reward favours a large first action; cost i favours it too (so the
  // constraint binds) with a share of the second action. Reward advantages are normalised,
  // cost advantages only centred (as the trainer does). c_i = J_Ci - d_i with d = 0, one step
  // per episode (the gradients are per step).
  UpdateInput input;
  input.observations = &obs;
  input.actions = &actions;
  input.log_likelihoods = &logp_old;
  Eigen::VectorXd adv = actions.row(0).transpose() + 0.1 * obs.row(0).transpose();
  adv.array() -= adv.mean();
  adv /= std::sqrt(adv.squaredNorm() / static_cast<double>(n)) + 1e-8;
  input.reward_advantages = input.raw_reward_advantages = adv;
  input.cost_advantages.resize(n, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double share = static_cast<double>(i) / static_cast<double>(m);
    input.cost_advantages.col(i) = ((1.0 - share) * actions.row(0) + (0.5 + share) * actions.row(1)).transpose();
    input.cost_advantages.col(i).array() -= input.cost_advantages.col(i).mean();
  }
  input.raw_cost_advantages = input.cost_advantages;
  input.episode_costs = Eigen::Map<const Eigen::VectorXd>(options.c.data(), m);
  input.cost_limits = Eigen::VectorXd::Zero(m);
  input.mean_episode_length = 1.0;
  const double t_data = seconds_since(t0);

  AlgorithmContext algorithm;
  algorithm.trust_region.target_kl = options.delta;
  algorithm.trust_region.damping = options.damping;
  algorithm.trust_region.fvp_fraction = options.fvp_fraction;
  algorithm.trust_region.cg_iterations = options.cg_iterations;
  algorithm.cost_count = static_cast<int>(m);
  t0 = Clock::now();
  const UpdateStats stats = make_algorithm("cpo", algorithm)->update(policy, input);
  const double t_update = seconds_since(t0);

  Eigen::Index n_fvp = 0;
  fisher_subsample(obs, options.fvp_fraction, 0, n, n_fvp);
  std::printf("saferl %s: one CPO update on a synthetic batch\n", version_string);
  std::printf("  policy: 9 -> (64, 32) tanh -> 2, %lld parameters; batch %lld, FVP on %lld\n",
              static_cast<long long>(policy.parameter_count()), static_cast<long long>(n),
              static_cast<long long>(n_fvp));
  std::printf("  q = %.6g", stats.q);
  for (Eigen::Index i = 0; i < m; ++i)
    std::printf(", r%lld = %.6g, s%lld = %.6g, c%lld = %.6g", static_cast<long long>(i), stats.r(i),
                static_cast<long long>(i), stats.s(i), static_cast<long long>(i), stats.c(i));
  std::printf("\n  case %s\n  lambda = %.6g, nu = [", case_name(stats.cpo_case), stats.kl_multiplier);
  print_vector("%.6g", stats.nu);
  std::printf("]\n  model: g'x = %.6g, (1/2)x'Hx = %.6g (delta %.6g), c + B'x = [", stats.model_objective,
              stats.model_trust_region, options.delta);
  print_vector("%.6g", stats.model_constraints);
  if (stats.accepted) {
    std::printf("]\n  line search: accepted fraction %.4g after %d tries; KL = %.6g, reward "
                "surrogate %+.6g, cost surrogate change [",
                stats.step_fraction, stats.line_search_steps, stats.kl, stats.surrogate_improvement);
    print_vector("%+.6g", stats.cost_change_surrogate);
    std::printf("]\n");
  } else {
    std::printf("]\n  line search: rejected all %d fractions, theta_k kept\n", stats.line_search_steps);
  }
  std::printf("  time: data %.3f s, update (gradients, CG, dual, line search) %.3f s\n", t_data, t_update);
  return 0;
}

}  // namespace saferl::cli
