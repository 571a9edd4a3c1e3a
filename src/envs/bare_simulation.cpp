#include "saferl/envs/bare_simulation.hpp"

#include <mujoco/mujoco.h>

#include <chrono>
#include <stdexcept>

#include "envs/mujoco_env.hpp"

namespace saferl::envs {

double bare_step_rate(const Env& env, const Eigen::MatrixXd& controls, double seconds) {
  const mjModel* m = env.simulation_model();
  if (m == nullptr) throw std::invalid_argument("bench: " + env.spec().name + " is not a MuJoCo environment");
  const EnvSpec& spec = env.spec();
  mjData* d = mj_makeData(m);
  using Clock = std::chrono::steady_clock;
  const auto since = [](Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  long steps = 0;
  const auto t0 = Clock::now();
  do {
    for (int k = 0; k < 500; ++k, ++steps) {
      if (steps % spec.max_episode_steps == 0) reset_data(m, d);
      const double* c = controls.col(steps % controls.cols()).data();
      for (int i = 0; i < m->nu; ++i) d->ctrl[i] = c[i];
      for (int f = 0; f < spec.frame_skip; ++f) mj_step(m, d);
    }
  } while (since(t0) < seconds);
  const double rate = static_cast<double>(steps) / since(t0);
  mj_deleteData(d);
  return rate;
}

}  // namespace saferl::envs
