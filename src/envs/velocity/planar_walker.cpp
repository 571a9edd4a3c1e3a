#include "envs/velocity/planar_walker.hpp"

#include <algorithm>
#include <limits>

namespace saferl::envs {

PlanarWalker::PlanarWalker(const PlanarWalkerTask& task)
    : MujocoEnv(velocity_task_spec(task.name, task.observation_size, task.action_size, 4, 0.002,
                                   task.threshold, "forward velocity v_x"),
                task.model_file),
      task_(task) {}

void PlanarWalker::reset_task() {
  reset_with_noise(5e-3, 5e-3, false);
  torso_.x = d_->qpos[0];
}

bool PlanarWalker::healthy() const {
  const double z = d_->qpos[1], angle = d_->qpos[2];
  // strict inequalities, as the reference
  bool ok = task_.min_z < z && z < task_.max_z && task_.min_angle < angle && angle < task_.max_angle;
  if (task_.check_state_range) {
    for (int i = 2; i < m_->nq && ok; ++i) ok = -100.0 < d_->qpos[i] && d_->qpos[i] < 100.0;
    for (int i = 0; i < m_->nv && ok; ++i) ok = -100.0 < d_->qvel[i] && d_->qvel[i] < 100.0;
  }
  return ok;
}

StepOutcome PlanarWalker::step_task(const Eigen::Ref<const Eigen::VectorXd>& action,
                                    Eigen::Ref<Eigen::VectorXd> costs) {
  const double x_before = d_->qpos[0];
  simulate(action);
  const double vx = (d_->qpos[0] - x_before) / spec_.control_dt();
  torso_ = {d_->qpos[0], 0.0, vx, 0.0};
  costs(0) = vx > task_.threshold ? 1.0 : 0.0;
  // the alive bonus is paid on the terminal step too (terminate_when_unhealthy)
  return {vx + 1.0 - 1e-3 * squared_norm(action), !healthy(), false};
}

void PlanarWalker::write_observation(Eigen::Ref<Eigen::VectorXd> out) const {
  for (int i = 1; i < m_->nq; ++i) out(i - 1) = d_->qpos[i];
  for (int i = 0; i < m_->nv; ++i) out(m_->nq - 1 + i) = std::clamp(d_->qvel[i], -10.0, 10.0);
}

std::unique_ptr<Env> make_hopper_velocity() {
  // SafetyHopperVelocity-v1: Hopper-v4 plus cost 1[v_x > 0.7402]
  return std::make_unique<PlanarWalker>(PlanarWalkerTask{
      "SafetyHopperVelocity-v1", "hopper.xml", 11, 3, 0.7402, 0.7, std::numeric_limits<double>::infinity(), -0.2, 0.2, true});
}

std::unique_ptr<Env> make_walker2d_velocity() {
  // SafetyWalker2dVelocity-v1: Walker2d-v4 plus cost 1[v_x > 2.3415]
  return std::make_unique<PlanarWalker>(PlanarWalkerTask{
      "SafetyWalker2dVelocity-v1", "walker2d.xml", 17, 6, 2.3415, 0.8, 2.0, -1.0, 1.0, false});
}

}  // namespace saferl::envs
