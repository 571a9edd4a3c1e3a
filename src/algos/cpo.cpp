// Constrained Policy Optimization (Achiam et al., 2017), Algorithm 1, for any number of
// constraints. Read alongside Section 6 of the paper:
//   g, b_i     gradients of the reward and cost surrogates at theta_k (b_i per episode: the
//              per-step surrogate gradient times the mean episode length, so that b_i and
//              c_i = J_Ci - d_i are in the same units)
//   H^-1 g, H^-1 b_i   by conjugate gradient on the Fisher-vector product
//   q, r, S    eq. (12)'s coefficients; the dual is solved exactly (Theorem 2 for m = 1)
//   x*         eq. (13) when feasible, the recovery step (eq. 14) otherwise
//   theta_k+1  backtracking line search on the sample surrogates: KL <= delta, the reward
//              surrogate improves, every cost surrogate rises by no more than its slack
//              max(-c_i, 0); theta_k is kept when no fraction passes. In recovery the reward
//              may fall, and the test is that the worst constraint, max_i (c_i + rise_i), does
//              not rise above max_i c_i: for m = 1 that is the same rule (the cost must not
//              rise); for m > 1 it lets the minimax step (see cpo_dual.hpp) trade a violated
//              constraint that is not the worst against the worst one.
#include <cmath>
#include <limits>

#include "saferl/algos/algorithm.hpp"
#include "saferl/core/cpo_dual.hpp"

namespace saferl {
namespace {

class Cpo final : public Algorithm {
 public:
  explicit Cpo(const AlgorithmOptions& options) : options_(options) {}
  std::string name() const override { return "cpo"; }

  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    TrustRegion tr(policy, in, options_.trust_region);
    const Eigen::Index m = in.cost_advantages.cols();
    const double L = in.mean_episode_length;
    const Eigen::VectorXd g = tr.surrogate_gradient(in.reward_advantages);
    Eigen::MatrixXd B(g.size(), m), W(g.size(), m);
    for (Eigen::Index i = 0; i < m; ++i) {
      B.col(i) = L * tr.surrogate_gradient(in.cost_advantages.col(i));
      W.col(i) = tr.solve(B.col(i));
    }
    const Eigen::VectorXd v = tr.solve(g);
    const double q = g.dot(v);
    const Eigen::VectorXd r = B.transpose() * v;
    const Eigen::MatrixXd S_cg = B.transpose() * W;
    const Eigen::MatrixXd S = 0.5 * (S_cg + S_cg.transpose());  // inexact CG is not symmetric
    const Eigen::VectorXd c = in.episode_costs - in.cost_limits;
    const CpoStep step = solve_cpo_step(std::max(q, 0.0), r, S, c, options_.trust_region.target_kl);
    const Eigen::VectorXd full_step = step.g_coefficient * v - W * step.b_coefficients;

    const bool recovery = step.kind == CpoCase::infeasible_recovery;
    const Eigen::VectorXd& theta_k = tr.theta_k();
    const double reward_before = tr.surrogate(theta_k, in.reward_advantages);
    Eigen::VectorXd cost_before(m);
    for (Eigen::Index i = 0; i < m; ++i) cost_before(i) = tr.surrogate(theta_k, in.cost_advantages.col(i));
    double improvement = 0.0, kl = 0.0;
    Eigen::VectorXd rises = Eigen::VectorXd::Zero(m);  // of the last candidate evaluated
    const LineSearchResult ls = tr.line_search(policy, full_step, [&](const Eigen::VectorXd& theta) {
      kl = tr.kl(theta);
      if (!(kl <= options_.trust_region.target_kl)) return false;
      improvement = tr.surrogate(theta, in.reward_advantages) - reward_before;
      if (!recovery && !(improvement > 0)) return false;
      double worst = -std::numeric_limits<double>::infinity();
      for (Eigen::Index i = 0; i < m; ++i) {
        const double rise = L * (tr.surrogate(theta, in.cost_advantages.col(i)) - cost_before(i));
        rises(i) = rise;
        if (!std::isfinite(rise)) return false;
        if (!recovery && !(rise <= std::max(-c(i), 0.0))) return false;
        worst = std::max(worst, c(i) + rise);
      }
      return !recovery || worst <= c.maxCoeff();
    });

    UpdateStats stats = line_search_stats(ls, kl, improvement, policy);
    stats.cpo_case = static_cast<int>(step.kind);
    stats.lambda = step.lambda;
    stats.nu = step.nu;
    stats.cost_change_linear = ls.accepted ? Eigen::VectorXd(ls.fraction * (B.transpose() * full_step))
                                           : Eigen::VectorXd::Zero(m);
    stats.cost_change_surrogate = ls.accepted ? rises : Eigen::VectorXd::Zero(m);
    return stats;
  }

 private:
  AlgorithmOptions options_;
};

}  // namespace

std::unique_ptr<Algorithm> make_cpo(const AlgorithmOptions& options) { return std::make_unique<Cpo>(options); }

}  // namespace saferl
