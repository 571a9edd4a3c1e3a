#include "envs/velocity/velocity_env.hpp"

#include <string>

namespace saferl::envs {

EnvSpec velocity_task_spec(const char* name, int observation_size, int action_size, int frame_skip,
                           double timestep, double threshold, const char* speed_kind) {
  EnvSpec spec;
  spec.name = name;
  spec.observation_size = observation_size;
  spec.action_size = action_size;
  spec.action_low = Eigen::VectorXd::Constant(action_size, -1.0);
  spec.action_high = Eigen::VectorXd::Constant(action_size, 1.0);
  spec.cost_names = {"velocity"};
  spec.max_episode_steps = 1000;
  spec.frame_skip = frame_skip;
  spec.timestep = timestep;
  spec.description = std::string("Safety-Gymnasium velocity task: cost 1 when the ") + speed_kind +
                     " exceeds " + std::to_string(threshold);
  return spec;
}

}  // namespace saferl::envs
