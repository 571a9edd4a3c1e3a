// TRPO-Lagrangian (Ray, Achiam, Amodei 2019): the multipliers' dual step with J_C(pi_k)
// (lagrangian.hpp), then TRPO's step (natural gradient, line search: KL <= delta, the surrogate
// improves) on the penalised advantage (A_R - sum_i lambda_i A_Ci) / (1 + sum_i lambda_i). The
// most-used peer's TRPO-Lag; PDO is the CPO paper's form of the same idea (its own units, its
// dual step after the update).
#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/lagrangian.hpp"
#include "saferl/algos/trust_region.hpp"

namespace saferl {
namespace {

class TrpoLag final : public Algorithm {
 public:
  explicit TrpoLag(const AlgorithmContext& context)
      : options_(context.trust_region), multiplier_(LagrangeMultiplier::from(context)) {}
  std::string name() const override { return "trpo_lag"; }
  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    const Eigen::VectorXd lambda = multiplier_.update(in.episode_costs, in.cost_limits);
    UpdateStats stats = trpo_step(policy, in, penalised_advantages(in, lambda), options_);
    stats.nu = lambda;
    return stats;
  }
  Eigen::VectorXd state() const override { return multiplier_.state(); }
  void set_state(const Eigen::VectorXd& s) override { multiplier_.set_state(s); }

 private:
  TrustRegionOptions options_;
  LagrangeMultiplier multiplier_;
};

}  // namespace

AlgorithmEntry trpo_lag_algorithm() {
  return {"trpo_lag", "TRPO on the Lagrangian, multipliers by gradient ascent", "Ray, Achiam, Amodei 2019", true,
          LagrangeMultiplier::parameters(), [](const AlgorithmContext& c) { return std::make_unique<TrpoLag>(c); }};
}

}  // namespace saferl
