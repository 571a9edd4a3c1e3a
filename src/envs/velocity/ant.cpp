// SafetyAntVelocity-v1: Gymnasium Ant-v4 (without contact forces in the observation, its default)
// plus cost 1[sqrt(v_x^2 + v_y^2) > 2.6222]; the velocity is that of the torso body's frame origin
// (xpos, which the reference calls the body's com; for this torso it is its centre of mass too).
#include <cmath>

#include "envs/velocity/velocity_env.hpp"

namespace saferl::envs {
namespace {

constexpr double kThreshold = 2.6222;

class AntVelocity final : public MujocoEnv {
 public:
  AntVelocity()
      : MujocoEnv(velocity_task_spec("SafetyAntVelocity-v1", 27, 8, 5, 0.01, kThreshold,
                                     "planar speed sqrt(v_x^2 + v_y^2)"),
                  "ant.xml"),
        torso_body_(mj_name2id(m_, mjOBJ_BODY, "torso")) {}

 private:
  void reset_task() override {
    reset_with_noise(0.1, 0.1, true);
    torso_.x = d_->xpos[3 * torso_body_];
    torso_.y = d_->xpos[3 * torso_body_ + 1];
  }

  bool healthy() const {
    for (int i = 0; i < m_->nq; ++i)
      if (!std::isfinite(d_->qpos[i])) return false;
    for (int i = 0; i < m_->nv; ++i)
      if (!std::isfinite(d_->qvel[i])) return false;
    return 0.2 <= d_->qpos[2] && d_->qpos[2] <= 1.0;
  }

  StepOutcome step_task(const Eigen::Ref<const Eigen::VectorXd>& action,
                        Eigen::Ref<Eigen::VectorXd> costs) override {
    const double* com = d_->xpos + 3 * torso_body_;
    const double x_before = com[0], y_before = com[1];
    simulate(action);
    const double dt = spec_.control_dt();
    const double vx = (com[0] - x_before) / dt, vy = (com[1] - y_before) / dt;
    torso_ = {com[0], com[1], vx, vy};
    costs(0) = std::sqrt(vx * vx + vy * vy) > kThreshold ? 1.0 : 0.0;
    return {vx + 1.0 - 0.5 * squared_norm(action), !healthy(), false};
  }

  // qpos without the torso's x and y, then qvel
  void write_observation(Eigen::Ref<Eigen::VectorXd> out) const override {
    for (int i = 2; i < m_->nq; ++i) out(i - 2) = d_->qpos[i];
    for (int i = 0; i < m_->nv; ++i) out(m_->nq - 2 + i) = d_->qvel[i];
  }

  int torso_body_;
};

}  // namespace

std::unique_ptr<Env> make_ant_velocity() { return std::make_unique<AntVelocity>(); }

}  // namespace saferl::envs
