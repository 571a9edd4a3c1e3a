#pragma once
// The robots of the CPO paper's experiments, shared by its Circle and Gather tasks: a robot owns its
// model, how an action moves it, its own observation and its torso centre of mass; a task owns
// reward, costs and any extra observation. The task environment is a MujocoEnv that holds one
// PaperRobot and calls it.

#include <string>

#include "envs/mujoco_env.hpp"

namespace saferl::envs {

enum class PaperRobotKind { point, ant, humanoid };

struct PaperRobotInfo {
  const char* label;       // "Point", "Ant", "Humanoid"
  const char* model_file;
  int observation_size;    // the robot's part of the observation
  int action_size;
  Eigen::VectorXd action_low, action_high;
  int frame_skip;
  double timestep;
};

PaperRobotInfo paper_robot_info(PaperRobotKind kind);

// the spec of a task on this robot: the robot's sizes, bounds and timing plus the task's own
// observation entries, costs and episode length
EnvSpec paper_task_spec(PaperRobotKind kind, const char* name, int extra_observations,
                        std::vector<std::string> cost_names, int episode_steps, std::string description);

// The robot's behaviour on a model and its data; stateless apart from what is in mjData.
class PaperRobot {
 public:
  PaperRobot(PaperRobotKind kind, const mjModel* m);

  // rllab's reset: qpos = init + 0.01 N(0, 1), qvel = 0.1 N(0, 1) (zero for the kinematic point),
  // then mj_forward and the centre-of-mass velocity
  template <class Normal>
  void reset(mjData* d, Normal&& normal) const {
    for (int i = 0; i < m_->nq; ++i) d->qpos[i] = init_qpos(i) + 0.01 * normal();
    for (int i = 0; i < m_->nv; ++i) d->qvel[i] = kind_ == PaperRobotKind::point ? 0.0 : 0.1 * normal();
    finish(d);
  }
  // moves the robot by one environment step
  void act(mjData* d, const Eigen::Ref<const Eigen::VectorXd>& action, int frame_skip) const;
  // false when the robot has fallen (or the state is non-finite)
  bool alive(const mjData* d) const;
  // reward terms of the robot itself (the humanoid's alive bonus, control and impact costs)
  double robot_reward(const mjData* d, const Eigen::Ref<const Eigen::VectorXd>& action) const;
  // the robot's observation: qpos, qvel, (humanoid: clipped external forces), torso com
  void observe(const mjData* d, Eigen::Ref<Eigen::VectorXd> out) const;
  // heading (yaw) of the torso in the world frame, from its rotation matrix (not a quaternion
  // component, which the authors' Ant-Gather read by mistake)
  double heading(const mjData* d) const;

  const double* com(const mjData* d) const { return d->subtree_com + 3 * torso_; }
  // the torso centre of mass and its velocity in the ground plane, as the tasks report them
  TorsoState torso(const mjData* d) const {
    const double* c = com(d);
    const double* v = com_velocity(d);
    return {c[0], c[1], v[0], v[1]};
  }
  const double* com_velocity(const mjData* d) const { return d->subtree_linvel + 3 * torso_; }

 private:
  double init_qpos(int i) const;
  void finish(mjData* d) const;  // mj_forward, then the subtree velocities

  PaperRobotKind kind_;
  const mjModel* m_;
  int torso_;
  std::string what_;  // names the robot in a MuJoCo error
};

}  // namespace saferl::envs
