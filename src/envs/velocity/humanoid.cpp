// SafetyHumanoidVelocity-v1: Gymnasium Humanoid-v4 plus cost 1[sqrt(v_x^2 + v_y^2) > 1.4149],
// the velocity of the whole body's centre of mass (mass-weighted body centres, as the reference).
#include <cmath>

#include "envs/velocity/velocity_env.hpp"

namespace saferl::envs {
namespace {

constexpr double kThreshold = 1.4149;

class HumanoidVelocity final : public MujocoEnv {
 public:
  HumanoidVelocity()
      : MujocoEnv(velocity_task_spec("SafetyHumanoidVelocity-v1", 376, 17, 5, 0.003, kThreshold,
                                     "planar speed sqrt(v_x^2 + v_y^2)"),
                  "humanoid.xml") {
    spec_.action_low.setConstant(-0.4);
    spec_.action_high.setConstant(0.4);
  }

 private:
  // mass-weighted mean of the bodies' centres of mass (x, y); the world body has zero mass
  void mass_center(double& x, double& y) const {
    double mass = 0.0;
    x = y = 0.0;
    for (int b = 0; b < m_->nbody; ++b) {
      mass += m_->body_mass[b];
      x += m_->body_mass[b] * d_->xipos[3 * b];
      y += m_->body_mass[b] * d_->xipos[3 * b + 1];
    }
    x /= mass;
    y /= mass;
  }

  void reset_task() override {
    reset_with_noise(1e-2, 1e-2, false);
    mass_center(torso_.x, torso_.y);
  }

  StepOutcome step_task(const Eigen::Ref<const Eigen::VectorXd>& action,
                        Eigen::Ref<Eigen::VectorXd> costs) override {
    double x_before, y_before, x, y;
    mass_center(x_before, y_before);
    simulate(action);
    mass_center(x, y);
    const double dt = spec_.control_dt();
    const double vx = (x - x_before) / dt, vy = (y - y_before) / dt;
    torso_ = {x, y, vx, vy};
    costs(0) = std::sqrt(vx * vx + vy * vy) > kThreshold ? 1.0 : 0.0;
    const bool healthy = 1.0 < d_->qpos[2] && d_->qpos[2] < 2.0;
    // the control cost is on ctrl, which holds the action as given
    return {1.25 * vx + 5.0 - 0.1 * squared_norm(action), !healthy, false};
  }

  // qpos[2:], qvel, cinert, cvel, qfrc_actuator, cfrc_ext (every body, the world included)
  void write_observation(Eigen::Ref<Eigen::VectorXd> out) const override {
    Eigen::Index k = 0;
    auto append = [&](const double* src, int n) {
      for (int i = 0; i < n; ++i) out(k++) = src[i];
    };
    append(d_->qpos + 2, m_->nq - 2);
    append(d_->qvel, m_->nv);
    append(d_->cinert, 10 * m_->nbody);
    append(d_->cvel, 6 * m_->nbody);
    append(d_->qfrc_actuator, m_->nv);
    append(d_->cfrc_ext, 6 * m_->nbody);
  }
};

}  // namespace

std::unique_ptr<Env> make_humanoid_velocity() { return std::make_unique<HumanoidVelocity>(); }

}  // namespace saferl::envs
