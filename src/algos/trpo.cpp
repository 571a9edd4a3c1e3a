// Trust Region Policy Optimization (Schulman et al., 2015), unconstrained: the natural gradient
// step sqrt(2 delta / g'H^-1 g) H^-1 g, then the line search (KL <= delta, surrogate improves).
// Also the engine of FPO (TRPO on a penalised reward, fpo.cpp).
#include <cmath>

#include "saferl/algos/algorithm.hpp"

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

namespace {

class Trpo final : public Algorithm {
 public:
  explicit Trpo(const AlgorithmOptions& options) : options_(options) {}
  std::string name() const override { return "trpo"; }
  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    return trpo_step(policy, in, in.reward_advantages, options_.trust_region);
  }

 private:
  AlgorithmOptions options_;
};

}  // namespace

std::unique_ptr<Algorithm> make_trpo(const AlgorithmOptions& options) { return std::make_unique<Trpo>(options); }

}  // namespace saferl
