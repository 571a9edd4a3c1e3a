// The choice among an environment's costs (cost_selection.hpp).
#include "saferl/envs/cost_selection.hpp"

#include "saferl/envs/wrapper.hpp"

#include <algorithm>
#include <stdexcept>

namespace saferl {

std::vector<std::string> EnvSpec::default_constraint_names() const {
  if (default_constraints.empty()) return cost_names;
  std::vector<std::string> out;
  for (int i : default_constraints) out.push_back(cost_names.at(static_cast<std::size_t>(i)));
  return out;
}

std::vector<int> cost_indices(const EnvSpec& inner, const std::vector<std::string>& names) {
  std::string known;
  for (const std::string& n : inner.cost_names) known += (known.empty() ? "" : ", ") + n;
  if (names.empty()) throw std::invalid_argument("constraints: name at least one of " + inner.name + "'s costs (" + known + ")");
  std::vector<int> out;
  for (const std::string& n : names) {
    const auto at = std::find(inner.cost_names.begin(), inner.cost_names.end(), n);
    if (at == inner.cost_names.end())
      throw std::invalid_argument("constraints: " + inner.name + " has no cost '" + n + "' (its costs: " + known + ")");
    const int i = static_cast<int>(at - inner.cost_names.begin());
    if (std::find(out.begin(), out.end(), i) != out.end())
      throw std::invalid_argument("constraints: '" + n + "' is named twice");
    out.push_back(i);
  }
  return out;
}

EnvSpec cost_selection_spec(const EnvSpec& inner, const std::vector<std::string>& names) {
  cost_indices(inner, names);
  EnvSpec s = inner;
  s.cost_names = names;
  s.default_constraints.clear();
  return s;
}

namespace {

class CostSelection final : public EnvWrapper {
 public:
  CostSelection(std::unique_ptr<Env> inner, const std::vector<std::string>& names)
      : EnvWrapper(std::move(inner)),
        spec_(cost_selection_spec(inner_->spec(), names)),
        indices_(cost_indices(inner_->spec(), names)),
        all_(inner_->spec().cost_count()) {}
  const EnvSpec& spec() const override { return spec_; }
  StepOutcome step(const Eigen::Ref<const Eigen::VectorXd>& action, Eigen::Ref<Eigen::VectorXd> observation,
                   Eigen::Ref<Eigen::VectorXd> costs) override {
    if (costs.size() != spec_.cost_count())
      throw std::invalid_argument(spec_.name + ": cost buffer has size " + std::to_string(costs.size()) + ", expected " +
                                  std::to_string(spec_.cost_count()));
    const StepOutcome s = inner_->step(action, observation, all_);
    for (std::size_t i = 0; i < indices_.size(); ++i) costs(static_cast<Eigen::Index>(i)) = all_(indices_[i]);
    return s;
  }

 private:
  EnvSpec spec_;
  std::vector<int> indices_;
  Eigen::VectorXd all_;
};

}  // namespace

std::unique_ptr<Env> make_cost_selection(std::unique_ptr<Env> inner, const std::vector<std::string>& names) {
  return std::make_unique<CostSelection>(std::move(inner), names);
}

}  // namespace saferl
