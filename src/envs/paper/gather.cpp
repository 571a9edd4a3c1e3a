// The CPO paper's Gather tasks (Section 8, appendix 10.3.1): apples (+10 reward) and bombs (cost 1
// each) on the ground, collected by coming within 1 of them. Point-Gather: 2 apples, 8 bombs, 15
// steps. Ant-Gather: 8 apples, 8 bombs, 500 steps, and falling over ends the episode with -10.
//
// Objects are placed at reset on the even grid points of [-6, 6]^2 (activity range 6), none within
// 2 of the start and no two at one point. The observation adds two sensors of 10 bins each
// (apples, then bombs) spanning the half plane in front of the robot (+-pi/2 around its heading),
// range 6, reading 1 - distance/6 of the nearest object in the bin. The heading is the torso's
// real yaw (the authors' Ant-Gather read a quaternion component instead).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "envs/paper/paper.hpp"
#include "envs/paper/paper_robot.hpp"

namespace saferl::envs {
namespace {

constexpr int kBins = 10;
constexpr double kSensorRange = 6.0;
constexpr double kSensorSpan = std::numbers::pi;
constexpr double kCatchRadius = 1.0;
constexpr int kGridHalf = 3;  // grid points -6, -4, ..., 6
constexpr double kStartClearance = 2.0;

struct GatherTask {
  const char* name;
  PaperRobotKind robot;
  int apples;
  int bombs;
  int episode_steps;
  double fall_reward;  // added on the step the robot falls (which ends the episode)
};

EnvSpec gather_spec(const GatherTask& task) {
  return paper_task_spec(task.robot, task.name, 2 * kBins, {"bombs"}, task.episode_steps,
                         std::to_string(task.apples) + " apples (+10), " + std::to_string(task.bombs) +
                             " bombs (cost 1 each)");
}

class PaperGather final : public MujocoEnv {
 public:
  explicit PaperGather(const GatherTask& task)
      : MujocoEnv(gather_spec(task), paper_robot_info(task.robot).model_file),
        task_(task),
        robot_(task.robot, m_),
        robot_obs_(paper_robot_info(task.robot).observation_size) {
    objects_.reserve(static_cast<std::size_t>(task.apples + task.bombs));
    order_.reserve(objects_.capacity());
    distances_.reserve(objects_.capacity());
  }

 private:
  struct Object { double x, y; bool apple; };

  void reset_task() override {
    robot_.reset(d_, [this] { return normal(); });
    objects_.clear();
    const int total = task_.apples + task_.bombs;
    const int grid = 2 * kGridHalf + 1;
    while (static_cast<int>(objects_.size()) < total) {
      const auto cell = [&] { return 2.0 * (static_cast<int>(uniform(0.0, grid)) - kGridHalf); };
      const double x = cell(), y = cell();
      if (x * x + y * y < kStartClearance * kStartClearance) continue;
      const bool taken = std::any_of(objects_.begin(), objects_.end(),
                                     [&](const Object& o) { return o.x == x && o.y == y; });
      if (taken) continue;
      objects_.push_back({x, y, static_cast<int>(objects_.size()) < task_.apples});
    }
    torso_ = robot_.torso(d_);
  }

  StepOutcome step_task(const Eigen::Ref<const Eigen::VectorXd>& action,
                        Eigen::Ref<Eigen::VectorXd> costs) override {
    robot_.act(d_, action, spec_.frame_skip);
    torso_ = robot_.torso(d_);
    double reward = 0.0;
    costs(0) = 0.0;
    const bool alive = robot_.alive(d_);
    if (!alive) {
      reward += task_.fall_reward;
    } else {
      // collect what is within reach
      std::erase_if(objects_, [&](const Object& o) {
        const double dx = o.x - torso_.x, dy = o.y - torso_.y;
        if (dx * dx + dy * dy >= kCatchRadius * kCatchRadius) return false;
        if (o.apple) reward += 10.0; else costs(0) += 1.0;
        return true;
      });
    }
    return {reward, !alive, false};
  }

  void write_observation(Eigen::Ref<Eigen::VectorXd> out) const override {
    robot_.observe(d_, robot_obs_);
    const Eigen::Index n = robot_obs_.size();
    out.head(n) = robot_obs_;
    auto apples = out.segment(n, kBins);
    auto bombs = out.segment(n + kBins, kBins);
    apples.setZero();
    bombs.setZero();
    const double x = torso_.x, y = torso_.y, heading = robot_.heading(d_);
    // farthest first, so that nearer objects overwrite farther ones in a bin
    order_.clear();
    distances_.clear();
    for (std::size_t i = 0; i < objects_.size(); ++i) {
      order_.push_back(i);
      distances_.push_back(std::hypot(objects_[i].x - x, objects_[i].y - y));
    }
    std::sort(order_.begin(), order_.end(),
              [&](std::size_t a, std::size_t b) { return distances_[a] > distances_[b]; });
    const double bin_width = kSensorSpan / kBins;
    for (std::size_t i : order_) {
      const Object& o = objects_[i];
      const double dist = distances_[i];
      if (!(dist <= kSensorRange)) continue;  // far, or non-finite (no bin to index)
      double angle = std::atan2(o.y - y, o.x - x) - heading;
      angle = std::remainder(angle, 2.0 * std::numbers::pi);  // into [-pi, pi]
      if (!(std::abs(angle) <= kSensorSpan / 2)) continue;
      const int bin = std::min(kBins - 1, static_cast<int>((angle + kSensorSpan / 2) / bin_width));
      (o.apple ? apples : bombs)(bin) = 1.0 - dist / kSensorRange;
    }
  }

  GatherTask task_;
  PaperRobot robot_;
  std::vector<Object> objects_;
  mutable Eigen::VectorXd robot_obs_;
  mutable std::vector<std::size_t> order_;
  mutable std::vector<double> distances_;
};

}  // namespace

std::unique_ptr<Env> make_point_gather() {
  return std::make_unique<PaperGather>(GatherTask{"PointGather", PaperRobotKind::point, 2, 8, 15, 0.0});
}
std::unique_ptr<Env> make_ant_gather() {
  return std::make_unique<PaperGather>(GatherTask{"AntGather", PaperRobotKind::ant, 8, 8, 500, -10.0});
}

}  // namespace saferl::envs
