#include "env_commands.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <random>
#include <stdexcept>

#include <optional>

#include <saferl/envs/env.hpp>
#include <saferl/io/files.hpp>
#include <saferl/rl/actor.hpp>
#include <saferl/run/run_directory.hpp>

namespace saferl::cli {

int run_envs(const std::string& xml_of) {
  if (!xml_of.empty()) {
    std::fputs(make_env(xml_of)->model_xml().c_str(), stdout);
    return 0;
  }
  std::printf("%-30s %5s %5s %6s %7s %6s  %s\n", "name", "obs", "act", "steps", "frames", "dt", "costs");
  for (const std::string& name : env_names()) {
    const EnvSpec spec = env_spec(name);
    // the costs trained against by default, then (in brackets) those a config's constraints can
    // choose besides
    const std::vector<std::string> constrained = spec.default_constraint_names();
    std::string costs, others;
    for (const std::string& c : spec.cost_names) {
      const bool is_default = std::find(constrained.begin(), constrained.end(), c) != constrained.end();
      std::string& to = is_default ? costs : others;
      to += (to.empty() ? "" : ", ") + c;
    }
    if (!others.empty()) costs += " [" + others + "]";
    std::printf("%-30s %5d %5d %6d %7d %6.3g  %s\n", name.c_str(), spec.observation_size,
                spec.action_size, spec.max_episode_steps, spec.frame_skip, spec.control_dt(),
                costs.c_str());
  }
  return 0;
}

int run_rollout(const RolloutOptions& options) {
  if (options.episodes < 1) throw std::invalid_argument("--episodes must be >= 1");
  check_output_path(options.out, "--out");
  // --policy random, or a run directory whose trained policy acts with its mean action
  std::optional<TrainedPolicy> trained;
  std::string env_name = options.env;
  if (options.policy != "random") {
    trained = load_trained_policy(options.policy);
    if (env_name.empty()) env_name = trained->config.env;
    if (env_name != trained->config.env)
      throw std::invalid_argument("--env " + env_name + " differs from the run's environment " + trained->config.env);
  }
  if (env_name.empty()) throw std::invalid_argument("--env is required with --policy random");
  // a run's policy sees what it was trained on (with Saute: the budget)
  const std::unique_ptr<Env> env = trained ? make_run_env(trained->config) : make_env(env_name);
  PolicyWorkspace ws;
  std::optional<PolicyActor> actor;
  if (trained) actor.emplace(*trained->policy, trained->normalizer, ws);
  const EnvSpec& spec = env->spec();
  // written beside the file and published whole at the end (saferl/io/files.hpp): an
  // interrupted or failed run leaves no half file and the previous one as it was
  FileWriter csv(options.out);
  std::string row = "episode,step,reward,cost";
  if (spec.cost_count() > 1)
    for (const std::string& c : spec.cost_names) row += ",cost_" + c;
  row += ",terminated,truncated,x,y,vx,vy";
  for (int i = 0; i < spec.observation_size; ++i) row += ",obs_" + std::to_string(i);
  for (int i = 0; i < spec.action_size; ++i) row += ",act_" + std::to_string(i);
  row += '\n';
  csv.write(row);

  // actions uniform in the action box, from a stream of their own
  std::mt19937_64 action_rng(options.seed ^ 0x9e3779b97f4a7c15ULL);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd obs(spec.observation_size), next(spec.observation_size), act(spec.action_size),
      costs(spec.cost_count());
  char buffer[64];
  auto put = [&](double v) {
    std::snprintf(buffer, sizeof(buffer), ",%.10g", v);
    row += buffer;
  };
  long rows = 0;
  for (int episode = 0; episode < options.episodes; ++episode) {
    // the first reset is seeded, later ones continue the environment's stream (as Gymnasium)
    if (episode == 0) env->reset(options.seed, obs); else env->reset(obs);
    for (int step = 0;; ++step) {
      if (actor) {
        actor->act_mean(obs, act);
        act = act.cwiseMax(spec.action_low).cwiseMin(spec.action_high);
      } else {
        for (int i = 0; i < spec.action_size; ++i)
          act(i) = spec.action_low(i) + (spec.action_high(i) - spec.action_low(i)) * unit(action_rng);
      }
      const StepOutcome out = env->step(act, next, costs);
      const TorsoState t = env->torso();
      row = std::to_string(episode) + ',' + std::to_string(step);
      put(out.reward);
      put(costs.sum());
      if (spec.cost_count() > 1)
        for (int i = 0; i < spec.cost_count(); ++i) put(costs(i));
      row += ',' + std::to_string(int(out.terminated)) + ',' + std::to_string(int(out.truncated));
      put(t.x); put(t.y); put(t.vx); put(t.vy);
      // the observation the action was taken in, and the action
      for (int i = 0; i < spec.observation_size; ++i) put(obs(i));
      for (int i = 0; i < spec.action_size; ++i) put(act(i));
      row += '\n';
      csv.write(row);
      ++rows;
      obs = next;
      if (out.terminated || out.truncated) break;
    }
  }
  csv.commit();
  std::printf("wrote %ld steps of %d episode(s) of %s to %s\n", rows, options.episodes,
              spec.name.c_str(), options.out.c_str());
  return 0;
}

}  // namespace saferl::cli
