// Primal-dual optimisation, the paper's baseline (appendix 10.3.3): TRPO on the Lagrangian reward
// r - nu_k . C per step (C+ with shaping), its advantages normalised after they are formed (the
// authors' form: nu is then reward per unit of cost, the same quantity as FPO's fixed lambda, and
// does not drift with the spread of the reward advantages), then the dual ascent
// nu_k+1 = max(0, nu_k + alpha (J_C(pi_k) - d)) on the constraint violation of pi_k, in episode
// units. The paper's nu_0 = 0 and alpha = 0.01 mean what they meant there.
#include <cmath>

#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/trust_region.hpp"

namespace saferl {
namespace {

class Pdo final : public Algorithm {
 public:
  explicit Pdo(const AlgorithmContext& context)
      : options_(context.trust_region),
        learning_rate_(context.number("pdo_lr")),
        nu_(Eigen::VectorXd::Constant(context.cost_count, context.number("pdo_nu0"))) {}
  std::string name() const override { return "pdo"; }
  Eigen::VectorXd state() const override { return nu_; }
  void set_state(const Eigen::VectorXd& s) override {
    if (s.size() != nu_.size()) throw std::invalid_argument("pdo: dual state has the wrong size");
    nu_ = s;
  }

  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    UpdateStats stats = lagrangian_trpo_step(policy, in, nu_, options_);  // nu: the multipliers used
    nu_ = (nu_ + learning_rate_ * (in.episode_costs - in.cost_limits)).cwiseMax(0.0);
    return stats;
  }

 private:
  TrustRegionOptions options_;
  double learning_rate_;
  Eigen::VectorXd nu_;
};

}  // namespace

AlgorithmEntry pdo_algorithm() {
  return {"pdo", "Primal-dual optimisation (TRPO on the Lagrangian, dual ascent)", "the CPO paper's baseline, 10.3.3",
          true,
          {number_parameter("pdo_nu0", 0.0, 0.0, kAnyFinite, "initial dual variable nu_0"),
           number_parameter("pdo_lr", 0.01, 0.0, kAnyFinite, "dual learning rate (per unit of episode cost)")},
          [](const AlgorithmContext& c) { return std::make_unique<Pdo>(c); }};
}

}  // namespace saferl
