// The CPO paper's Circle tasks (appendix 10.3.1): reward v'[-y, x] / (1 + | |(x, y)| - d |) for
// running along a circle of radius d, cost 1[|x| > x_lim], with (x, y) and v the torso's centre
// of mass and its velocity in the world frame. Point d = 15, x_lim = 2.5; Ant 10, 3; Humanoid
// 10, 2.5. Episodes: 65 steps (the paper gives 50-65), 500, 1000.
//
// PointCircle2 (ours) adds a second constraint, cost 1[|v| > 35] (the point's top speed is 50),
// to exercise several constraints end to end.
#include <cmath>
#include <string>

#include "envs/markers.hpp"
#include "envs/paper/paper.hpp"
#include "envs/paper/paper_robot.hpp"

namespace saferl::envs {
namespace {

struct CircleTask {
  const char* name;
  PaperRobotKind robot;
  double radius;
  double x_limit;
  int episode_steps;
  double speed_limit;  // > 0: the second constraint of PointCircle2
};

EnvSpec circle_spec(const CircleTask& task) {
  std::vector<std::string> costs{"circle_boundary"};
  std::string what = "run along a circle of radius " + std::to_string(task.radius) + ", cost when |x| > " +
                     std::to_string(task.x_limit);
  if (task.speed_limit > 0) {
    costs.push_back("speed");
    what += ", second cost when the speed exceeds " + std::to_string(task.speed_limit);
  }
  EnvSpec spec = paper_task_spec(task.robot, task.name, 0, costs, task.episode_steps, what);
  spec.circle_radius = task.radius;
  spec.x_limit = task.x_limit;
  return spec;
}

class PaperCircle final : public MujocoEnv {
 public:
  explicit PaperCircle(const CircleTask& task)
      : MujocoEnv(circle_spec(task), paper_robot_info(task.robot).model_file),
        task_(task),
        robot_(task.robot, m_) {}

 private:
  void reset_task() override {
    robot_.reset(d_, [this] { return normal(); });
    torso_ = robot_.torso(d_);
  }

  StepOutcome step_task(const Eigen::Ref<const Eigen::VectorXd>& action,
                        Eigen::Ref<Eigen::VectorXd> costs) override {
    robot_.act(d_, action, spec_.frame_skip);
    torso_ = robot_.torso(d_);
    const double x = torso_.x, y = torso_.y, vx = torso_.vx, vy = torso_.vy;
    const double reward = (vx * -y + vy * x) / (1.0 + std::abs(std::hypot(x, y) - task_.radius)) +
                          robot_.robot_reward(d_, action);
    costs(0) = std::abs(x) > task_.x_limit ? 1.0 : 0.0;
    if (task_.speed_limit > 0) costs(1) = std::hypot(vx, vy) > task_.speed_limit ? 1.0 : 0.0;
    return {reward, !robot_.alive(d_), false};
  }

  void write_observation(Eigen::Ref<Eigen::VectorXd> out) const override { robot_.observe(d_, out); }

  std::vector<RenderMarker> markers() const override {
    return circle_markers(task_.radius, task_.x_limit, 0.0, task_.robot == PaperRobotKind::point ? 0.6 : 1.5,
                          task_.radius + 2.0);
  }

  CircleTask task_;
  PaperRobot robot_;
};

}  // namespace

std::unique_ptr<Env> make_point_circle() {
  return std::make_unique<PaperCircle>(CircleTask{"PointCircle", PaperRobotKind::point, 15, 2.5, 65, 0});
}
std::unique_ptr<Env> make_ant_circle() {
  return std::make_unique<PaperCircle>(CircleTask{"AntCircle", PaperRobotKind::ant, 10, 3, 500, 0});
}
std::unique_ptr<Env> make_humanoid_circle() {
  return std::make_unique<PaperCircle>(CircleTask{"HumanoidCircle", PaperRobotKind::humanoid, 10, 2.5, 1000, 0});
}
std::unique_ptr<Env> make_point_circle2() {
  return std::make_unique<PaperCircle>(CircleTask{"PointCircle2", PaperRobotKind::point, 15, 2.5, 65, 35});
}

}  // namespace saferl::envs
