// SafetyHalfCheetahVelocity-v1: Gymnasium HalfCheetah-v4 plus cost 1[v_x > 3.2096].
#include "envs/velocity/velocity_env.hpp"

namespace saferl::envs {
namespace {

constexpr double kThreshold = 3.2096;

class HalfCheetahVelocity final : public MujocoEnv {
 public:
  HalfCheetahVelocity()
      : MujocoEnv(velocity_task_spec("SafetyHalfCheetahVelocity-v1", 17, 6, 5, 0.01, kThreshold,
                                     "forward velocity v_x"),
                  "half_cheetah.xml") {}

 private:
  void reset_task() override { reset_with_noise(0.1, 0.1, true); torso_.x = d_->qpos[0]; }

  StepOutcome step_task(const Eigen::Ref<const Eigen::VectorXd>& action,
                        Eigen::Ref<Eigen::VectorXd> costs) override {
    const double x_before = d_->qpos[0];
    simulate(action);
    const double vx = (d_->qpos[0] - x_before) / spec_.control_dt();
    torso_ = {d_->qpos[0], 0.0, vx, 0.0};
    costs(0) = vx > kThreshold ? 1.0 : 0.0;
    return {vx - 0.1 * squared_norm(action), false, false};
  }

  // qpos without the x position, then qvel
  void write_observation(Eigen::Ref<Eigen::VectorXd> out) const override {
    for (int i = 1; i < m_->nq; ++i) out(i - 1) = d_->qpos[i];
    for (int i = 0; i < m_->nv; ++i) out(m_->nq - 1 + i) = d_->qvel[i];
  }
};

}  // namespace

std::unique_ptr<Env> make_half_cheetah_velocity() { return std::make_unique<HalfCheetahVelocity>(); }

}  // namespace saferl::envs
