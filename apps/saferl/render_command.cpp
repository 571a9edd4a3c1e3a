#include "render_command.hpp"

#include <cstdio>
#include <optional>
#include <random>
#include <stdexcept>

#include <saferl/io/files.hpp>
#include <saferl/render.hpp>
#include <saferl/rl/actor.hpp>
#include <saferl/run/run_directory.hpp>

namespace saferl::cli {

int run_render(const RenderCommandOptions& o) {
  if (o.episodes < 1) throw std::invalid_argument("--episodes must be >= 1");
  if (!(o.fps >= 0)) throw std::invalid_argument("--fps must be >= 0");
  check_output_path(o.out, "--out");
  // --run DIR, or --policy random|DIR (as rollout takes it)
  const std::string run = !o.run.empty() ? o.run : (o.policy != "random" ? o.policy : "");
  std::optional<TrainedPolicy> trained;
  std::string env_name = o.env;
  if (!run.empty()) {
    trained = load_trained_policy(run);
    if (env_name.empty()) env_name = trained->config.env;
    if (env_name != trained->config.env)
      throw std::invalid_argument("--env " + env_name + " differs from the run's environment " + trained->config.env);
  }
  if (env_name.empty()) throw std::invalid_argument("--env is required with --policy random");
  const std::unique_ptr<Env> env = trained ? make_run_env(trained->config) : make_env(env_name);
  const EnvSpec& spec = env->spec();

  RenderOptions options;
  options.width = o.width;
  options.height = o.height;
  options.distance = o.distance;
  options.elevation = o.elevation;
  options.azimuth = o.azimuth;
  options.camera = o.camera;
  Renderer renderer(*env, options);
  const FrameRate rate = o.fps > 0 ? FrameRate{o.fps, 1} : frame_rate(spec.control_dt());
  VideoWriter video(o.out, o.width, o.height, rate.fps);

  std::mt19937_64 rng(o.seed ^ 0x5eedf00dULL);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  PolicyWorkspace ws;
  std::optional<PolicyActor> actor;
  if (trained) actor.emplace(*trained->policy, trained->normalizer, ws);
  const auto draw = [&] { return normal(rng); };
  Eigen::VectorXd obs(spec.observation_size), act(spec.action_size), costs(spec.cost_count());
  FrameNote note;
  note.title = spec.name + (trained ? " (" + trained->config.algo + ")" : std::string(" (random actions)"));
  double total_return = 0.0;
  Eigen::VectorXd total_cost = Eigen::VectorXd::Zero(spec.cost_count());
  for (int episode = 0; episode < o.episodes; ++episode) {
    if (episode == 0) env->reset(o.seed, obs); else env->reset(obs);
    note.episode = episode + 1;
    note.step = 0;
    note.episode_return = 0.0;
    note.step_costs = Eigen::VectorXd::Zero(spec.cost_count());
    note.episode_costs = Eigen::VectorXd::Zero(spec.cost_count());
    video.write(renderer.render(*env, &note));
    for (int step = 1;; ++step) {
      if (actor && o.deterministic) {
        actor->act_mean(obs, act);
      } else if (actor) {
        actor->act(obs, draw, act);
      } else {
        for (int j = 0; j < spec.action_size; ++j)
          act(j) = spec.action_low(j) + (spec.action_high(j) - spec.action_low(j)) * unit(rng);
      }
      act = act.cwiseMax(spec.action_low).cwiseMin(spec.action_high);
      const StepOutcome s = env->step(act, obs, costs);
      note.step = step;
      note.episode_return += s.logged_reward();
      note.step_costs = costs;
      note.episode_costs += costs;
      const bool last = s.terminated || s.truncated;
      if (step % rate.stride == 0 || last) video.write(renderer.render(*env, &note));
      if (last) break;
    }
    total_return += note.episode_return;
    total_cost += note.episode_costs;
  }
  const long frames = video.close();
  std::printf("wrote %s: %ld frames at %.4g fps, %d episode(s) of %s (%s), mean return %.4g, mean cost %.4g\n",
              o.out.c_str(), frames, rate.fps, o.episodes, spec.name.c_str(),
              trained ? (trained->config.algo + (o.deterministic ? ", mean action" : ", sampled actions")).c_str()
                      : "random actions",
              total_return / o.episodes, total_cost.sum() / o.episodes);
  return 0;
}

}  // namespace saferl::cli
