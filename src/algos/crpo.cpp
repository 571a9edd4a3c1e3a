// Constraint-Rectified Policy Optimization (Xu, Liang, Lan 2021), Algorithm 1 on TRPO's step (the
// paper's natural policy gradient): when every constraint holds within its tolerance,
// J_Ci(pi_k) <= d_i + eta, the step improves the reward; otherwise it lowers the cost of a
// violated constraint (the one violated most, in units of its limit's tolerance: the paper allows
// any), by TRPO's step on that cost's negated advantages. UpdateStats::nu marks the constraint
// stepped on (1) among zeros; all zeros is a reward step.
#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/trust_region.hpp"

namespace saferl {
namespace {

class Crpo final : public Algorithm {
 public:
  explicit Crpo(const AlgorithmContext& context)
      : options_(context.trust_region), tolerance_(context.number("crpo_tolerance")) {}
  std::string name() const override { return "crpo"; }
  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    const Eigen::VectorXd excess = in.episode_costs - in.cost_limits.array().matrix() -
                                   Eigen::VectorXd::Constant(in.cost_limits.size(), tolerance_);
    Eigen::Index worst = 0;
    const double most = excess.maxCoeff(&worst);
    Eigen::VectorXd chosen = Eigen::VectorXd::Zero(excess.size());
    UpdateStats stats;
    if (most > 0.0) {
      chosen(worst) = 1.0;
      const Eigen::VectorXd lower_cost = -in.cost_advantages.col(worst);
      stats = trpo_step(policy, in, lower_cost, options_);
    } else {
      stats = trpo_step(policy, in, in.reward_advantages, options_);
    }
    stats.nu = chosen;
    return stats;
  }

 private:
  TrustRegionOptions options_;
  double tolerance_;
};

}  // namespace

AlgorithmEntry crpo_algorithm() {
  return {"crpo", "Constraint-rectified policy optimisation (reward or cost step, by the constraints)",
          "Xu, Liang, Lan 2021", true,
          {number_parameter("crpo_tolerance", 0.0, 0.0, kAnyFinite,
                            "CRPO: the tolerance eta above each limit before a step lowers that cost")},
          [](const AlgorithmContext& c) { return std::make_unique<Crpo>(c); }};
}

}  // namespace saferl
