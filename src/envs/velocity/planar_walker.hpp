#pragma once
// Hopper and Walker2d share their task: reward v_x + 1 (alive) - 1e-3 |a|^2, termination when the
// torso leaves a height and angle range, observation qpos[1:] and qvel clipped to [-10, 10].

#include "envs/velocity/velocity_env.hpp"

namespace saferl::envs {

struct PlanarWalkerTask {
  const char* name;
  const char* model_file;
  int observation_size;
  int action_size;
  double threshold;
  double min_z, max_z, min_angle, max_angle;
  bool check_state_range;  // Hopper also ends when |qpos[2:], qvel| reaches 100
};

class PlanarWalker final : public MujocoEnv {
 public:
  explicit PlanarWalker(const PlanarWalkerTask& task);

 private:
  void reset_task() override;
  StepOutcome step_task(const Eigen::Ref<const Eigen::VectorXd>& action,
                        Eigen::Ref<Eigen::VectorXd> costs) override;
  void write_observation(Eigen::Ref<Eigen::VectorXd> out) const override;
  bool healthy() const;

  PlanarWalkerTask task_;
};

}  // namespace saferl::envs
