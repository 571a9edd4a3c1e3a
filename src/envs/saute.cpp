// The Saute state augmentation (saute.hpp).
#include "saferl/envs/saute.hpp"

#include "saferl/envs/wrapper.hpp"

#include <cmath>
#include <stdexcept>

namespace saferl {

std::vector<double> saute_budgets(const SauteOptions& o, int max_episode_steps) {
  std::vector<double> budgets = o.limits;
  if (o.scale_budget && o.gamma < 1.0 && max_episode_steps > 0) {
    const double T = max_episode_steps;
    const double scale = (1.0 - std::pow(o.gamma, T)) / ((1.0 - o.gamma) * T);
    for (double& b : budgets) b *= scale;
  }
  return budgets;
}

EnvSpec saute_spec(const EnvSpec& inner) {
  EnvSpec s = inner;
  s.name = inner.name + "+saute";
  s.observation_size = inner.observation_size + inner.cost_count();
  s.description = inner.description + " With the Saute safety budget (one remaining share per cost) last in the "
                  "observation.";
  return s;
}

namespace {

class SauteEnv final : public EnvWrapper {
 public:
  SauteEnv(std::unique_ptr<Env> inner, const SauteOptions& o)
      : EnvWrapper(std::move(inner)), spec_(saute_spec(inner_->spec())), options_(o) {
    const int m = inner_->spec().cost_count();
    if (static_cast<int>(o.limits.size()) != m)
      throw std::invalid_argument("saute: " + inner_->spec().name + " has " + std::to_string(m) + " cost(s), got " +
                                  std::to_string(o.limits.size()) + " limit(s)");
    for (double d : o.limits)
      if (!(d > 0.0)) throw std::invalid_argument("saute: every cost limit must be > 0 (it is the safety budget)");
    if (!(o.gamma > 0.0 && o.gamma <= 1.0)) throw std::invalid_argument("saute: saute_gamma must be in (0, 1]");
    const std::vector<double> b = saute_budgets(o, inner_->spec().max_episode_steps);
    budgets_ = Eigen::Map<const Eigen::VectorXd>(b.data(), m);
    z_ = Eigen::VectorXd::Ones(m);
    inner_obs_.resize(inner_->spec().observation_size);
  }
  const EnvSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> observation) override {
    inner_->reset(seed, observation.head(inner_obs_.size()));
    start(observation);
  }
  void reset(Eigen::Ref<Eigen::VectorXd> observation) override {
    inner_->reset(observation.head(inner_obs_.size()));
    start(observation);
  }
  StepOutcome step(const Eigen::Ref<const Eigen::VectorXd>& action, Eigen::Ref<Eigen::VectorXd> observation,
                   Eigen::Ref<Eigen::VectorXd> costs) override {
    StepOutcome s = inner_->step(action, observation.head(inner_obs_.size()), costs);
    z_ = (z_ - costs.cwiseQuotient(budgets_)) / options_.gamma;
    s.task_reward = s.reward;
    if ((z_.array() <= 0.0).any()) s.reward = options_.unsafe_reward;
    observation.tail(z_.size()) = z_;
    return s;
  }
  // set_state (inherited) moves the simulator's state only: the budget is not part of qpos/qvel
  // and stays as it is
  void observation(Eigen::Ref<Eigen::VectorXd> out) const override {
    inner_->observation(out.head(inner_obs_.size()));
    out.tail(z_.size()) = z_;
  }

 private:
  void start(Eigen::Ref<Eigen::VectorXd> observation) {
    z_.setOnes();
    observation.tail(z_.size()) = z_;
  }
  EnvSpec spec_;
  SauteOptions options_;
  Eigen::VectorXd budgets_, z_, inner_obs_;
};

}  // namespace

std::unique_ptr<Env> make_saute(std::unique_ptr<Env> inner, const SauteOptions& options) {
  return std::make_unique<SauteEnv>(std::move(inner), options);
}

}  // namespace saferl
