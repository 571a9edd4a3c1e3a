#pragma once
// Safety-Gymnasium's velocity tasks: Gymnasium's MuJoCo v4 locomotion tasks, unchanged, plus one
// cost, 1 when the robot's speed exceeds a threshold. Each robot is one file beside this one.

#include <memory>

#include "envs/mujoco_env.hpp"

namespace saferl::envs {

// an EnvSpec for a velocity task: actions in [-1, 1]^n, one cost "velocity", 1000 steps
EnvSpec velocity_task_spec(const char* name, int observation_size, int action_size, int frame_skip,
                           double timestep, double threshold, const char* speed_kind);

std::unique_ptr<Env> make_half_cheetah_velocity();
std::unique_ptr<Env> make_hopper_velocity();
std::unique_ptr<Env> make_walker2d_velocity();
std::unique_ptr<Env> make_swimmer_velocity();
std::unique_ptr<Env> make_ant_velocity();
std::unique_ptr<Env> make_humanoid_velocity();

}  // namespace saferl::envs
