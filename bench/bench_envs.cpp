// Environment throughput: steps per second of every environment through saferl's interface
// (random actions, observations, rewards, costs, resets), next to bare mj_step x frame skip on
// the same model (random controls, nothing else), measured back to back in one run.
// Run: ./build/bench/saferl_bench_envs [seconds per measurement] [name...]

#include <mujoco/mujoco.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <saferl/envs/env.hpp>

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double interface_rate(const std::string& name, double budget) {
  const auto env = saferl::make_env(name);
  const saferl::EnvSpec& spec = env->spec();
  Eigen::VectorXd obs(spec.observation_size), costs(spec.cost_count());
  Eigen::MatrixXd actions(spec.action_size, 4096);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  for (Eigen::Index j = 0; j < actions.cols(); ++j)
    for (int i = 0; i < spec.action_size; ++i)
      actions(i, j) = spec.action_low(i) + (spec.action_high(i) - spec.action_low(i)) * u(rng);
  env->reset(0, obs);
  long steps = 0;
  const auto t0 = Clock::now();
  while (true) {
    for (int k = 0; k < 1000; ++k, ++steps) {
      const saferl::StepOutcome s = env->step(actions.col(steps % actions.cols()), obs, costs);
      if (s.terminated || s.truncated) env->reset(obs);
    }
    if (seconds(t0) > budget) break;
  }
  return static_cast<double>(steps) / seconds(t0);
}

double raw_rate(const std::string& name, double budget) {
  const auto env = saferl::make_env(name);
  const saferl::EnvSpec& spec = env->spec();
  // the same model, compiled from the same MJCF
  char error[1000];
  const std::string xml = env->model_xml();
  mjVFS* vfs = new mjVFS;
  mj_defaultVFS(vfs);
  mj_makeEmptyFileVFS(vfs, "model.xml", static_cast<int>(xml.size()));
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[mj_findFileVFS(vfs, "model.xml")]));
  mjModel* m = mj_loadXML("model.xml", vfs, error, sizeof(error));
  mj_deleteVFS(vfs);
  delete vfs;
  if (m == nullptr) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), error);
    std::exit(1);
  }
  mjData* d = mj_makeData(m);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> controls(static_cast<std::size_t>(m->nu) * 4096);
  for (double& c : controls) c = u(rng);
  long steps = 0;
  const auto t0 = Clock::now();
  while (true) {
    for (int k = 0; k < 1000; ++k, ++steps) {
      // restart from the initial state as often as the task's episodes would, so the simulation
      // stays in the regime the environment measures (no runaway states)
      if (steps % spec.max_episode_steps == 0) mj_resetData(m, d);
      const double* c = controls.data() + (steps % 4096) * m->nu;
      for (int i = 0; i < m->nu; ++i) d->ctrl[i] = c[i];
      for (int f = 0; f < spec.frame_skip; ++f) mj_step(m, d);
    }
    if (seconds(t0) > budget) break;
  }
  const double rate = static_cast<double>(steps) / seconds(t0);
  mj_deleteData(d);
  mj_deleteModel(m);
  return rate;
}

}  // namespace

int main(int argc, char** argv) {
  const double budget = argc > 1 ? std::atof(argv[1]) : 1.0;
  std::vector<std::string> names;
  for (int i = 2; i < argc; ++i) names.emplace_back(argv[i]);
  if (names.empty()) names = saferl::env_names();
  std::printf("MuJoCo %s, one thread, %.1f s per measurement\n", mj_versionString(), budget);
  std::printf("%-30s %14s %16s %8s\n", "environment", "env steps/s", "bare mj_step x fs", "ratio");
  for (const std::string& name : names) {
    const double raw = raw_rate(name, budget);
    const double ours = interface_rate(name, budget);
    std::printf("%-30s %14.0f %16.0f %7.1f%%\n", name.c_str(), ours, raw, 100.0 * ours / raw);
  }
  return 0;
}
