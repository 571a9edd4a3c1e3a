// Projection-Based Constrained Policy Optimization (Yang, Rosca, Narasimhan, Ramadge 2020), the
// KL projection: a TRPO step on the reward, x_R = sqrt(2 delta / g'H^-1 g) H^-1 g (their eq. 4's
// first stage), then the projection of theta_k + x_R onto the linearised constraint set
// {x : c + b'x <= 0} in the KL metric H (the second stage, their eq. 5 with L = H):
//   x = x_R - max(0, (b'x_R + c) / (b'H^-1 b)) H^-1 b,
// with b the cost surrogate's gradient per episode and c = J_C(pi_k) - d, as in CPO. The paper's
// update takes x as it is (no line search); the KL of the taken step is reported. The paper
// treats one constraint, and so does this entry.
#include <algorithm>
#include <cmath>

#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/trust_region.hpp"

namespace saferl {
namespace {

class Pcpo final : public Algorithm {
 public:
  explicit Pcpo(const AlgorithmContext& context) : options_(context.trust_region) {}
  std::string name() const override { return "pcpo"; }
  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    TrustRegion tr(policy, in, options_);
    const Eigen::VectorXd g = tr.surrogate_gradient(in.reward_advantages);
    const Eigen::VectorXd b = in.mean_episode_length * tr.surrogate_gradient(in.cost_advantages.col(0));
    const Eigen::VectorXd hg = tr.solve(g), hb = tr.solve(b);
    const double q = g.dot(hg), s = b.dot(hb), c = in.episode_costs(0) - in.cost_limits(0);
    const Eigen::VectorXd reward_step =
        q > 0 ? Eigen::VectorXd(std::sqrt(2.0 * options_.target_kl / q) * hg) : Eigen::VectorXd::Zero(g.size());
    const double violation = b.dot(reward_step) + c;  // the linear model's J_C - d after the reward step
    const double projection = s > 0 ? std::max(0.0, violation / s) : 0.0;
    const Eigen::VectorXd step = reward_step - projection * hb;
    const Eigen::VectorXd theta = tr.theta_k() + step;
    const double before = tr.surrogate(tr.theta_k(), in.reward_advantages);
    UpdateStats stats;
    stats.kl = tr.kl(theta);
    stats.surrogate_improvement = tr.surrogate(theta, in.reward_advantages) - before;
    policy.set_parameters(theta);
    stats.entropy = policy.entropy();
    stats.accepted = true;
    stats.step_fraction = 1.0;
    stats.nu = Eigen::VectorXd::Constant(1, projection);  // the projection's multiplier
    stats.q = q;
    stats.r = Eigen::VectorXd::Constant(1, b.dot(hg));
    stats.s = Eigen::VectorXd::Constant(1, s);
    stats.c = Eigen::VectorXd::Constant(1, c);
    stats.cost_change_linear = Eigen::VectorXd::Constant(1, b.dot(step));
    return stats;
  }

 private:
  TrustRegionOptions options_;
};

}  // namespace

AlgorithmEntry pcpo_algorithm() {
  AlgorithmEntry e{"pcpo", "Projection-based CPO (TRPO step, then KL projection onto the constraint)",
                   "Yang, Rosca, Narasimhan, Ramadge 2020", true, {},
                   [](const AlgorithmContext& c) { return std::make_unique<Pcpo>(c); }};
  e.max_constraints = 1;
  return e;
}

}  // namespace saferl
