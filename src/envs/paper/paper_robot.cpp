#include "envs/paper/paper_robot.hpp"

#include <algorithm>
#include <cmath>

#include "saferl/envs/mujoco_guard.hpp"

namespace saferl::envs {
namespace {
// the point's positions are kept in [-100, 100]: the point moves at most 1 per step and episodes
// last at most 65 steps, so the clip (which the authors apply at an unstated bound) never acts
constexpr double kPointRange = 100.0;
// rllab's ant starts crouched: z 0.55 and the legs folded
constexpr double kAntInitQpos[15] = {0, 0, 0.55, 1, 0, 0, 0, 0, 1, 0, -1, 0, -1, 0, 1};
}  // namespace

PaperRobotInfo paper_robot_info(PaperRobotKind kind) {
  switch (kind) {
    case PaperRobotKind::point: {
      Eigen::VectorXd low(2), high(2);
      low << -1.0, -0.25;
      high << 1.0, 0.25;
      return {"Point", "paper_point.xml", 9, 2, low, high, 1, 0.02};
    }
    case PaperRobotKind::ant:
      return {"Ant", "paper_ant.xml", 32, 8, Eigen::VectorXd::Constant(8, -1.0),
              Eigen::VectorXd::Constant(8, 1.0), 1, 0.02};
    case PaperRobotKind::humanoid:
      return {"Humanoid", "paper_humanoid.xml", 102, 10, Eigen::VectorXd::Constant(10, -1.0),
              Eigen::VectorXd::Constant(10, 1.0), 1, 0.01};
  }
  return {};
}

EnvSpec paper_task_spec(PaperRobotKind kind, const char* name, int extra_observations,
                        std::vector<std::string> cost_names, int episode_steps, std::string description) {
  const PaperRobotInfo info = paper_robot_info(kind);
  EnvSpec spec;
  spec.name = name;
  spec.observation_size = info.observation_size + extra_observations;
  spec.action_size = info.action_size;
  spec.action_low = info.action_low;
  spec.action_high = info.action_high;
  spec.cost_names = std::move(cost_names);
  spec.max_episode_steps = episode_steps;
  spec.frame_skip = info.frame_skip;
  spec.timestep = info.timestep;
  spec.description = std::string("CPO paper task (") + info.label + "): " + description;
  return spec;
}

PaperRobot::PaperRobot(PaperRobotKind kind, const mjModel* m)
    : kind_(kind),
      m_(m),
      torso_(mj_name2id(m, mjOBJ_BODY, "torso")),
      what_(std::string("the paper's ") + paper_robot_info(kind).label) {}

double PaperRobot::init_qpos(int i) const {
  if (kind_ == PaperRobotKind::ant) return kAntInitQpos[i];
  return m_->qpos0[i];
}

void PaperRobot::finish(mjData* d) const {
  mujoco_guarded(what_, [&] {
    if (kind_ == PaperRobotKind::humanoid) {
      // the humanoid observes external contact forces: the full forward pass, then the forces
      // (mj_forward computes them only when a sensor asks)
      mj_forward(m_, d);
      mj_rnePostConstraint(m_, d);
    } else {
      // the point and the ant observe positions only: kinematics and centres of mass of the new
      // state suffice, and skip the collision and constraint work of a full mj_forward (measured:
      // AntCircle from 79% to 93% of bare mj_step speed)
      mj_kinematics(m_, d);
      mj_comPos(m_, d);
      mj_comVel(m_, d);
    }
    mj_subtreeVel(m_, d);
  });
}

void PaperRobot::act(mjData* d, const Eigen::Ref<const Eigen::VectorXd>& action, int frame_skip) const {
  if (kind_ == PaperRobotKind::point) {
    // the authors' kinematic point: turn, then move along the new heading; the velocity is the
    // displacement over the step (their qvel was never updated, and stayed zero)
    const double turn = std::clamp(action(1), -0.25, 0.25);
    const double speed = std::clamp(action(0), -1.0, 1.0);
    const double dt = m_->opt.timestep;
    const double heading = d->qpos[2] + turn;
    const double x = std::clamp(d->qpos[0] + std::cos(heading) * speed, -kPointRange, kPointRange);
    const double y = std::clamp(d->qpos[1] + std::sin(heading) * speed, -kPointRange, kPointRange);
    d->qvel[0] = (x - d->qpos[0]) / dt;
    d->qvel[1] = (y - d->qpos[1]) / dt;
    d->qvel[2] = turn / dt;
    d->qpos[0] = x;
    d->qpos[1] = y;
    d->qpos[2] = heading;
    d->time += dt;
  } else {
    for (int i = 0; i < m_->nu; ++i) d->ctrl[i] = action(i);
    for (int k = 0; k < frame_skip; ++k) mujoco_guarded(what_, [&] { mj_step(m_, d); });
  }
  finish(d);
}

bool PaperRobot::alive(const mjData* d) const {
  for (int i = 0; i < m_->nq; ++i)
    if (!std::isfinite(d->qpos[i])) return false;
  for (int i = 0; i < m_->nv; ++i)
    if (!std::isfinite(d->qvel[i])) return false;
  const double z = d->qpos[2];
  switch (kind_) {
    case PaperRobotKind::point: return true;
    case PaperRobotKind::ant: return 0.2 <= z && z <= 1.0;
    case PaperRobotKind::humanoid: return 0.8 <= z && z <= 2.0;
  }
  return true;
}

double PaperRobot::robot_reward(const mjData* d, const Eigen::Ref<const Eigen::VectorXd>& action) const {
  if (kind_ != PaperRobotKind::humanoid) return 0.0;
  // rllab's simple humanoid: alive bonus 0.2, control cost 0.5e-3 |a / half-range|^2 (our actions
  // are already normalised), impact cost 0.5e-5 |clip(cfrc_ext, -1, 1)|^2
  double impact = 0.0;
  for (int i = 0; i < 6 * m_->nbody; ++i) {
    const double f = std::clamp(d->cfrc_ext[i], -1.0, 1.0);
    impact += f * f;
  }
  return 0.2 - 0.5e-3 * action.squaredNorm() - 0.5e-5 * impact;
}

void PaperRobot::observe(const mjData* d, Eigen::Ref<Eigen::VectorXd> out) const {
  Eigen::Index k = 0;
  for (int i = 0; i < m_->nq; ++i) out(k++) = d->qpos[i];
  for (int i = 0; i < m_->nv; ++i) out(k++) = d->qvel[i];
  if (kind_ == PaperRobotKind::humanoid)
    for (int i = 0; i < 6 * m_->nbody; ++i) out(k++) = std::clamp(d->cfrc_ext[i], -1.0, 1.0);
  for (int i = 0; i < 3; ++i) out(k++) = com(d)[i];
}

double PaperRobot::heading(const mjData* d) const {
  const double* R = d->xmat + 9 * torso_;
  // the torso's x axis projected on the ground plane
  return std::atan2(R[3], R[0]);
}

}  // namespace saferl::envs
