// Primal-dual optimisation, the paper's baseline (appendix 10.3.3, eq. 16): a trust-region step on
// the Lagrangian, theta_k+1 = theta_k + s^j sqrt(2 delta / u'H^-1 u) H^-1 u with u = g - B nu_k,
// then the dual ascent nu_k+1 = max(0, nu_k + alpha (J_C(pi_k) - d)). Same g, b_i (per episode)
// and line search as CPO: the paper gives PDO every advantage CPO has.
#include <cmath>

#include "saferl/algos/algorithm.hpp"

namespace saferl {
namespace {

class Pdo final : public Algorithm {
 public:
  explicit Pdo(const AlgorithmOptions& options)
      : options_(options), nu_(Eigen::VectorXd::Constant(options.cost_count, options.pdo_nu0)) {}
  std::string name() const override { return "pdo"; }
  Eigen::VectorXd state() const override { return nu_; }
  void set_state(const Eigen::VectorXd& s) override {
    if (s.size() != nu_.size()) throw std::invalid_argument("pdo: dual state has the wrong size");
    nu_ = s;
  }

  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    const TrustRegionOptions& opt = options_.trust_region;
    TrustRegion tr(policy, in, opt);
    const Eigen::Index m = in.cost_advantages.cols();
    const double L = in.mean_episode_length;
    const Eigen::VectorXd g = tr.surrogate_gradient(in.reward_advantages);
    Eigen::VectorXd u = g;
    for (Eigen::Index i = 0; i < m; ++i) u -= nu_(i) * L * tr.surrogate_gradient(in.cost_advantages.col(i));
    const Eigen::VectorXd hu = tr.solve(u);
    const double quad = u.dot(hu);
    const Eigen::VectorXd full_step = quad > 0 ? Eigen::VectorXd(std::sqrt(2.0 * opt.target_kl / quad) * hu)
                                               : Eigen::VectorXd::Zero(g.size());
    // the Lagrangian surrogate: reward advantage minus nu-weighted per-episode cost advantages
    Eigen::VectorXd lagrangian = in.reward_advantages;
    for (Eigen::Index i = 0; i < m; ++i) lagrangian -= nu_(i) * L * in.cost_advantages.col(i);
    const double before = tr.surrogate(tr.theta_k(), lagrangian);
    double improvement = 0.0, kl = 0.0;
    const LineSearchResult ls = tr.line_search(policy, full_step, [&](const Eigen::VectorXd& theta) {
      kl = tr.kl(theta);
      if (!(kl <= opt.target_kl)) return false;
      improvement = tr.surrogate(theta, lagrangian) - before;
      return improvement > 0;
    });
    UpdateStats stats = line_search_stats(ls, kl, improvement, policy);
    stats.nu = nu_;  // the multipliers this step used
    // dual ascent on the constraint violation of pi_k
    nu_ = (nu_ + options_.pdo_learning_rate * (in.episode_costs - in.cost_limits)).cwiseMax(0.0);
    return stats;
  }

 private:
  AlgorithmOptions options_;
  Eigen::VectorXd nu_;
};

}  // namespace

std::unique_ptr<Algorithm> make_pdo(const AlgorithmOptions& options) { return std::make_unique<Pdo>(options); }

}  // namespace saferl
