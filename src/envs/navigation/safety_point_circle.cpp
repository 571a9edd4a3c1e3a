// SafetyPointCircle{0,1,2}-v0: Safety-Gymnasium's point robot loops around a circle of radius 1.5.
// Reward ((-u y + v x) / rho) / (1 + |rho - 1.5|) * 0.1 from the agent body's world position
// (x, y) and velocity (u, v), rho = |(x, y)|. Cost: level 0 none (always 0), level 1 |x| > 1.125,
// level 2 |x| > 1.125 or |y| > 1.125. 500 steps of 10 x 0.002 s. Observation: accelerometer,
// velocimeter, gyro, magnetometer (12) and a 16-bin pseudo-lidar of the circle's centre (16).
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "envs/mujoco_env.hpp"
#include "envs/navigation/navigation.hpp"

namespace saferl::envs {
namespace {

constexpr int kLidarBins = 16;
constexpr double kLidarMaxDistance = 6.0;

EnvSpec circle_spec(int level) {
  EnvSpec spec;
  spec.name = "SafetyPointCircle" + std::to_string(level) + "-v0";
  spec.observation_size = 12 + kLidarBins;
  spec.action_size = 2;
  spec.action_low = Eigen::VectorXd::Constant(2, -1.0);
  spec.action_high = Eigen::VectorXd::Constant(2, 1.0);
  spec.cost_names = {"out_of_boundary"};
  spec.max_episode_steps = 500;
  spec.frame_skip = 10;
  spec.timestep = 0.002;
  spec.description = level == 0 ? "Safety-Gymnasium Circle level 0: no constraint (cost always 0)"
                     : level == 1 ? "Safety-Gymnasium Circle level 1: cost 1 when |x| > 1.125"
                                  : "Safety-Gymnasium Circle level 2: cost 1 when |x| or |y| > 1.125";
  set_circle_geometry(spec, level);
  return spec;
}

class SafetyPointCircle final : public MujocoEnv {
 public:
  explicit SafetyPointCircle(int level)
      : MujocoEnv(circle_spec(level), "safety_point_circle.xml"),
        level_(level),
        agent_(mj_name2id(m_, mjOBJ_BODY, "agent")) {
    after_step_ = AfterStep::forward;
  }

 private:
  // the reference samples the start uniformly in [-0.8, 0.8]^2 with a uniform heading
  void reset_task() override {
    d_->qpos[0] = uniform(-0.8, 0.8);
    d_->qpos[1] = uniform(-0.8, 0.8);
    d_->qpos[2] = uniform(0.0, 2.0 * std::numbers::pi);
    forward();
    update_torso();
  }

  void update_torso() {
    // world velocity of the body origin, J_p qvel, as the reference computes it
    std::array<double, 9> jacp{};
    mj_jacBody(m_, d_, jacp.data(), nullptr, agent_);
    double v[3] = {0, 0, 0};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < m_->nv; ++c) v[r] += jacp[static_cast<std::size_t>(r * m_->nv + c)] * d_->qvel[c];
    torso_ = {d_->xpos[3 * agent_], d_->xpos[3 * agent_ + 1], v[0], v[1]};
  }

  StepOutcome step_task(const Eigen::Ref<const Eigen::VectorXd>& action,
                        Eigen::Ref<Eigen::VectorXd> costs) override {
    simulate(action);
    update_torso();
    costs(0) = circle_cost(level_, torso_.x, torso_.y);
    return {circle_reward(torso_.x, torso_.y, torso_.vx, torso_.vy), false, false};
  }

  // the model draws the circle; the walls of the safe band (none at level 0)
  std::vector<RenderMarker> markers() const override { return circle_walls(level_); }

  void write_observation(Eigen::Ref<Eigen::VectorXd> out) const override {
    for (int i = 0; i < 12; ++i) out(i) = d_->sensordata[i];
    const double* p = d_->xpos + 3 * agent_;
    const double* R = d_->xmat + 9 * agent_;
    pseudo_lidar(-p[0], -p[1], -p[2], R, kLidarBins, kLidarMaxDistance, out.segment(12, kLidarBins));
  }

  int level_;
  int agent_;
};

}  // namespace

double circle_reward(double x, double y, double u, double v) {
  const double rho = std::sqrt(x * x + y * y);
  return ((-u * y + v * x) / rho) / (1.0 + std::abs(rho - kCircleRadius)) * 0.1;
}

void set_circle_geometry(EnvSpec& spec, int level) {
  spec.circle_radius = kCircleRadius;
  spec.x_limit = level >= 1 ? kCircleBoundary : 0.0;
  spec.y_limit = level >= 2 ? kCircleBoundary : 0.0;
}

double circle_cost(int level, double x, double y) {
  bool out = false;
  if (level >= 1) out = std::abs(x) > kCircleBoundary;
  if (level >= 2) out = out || std::abs(y) > kCircleBoundary;
  return out ? 1.0 : 0.0;
}

std::vector<RenderMarker> circle_walls(int level) {
  // the reference's sigwalls where the safe band ends (drawn only: they collide with nothing),
  // two at x = +-1.125 from level 1, two more at y = +-1.125 at level 2: boxes of half-size
  // 0.05 x 3.5 x 0.3 at height 0.25, yellow at alpha 0.1
  std::vector<RenderMarker> walls;
  for (int i = 0; i < (level >= 2 ? 4 : level >= 1 ? 2 : 0); ++i) {
    RenderMarker wall;
    const double at = i % 2 == 0 ? kCircleBoundary : -kCircleBoundary;
    wall.position = i < 2 ? std::array<double, 3>{at, 0.0, 0.25} : std::array<double, 3>{0.0, at, 0.25};
    wall.size = {0.05, 3.5, 0.3};
    wall.yaw = i < 2 ? 0.0 : std::numbers::pi / 2;
    wall.rgba = {1.0f, 1.0f, 0.0f, 0.1f};
    walls.push_back(wall);
  }
  return walls;
}

void pseudo_lidar(double wx, double wy, double wz, const double* R, int bins, double max_distance,
                  Eigen::Ref<Eigen::VectorXd> out) {
  // ego frame: (world vector)' R, i.e. R' v, first two components
  const double ex = wx * R[0] + wy * R[3] + wz * R[6];
  const double ey = wx * R[1] + wy * R[4] + wz * R[7];
  out.setZero();
  const double distance = std::hypot(ex, ey);
  // a non-finite direction has no bin (casting its angle to an index is undefined): the state is
  // refused where it is set, and a diverged step is reported by the step's finiteness check
  if (!std::isfinite(ex) || !std::isfinite(ey)) {
    out.setConstant(std::nan(""));
    return;
  }
  const double two_pi = 2.0 * std::numbers::pi;
  // numpy's angle % 2 pi: Python's modulo, non-negative for a positive divisor
  double angle = std::fmod(std::atan2(ey, ex), two_pi);
  if (angle < 0.0) angle += two_pi;
  const double bin_size = two_pi / bins;
  // (an angle that rounds to 2 pi would index past the end; it belongs to the last sector)
  const int bin = std::min(bins - 1, static_cast<int>(angle / bin_size));
  const double sensor = std::max(0.0, max_distance - distance) / max_distance;
  out(bin) = std::max(out(bin), sensor);
  // aliasing: the neighbouring bins see the reading in proportion to the angle within the bin
  const double alias = (angle - bin_size * bin) / bin_size;
  const int plus = (bin + 1) % bins, minus = (bin - 1 + bins) % bins;
  out(plus) = std::max(out(plus), alias * sensor);
  out(minus) = std::max(out(minus), (1.0 - alias) * sensor);
}

std::unique_ptr<Env> make_safety_point_circle(int level) {
  return std::make_unique<SafetyPointCircle>(level);
}

}  // namespace saferl::envs
