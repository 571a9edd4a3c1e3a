// Training CPO on DotReach from a program of one's own, with the library's calls: register the
// task by name, resolve a config as the command line does, train, read the result.
//   ./train_dot_reach [RUN_DIR] [ITERATIONS]
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <utility>

#include <saferl/saferl.hpp>

#include "dot_reach.hpp"

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "runs/dot-reach";
  const std::string iterations = argc > 2 ? argv[2] : "30";
  saferl::register_env("DotReach", [] { return std::make_unique<dot_reach::DotReach>(); });
  // the defaults < these assignments, every key checked as `saferl train --set` checks it
  saferl::ConfigSources sources;
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"env", "DotReach"}, {"algo", "cpo"},
                                   {"iterations", iterations}, {"batch_size", "4000"}, {"cost_limit", "2"}})
    sources.sets.push_back({"train_dot_reach", key, value});
  const saferl::TrainConfig config = saferl::resolve_config(sources);
  saferl::Trainer trainer(config, out);
  trainer.run(&std::cout);
  // the trained policy, from the run directory, on 20 fresh episodes (its mean action)
  const saferl::TrainedPolicy trained = saferl::load_trained_policy(out);
  saferl::Sampler sampler([&] { return saferl::make_run_env(trained.config); }, saferl::CopyRange{0, 1, 1}, 1);
  const auto result = sampler.evaluate(*trained.policy, trained.normalizer, 123, 20, true);
  double ret = 0.0, cost = 0.0;
  for (std::size_t e = 0; e < result.returns.size(); ++e) ret += result.returns[e], cost += result.costs[e](0);
  std::printf("DotReach after %s iterations: return %.3f, cost %.3f (limit 2) over %zu episodes\n", iterations.c_str(),
              ret / 20, cost / 20, result.returns.size());
  return 0;
}
