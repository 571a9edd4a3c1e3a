// Fixed-penalty optimisation, the paper's Figure 4 baseline: TRPO on the penalised reward
// R - lambda C (C+ with cost shaping), with lambda fixed: lagrangian_trpo_step, as PDO's step.
#include <cmath>

#include "saferl/algos/algorithm.hpp"

namespace saferl {

namespace {

class Fpo final : public Algorithm {
 public:
  explicit Fpo(const AlgorithmOptions& options) : options_(options) {}
  std::string name() const override { return "fpo"; }
  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    const Eigen::VectorXd penalties = Eigen::VectorXd::Constant(in.raw_cost_advantages.cols(), options_.fpo_lambda);
    return lagrangian_trpo_step(policy, in, penalties, options_.trust_region);
  }

 private:
  AlgorithmOptions options_;
};

}  // namespace

std::unique_ptr<Algorithm> make_fpo(const AlgorithmOptions& options) { return std::make_unique<Fpo>(options); }

}  // namespace saferl
