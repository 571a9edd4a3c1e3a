// Fixed-penalty optimisation, the paper's Figure 4 baseline: TRPO on the penalised reward
// R - lambda C (C+ with cost shaping), with lambda fixed. The penalised advantage is formed from
// the raw advantages (GAE is linear) and then normalised, as TRPO's reward advantages are.
#include <cmath>

#include "saferl/algos/algorithm.hpp"

namespace saferl {

UpdateStats trpo_step(GaussianPolicy& policy, const UpdateInput& in, const Eigen::VectorXd& advantages,
                      const TrustRegionOptions& options);

namespace {

class Fpo final : public Algorithm {
 public:
  explicit Fpo(const AlgorithmOptions& options) : options_(options) {}
  std::string name() const override { return "fpo"; }
  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    Eigen::VectorXd penalised = in.raw_reward_advantages - options_.fpo_lambda * in.raw_cost_advantages.rowwise().sum();
    penalised.array() -= in.batch_mean(penalised);
    const double sd = std::sqrt(in.batch_mean(penalised.array().square().matrix()));
    penalised /= sd + 1e-8;
    UpdateStats stats = trpo_step(policy, in, penalised, options_.trust_region);
    stats.nu = Eigen::VectorXd::Constant(in.cost_advantages.cols(), options_.fpo_lambda);
    return stats;
  }

 private:
  AlgorithmOptions options_;
};

}  // namespace

std::unique_ptr<Algorithm> make_fpo(const AlgorithmOptions& options) { return std::make_unique<Fpo>(options); }

}  // namespace saferl
