#pragma once
// The base of environments that wrap another (Saute's budget, a choice of costs): every call goes
// to the wrapped environment unless the wrapper overrides it.
#include <memory>
#include <string>
#include <utility>

#include "saferl/envs/env.hpp"

namespace saferl {

class EnvWrapper : public Env {
 public:
  explicit EnvWrapper(std::unique_ptr<Env> inner) : inner_(std::move(inner)) {}
  void reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> observation) override { inner_->reset(seed, observation); }
  void reset(Eigen::Ref<Eigen::VectorXd> observation) override { inner_->reset(observation); }
  TorsoState torso() const override { return inner_->torso(); }
  Eigen::VectorXd qpos() const override { return inner_->qpos(); }
  Eigen::VectorXd qvel() const override { return inner_->qvel(); }
  void set_state(const Eigen::Ref<const Eigen::VectorXd>& qpos, const Eigen::Ref<const Eigen::VectorXd>& qvel) override {
    inner_->set_state(qpos, qvel);
  }
  void observation(Eigen::Ref<Eigen::VectorXd> out) const override { inner_->observation(out); }
  const std::string& model_xml() const override { return inner_->model_xml(); }
  Eigen::VectorXd layout() const override { return inner_->layout(); }
  void set_layout(const Eigen::Ref<const Eigen::VectorXd>& layout) override { inner_->set_layout(layout); }
  const mjModel_* simulation_model() const override { return inner_->simulation_model(); }
  const mjData_* simulation_data() const override { return inner_->simulation_data(); }
  std::vector<RenderMarker> markers() const override { return inner_->markers(); }

 protected:
  std::unique_ptr<Env> inner_;
};

}  // namespace saferl
