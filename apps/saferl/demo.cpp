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

const char* case_name(CpoCase kind) {
  switch (kind) {
    case CpoCase::infeasible_recovery: return "0 infeasible: recovery (eq. 14)";
    case CpoCase::infeasible_point_feasible_step: return "1 infeasible point, feasible step";
    case CpoCase::constraint_cuts_region: return "2 constraint cuts the trust region";
    case CpoCase::region_all_feasible: return "3 whole trust region feasible (TRPO step)";
  }
  return "?";
}

}  // namespace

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
  const Eigen::VectorXd theta_k = policy.parameters();

  auto t0 = Clock::now();
  std::normal_distribution<double> normal;
  Eigen::MatrixXd obs(9, n);
  for (Eigen::Index k = 0; k < obs.size(); ++k) obs.data()[k] = normal(rng);
  PolicyWorkspace ws;
  Eigen::MatrixXd actions;
  Eigen::VectorXd logp_old;
  policy.sample(obs, rng, ws, actions, logp_old);
  const Eigen::MatrixXd old_means = policy.mean(obs, ws);
  const Eigen::VectorXd old_log_std = policy.log_std();

  // synthetic advantages: reward favours a large first action; cost i favours it too (so the
  // constraint binds) with a share of the second action. Reward advantages are normalised,
  // cost advantages only centred (as the authors do).
  Eigen::VectorXd adv = actions.row(0).transpose() + 0.1 * obs.row(0).transpose();
  adv.array() -= adv.mean();
  adv /= std::sqrt(adv.squaredNorm() / static_cast<double>(n)) + 1e-8;
  Eigen::MatrixXd cost_adv(n, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double share = static_cast<double>(i) / static_cast<double>(m);
    cost_adv.col(i) = ((1.0 - share) * actions.row(0) + (0.5 + share) * actions.row(1)).transpose();
    cost_adv.col(i).array() -= cost_adv.col(i).mean();
  }
  const Eigen::VectorXd c = Eigen::Map<const Eigen::VectorXd>(options.c.data(), m);
  const double t_data = seconds_since(t0);

  t0 = Clock::now();
  Eigen::VectorXd g;
  const double reward_surrogate_old = policy.surrogate(obs, actions, logp_old, adv, ws, &g);
  Eigen::MatrixXd B(policy.parameter_count(), m);
  Eigen::VectorXd cost_surrogate_old(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    Eigen::VectorXd b;
    cost_surrogate_old(i) = policy.surrogate(obs, actions, logp_old, cost_adv.col(i), ws, &b);
    B.col(i) = b;
  }
  const double t_grad = seconds_since(t0);

  t0 = Clock::now();
  const auto n_fvp = std::max<Eigen::Index>(
      1, static_cast<Eigen::Index>(std::llround(options.fvp_fraction * static_cast<double>(n))));
  FisherVectorProduct fvp(policy, obs.leftCols(n_fvp), options.damping);
  const LinearOperator H = [&fvp](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
    fvp.apply(v, out);
  };
  const ConjugateGradientOptions cg{options.cg_iterations, 1e-10};
  const Eigen::VectorXd v = conjugate_gradient(H, g, cg).x;  // H^-1 g
  Eigen::MatrixXd W(policy.parameter_count(), m);            // H^-1 B
  for (Eigen::Index i = 0; i < m; ++i) W.col(i) = conjugate_gradient(H, B.col(i), cg).x;
  const double t_cg = seconds_since(t0);

  t0 = Clock::now();
  const double q = g.dot(v);
  const Eigen::VectorXd r = B.transpose() * v;
  // b_i'H^-1 b_j from inexact CG solves is not exactly symmetric; the solver takes symmetric S
  const Eigen::MatrixXd S_cg = B.transpose() * W;
  const Eigen::MatrixXd S = 0.5 * (S_cg + S_cg.transpose());
  const CpoStep step = solve_cpo_step(q, r, S, c, options.delta);
  const double t_dual = seconds_since(t0);
  const Eigen::VectorXd full_step = step.g_coefficient * v - W * step.b_coefficients;

  t0 = Clock::now();
  const bool recovery = step.kind == CpoCase::infeasible_recovery;
  double kl = 0.0, reward_gain = 0.0;
  Eigen::VectorXd cost_change(m);
  GaussianPolicy trial = policy;
  const LineSearchAcceptance accept = [&](const Eigen::VectorXd& theta, double) {
    trial.set_parameters(theta);
    kl = trial.mean_kl(obs, old_means, old_log_std, ws);
    reward_gain = trial.surrogate(obs, actions, logp_old, adv, ws) - reward_surrogate_old;
    bool costs_ok = true;
    for (Eigen::Index i = 0; i < m; ++i) {
      cost_change(i) =
          trial.surrogate(obs, actions, logp_old, cost_adv.col(i), ws) - cost_surrogate_old(i);
      costs_ok = costs_ok && cost_change(i) <= std::max(-c(i), 0.0);
    }
    return std::isfinite(kl) && kl <= options.delta && (recovery || reward_gain > 0.0) && costs_ok;
  };
  Eigen::VectorXd theta_new;
  const LineSearchResult ls = backtracking_line_search(theta_k, full_step, accept, theta_new);
  const double t_ls = seconds_since(t0);

  std::printf("saferl %s: one CPO update on a synthetic batch\n", version_string);
  std::printf("  policy: 9 -> (64, 32) tanh -> 2, %lld parameters; batch %lld, FVP on %lld\n",
              static_cast<long long>(policy.parameter_count()), static_cast<long long>(n),
              static_cast<long long>(n_fvp));
  std::printf("  q = %.6g", q);
  for (Eigen::Index i = 0; i < m; ++i)
    std::printf(", r%lld = %.6g, s%lld = %.6g, c%lld = %.6g", static_cast<long long>(i), r(i),
                static_cast<long long>(i), S(i, i), static_cast<long long>(i), c(i));
  std::printf("\n  case %s\n  lambda = %.6g, nu = [", case_name(step.kind), step.lambda);
  for (Eigen::Index i = 0; i < m; ++i) std::printf(i ? ", %.6g" : "%.6g", step.nu(i));
  std::printf("]\n  model: g'x = %.6g, (1/2)x'Hx = %.6g (delta %.6g), c + B'x = [",
              step.objective, step.trust_region_value, options.delta);
  for (Eigen::Index i = 0; i < m; ++i) std::printf(i ? ", %.6g" : "%.6g", step.constraint_values(i));
  if (ls.accepted) {
    std::printf("]\n  line search: accepted fraction %.4g after %d tries; KL = %.6g, reward "
                "surrogate %+.6g, cost surrogate change [",
                ls.fraction, ls.steps_tried, kl, reward_gain);
    for (Eigen::Index i = 0; i < m; ++i) std::printf(i ? ", %+.6g" : "%+.6g", cost_change(i));
    std::printf("]\n");
  } else {
    std::printf("]\n  line search: rejected all %d fractions, theta_k kept\n", ls.steps_tried);
  }
  std::printf("  time: data %.3f s, gradients %.3f s, CG %.3f s, dual %.6f s, line search %.3f s\n",
              t_data, t_grad, t_cg, t_dual, t_ls);
  return 0;
}

}  // namespace saferl::cli
