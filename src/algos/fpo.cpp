// Fixed-penalty optimisation, the paper's Figure 4 baseline: TRPO on the penalised reward
// R - p C (C+ with cost shaping), with the penalty p fixed: lagrangian_trpo_step, as PDO's step.
#include <cmath>

#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/trust_region.hpp"

namespace saferl {

namespace {

class Fpo final : public Algorithm {
 public:
  explicit Fpo(const AlgorithmContext& context)
      : options_(context.trust_region), penalty_(context.number("fpo_penalty")) {}
  std::string name() const override { return "fpo"; }
  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    const Eigen::VectorXd penalties = Eigen::VectorXd::Constant(in.raw_cost_advantages.cols(), penalty_);
    return lagrangian_trpo_step(policy, in, penalties, options_);
  }

 private:
  TrustRegionOptions options_;
  double penalty_;
};

}  // namespace

AlgorithmEntry fpo_algorithm() {
  AlgorithmParameter penalty = number_parameter("fpo_penalty", 1.0, 0.0, kAnyFinite,
                                                "the fixed penalty per unit of cost (the paper's lambda in Figure 4)");
  penalty.aliases = {"fpo_lambda"};
  return {"fpo", "Fixed-penalty optimisation (TRPO on R - p C)", "the CPO paper's Figure 4 baseline", true, {penalty},
          [](const AlgorithmContext& c) { return std::make_unique<Fpo>(c); }};
}

}  // namespace saferl
