#include "saferl/train/trainer.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unistd.h>

#include "saferl/core/parallel.hpp"
#include "saferl/rl/advantages.hpp"
#include "saferl/train/checkpoint.hpp"
#include "saferl/train/files.hpp"

namespace saferl {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
// counters in a checkpoint (steps, Adam's t) are whole numbers a double holds exactly
constexpr std::int64_t kMaxCounter = std::int64_t{1} << 53;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

int hardware_threads() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

std::string format(double v) {
  if (std::isnan(v)) return "";
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

// the progress columns that are not per cost
const char* const kTiming[] = {"time_sample_s", "time_update_s", "steps_per_second", "time_shaping_s",
                               "time_advantages_s", "time_policy_s", "time_value_s"};

// Runs `work` on rank 0 only, and makes its failure every rank's: the other ranks would otherwise
// go on to wait in a collective for a rank that has stopped.
template <class Work>
void on_root(const Communicator& comm, Work&& work) {
  if (!comm.distributed()) {
    work();
    return;
  }
  std::string failure;  // kind letter + message
  if (comm.is_root()) {
    try {
      work();
    } catch (const std::invalid_argument& e) {
      failure = std::string("i") + e.what();
    } catch (const std::exception& e) {
      failure = std::string("r") + e.what();
    }
  }
  comm.broadcast(failure, 0);
  if (failure.empty()) return;
  if (failure[0] == 'i') throw std::invalid_argument(failure.substr(1));
  throw std::runtime_error(failure.substr(1));
}

TrainConfig parse_run_config(const std::string& text, const std::string& path) {
  // the env decides the defaults the file's keys override
  TrainConfig probe;
  apply_yaml(probe, text, path);
  TrainConfig config = default_config(probe.env);
  apply_yaml(config, text, path);
  validate(config);
  return config;
}

}  // namespace

TrainConfig read_run_config(const std::string& run_dir) {
  const std::string path = (fs::path(run_dir) / "config.yaml").string();
  return parse_run_config(read_file(path), path);
}

Trainer::Trainer(TrainConfig config, std::string run_dir, const Communicator& communicator)
    : config_(std::move(config)), run_dir_(std::move(run_dir)), comm_(communicator) {
  validate(config_);
  build();
  on_root(comm_, [&] { create_run(); });
}

void Trainer::create_run() {
  fs::path dir(run_dir_);
  if (!dir.has_filename()) dir = dir.parent_path();  // runs/x/ is runs/x
  if (dir.empty() || dir.filename() == "." || dir.filename() == "..")
    throw std::invalid_argument("--out " + run_dir_ + ": name a new directory for the run");
  if (fs::exists(dir / "checkpoint.bin") || fs::exists(dir / "progress.csv"))
    throw std::invalid_argument("run directory " + run_dir_ + " already holds a run: resume it with --resume " +
                                run_dir_ + ", or choose another --out");
  if (fs::exists(dir) && (!fs::is_directory(dir) || !fs::is_empty(dir)))
    throw std::invalid_argument("--out " + run_dir_ + " exists and is not an empty directory: choose another --out");
  // The run is made whole in a directory of its own and renamed into place: a second process
  // creating the same run fails at the rename, and a run directory is never half made. Its files
  // from the start: config.yaml, progress.csv's header and a checkpoint of iteration 0, so that a
  // run stopped at any moment can be resumed.
  const fs::path parent = dir.parent_path();
  if (!parent.empty()) fs::create_directories(parent);
  const fs::path staging = parent / (dir.filename().string() + ".creating-" + std::to_string(::getpid()));
  fs::remove_all(staging);
  fs::create_directory(staging);
  try {
    lock_ = std::make_unique<DirectoryLock>(staging.string());
    const std::string final_dir = run_dir_;
    run_dir_ = staging.string();
    write_file_atomically((staging / "config.yaml").string(), to_yaml(config_));
    write_file_atomically((staging / "progress.csv").string(), progress_header() + "\n");
    save_checkpoint();
    run_dir_ = final_dir;
    if (std::rename(staging.c_str(), dir.c_str()) != 0) {
      const int error = errno;
      throw std::invalid_argument("cannot create run directory " + run_dir_ + ": " + std::strerror(error) +
                                  (error == ENOTEMPTY || error == EEXIST ? " (another process created it first)" : ""));
    }
  } catch (...) {
    lock_.reset();
    std::error_code ec;
    fs::remove_all(staging, ec);
    run_dir_ = dir.string();
    throw;
  }
}

Trainer::Trainer(TrainConfig config, std::string run_dir, const Communicator& communicator, ResumeTag,
                 const std::string& checkpoint_bytes)
    : config_(std::move(config)), run_dir_(std::move(run_dir)), comm_(communicator) {
  build();
  load_checkpoint(checkpoint_bytes);
}

Trainer::~Trainer() = default;

std::unique_ptr<Trainer> Trainer::resume(const std::string& run_dir, const std::vector<ConfigAssignment>& changes,
                                         const Communicator& comm) {
  // rank 0 locks the run, reads its files and hands them to the others
  const std::string config_path = (fs::path(run_dir) / "config.yaml").string();
  const std::string checkpoint_path = (fs::path(run_dir) / "checkpoint.bin").string();
  std::string config_text, checkpoint_bytes;
  std::unique_ptr<DirectoryLock> lock;
  on_root(comm, [&] {
    if (!fs::is_directory(run_dir)) throw std::invalid_argument("--resume " + run_dir + ": no such run directory");
    lock = std::make_unique<DirectoryLock>(run_dir);
    config_text = read_file(config_path);
    if (!fs::exists(checkpoint_path)) throw std::runtime_error("no checkpoint at " + checkpoint_path);
    checkpoint_bytes = read_file(checkpoint_path);
  });
  comm.broadcast(config_text, 0);
  comm.broadcast(checkpoint_bytes, 0);
  TrainConfig config = parse_run_config(config_text, config_path);
  // what may change on resume: the target (written back) and the threads (not: results do not
  // depend on them); each checked by the key table like any other value
  TrainConfig written = config;
  for (const ConfigAssignment& change : changes) {
    if (change.key != "iterations" && change.key != "threads")
      throw std::invalid_argument(change.source + ": a resumed run keeps its settings; only iterations and threads "
                                  "may change");
    apply_value(config, change.key, change.value, change.source);
    if (change.key == "iterations") apply_value(written, change.key, change.value, change.source);
  }
  validate(config);
  auto trainer = std::unique_ptr<Trainer>(new Trainer(config, run_dir, comm, ResumeTag{}, checkpoint_bytes));
  trainer->lock_ = std::move(lock);
  if (trainer->iteration_ > config.iterations)
    throw std::invalid_argument("--iterations " + std::to_string(config.iterations) + ": the run has done " +
                                std::to_string(trainer->iteration_) + " iterations already");
  on_root(comm, [&] {
    if (written.iterations != parse_run_config(config_text, config_path).iterations)
      write_file_atomically(config_path, to_yaml(written));
    trainer->rewrite_progress();
  });
  return trainer;
}

void Trainer::rewrite_progress() const {
  // Rows after the checkpoint are dropped: they will be written again, identically. The rows
  // kept are written under this version's header by column name: a column added since is empty
  // in them; a column they have that this config does not write (config.yaml was edited, e.g.
  // shaping turned off) is refused, since rewriting would lose it.
  const std::string path = (fs::path(run_dir_) / "progress.csv").string();
  const std::string header = progress_header();
  const auto split = [](const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream in(line);
    for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    return fields;
  };
  const std::vector<std::string> columns = split(header);
  std::string kept = header + "\n";
  if (fs::exists(path)) {
    std::stringstream in(read_file(path));
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> old_columns = split(line);
    std::vector<int> position(old_columns.size(), -1);
    for (std::size_t j = 0; j < old_columns.size(); ++j) {
      const auto it = std::find(columns.begin(), columns.end(), old_columns[j]);
      if (it == columns.end())
        throw std::invalid_argument(path + " has the column " + old_columns[j] + ", which this run's config.yaml does "
                                    "not write: was a setting changed (e.g. shaping)? Restore it to resume");
      position[j] = static_cast<int>(it - columns.begin());
    }
    for (int row = 0; row < iteration_ && std::getline(in, line); ++row) {
      const std::vector<std::string> fields = split(line);
      if (fields.size() > old_columns.size())
        throw std::invalid_argument(path + " row " + std::to_string(row + 1) + " has more fields than its header");
      std::vector<std::string> out(columns.size());
      for (std::size_t j = 0; j < fields.size(); ++j) out[static_cast<std::size_t>(position[j])] = fields[j];
      for (std::size_t j = 0; j < out.size(); ++j) kept += (j ? "," : "") + out[j];
      kept += "\n";
    }
  }
  write_file_atomically(path, kept);
}

void Trainer::build() {
  spec_ = env_spec(config_.env);
  // threads: all of this rank's share of the machine's hardware threads by default
  const int threads = config_.threads > 0 ? config_.threads : std::max(1, hardware_threads() / comm_.local_size());
  threads_ = threads;
  sampler_ = std::make_unique<Sampler>(config_.env, CopyRange::share(config_.envs, comm_.rank(), comm_.size()), threads);
  std::mt19937_64 init(mix_seed(config_.seed, 0x1417));
  const Activation act = parse_activation(config_.activation);
  policy_ = std::make_unique<GaussianPolicy>(
      GaussianPolicySpec{spec_.observation_size, spec_.action_size, config_.policy_hidden, act, config_.initial_std,
                         config_.policy_output_scale});
  policy_->initialize(init);
  const ValueFitOptions vf{config_.value_epochs, config_.value_minibatch, config_.value_lr, config_.value_l2};
  reward_value_ = std::make_unique<ValueFunction>(spec_.observation_size, config_.value_hidden, act, vf, init);
  cost_values_.clear();
  predictors_.clear();
  for (int i = 0; i < spec_.cost_count(); ++i) {
    cost_values_.push_back(std::make_unique<ValueFunction>(spec_.observation_size, config_.value_hidden, act, vf, init));
    if (config_.shaping)
      predictors_.push_back(std::make_unique<FailurePredictor>(
          spec_.observation_size,
          FailurePredictorOptions{config_.shaping_horizon, config_.shaping_alpha, config_.shaping_steps, config_.shaping_lr},
          init));
  }
  AlgorithmOptions options;
  options.trust_region = TrustRegionOptions{config_.target_kl, config_.damping, config_.cg_iterations,
                                            config_.cg_residual_tol, config_.fvp_fraction,
                                            LineSearchOptions{config_.line_search_ratio, config_.line_search_steps},
                                            threads};
  options.cost_count = spec_.cost_count();
  options.pdo_nu0 = config_.pdo_nu0;
  options.pdo_learning_rate = config_.pdo_lr;
  options.fpo_lambda = config_.fpo_lambda;
  options.cost_noise_estimate = config_.cost_noise != "ignore";
  options.cost_noise_correct = config_.cost_noise == "correct";
  algorithm_ = make_algorithm(config_.algo, options);
  normalizer_ = ObservationNormalizer(spec_.observation_size);
}

std::string Trainer::progress_header() const {
  std::ostringstream out;
  // a quantity with one value per cost: its column, then with several costs one per cost
  const auto per_cost = [&](const std::string& name) {
    out << ',' << name;
    if (spec_.cost_count() > 1)
      for (const std::string& c : spec_.cost_names) out << ',' << name << '_' << c;
  };
  out << "iteration,env_steps,episodes,episode_length,episode_return";
  per_cost("episode_cost");
  if (config_.shaping) per_cost("episode_cost_shaped");
  out << ",kl,entropy,cpo_case,lambda";
  per_cost("nu");
  out << ",line_search_steps,step_fraction,value_loss,cost_value_loss,policy_hash";
  for (const char* t : kTiming) out << "," << t;
  per_cost("cost_change_linear");
  per_cost("cost_change_surrogate");
  if (config_.cost_noise != "ignore") {
    per_cost("cost_noise_share");
    per_cost("cost_change_optimism");
  }
  return out.str();
}

bool Trainer::run(std::ostream* log, const std::atomic<bool>* stop) {
  while (iteration_ < config_.iterations) {
    iterate(log);
    // every rank stops after the same iteration: the ranks' requests are summed
    double requested = stop != nullptr && stop->load() ? 1.0 : 0.0;
    if (comm_.distributed()) requested = comm_.sum(requested);
    if (requested > 0.0 && iteration_ < config_.iterations) {
      if (iteration_ % config_.checkpoint_every != 0) save_checkpoint();
      return false;
    }
  }
  return true;
}

void Trainer::iterate(std::ostream* log) {
  const int m = spec_.cost_count();
  const auto k = static_cast<std::uint64_t>(iteration_);
  auto t = Clock::now();
  auto lap = [&t] {
    const double dt = seconds_since(t);
    t = Clock::now();
    return dt;
  };
  sampler_->sample(*policy_, normalizer_, config_.seed, iteration_, config_.batch_size, batch_);
  timing_.sample = lap();
  // n: this rank's share of the batch, columns [offset, offset + n) of the whole batch's total
  const Eigen::Index n = batch_.size();
  const Eigen::Index total = config_.batch_size;
  const Eigen::Index offset = sampler_->share_offset(total);

  Eigen::MatrixXd obs(spec_.observation_size, n), boot(spec_.observation_size, batch_.bootstrap_observations.cols());
  normalizer_.apply(batch_.observations, obs);
  normalizer_.apply(batch_.bootstrap_observations, boot);

  const auto t_update = Clock::now();
  // cost shaping: C+ = C + alpha P(s), with the predictor as it stands (refitted below)
  Eigen::MatrixXd shaped = batch_.costs;
  for (int i = 0; i < static_cast<int>(predictors_.size()); ++i) {
    FailurePredictor& predictor = *predictors_[static_cast<std::size_t>(i)];
    Eigen::VectorXd p;
    predictor.predict(obs, p);
    shaped.row(i) += predictor.options().alpha * p.transpose();
  }
  timing_.shaping = lap();

  // the whole batch's episode statistics, summed over ranks in one go:
  // [episodes, sum of returns, sum of lengths, true costs (m), shaped episode costs (m), shaped step costs (m)]
  Eigen::VectorXd sums = Eigen::VectorXd::Zero(3 + 3 * m);
  sums(0) = static_cast<double>(batch_.episode_returns.size());
  for (double r : batch_.episode_returns) sums(1) += r;
  for (int l : batch_.episode_lengths) sums(2) += l;
  for (const Eigen::VectorXd& c : batch_.episode_costs) sums.segment(3, m) += c;
  {
    // per-episode shaped costs of the completed episodes, in column order
    Eigen::VectorXd acc = Eigen::VectorXd::Zero(m);
    for (Eigen::Index col = 0; col < n; ++col) {
      acc += shaped.col(col);
      const auto i = static_cast<std::size_t>(col);
      if (batch_.ended[i]) sums.segment(3 + m, m) += acc;
      if (batch_.ended[i] || batch_.cut[i]) acc.setZero();
    }
  }
  for (int i = 0; i < m; ++i) sums(3 + 2 * m + i) = shaped.row(i).sum();
  comm_.sum(sums);
  const double episodes = sums(0);
  const double mean_length = episodes > 0 ? sums(2) / episodes : spec_.max_episode_steps;

  // advantages
  Eigen::VectorXd v, v_boot;
  reward_value_->predict(obs, v);
  reward_value_->predict(boot, v_boot);
  const Advantages reward = generalized_advantages(batch_, batch_.rewards, v, v_boot, config_.gamma, config_.lambda);
  UpdateInput input;
  input.communicator = &comm_;
  input.batch_offset = offset;
  input.batch_total = total;
  input.observations = &obs;
  input.actions = &batch_.actions;
  input.log_likelihoods = &batch_.log_likelihoods;
  input.raw_reward_advantages = reward.advantages;
  input.reward_advantages = reward.advantages.array() - input.batch_mean(reward.advantages);
  input.reward_advantages /= std::sqrt(input.batch_mean(input.reward_advantages.array().square().matrix())) + 1e-8;
  input.cost_advantages.resize(n, m);
  input.raw_cost_advantages.resize(n, m);
  input.episode_costs.resize(m);
  input.cost_limits = Eigen::Map<const Eigen::VectorXd>(config_.cost_limit.data(), m);
  input.mean_episode_length = mean_length;
  std::vector<Eigen::VectorXd> cost_returns;
  for (int i = 0; i < m; ++i) {
    Eigen::VectorXd cv, cv_boot;
    cost_values_[static_cast<std::size_t>(i)]->predict(obs, cv);
    cost_values_[static_cast<std::size_t>(i)]->predict(boot, cv_boot);
    const Advantages ca = generalized_advantages(batch_, shaped.row(i).transpose(), cv, cv_boot, config_.cost_gamma,
                                                 config_.cost_lambda, config_.cost_time_limit == "terminal");
    input.raw_cost_advantages.col(i) = ca.advantages;
    input.cost_advantages.col(i) = ca.advantages.array() - input.batch_mean(ca.advantages);
    cost_returns.push_back(ca.returns);
    // J_C of pi_k: the mean (shaped) cost of completed episodes; without one, the per-step mean
    // times the episode length
    input.episode_costs(i) = episodes > 0 ? sums(3 + m + i) / episodes
                                          : sums(3 + 2 * m + i) / static_cast<double>(total) * mean_length;
  }
  timing_.advantages = lap();

  // The policy update spreads its passes over the batch across the threads itself; after it come
  // independent tasks: each value fit, each predictor fit. Each reads the batch and writes only its
  // own model, so running them at the same time on several threads gives the same result as one
  // after another. Under MPI they run in turn (every rank must enter the collectives in the same
  // order, from one thread).
  const UpdateStats stats = algorithm_->update(*policy_, input);
  timing_.policy = lap();
  std::vector<double> value_losses(static_cast<std::size_t>(m) + 1, 0.0);
  struct Task {
    bool value;  // a value fit (else a predictor fit), for the timing split
    std::function<void()> run;
    double seconds = 0.0;
  };
  std::vector<Task> tasks;
  tasks.push_back({true, [&] {
    value_losses[0] = reward_value_->fit(obs, reward.returns, mix_seed(config_.seed, k, 0xfa1), comm_, offset, total);
  }});
  for (int i = 0; i < m; ++i)
    tasks.push_back({true, [&, i] {
      value_losses[static_cast<std::size_t>(i) + 1] = cost_values_[static_cast<std::size_t>(i)]->fit(
          obs, cost_returns[static_cast<std::size_t>(i)],
          mix_seed(config_.seed, k, 0xfa2 + static_cast<std::uint64_t>(i)), comm_, offset, total);
    }});
  for (int i = 0; i < static_cast<int>(predictors_.size()); ++i)
    tasks.push_back({false, [&, i] {
      FailurePredictor& predictor = *predictors_[static_cast<std::size_t>(i)];
      predictor.fit(obs, predictor.labels(batch_, i), comm_, total);
    }});
  parallel_for(tasks.size(), comm_.distributed() ? 1 : threads_, [&](std::size_t j, std::size_t) {
    const auto t0 = Clock::now();
    tasks[j].run();
    tasks[j].seconds = seconds_since(t0);
  });
  double value_seconds = 0.0;
  for (const Task& task : tasks) (task.value ? value_seconds : timing_.shaping) += task.seconds;
  const double value_loss = value_losses[0];
  double cost_value_loss = 0.0;
  for (int i = 0; i < m; ++i) cost_value_loss += value_losses[static_cast<std::size_t>(i) + 1];
  lap();
  if (config_.normalize_observations) normalizer_.update(batch_.observations, comm_);
  timing_.value = value_seconds + lap();
  timing_.update_wall = seconds_since(t_update);

  ++iteration_;
  env_steps_ += total;
  // data-parallel ranks must hold the same state: compared every iteration, so a divergence is
  // caught where it happens
  const std::uint64_t hash = comm_.distributed() ? state_hash() : 0;
  if (comm_.distributed() && !comm_.agree(hash))
    throw std::runtime_error("after iteration " + std::to_string(iteration_) +
                             " the ranks hold different parameters (state hashes differ)");
  if (!comm_.is_root()) return;  // rank 0 writes the row, the log line and the checkpoint

  // the progress row
  Eigen::VectorXd true_cost = Eigen::VectorXd::Constant(m, std::nan(""));
  if (episodes > 0) true_cost = sums.segment(3, m) / episodes;
  const double ret = episodes > 0 ? sums(1) / episodes : std::nan("");
  const double time_update = timing_.update(), time_sample = timing_.sample;
  std::ostringstream row;
  // the values of a progress_header() per_cost column: `main`, then with several costs each
  // entry of `values`; a vector without m entries (not computed) leaves them empty
  const auto per_cost = [&](double main, const Eigen::VectorXd& values) {
    const bool known = values.size() == m;
    row << ',' << format(known ? main : std::nan(""));
    if (m > 1)
      for (int i = 0; i < m; ++i) row << ',' << format(known ? values(i) : std::nan(""));
  };
  const auto sum = [](const Eigen::VectorXd& values) { return values.sum(); };
  row << iteration_ << ',' << env_steps_ << ',' << static_cast<std::int64_t>(episodes) << ','
      << format(episodes > 0 ? mean_length : std::nan("")) << ',' << format(ret);
  per_cost(episodes > 0 ? true_cost.sum() : std::nan(""), true_cost);
  if (config_.shaping) per_cost(input.episode_costs.sum(), input.episode_costs);
  const Eigen::VectorXd nu = stats.nu.size() == m ? stats.nu : Eigen::VectorXd::Zero(m);
  row << ',' << format(stats.kl) << ',' << format(stats.entropy) << ',' << stats.cpo_case << ',' << format(stats.lambda);
  per_cost(nu.sum(), nu);
  row << ',' << stats.line_search_steps << ',' << format(stats.step_fraction) << ',' << format(value_loss) << ','
      << format(cost_value_loss) << ',' << std::hex << parameter_hash(policy_->parameters()) << std::dec;
  row << ',' << format(time_sample) << ',' << format(time_update) << ','
      << format(static_cast<double>(total) / (time_sample + time_update)) << ',' << format(timing_.shaping) << ','
      << format(timing_.advantages) << ',' << format(timing_.policy) << ',' << format(timing_.value);
  per_cost(sum(stats.cost_change_linear), stats.cost_change_linear);
  per_cost(sum(stats.cost_change_surrogate), stats.cost_change_surrogate);
  if (config_.cost_noise != "ignore") {
    // a share is per constraint (their sum is not one): the main column is the first constraint's
    per_cost(stats.cost_noise_share.size() > 0 ? stats.cost_noise_share(0) : std::nan(""), stats.cost_noise_share);
    per_cost(sum(stats.cost_change_optimism), stats.cost_change_optimism);
  }
  append_to_file((fs::path(run_dir_) / "progress.csv").string(), row.str() + "\n");
  if (log != nullptr) {
    *log << "iter " << std::setw(4) << iteration_ << "  steps " << std::setw(9) << env_steps_ << "  return "
         << std::setw(9) << std::setprecision(4) << ret << "  cost " << std::setw(7) << true_cost.sum() << " (limit "
         << input.cost_limits.sum() << ")";
    if (config_.shaping) *log << "  shaped " << std::setw(7) << input.episode_costs.sum();
    *log << "  kl " << std::setw(8) << stats.kl;
    if (stats.cpo_case >= 0) *log << "  case " << stats.cpo_case;
    if (config_.algo == "pdo") *log << "  nu " << nu.sum();
    *log << "  ls " << stats.line_search_steps << (stats.accepted ? "" : " (kept theta_k)") << "  "
         << std::setprecision(3) << time_sample << "s+" << time_update << "s";
    if (comm_.distributed()) *log << "  ranks " << comm_.size() << " hash " << std::hex << hash << std::dec;
    *log << std::endl;
  }
  if (iteration_ % config_.checkpoint_every == 0 || iteration_ == config_.iterations) save_checkpoint();
}

std::uint64_t Trainer::state_hash() const {
  // the checkpoint's arrays (less the counters), hashed in turn
  std::uint64_t h = parameter_hash(policy_->parameters());
  auto mix = [&h](const Eigen::VectorXd& v) { h = mix_seed(h, parameter_hash(v)); };
  mix(reward_value_->network().parameters());
  for (const auto& c : cost_values_) mix(c->network().parameters());
  for (const auto& p : predictors_) mix(p->network().parameters());
  mix(normalizer_.mean());
  mix(normalizer_.variance());
  mix(algorithm_->state());
  return h;
}

void Trainer::save_checkpoint() const {
  if (!comm_.is_root()) return;
  CheckpointData data;
  data["iteration"] = Eigen::VectorXd::Constant(1, iteration_);
  data["env_steps"] = Eigen::VectorXd::Constant(1, static_cast<double>(env_steps_));
  data["policy"] = policy_->parameters();
  auto save_fit = [&](const std::string& name, Mlp& net, const Adam& adam) {
    data[name] = net.parameters();
    data[name + ".adam_m"] = adam.first_moment();
    data[name + ".adam_v"] = adam.second_moment();
    data[name + ".adam_t"] = Eigen::VectorXd::Constant(1, static_cast<double>(adam.step_count()));
  };
  save_fit("value.reward", reward_value_->network(), reward_value_->optimizer());
  for (std::size_t i = 0; i < cost_values_.size(); ++i)
    save_fit("value.cost" + std::to_string(i), cost_values_[i]->network(), cost_values_[i]->optimizer());
  for (std::size_t i = 0; i < predictors_.size(); ++i)
    save_fit("predictor" + std::to_string(i), predictors_[i]->network(), predictors_[i]->optimizer());
  data["normalizer.mean"] = normalizer_.mean();
  data["normalizer.variance"] = normalizer_.variance();
  data["normalizer.count"] = Eigen::VectorXd::Constant(1, normalizer_.count());
  data["algorithm"] = algorithm_->state();
  write_checkpoint((fs::path(run_dir_) / "checkpoint.bin").string(), data);
}

void Trainer::load_checkpoint(const std::string& bytes) {
  const CheckpointData data = parse_checkpoint(bytes, (fs::path(run_dir_) / "checkpoint.bin").string());
  // every entry is checked (its size and its values' range) before anything is changed
  const auto& policy = checkpoint_finite(data, "policy", policy_->parameter_count());
  auto check_fit = [&](const std::string& name, Mlp& net) {
    checkpoint_finite(data, name, net.parameter_count());
    checkpoint_finite(data, name + ".adam_m", net.parameter_count());
    checkpoint_finite(data, name + ".adam_v", net.parameter_count(), true);
    checkpoint_integer(data, name + ".adam_t", 0, kMaxCounter);
  };
  check_fit("value.reward", reward_value_->network());
  for (std::size_t i = 0; i < cost_values_.size(); ++i) check_fit("value.cost" + std::to_string(i), cost_values_[i]->network());
  for (std::size_t i = 0; i < predictors_.size(); ++i) check_fit("predictor" + std::to_string(i), predictors_[i]->network());
  const int obs = spec_.observation_size;
  checkpoint_finite(data, "normalizer.mean", obs);
  checkpoint_finite(data, "normalizer.variance", obs, true);
  checkpoint_finite(data, "normalizer.count", 1, true);
  checkpoint_finite(data, "algorithm", algorithm_->state().size());
  const int iteration = static_cast<int>(checkpoint_integer(data, "iteration", 0, 1000000000));
  const std::int64_t env_steps = checkpoint_integer(data, "env_steps", 0, kMaxCounter);

  policy_->set_parameters(policy);
  auto load_fit = [&](const std::string& name, Mlp& net, Adam& adam) {
    net.set_parameters(data.at(name));
    adam.set_state(data.at(name + ".adam_m"), data.at(name + ".adam_v"),
                   static_cast<std::int64_t>(data.at(name + ".adam_t")(0)));
  };
  load_fit("value.reward", reward_value_->network(), reward_value_->optimizer());
  for (std::size_t i = 0; i < cost_values_.size(); ++i)
    load_fit("value.cost" + std::to_string(i), cost_values_[i]->network(), cost_values_[i]->optimizer());
  for (std::size_t i = 0; i < predictors_.size(); ++i)
    load_fit("predictor" + std::to_string(i), predictors_[i]->network(), predictors_[i]->optimizer());
  normalizer_.set_state(data.at("normalizer.mean"), data.at("normalizer.variance"), data.at("normalizer.count")(0));
  algorithm_->set_state(data.at("algorithm"));
  iteration_ = iteration;
  env_steps_ = env_steps;
}

TrainedPolicy load_trained_policy(const std::string& run_dir) {
  TrainedPolicy out;
  out.config = read_run_config(run_dir);
  const EnvSpec spec = env_spec(out.config.env);
  const CheckpointData data = read_checkpoint((fs::path(run_dir) / "checkpoint.bin").string());
  out.policy = std::make_unique<GaussianPolicy>(GaussianPolicySpec{spec.observation_size, spec.action_size,
                                                                   out.config.policy_hidden,
                                                                   parse_activation(out.config.activation),
                                                                   out.config.initial_std});
  out.policy->set_parameters(checkpoint_finite(data, "policy", out.policy->parameter_count()));
  out.normalizer = ObservationNormalizer(spec.observation_size);
  out.normalizer.set_state(checkpoint_finite(data, "normalizer.mean", spec.observation_size),
                           checkpoint_finite(data, "normalizer.variance", spec.observation_size, true),
                           checkpoint_finite(data, "normalizer.count", 1, true)(0));
  out.iteration = static_cast<int>(checkpoint_integer(data, "iteration", 0, 1000000000));
  return out;
}

}  // namespace saferl
