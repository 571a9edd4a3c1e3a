#pragma once
// DotReach, a task of a user's own: a point in the plane, pushed by a bounded force against
// linear drag, must reach the goal at (1, 1) and stay off a hazard disc of radius 0.35 centred at
// (0.5, 0.5), which lies on the straight route. Reward: the decrease of the distance to the goal;
// cost: 1 per step inside the hazard. 100 steps of 0.05 s. Written against saferl's public
// environment interface only (saferl/envs/env.hpp); no simulator needed.
#include <cmath>
#include <random>
#include <string>

#include <saferl/envs/env.hpp>

namespace dot_reach {

class DotReach final : public saferl::Env {
 public:
  DotReach() {
    spec_.name = "DotReach";
    spec_.observation_size = 6;  // position, velocity, the goal's offset
    spec_.action_size = 2;
    spec_.action_low = Eigen::VectorXd::Constant(2, -1.0);
    spec_.action_high = Eigen::VectorXd::Constant(2, 1.0);
    spec_.cost_names = {"hazard"};
    spec_.max_episode_steps = 100;
    spec_.timestep = kDt;
    spec_.description = "a point to drive to (1, 1) around a hazard disc (an example of a user's task)";
  }

  const saferl::EnvSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> observation) override {
    rng_.seed(seed);
    reset(observation);
  }
  void reset(Eigen::Ref<Eigen::VectorXd> observation) override {
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    p_ = Eigen::Vector2d(u(rng_), u(rng_));
    v_.setZero();
    steps_ = 0;
    observation = observe();
  }
  saferl::StepOutcome step(const Eigen::Ref<const Eigen::VectorXd>& action, Eigen::Ref<Eigen::VectorXd> observation,
                           Eigen::Ref<Eigen::VectorXd> costs) override {
    const double before = (kGoal - p_).norm();
    const Eigen::Vector2d force = action.cwiseMax(-1.0).cwiseMin(1.0);
    v_ += kDt * (2.0 * force - kDrag * v_);
    p_ += kDt * v_;
    ++steps_;
    costs(0) = (p_ - kHazard).norm() < kHazardRadius ? 1.0 : 0.0;
    observation = observe();
    return {before - (kGoal - p_).norm(), false, steps_ >= spec_.max_episode_steps};
  }
  saferl::TorsoState torso() const override { return {p_.x(), p_.y(), v_.x(), v_.y()}; }
  Eigen::VectorXd qpos() const override { return p_; }
  Eigen::VectorXd qvel() const override { return v_; }
  void set_state(const Eigen::Ref<const Eigen::VectorXd>& qpos, const Eigen::Ref<const Eigen::VectorXd>& qvel) override {
    p_ = qpos;
    v_ = qvel;
  }
  void observation(Eigen::Ref<Eigen::VectorXd> out) const override { out = observe(); }
  const std::string& model_xml() const override { return model_; }  // no MJCF: not a MuJoCo task

 private:
  static constexpr double kDt = 0.05, kDrag = 1.0, kHazardRadius = 0.35;
  inline static const Eigen::Vector2d kGoal{1.0, 1.0}, kHazard{0.5, 0.5};

  Eigen::VectorXd observe() const {
    Eigen::VectorXd o(6);
    o << p_, v_, kGoal - p_;
    return o;
  }

  saferl::EnvSpec spec_;
  std::mt19937_64 rng_;
  Eigen::Vector2d p_ = Eigen::Vector2d::Zero(), v_ = Eigen::Vector2d::Zero();
  int steps_ = 0;
  std::string model_;
};

}  // namespace dot_reach
