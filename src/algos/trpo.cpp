// Trust Region Policy Optimization (Schulman et al., 2015), unconstrained: the natural gradient
// step sqrt(2 delta / g'H^-1 g) H^-1 g, then the line search (KL <= delta, surrogate improves).
// Also the engine of FPO (TRPO on a penalised reward, fpo.cpp).
#include <cmath>

#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/trust_region.hpp"

namespace saferl {

UpdateStats trpo_step(GaussianPolicy& policy, const UpdateInput& in, const Eigen::VectorXd& advantages,
                      const TrustRegionOptions& options) {
  TrustRegion tr(policy, in, options);
  const Eigen::VectorXd g = tr.surrogate_gradient(advantages);
  const Eigen::VectorXd v = tr.solve(g);
  const double q = g.dot(v);
  const Eigen::VectorXd full_step = q > 0 ? Eigen::VectorXd(std::sqrt(2.0 * options.target_kl / q) * v)
                                          : Eigen::VectorXd::Zero(g.size());
  const double before = tr.surrogate(tr.theta_k(), advantages);
  double improvement = 0.0, kl = 0.0;
  const LineSearchResult ls = tr.line_search(policy, full_step, [&](const Eigen::VectorXd& theta) {
    kl = tr.kl(theta);
    if (!(kl <= options.target_kl)) return false;
    improvement = tr.surrogate(theta, advantages) - before;
    return improvement > 0;
  });
  return line_search_stats(ls, kl, improvement, policy);
}

UpdateStats lagrangian_trpo_step(GaussianPolicy& policy, const UpdateInput& in, const Eigen::VectorXd& penalties,
                                 const TrustRegionOptions& options) {
  // the advantage of r - sum_i nu_i C_i per step is the raw reward advantage less the nu-weighted
  // raw cost advantages (GAE is linear in the rewards; each channel keeps its own gamma and
  // lambda), normalised afterwards as TRPO's reward advantages are
  Eigen::VectorXd lagrangian = in.raw_reward_advantages - in.raw_cost_advantages * penalties;
  lagrangian.array() -= in.batch_mean(lagrangian);
  const double sd = std::sqrt(in.batch_mean(lagrangian.array().square().matrix()));
  lagrangian /= sd + 1e-8;
  UpdateStats stats = trpo_step(policy, in, lagrangian, options);
  stats.nu = penalties;
  return stats;
}

namespace {

class Trpo final : public Algorithm {
 public:
  explicit Trpo(const AlgorithmContext& context) : options_(context.trust_region) {}
  std::string name() const override { return "trpo"; }
  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    return trpo_step(policy, in, in.reward_advantages, options_);
  }

 private:
  TrustRegionOptions options_;
};

}  // namespace

AlgorithmEntry trpo_algorithm() {
  return {"trpo", "Trust Region Policy Optimization", "Schulman et al. 2015", false, {},
          [](const AlgorithmContext& c) { return std::make_unique<Trpo>(c); }};
}

}  // namespace saferl
