#pragma once
// The simulator alone, as the yardstick of saferl's own speed (saferl bench, src/tools/bench.cpp).

#include <Eigen/Core>

#include "saferl/envs/env.hpp"

namespace saferl::envs {

// Steps `env`'s own compiled model with MuJoCo alone: each environment step sets the controls to
// the next column of `controls` (reused in turn) and calls mj_step frame_skip times, restarted
// every max_episode_steps steps by the reset the environments use, so that the simulation stays
// in the regime the environment measures. Runs in data of its own (the environment's is not
// touched) for at least `seconds`; returns environment steps per second. Throws
// std::invalid_argument for an environment not on MuJoCo.
double bare_step_rate(const Env& env, const Eigen::MatrixXd& controls, double seconds);

}  // namespace saferl::envs
