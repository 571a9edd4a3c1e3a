// Environment throughput: steps per second of every environment through saferl's interface
// (random actions, observations, rewards, costs, resets), next to bare mj_step x frame skip on
// the same model (random controls, nothing else), measured back to back in one run.
// Run: ./build/bench/saferl_bench_envs [seconds per measurement] [name...]
// (`saferl bench --env NAME` measures the same two rates, and the sampler and training on top.)

#include <mujoco/mujoco.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <saferl/envs/env.hpp>
#include <saferl/tools/bench.hpp>

int main(int argc, char** argv) {
  const double budget = argc > 1 ? std::atof(argv[1]) : 1.0;
  std::vector<std::string> names;
  for (int i = 2; i < argc; ++i) names.emplace_back(argv[i]);
  if (names.empty()) names = saferl::env_names();
  std::printf("MuJoCo %s, one thread, %.1f s per measurement\n", mj_versionString(), budget);
  std::printf("%-30s %14s %16s %8s\n", "environment", "env steps/s", "bare mj_step x fs", "ratio");
  for (const std::string& name : names) {
    const double raw = saferl::bare_simulator_rate(name, budget, 1);
    const double ours = saferl::environment_rate(name, budget, 1);
    std::printf("%-30s %14.0f %16.0f %7.1f%%\n", name.c_str(), ours, raw, 100.0 * ours / raw);
  }
  return 0;
}
