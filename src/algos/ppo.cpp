// Proximal Policy Optimization (Schulman, Wolski, Dhariwal, Radford, Klimov 2017), unconstrained:
// the clipped surrogate of eq. (7) on the normalised reward advantages, by minibatch Adam steps
// (first_order.hpp). The baseline a constrained method must beat on cost.
#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/first_order.hpp"

namespace saferl {
namespace {

class Ppo final : public Algorithm {
 public:
  explicit Ppo(const AlgorithmContext& context)
      : update_(context.policy_parameters, minibatch_options(context)), objective_(clipped_surrogate(clip_of(context))) {}
  std::string name() const override { return "ppo"; }
  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    return update_.update(policy, in, in.reward_advantages, objective_);
  }
  Eigen::VectorXd state() const override { return update_.state(); }
  void set_state(const Eigen::VectorXd& s) override { update_.set_state(s); }

 private:
  MinibatchPolicyUpdate update_;
  MinibatchObjective objective_;
};

std::vector<AlgorithmParameter> parameters() {
  std::vector<AlgorithmParameter> p = minibatch_parameters();
  p.push_back(clip_parameter());
  return p;
}

}  // namespace

AlgorithmEntry ppo_algorithm() {
  return {"ppo", "Proximal Policy Optimization", "Schulman et al. 2017", false,
          parameters(), [](const AlgorithmContext& c) { return std::make_unique<Ppo>(c); }};
}

}  // namespace saferl
