#include "train_commands.hpp"

#include "progress_bar.hpp"

#include <atomic>
#include <csignal>
#include <cmath>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <saferl/io/files.hpp>
#include <saferl/tools/export.hpp>
#include <saferl/train/trainer.hpp>

#include <signal.h>

namespace saferl::cli {

namespace {

// Ctrl-C or SIGTERM: the first finishes the current iteration and writes a checkpoint, a second
// stops at once (the default action, re-raised)
std::atomic<bool> stop_flag{false};

extern "C" void on_stop_signal(int signal) {
  if (stop_flag.exchange(true)) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
}

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

int finish(Trainer& trainer, std::ostream* log, const Communicator& comm) {
  // on a terminal one redrawn line in place of a line per iteration; not under MPI, whose
  // launcher gives each rank a pseudo-terminal even when its own output goes to a file
  std::optional<ProgressBar> bar;
  if (log != nullptr && !comm.distributed() && stdout_is_terminal()) {
    double limit = 0.0;
    for (double d : trainer.config().cost_limit) limit += d;
    bar.emplace(trainer.run_dir(), trainer.iteration(), trainer.config().iterations, limit);
    log = nullptr;
  }
  const bool done = trainer.run(log, &stop_flag, bar ? std::function<void()>([&] { bar->update(); }) : nullptr);
  if (bar) bar->finish();
  if (!comm.is_root()) return done ? 0 : 130;
  const std::string dir = trainer.run_dir();
  if (!done) {
    std::cout << "stopped at iteration " << trainer.iteration() << " of " << trainer.config().iterations
              << " with a checkpoint: continue with saferl train --resume " << dir << std::endl;
    return 130;
  }
  std::cout << "done: " << dir << "/progress.csv, " << dir << "/checkpoint.bin\n";
  return 0;
}

// the flag's value as its key's (a list as YAML's [a, b]), or none when it was not given
std::optional<ConfigAssignment> flag_assignment(const TrainOptions& o, const NamedFlag& f) {
  const auto it = o.flags.find(f.key);
  if (it == o.flags.end() || it->second.empty()) return std::nullopt;
  if (!f.list) return ConfigAssignment{f.flag, f.key, it->second.back()};
  std::string list = "[";
  for (std::size_t i = 0; i < it->second.size(); ++i) list += (i ? ", " : "") + it->second[i];
  return ConfigAssignment{f.flag, f.key, list + "]"};
}

// the named flags as assignments, in the order the help lists them
std::vector<ConfigAssignment> flag_assignments(const TrainOptions& o) {
  std::vector<ConfigAssignment> flags;
  for (const NamedFlag& f : kTrainFlags)
    if (auto a = flag_assignment(o, f)) flags.push_back(std::move(*a));
  return flags;
}

}  // namespace

ConfigSources train_config_sources(const TrainOptions& o) {
  ConfigSources sources;
  if (!o.config_file.empty()) {
    sources.file_name = o.config_file;
    sources.file_text = config_file_text(o.config_file);
  }
  sources.flags = flag_assignments(o);
  for (const std::string& a : o.set) sources.sets.push_back(parse_set(a));
  return sources;
}

int run_train(const TrainOptions& o, const Communicator& comm) {
  // before anything is created: a signal while the run is being made stops it once it is whole
  // (with its checkpoint of iteration 0), never half made
  install_stop_handlers();
  std::ostream* log = o.quiet || !comm.is_root() ? nullptr : &std::cout;
  auto ranks = [&] { return comm.distributed() ? " on " + std::to_string(comm.size()) + " ranks" : std::string(); };
  if (!o.resume.empty()) {
    // a run continues with its own settings: the target and the thread count may change
    std::vector<std::string> refused, allowed;
    for (const NamedFlag& f : kTrainFlags) {
      if (f.on_resume) allowed.emplace_back(f.flag);
      else if (flag_assignment(o, f)) refused.emplace_back(f.flag);
    }
    if (!o.config_file.empty()) refused.push_back("--config");
    if (!o.set.empty()) refused.push_back("--set");
    if (!o.out.empty()) refused.push_back("--out");
    if (!refused.empty()) {
      std::string list;
      for (const std::string& f : refused) list += (list.empty() ? "" : ", ") + f;
      std::string ok;
      for (const std::string& f : allowed) ok += f + ", ";
      throw std::invalid_argument("--resume continues a run with the settings in its config.yaml: " + list +
                                  " cannot be given with it (allowed: " + ok + "--quiet)");
    }
    std::vector<ConfigAssignment> changes;
    for (const NamedFlag& f : kTrainFlags)
      if (f.on_resume)
        if (auto a = flag_assignment(o, f)) changes.push_back(std::move(*a));
    auto trainer = Trainer::resume(o.resume, changes, comm);
    if (comm.is_root())
      std::cout << "resuming " << o.resume << " at iteration " << trainer->iteration() << " of "
                << trainer->config().iterations << ranks() << "\n";
    return finish(*trainer, log, comm);
  }
  const TrainConfig config = resolve_config(train_config_sources(o));
  const std::string out = o.out.empty() ? "runs/" + config.env + "-" + config.algo + "-seed" + std::to_string(config.seed) : o.out;
  Trainer trainer(config, out, comm);
  if (comm.is_root())
    std::cout << "training " << config.algo << " on " << config.env << " for " << config.iterations
              << " iterations of " << config.batch_size << " steps" << ranks() << ", writing " << out << "\n";
  return finish(trainer, log, comm);
}

int run_eval(const EvalOptions& o) {
  const TrainedPolicy trained = load_trained_policy(o.run);
  Sampler sampler([&] { return make_run_env(trained.config); }, CopyRange{0, 1, 1}, 1);
  const auto result = sampler.evaluate(*trained.policy, trained.normalizer, o.seed, o.episodes, o.deterministic);
  const EnvSpec& spec = sampler.spec();
  const auto n = static_cast<Eigen::Index>(result.returns.size());
  Eigen::MatrixXd values(1 + spec.cost_count(), n);  // return, then each cost, per episode
  double len = 0;
  for (Eigen::Index e = 0; e < n; ++e) {
    values(0, e) = result.returns[static_cast<std::size_t>(e)];
    values.col(e).tail(spec.cost_count()) = result.costs[static_cast<std::size_t>(e)];
    len += result.lengths[static_cast<std::size_t>(e)];
  }
  // the mean and its standard error (episode returns are often heavy-tailed: a handful of
  // episodes says little, and the error says how little)
  const Eigen::VectorXd mean = values.rowwise().mean();
  Eigen::VectorXd error = Eigen::VectorXd::Zero(values.rows());
  if (n > 1)
    error = (((values.colwise() - mean).array().square().rowwise().sum() / static_cast<double>(n - 1)) /
             static_cast<double>(n)).sqrt().matrix();
  std::printf("%s (%s, iteration %d), %d episode(s)%s:\n", trained.config.env.c_str(), trained.config.algo.c_str(),
              trained.iteration, o.episodes, o.deterministic ? ", deterministic" : "");
  std::printf("  mean return %.4f +- %.4f (standard error), mean length %.1f\n", mean(0), error(0),
              len / static_cast<double>(n));
  for (int i = 0; i < spec.cost_count(); ++i)
    std::printf("  mean cost %-16s %.4f +- %.4f (limit %g)\n", spec.cost_names[static_cast<std::size_t>(i)].c_str(),
                mean(1 + i), error(1 + i), trained.config.cost_limit[static_cast<std::size_t>(i)]);
  return 0;
}

int run_export(const std::string& run, const std::string& out, const std::string& name) {
  const TrainedPolicy trained = load_trained_policy(run);
  const std::string what = export_policy(trained, run, out, name);
  std::printf("wrote %s: the mean action of %s on %s (iteration %d), %d -> %d, %s\n", out.c_str(),
              trained.config.algo.c_str(), trained.config.env.c_str(), trained.iteration,
              trained.policy->observation_size(), trained.policy->action_size(), what.c_str());
  return 0;
}

}  // namespace saferl::cli
