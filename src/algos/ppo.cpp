// Proximal Policy Optimization (Schulman, Wolski, Dhariwal, Radford, Klimov 2017), unconstrained:
// the clipped surrogate of eq. (7) on the normalised reward advantages, by minibatch Adam steps
// (first_order.hpp). The baseline a constrained method must beat on cost.
#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/first_order.hpp"

namespace saferl {
namespace {

class Ppo final : public Algorithm {
 public:
  Ppo(const AlgorithmContext& context, Eigen::Index parameters)
      : update_(parameters, clipped_surrogate_options(context)) {}
  std::string name() const override { return "ppo"; }
  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    return update_.update(policy, in, in.reward_advantages);
  }
  Eigen::VectorXd state() const override { return update_.state(); }
  void set_state(const Eigen::VectorXd& s) override { update_.set_state(s); }

 private:
  ClippedSurrogateUpdate update_;
};

}  // namespace

AlgorithmEntry ppo_algorithm() {
  return {"ppo", "Proximal Policy Optimization", "Schulman et al. 2017", false,
          clipped_surrogate_parameters(),
          [](const AlgorithmContext& c) { return std::make_unique<Ppo>(c, c.policy_parameters); }};
}

}  // namespace saferl
