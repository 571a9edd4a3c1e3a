// Constrained Policy Optimization (Achiam et al., 2017), Algorithm 1, for any number of
// constraints. Read alongside Section 6 of the paper:
//   g, b_i     gradients of the reward and cost surrogates at theta_k (b_i per episode: the
//              per-step surrogate gradient times the mean episode length, so that b_i and
//              c_i = J_Ci - d_i are in the same units)
//   H^-1 g, H^-1 b_i   by conjugate gradient on the Fisher-vector product
//   q, r, S    eq. (12)'s coefficients; the dual is solved exactly (Theorem 2 for m = 1)
//   x*         eq. (13) when feasible, the recovery step (eq. 14) otherwise
//   theta_k+1  backtracking line search on the sample surrogates: KL <= delta, the reward
//              surrogate improves (only where pi_k is feasible: cases 2 and 3), every cost
//              surrogate rises by no more than its slack max(-c_i, 0); theta_k is kept when no
//              fraction passes. In recovery the test is that the worst constraint,
//              max_i (c_i + rise_i), does not rise above max_i c_i: for m = 1 that is the same
//              rule (the cost must not rise); for m > 1 it lets the minimax step (see
//              cpo_dual.hpp) trade a violated constraint that is not the worst against the
//              worst one.
// With cost_noise = estimate the update also measures how much of its linear cost model is
// sampling noise (it does not change the step): d_i = b_i(first half) - b_i(second half) of the
// batch has covariance 4 Cov(b_i), so tr(H^-1 Cov(b_i)) ~ d_i' H^-1 d_i / 4, and likewise for the
// reward gradient's cross term. The step's direction H^-1 b_i carries the noise it is predicted
// with, which makes b_i'x expect, on average, g_coef * tr(H^-1 Cov(b_i, g)) -
// sum_j b_coef_j tr(H^-1 Cov(b_i, b_j)) more than the true gradient would (the optimism).
// With cost_gradient = step, b_i is the per-step surrogate's gradient while c_i stays per episode
// (the most-used peer's form); the predicted changes (cost_change_*) are then per step too.
// With cost_noise = correct the step solves (11) with the noise's share removed from the linear
// model (solve_cpo_step_with_model; the trust region is still measured with the sample's
// directions), and the line search takes the same share off each cost surrogate's rise.
#include <cmath>
#include <limits>
#include <stdexcept>

#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/trust_region.hpp"
#include "saferl/core/cpo_dual.hpp"

namespace saferl {
namespace {

class Cpo final : public Algorithm {
 public:
  explicit Cpo(const AlgorithmContext& context)
      : options_(context.trust_region),
        margin_(context.number("cost_margin")),
        integral_gain_(context.number("cost_integral")),
        recovery_fraction_(context.number("recovery_fraction")) {
    const std::string& noise = context.choice("cost_noise");
    cost_noise_estimate_ = noise != "ignore";
    cost_noise_correct_ = noise == "correct";
    per_step_gradient_ = context.choice("cost_gradient") == "step";
    if (integral_gain_ > 0.0) integral_ = Eigen::VectorXd::Zero(context.cost_count);
  }
  std::string name() const override { return "cpo"; }
  bool reports_cost_noise() const override { return cost_noise_estimate_; }
  bool reports_cost_bound() const override { return true; }
  // the integral of the constraint's violation (only with cost_integral > 0, so that the paper's
  // CPO has no state)
  Eigen::VectorXd state() const override { return integral_; }
  void set_state(const Eigen::VectorXd& s) override {
    if (s.size() != integral_.size()) throw std::invalid_argument("cpo: integral state has the wrong size");
    integral_ = s;
  }

  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    TrustRegion tr(policy, in, options_);
    // b_i per episode, consistent with c_i (the authors'), or per step against c_i per episode
    // (the most-used peer's: its linear model sees a step change the cost L times less than it does)
    const double L = per_step_gradient_ ? 1.0 : in.mean_episode_length;
    const Model model = linear_model(tr, in, L);
    const Eigen::VectorXd c = constraint_values(in);
    // the extension (cost_noise): the linear cost model's b_i'H^-1 g and b_i'H^-1 b_j less the
    // sampling noise's share (row i: constraint i), estimated from the two halves of the batch.
    // (Written here, not as a function of its own: compiled as one, its results differed in
    // their last bits, and so did every cost_noise run; the cause was not pinned down.)
    NoiseShare noise{model.r, model.S};
    if (cost_noise_estimate_) {
      const Eigen::Index m = in.cost_advantages.cols(), n = model.g.size();
      // +2 a on the first half of this share's columns, -2 a on the second: the gradient of the
      // surrogate with it is the difference of the two half batches' gradients
      const auto halves = [](const Eigen::Ref<const Eigen::VectorXd>& a) {
        Eigen::VectorXd d = 2.0 * a;
        d.tail(a.size() - a.size() / 2) *= -1.0;
        return d;
      };
      const Eigen::VectorXd dg = tr.surrogate_gradient(halves(in.reward_advantages));
      Eigen::MatrixXd D(n, m), WD(n, m);
      for (Eigen::Index i = 0; i < m; ++i) {
        D.col(i) = L * tr.surrogate_gradient(halves(in.cost_advantages.col(i)));
        WD.col(i) = tr.solve(D.col(i));
      }
      const Eigen::MatrixXd cross = 0.25 * D.transpose() * WD;
      const Eigen::MatrixXd S_noise = 0.5 * (cross + cross.transpose());
      const Eigen::VectorXd r_noise = 0.25 * WD.transpose() * dg;
      for (Eigen::Index i = 0; i < m; ++i) {
        // an estimate is itself noisy: never let it claim more than 95% of s_i
        const double keep = S_noise(i, i) > 0.95 * model.S(i, i) ? 0.95 * model.S(i, i) / S_noise(i, i) : 1.0;
        noise.r(i) -= keep * r_noise(i);
        noise.S.row(i) -= keep * S_noise.row(i);
      }
    }
    const Choice choice = choose_step(model, noise, c);
    const Eigen::VectorXd full_step = choice.step.g_coefficient * model.v - model.W * choice.step.b_coefficients;
    // how much more the sample's b_i predicts for the full step than the model does
    const Eigen::VectorXd optimism =
        choice.step.g_coefficient * (model.r - noise.r) - (model.S - noise.S) * choice.step.b_coefficients;
    Eigen::VectorXd rises;
    double improvement = 0.0, kl = 0.0;
    const LineSearchResult ls =
        search(tr, policy, in, L, c, choice, full_step, choice.corrected ? optimism : Eigen::VectorXd(), rises,
               improvement, kl);

    UpdateStats stats = line_search_stats(ls, kl, improvement, policy);
    const CpoStep& step = choice.step;
    stats.cpo_case = static_cast<int>(step.kind);
    stats.kl_multiplier = step.lambda;
    stats.nu = step.nu;
    stats.q = model.q;
    stats.r = model.r;
    stats.s = model.S.diagonal();
    stats.c = c;
    stats.model_objective = step.objective;
    stats.model_trust_region = step.trust_region_value;
    stats.model_constraints = step.constraint_values;
    const Eigen::Index m = c.size();
    const Eigen::VectorXd linear =
        choice.corrected ? Eigen::VectorXd(step.g_coefficient * noise.r - noise.S * step.b_coefficients)
                         : Eigen::VectorXd(model.B.transpose() * full_step);
    stats.cost_change_linear = ls.accepted ? Eigen::VectorXd(ls.fraction * linear) : Eigen::VectorXd::Zero(m);
    stats.cost_change_surrogate = ls.accepted ? rises : Eigen::VectorXd::Zero(m);
    proposition_2(tr, in, policy.parameters(), ls.accepted ? kl / options_.kl_scale : 0.0, stats);
    if (cost_noise_estimate_) {
      stats.cost_noise_share = (model.S - noise.S).diagonal().cwiseQuotient(model.S.diagonal());
      stats.cost_change_optimism = ls.accepted ? Eigen::VectorXd(ls.fraction * optimism) : Eigen::VectorXd::Zero(m);
    }
    return stats;
  }

 private:
  // the paper's linear model at theta_k: g, B (columns b_i, times L), H^-1 g and H^-1 B, and
  // eq. (12)'s q = g'H^-1 g, r = B'H^-1 g, S = B'H^-1 B
  struct Model {
    Eigen::VectorXd g, v, r;
    Eigen::MatrixXd B, W, S;
    double q = 0.0;
  };
  static Model linear_model(TrustRegion& tr, const UpdateInput& in, double L) {
    const Eigen::Index m = in.cost_advantages.cols();
    Model model;
    model.g = tr.surrogate_gradient(in.reward_advantages);
    model.B.resize(model.g.size(), m);
    model.W.resize(model.g.size(), m);
    for (Eigen::Index i = 0; i < m; ++i) {
      model.B.col(i) = L * tr.surrogate_gradient(in.cost_advantages.col(i));
      model.W.col(i) = tr.solve(model.B.col(i));
    }
    model.v = tr.solve(model.g);
    model.q = model.g.dot(model.v);
    model.r = model.B.transpose() * model.v;
    const Eigen::MatrixXd S_cg = model.B.transpose() * model.W;
    model.S = 0.5 * (S_cg + S_cg.transpose());  // inexact CG is not symmetric
    return model;
  }

  // the linear cost model's r and S less the sampling noise's share (cost_noise), or as they are
  struct NoiseShare {
    Eigen::VectorXd r;
    Eigen::MatrixXd S;
  };

  // the step of (11): the paper's (Theorem 2, the dual (12), recovery (14)), or with
  // cost_noise = correct the one of the model less the noise; with recovery_fraction < 1 a
  // softer recovery
  struct Choice {
    CpoStep step;
    bool corrected = false;  // solved on the model less the noise
  };
  Choice choose_step(const Model& model, const NoiseShare& noise, const Eigen::VectorXd& c) const {
    const double delta = options_.target_kl;
    const auto solve = [&](const Eigen::VectorXd& constraints) {
      if (cost_noise_correct_ && model.q > 0.0) {
        try {
          return Choice{solve_cpo_step_with_model(model.q, model.r, model.S, constraints, delta, noise.r, noise.S), true};
        } catch (const std::invalid_argument&) {
          // H^-1 g (numerically) in the span of H^-1 B: the model cannot be expressed; plain step
        }
      }
      return Choice{solve_cpo_step(std::max(model.q, 0.0), model.r, model.S, constraints, delta), false};
    };
    Choice choice = solve(c);
    if (choice.step.kind == CpoCase::infeasible_recovery && recovery_fraction_ < 1.0) {
      // A softer recovery: of the steps that lower each c_i by recovery_fraction of what the
      // recovery step (14) lowers it by, the one that serves the reward best. For one constraint,
      // c' = kappa sqrt(2 delta / s) s: a feasible problem (B = 2 delta (1 - kappa^2) > 0) whose
      // step keeps kappa of the recovery's predicted decrease and spends the rest of the trust
      // region on g. Where that problem is itself infeasible, the recovery step stands.
      const Eigen::VectorXd softened = recovery_fraction_ * (c - choice.step.constraint_values);
      Choice soft = solve(softened);
      if (soft.step.kind != CpoCase::infeasible_recovery) {
        soft.step.kind = CpoCase::infeasible_recovery;  // still the infeasible case: its line search
        soft.step.constraint_values += c - softened;     // the model's c + B'x, for c
        choice = soft;
      }
    }
    return choice;
  }

  // Algorithm 1's backtracking line search on the sample surrogates (see the top of the file);
  // `optimism` (empty unless corrected) is taken off each cost surrogate's rise in proportion to
  // the fraction of the step a candidate takes. Leaves the last candidate's rises, reward
  // improvement and KL in the out-parameters.
  LineSearchResult search(TrustRegion& tr, GaussianPolicy& policy, const UpdateInput& in, double L,
                          const Eigen::VectorXd& c, const Choice& choice, const Eigen::VectorXd& full_step,
                          const Eigen::VectorXd& optimism, Eigen::VectorXd& rises, double& improvement,
                          double& kl) const {
    const Eigen::Index m = c.size();
    const bool recovery = choice.step.kind == CpoCase::infeasible_recovery;
    const bool corrected = choice.corrected;
    // Algorithm 1 asks the objective to improve only where pi_k is feasible (cases 2 and 3): in
    // case 1 the exact optimum of (11) may lower the reward on the way back to feasibility, and
    // the authors' code checks no objective in cases 0 and 1 either
    const bool require_improvement = (c.array() < 0.0).all();
    const double step_norm2 = full_step.squaredNorm();
    const Eigen::VectorXd& theta_k = tr.theta_k();
    const double reward_before = tr.surrogate(theta_k, in.reward_advantages);
    Eigen::VectorXd cost_before(m);
    for (Eigen::Index i = 0; i < m; ++i) cost_before(i) = tr.surrogate(theta_k, in.cost_advantages.col(i));
    rises = Eigen::VectorXd::Zero(m);  // of the last candidate evaluated
    return tr.line_search(policy, full_step, [&](const Eigen::VectorXd& theta) {
      kl = tr.kl(theta);
      if (!(kl <= options_.target_kl)) return false;
      improvement = tr.surrogate(theta, in.reward_advantages) - reward_before;
      if (require_improvement && !(improvement > 0)) return false;
      double worst = -std::numeric_limits<double>::infinity();
      // the surrogate on the batch shares the sample's optimism: the model's share comes off
      // in proportion to the fraction of the step this candidate takes
      const double fraction =
          corrected && step_norm2 > 0.0 ? (theta - theta_k).dot(full_step) / step_norm2 : 0.0;
      for (Eigen::Index i = 0; i < m; ++i) {
        const double rise = L * (tr.surrogate(theta, in.cost_advantages.col(i)) - cost_before(i)) -
                            (corrected ? fraction * optimism(i) : 0.0);
        rises(i) = rise;
        if (!std::isfinite(rise)) return false;
        if (!recovery && !(rise <= std::max(-c(i), 0.0))) return false;
        worst = std::max(worst, c(i) + rise);
      }
      return !recovery || worst <= c.maxCoeff();
    });
  }

  // Proposition 2's two terms for the step to theta (docs/training.md): the discounted surrogate
  // of the change and the worst case sqrt(2 KL) gamma eps / (1 - gamma)^2 (KL summed over the
  // action's dimensions: the paper's)
  static void proposition_2(TrustRegion& tr, const UpdateInput& in, const Eigen::VectorXd& theta, double kl,
                            UpdateStats& stats) {
    const Eigen::Index m = in.raw_cost_advantages.cols(), n = in.raw_cost_advantages.rows();
    if (in.cost_discounts.size() != n || !(in.episodes_begun > 0) || !(in.cost_gamma < 1.0)) return;
    const Eigen::ArrayXd& ratio = tr.ratios(theta);
    Eigen::VectorXd change(m), eps(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      const Eigen::ArrayXd a = in.raw_cost_advantages.col(i).array();
      change(i) = ((ratio - 1.0) * in.cost_discounts.array() * a).sum();
      eps(i) = n > 0 ? (ratio * a).abs().maxCoeff() : 0.0;
    }
    in.comm().sum(change);
    in.comm().max(eps);
    const double g = in.cost_gamma;
    stats.cost_change_discounted = change / in.episodes_begun;
    stats.cost_bound_penalty = std::sqrt(2.0 * std::max(kl, 0.0)) * g / ((1.0 - g) * (1.0 - g)) * eps;
  }

  // c_i of (11): J_Ci(pi_k) - d_i (the paper), plus cost_margin standard errors of the batch's
  // estimate of J_Ci (an upper confidence bound on it), plus cost_integral times the running sum
  // of those violations (integral action: a violation that persists tightens the constraint
  // until it stops). The sum never goes below 0, and its offset never exceeds d_i, so that it
  // only tightens and unwinds within d_i / cost_integral iterations under the limit.
  Eigen::VectorXd constraint_values(const UpdateInput& in) {
    Eigen::VectorXd c = in.episode_costs - in.cost_limits;
    if (margin_ > 0.0 && in.episode_cost_errors.size() == c.size()) c += margin_ * in.episode_cost_errors;
    if (integral_gain_ > 0.0) {
      integral_ = (integral_ + c).cwiseMax(0.0).cwiseMin(in.cost_limits.cwiseMax(0.0) / integral_gain_);
      c += integral_gain_ * integral_;
    }
    return c;
  }

  TrustRegionOptions options_;
  double margin_ = 0.0, integral_gain_ = 0.0, recovery_fraction_ = 1.0;
  Eigen::VectorXd integral_;
  bool cost_noise_estimate_ = false, cost_noise_correct_ = false, per_step_gradient_ = false;
};

}  // namespace

AlgorithmEntry cpo_algorithm() {
  return {"cpo", "Constrained Policy Optimization", "Achiam, Held, Tamar, Abbeel 2017", true,
          {choice_parameter("cost_noise", {"ignore", "estimate", "correct"}, "ignore",
                            "the sampling noise of the cost gradient, from two half batches: ignore it (the paper), "
                            "estimate its share of the predicted cost change, or correct the linear model for it"),
           number_parameter("cost_margin", 0.0, 0.0, 100.0,
                            "standard errors of the batch's mean episode cost added to it in c = J_C - d (an upper "
                            "confidence bound; 0: the paper)"),
           number_parameter("cost_integral", 0.0, 0.0, 100.0,
                            "gain on the running sum of c in c (integral action on a persistent violation; 0: the "
                            "paper)"),
           choice_parameter("cost_gradient", {"episode", "step"}, "episode",
                            "b_i as the gradient of the episode cost, in c_i's units (the authors'), or of the mean "
                            "per-step cost against c_i per episode (the most-used peer's)"),
           number_parameter("recovery_fraction", 1.0, 0.0, 1.0,
                            "in recovery, the share of the recovery step's predicted cost decrease to keep, the rest "
                            "of the trust region going to the reward (1: the paper's eq. 14)")},
          [](const AlgorithmContext& c) { return std::make_unique<Cpo>(c); }};
}

}  // namespace saferl
