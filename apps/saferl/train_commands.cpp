#include "train_commands.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <saferl/train/trainer.hpp>

namespace saferl::cli {

int run_train(const TrainOptions& o, const Communicator& comm) {
  std::ostream* log = o.quiet || !comm.is_root() ? nullptr : &std::cout;
  auto ranks = [&] { return comm.distributed() ? " on " + std::to_string(comm.size()) + " ranks" : std::string(); };
  if (!o.resume.empty()) {
    auto trainer = Trainer::resume(o.resume, o.iterations.value_or(0), o.threads.value_or(-1), comm);
    if (comm.is_root())
      std::cout << "resuming " << o.resume << " at iteration " << trainer->iteration() << " of "
                << trainer->config().iterations << ranks() << "\n";
    trainer->run(log);
    return 0;
  }
  // precedence: environment defaults < config file < flags < --set; the environment is chosen
  // first, the same way, because it decides the defaults
  std::string env = "PointCircle";
  std::string file_text;
  if (!o.config_file.empty()) {
    std::ifstream in(o.config_file);
    if (!in) throw std::invalid_argument("--config: cannot read " + o.config_file);
    std::stringstream s;
    s << in.rdbuf();
    file_text = s.str();
    TrainConfig probe;
    apply_yaml(probe, file_text, o.config_file);
    if (file_text.find("env:") != std::string::npos) env = probe.env;
  }
  if (!o.env.empty()) env = o.env;
  for (const std::string& a : o.set)
    if (a.rfind("env=", 0) == 0) env = a.substr(4);
  TrainConfig config = default_config(env);
  if (!file_text.empty()) apply_yaml(config, file_text, o.config_file);
  apply_yaml(config, "env: \"" + env + "\"", "--env");  // checks the name
  if (!o.algo.empty()) apply_assignment(config, "algo=" + o.algo);
  if (o.seed) config.seed = *o.seed;
  if (o.iterations) apply_assignment(config, "iterations=" + std::to_string(*o.iterations));
  if (o.batch_size) apply_assignment(config, "batch_size=" + std::to_string(*o.batch_size));
  if (o.threads) apply_assignment(config, "threads=" + std::to_string(*o.threads));
  if (!o.cost_limit.empty()) {
    std::string list = "[";
    for (std::size_t i = 0; i < o.cost_limit.size(); ++i) list += (i ? "," : "") + std::to_string(o.cost_limit[i]);
    apply_assignment(config, "cost_limit=" + list + "]");
  }
  for (const std::string& a : o.set) apply_assignment(config, a);
  validate(config);
  const std::string out = o.out.empty() ? "runs/" + config.env + "-" + config.algo + "-seed" + std::to_string(config.seed) : o.out;
  Trainer trainer(config, out, comm);
  if (comm.is_root())
    std::cout << "training " << config.algo << " on " << config.env << " for " << config.iterations
              << " iterations of " << config.batch_size << " steps" << ranks() << ", writing " << out << "\n";
  trainer.run(log);
  if (comm.is_root()) std::cout << "done: " << out << "/progress.csv, " << out << "/checkpoint.bin\n";
  return 0;
}

int run_eval(const EvalOptions& o) {
  const TrainedPolicy trained = load_trained_policy(o.run);
  Sampler sampler(trained.config.env, 1, 1);
  const auto result = sampler.evaluate(*trained.policy, trained.normalizer, o.seed, o.episodes, o.deterministic);
  const EnvSpec& spec = sampler.spec();
  double ret = 0, len = 0;
  Eigen::VectorXd cost = Eigen::VectorXd::Zero(spec.cost_count());
  for (std::size_t e = 0; e < result.returns.size(); ++e) {
    ret += result.returns[e];
    cost += result.costs[e];
    len += result.lengths[e];
  }
  const double n = static_cast<double>(result.returns.size());
  std::printf("%s (%s, iteration %d), %d episode(s)%s:\n", trained.config.env.c_str(), trained.config.algo.c_str(),
              trained.iteration, o.episodes, o.deterministic ? ", deterministic" : "");
  std::printf("  mean return %.4f, mean length %.1f\n", ret / n, len / n);
  for (int i = 0; i < spec.cost_count(); ++i)
    std::printf("  mean cost %-16s %.4f (limit %g)\n", spec.cost_names[static_cast<std::size_t>(i)].c_str(), cost(i) / n,
                trained.config.cost_limit[static_cast<std::size_t>(i)]);
  return 0;
}

}  // namespace saferl::cli
