#include "saferl/train/trainer.hpp"

#include <signal.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unistd.h>

#include "saferl/core/parallel.hpp"
#include "saferl/core/seeds.hpp"
#include "saferl/io/files.hpp"
#include "saferl/rl/advantages.hpp"
#include "saferl/run/checkpoint.hpp"
#include "saferl/run/progress.hpp"
#include "saferl/run/tensorboard.hpp"

namespace saferl {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

int hardware_threads() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

std::string format(double v) {
  if (std::isnan(v)) return "";
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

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


}  // namespace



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
  if (fs::exists(dir / kCheckpointFile) || fs::exists(dir / kProgressFile))
    throw std::invalid_argument("run directory " + run_dir_ + " already holds a run: resume it with --resume " +
                                run_dir_ + ", or choose another --out");
  if (fs::is_symlink(dir))
    throw std::invalid_argument("--out " + run_dir_ + " is a symbolic link: a run is made in place of a new directory; "
                                "name the directory itself (" + fs::read_symlink(dir).string() + ") or a new one");
  if (fs::exists(dir) && (!fs::is_directory(dir) || !fs::is_empty(dir)))
    throw std::invalid_argument("--out " + run_dir_ + " exists and is not an empty directory: choose another --out");
  // The run is made whole in a directory of its own and renamed into place: a second process
  // creating the same run fails at the rename, and a run directory is never half made. Its files
  // from the start: config.yaml, progress.csv's header and a checkpoint of iteration 0, so that a
  // run stopped at any moment can be resumed.
  const fs::path parent = dir.parent_path();
  if (!parent.empty()) fs::create_directories(parent);
  // a creation cut off before (its process killed): its half-made directory is removed
  const std::string prefix = dir.filename().string() + ".creating-";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(parent.empty() ? fs::path(".") : parent, ec)) {
    const std::string n = entry.path().filename().string();
    if (n.rfind(prefix, 0) != 0 || n.size() == prefix.size()) continue;
    const std::string pid = n.substr(prefix.size());
    if (pid.find_first_not_of("0123456789") != std::string::npos || pid.size() > 9) continue;
    if (::kill(static_cast<pid_t>(std::stol(pid)), 0) != 0 && errno == ESRCH) fs::remove_all(entry.path(), ec);
  }
  const fs::path staging = parent / (dir.filename().string() + ".creating-" + std::to_string(::getpid()));
  fs::remove_all(staging);
  fs::create_directory(staging);
  try {
    lock_ = std::make_unique<DirectoryLock>(staging.string());
    const std::string final_dir = run_dir_;
    run_dir_ = staging.string();
    write_file_atomically((staging / kRunConfigFile).string(), to_yaml(config_));
    write_file_atomically((staging / kProgressFile).string(), progress_header() + "\n");
    if (config_.tensorboard)
      write_file_atomically((staging / kTensorBoardFile).string(), tensorboard_start(tensorboard_wall_time(), to_yaml(config_)));
    save_checkpoint();
    run_dir_ = final_dir;
    if (std::rename(staging.c_str(), dir.c_str()) != 0) {
      const int error = errno;
      throw std::invalid_argument("cannot create run directory " + run_dir_ + ": " + std::strerror(error) +
                                  (error == ENOTEMPTY || error == EEXIST ? " (another process created it first)" : ""));
    }
  } catch (...) {
    lock_.reset();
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
  const std::string config_path = (fs::path(run_dir) / kRunConfigFile).string();
  const std::string checkpoint_path = (fs::path(run_dir) / kCheckpointFile).string();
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

namespace {

// a progress row as TensorBoard scalars: every column holding a finite number but the iteration
// (the event's step) and the policy's hash (not a number), each under its tag (tensorboard_tag)
std::vector<TensorBoardScalar> progress_scalars(const std::vector<std::string>& columns,
                                                const std::vector<std::string>& fields) {
  std::vector<TensorBoardScalar> out;
  for (std::size_t j = 0; j < columns.size() && j < fields.size(); ++j) {
    if (columns[j] == "iteration" || columns[j] == "policy_hash" || fields[j].empty()) continue;
    char* end = nullptr;
    const double value = std::strtod(fields[j].c_str(), &end);
    if (end == fields[j].c_str() + fields[j].size() && std::isfinite(value))
      out.push_back(TensorBoardScalar{tensorboard_tag(columns[j]), value});
  }
  return out;
}

}  // namespace

void Trainer::rewrite_progress() const {
  // Rows after the checkpoint are dropped: they will be written again, identically. The rows
  // kept are written under this version's header by column name: a column added since is empty
  // in them; a column they have that this config does not write (config.yaml was edited, e.g.
  // shaping turned off) is refused, since rewriting would lose it.
  const std::string path = (fs::path(run_dir_) / kProgressFile).string();
  const std::string header = progress_header();
  const std::vector<std::string> columns = split_csv_line(header);
  std::vector<std::vector<std::string>> rows;
  std::string kept = header + "\n";
  // the rows must be the checkpoint's: iterations 1..k, one whole numeric row each
  const auto damaged = [&](const std::string& what) {
    throw std::invalid_argument(path + " " + what + ": the checkpoint is at iteration " + std::to_string(iteration_) +
                                " and the file must hold its rows 1.." + std::to_string(iteration_) +
                                ", whole, to resume; restore it from a copy (eval and export need only the checkpoint)");
  };
  if (iteration_ > 0 && !fs::exists(path)) damaged("is missing");
  if (fs::exists(path)) {
    const CsvTable old = read_progress(run_dir_);
    const std::vector<std::string>& old_columns = old.columns();
    if (old_columns.empty() && iteration_ > 0) damaged("is empty");
    const std::size_t iteration_column = old.column("iteration");
    if (iteration_ > 0 && iteration_column == CsvTable::npos) damaged("has no iteration column");
    std::vector<int> position(old_columns.size(), -1);
    // columns renamed since: CPO's trust-region multiplier was "lambda"
    static const std::map<std::string, std::string> renamed = {{"lambda", "kl_multiplier"}};
    for (std::size_t j = 0; j < old_columns.size(); ++j) {
      const auto rename = renamed.find(old_columns[j]);
      const std::string& name = rename == renamed.end() ? old_columns[j] : rename->second;
      const auto it = std::find(columns.begin(), columns.end(), name);
      if (it == columns.end())
        throw std::invalid_argument(path + " has the column " + old_columns[j] + ", which this run's config.yaml does "
                                    "not write: was a setting changed (e.g. shaping)? Restore it to resume");
      position[j] = static_cast<int>(it - columns.begin());
    }
    for (int row = 0; row < iteration_; ++row) {
      const auto r = static_cast<std::size_t>(row);
      const std::string where = "row " + std::to_string(row + 1);
      if (r >= old.rows() || old.fields(r).empty()) damaged("holds " + std::to_string(row) + " whole rows");
      if (const std::string defect = progress_row_defect(old, r); !defect.empty()) damaged(where + " " + defect);
      const std::vector<std::string>& fields = old.fields(r);
      if (fields[iteration_column] != std::to_string(row + 1))
        damaged(where + " is iteration " + fields[iteration_column]);
      std::vector<std::string> out(columns.size());
      for (std::size_t j = 0; j < fields.size(); ++j) out[static_cast<std::size_t>(position[j])] = fields[j];
      for (std::size_t j = 0; j < out.size(); ++j) kept += (j ? "," : "") + out[j];
      kept += "\n";
      rows.push_back(std::move(out));
    }
  }
  // the event file is checked and cut back before anything is written
  std::string events;
  const std::string events_path = (fs::path(run_dir_) / kTensorBoardFile).string();
  if (config_.tensorboard) {
    if (fs::exists(events_path)) {
      try {
        events = tensorboard_keep_until(read_file(events_path), iteration_, events_path);
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(std::string(e.what()) + ": move the file away to resume (it is then rebuilt from "
                                 "progress.csv)");
      }
    } else {
      // a run from before the event files, or one whose file was moved away: its rows, now
      const double now = tensorboard_wall_time();
      events = tensorboard_start(now, to_yaml(config_));
      for (std::size_t r = 0; r < rows.size(); ++r)
        events += tensorboard_scalars(now, static_cast<std::int64_t>(r + 1), progress_scalars(columns, rows[r]));
    }
  }
  write_file_atomically(path, kept);
  if (config_.tensorboard) write_file_atomically(events_path, events);
}

void Trainer::build() {
  spec_ = run_env_spec(config_);
  // threads: all of this rank's share of the machine's hardware threads by default
  const int threads = config_.threads > 0 ? config_.threads : std::max(1, hardware_threads() / comm_.local_size());
  threads_ = threads;
  sampler_ = std::make_unique<Sampler>([this] { return make_run_env(config_); },
                                       CopyRange::share(config_.envs, comm_.rank(), comm_.size()), threads);
  sampler_->set_clip_actions(config_.clip_actions);
  if (config_.cost_window > 0)
    window_ = std::make_unique<EpisodeWindow>(config_.cost_window, 1 + 2 * spec_.cost_count());
  std::mt19937_64 init(mix_seed(config_.seed, 0x1417));
  const Activation act = config_.activation;
  policy_ = std::make_unique<GaussianPolicy>(
      GaussianPolicySpec{spec_.observation_size, spec_.action_size, config_.policy_hidden, act, config_.initial_std,
                         config_.policy_output_scale, config_.network_init});
  policy_->initialize(init);
  ValueFitOptions vf{config_.value_epochs, config_.value_minibatch, config_.value_lr, config_.value_l2,
                     config_.fit_precision, config_.value_max_grad_norm, config_.network_init};
  vf.method = config_.value_fit;
  vf.trust_region_kl = config_.value_kl;
  reward_value_ = std::make_unique<ValueFunction>(spec_.observation_size, config_.value_hidden, act, vf, init);
  cost_values_.clear();
  predictors_.clear();
  for (int i = 0; i < spec_.cost_count(); ++i) {
    cost_values_.push_back(std::make_unique<ValueFunction>(spec_.observation_size, config_.value_hidden, act, vf, init));
    if (config_.shaping)
      predictors_.push_back(std::make_unique<FailurePredictor>(
          spec_.observation_size,
          FailurePredictorOptions{config_.shaping_horizon, config_.shaping_alpha, config_.shaping_steps, config_.shaping_lr,
                                  config_.fit_precision},
          init));
  }
  AlgorithmContext options;
  options.trust_region = TrustRegionOptions{config_.target_kl, config_.damping, config_.cg_iterations,
                                            config_.cg_residual_tol, config_.fvp_fraction,
                                            LineSearchOptions{config_.line_search_ratio, config_.line_search_steps},
                                            threads, config_.fvp_precision,
                                            config_.kl_mean_over_actions ? 1.0 / spec_.action_size : 1.0};
  options.cost_count = spec_.cost_count();
  options.parameters = config_.parameters;
  options.iterations = config_.iterations;
  options.policy_parameters = policy_->parameter_count();
  options.seed = config_.seed;
  options.cost_gamma = config_.cost_gamma;
  options.cost_gae_lambda = config_.cost_gae_lambda;
  algorithm_ = make_algorithm(config_.algo, options);
  normalizer_ = ObservationNormalizer(spec_.observation_size, ObservationNormalizer::kDefaultClip, config_.observation_std_floor);
}

bool Trainer::run(std::ostream* log, const std::atomic<bool>* stop, const std::function<void()>& after_iteration) {
  // every rank stops after the same iteration: the ranks' requests are summed
  const auto stop_requested = [&] {
    double requested = stop != nullptr && stop->load() ? 1.0 : 0.0;
    if (comm_.distributed()) requested = comm_.sum(requested);
    return requested > 0.0;
  };
  // a stop asked for before run() (while the run was being set up) stops before another
  // iteration, with a checkpoint where the last one is not the schedule's
  if (iteration_ < config_.iterations && stop_requested()) {
    if (iteration_ % config_.checkpoint_every != 0) save_checkpoint();
    return false;
  }
  while (iteration_ < config_.iterations) {
    iterate(log);
    if (after_iteration) after_iteration();
    if (stop_requested() && iteration_ < config_.iterations) {
      if (iteration_ % config_.checkpoint_every != 0) save_checkpoint();
      return false;
    }
  }
  return true;
}

// ---- the iteration's stages ----

// the whole batch's episode statistics (every rank's), from one collective sum
struct Trainer::EpisodeStatistics {
  double episodes = 0;               // completed episodes
  double return_sum = 0;             // their returns' sum
  double length_sum = 0;             // their lengths' sum
  Eigen::VectorXd true_cost_sum;     // their true costs' sums (m)
  Eigen::VectorXd shaped_cost_sum;   // their shaped costs' sums (m): C+ = C + alpha P(s)
  Eigen::VectorXd shaped_cost_sq_sum;  // the sums of their shaped costs' squares (m)
  Eigen::VectorXd shaped_step_sum;   // the shaped costs of every step, ended or not (m)
  // with cost_window: the whole batch's completed episodes, one per column (its return, true
  // costs, shaped costs), rank after rank and within a rank in column order
  Eigen::MatrixXd completed;

  double mean_length(int max_episode_steps) const { return episodes > 0 ? length_sum / episodes : max_episode_steps; }
  double mean_return() const { return episodes > 0 ? return_sum / episodes : std::nan(""); }
  // the standard error of J_Ci's estimate, the mean shaped episode cost (0 with fewer than 2 episodes)
  Eigen::VectorXd shaped_cost_error() const {
    if (episodes < 2) return Eigen::VectorXd::Zero(shaped_cost_sum.size());
    const Eigen::ArrayXd mean = shaped_cost_sum.array() / episodes;
    const Eigen::ArrayXd variance = (shaped_cost_sq_sum.array() - episodes * mean.square()) / (episodes - 1);
    return (variance.max(0.0) / episodes).sqrt().matrix();
  }
  Eigen::VectorXd mean_true_cost() const {
    return episodes > 0 ? Eigen::VectorXd(true_cost_sum / episodes)
                        : Eigen::VectorXd::Constant(true_cost_sum.size(), std::nan(""));
  }
};

// the advantages' targets the fits need after the update
struct Trainer::Advantage {
  Eigen::VectorXd reward_returns;
  std::vector<Eigen::VectorXd> cost_returns;
  // the critics' predictions on the batch before their fits (the fits' losses before come from them)
  Eigen::VectorXd reward_values;
  std::vector<Eigen::VectorXd> cost_values;
};

// what one iteration produced: the progress row and the log line are made from this
struct Trainer::IterationRecord {
  EpisodeStatistics episodes;
  double mean_length = 0;
  Eigen::VectorXd episode_costs;  // J_Ci(pi_k) as the update saw it (shaped when shaping is on)
  Eigen::VectorXd episode_cost_errors;  // the standard errors of those estimates
  Eigen::VectorXd window_mean;          // with cost_window: the window's mean return, true and shaped costs
  Eigen::VectorXd episode_cost_discounted;  // CPO: the constrained costs' discounted return per episode
  Eigen::VectorXd cost_limits;
  UpdateStats stats;
  double value_loss = 0, cost_value_loss = 0;
  std::uint64_t state_hash = 0;   // under MPI: the ranks' common state
  double samples = 0;             // the whole batch's steps
};

void Trainer::sample_batch() {
  sampler_->sample(*policy_, normalizer_, config_.seed, iteration_, config_.batch_size, batch_);
}

Eigen::MatrixXd Trainer::shaped_costs(const Eigen::MatrixXd& obs) {
  // cost shaping: C+ = C + alpha P(s), with the predictor as it stands (refitted after the update)
  Eigen::MatrixXd shaped = batch_.costs;
  for (std::size_t i = 0; i < predictors_.size(); ++i) {
    FailurePredictor& predictor = *predictors_[i];
    Eigen::VectorXd p;
    predictor.predict(obs, p);
    shaped.row(static_cast<Eigen::Index>(i)) += predictor.options().alpha * p.transpose();
  }
  return shaped;
}

namespace {

// every rank's columns, rank after rank, on every rank (two sums: the counts, then the values)
Eigen::MatrixXd gather_columns(const Communicator& comm, const Eigen::MatrixXd& local) {
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(comm.size());
  counts(comm.rank()) = static_cast<double>(local.cols());
  comm.sum(counts);
  const auto before = static_cast<Eigen::Index>(counts.head(comm.rank()).sum());
  const auto total = static_cast<Eigen::Index>(counts.sum());
  Eigen::MatrixXd all = Eigen::MatrixXd::Zero(local.rows(), total);
  all.middleCols(before, local.cols()) = local;
  comm.sum(Eigen::Map<Eigen::VectorXd>(all.data(), all.size()));
  return all;
}

}  // namespace

Trainer::EpisodeStatistics Trainer::episode_statistics(const Eigen::MatrixXd& shaped) const {
  const Eigen::Index m = spec_.cost_count(), n = batch_.size();
  EpisodeStatistics e;
  e.episodes = static_cast<double>(batch_.episode_returns.size());
  for (double r : batch_.episode_returns) e.return_sum += r;
  for (int l : batch_.episode_lengths) e.length_sum += l;
  e.true_cost_sum = Eigen::VectorXd::Zero(m);
  for (const Eigen::VectorXd& c : batch_.episode_costs) e.true_cost_sum += c;
  // per-episode shaped costs of the completed episodes, in column order
  e.shaped_cost_sum = Eigen::VectorXd::Zero(m);
  e.shaped_cost_sq_sum = Eigen::VectorXd::Zero(m);
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(m);
  if (window_) e.completed.resize(1 + 2 * m, static_cast<Eigen::Index>(batch_.episode_returns.size()));
  Eigen::Index episode = 0;
  for (Eigen::Index col = 0; col < n; ++col) {
    acc += shaped.col(col);
    const auto i = static_cast<std::size_t>(col);
    if (batch_.ended[i]) {
      e.shaped_cost_sum += acc;
      e.shaped_cost_sq_sum += acc.cwiseAbs2();
      if (window_) {
        const auto k = static_cast<std::size_t>(episode);
        e.completed(0, episode) = batch_.episode_returns[k];
        e.completed.col(episode).segment(1, m) = batch_.episode_costs[k];
        e.completed.col(episode).tail(m) = acc;
      }
      ++episode;
    }
    if (batch_.ended[i] || batch_.cut[i]) acc.setZero();
  }
  e.shaped_step_sum = shaped.rowwise().sum();
  if (comm_.distributed()) {
    // one collective for all of it
    Eigen::VectorXd packed(3 + 4 * m);
    packed << e.episodes, e.return_sum, e.length_sum, e.true_cost_sum, e.shaped_cost_sum, e.shaped_step_sum,
        e.shaped_cost_sq_sum;
    comm_.sum(packed);
    e.episodes = packed(0);
    e.return_sum = packed(1);
    e.length_sum = packed(2);
    e.true_cost_sum = packed.segment(3, m);
    e.shaped_cost_sum = packed.segment(3 + m, m);
    e.shaped_step_sum = packed.segment(3 + 2 * m, m);
    e.shaped_cost_sq_sum = packed.segment(3 + 3 * m, m);
    if (window_) e.completed = gather_columns(comm_, e.completed);
  }
  return e;
}

UpdateInput Trainer::update_input(const Eigen::MatrixXd& obs, const Eigen::MatrixXd& boot, const Eigen::MatrixXd& shaped,
                                  const EpisodeStatistics& episodes, Advantage& returns) const {
  const int m = spec_.cost_count();
  const Eigen::Index n = batch_.size(), total = config_.batch_size;
  Eigen::VectorXd v, v_boot;
  reward_value_->predict(obs, v);
  reward_value_->predict(boot, v_boot);
  const Advantages reward = generalized_advantages(batch_, batch_.rewards, v, v_boot, config_.gamma, config_.gae_lambda);
  returns.reward_returns = reward.returns;
  returns.reward_values = std::move(v);
  UpdateInput input;
  input.communicator = &comm_;
  input.batch_offset = sampler_->share_offset(total);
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
  input.episode_cost_errors = episodes.shaped_cost_error();
  input.cost_limits = Eigen::Map<const Eigen::VectorXd>(config_.cost_limit.data(), m);
  const double mean_length = episodes.mean_length(spec_.max_episode_steps);
  input.mean_episode_length = mean_length;
  if (algorithm_->reports_cost_bound()) {
    // gamma_C^t of each sample, t its step in its episode (a batch's episodes all start in it),
    // and the episodes begun in the whole batch (Proposition 2's bound)
    input.cost_gamma = config_.cost_gamma;
    input.cost_discounts.resize(n);
    std::size_t e = 0;
    double weight = 1.0;
    for (Eigen::Index col = 0; col < n; ++col) {
      if (e < batch_.episode_start.size() && batch_.episode_start[e] == col) {
        weight = 1.0;
        ++e;
      }
      input.cost_discounts(col) = weight;
      weight *= config_.cost_gamma;
    }
    input.episodes_begun = static_cast<double>(batch_.episode_start.size());
    if (comm_.distributed()) input.episodes_begun = comm_.sum(input.episodes_begun);
  }
  returns.cost_returns.clear();
  returns.cost_values.clear();
  for (int i = 0; i < m; ++i) {
    Eigen::VectorXd cv, cv_boot;
    cost_values_[static_cast<std::size_t>(i)]->predict(obs, cv);
    cost_values_[static_cast<std::size_t>(i)]->predict(boot, cv_boot);
    const Advantages ca = generalized_advantages(batch_, shaped.row(i).transpose(), cv, cv_boot, config_.cost_gamma,
                                                 config_.cost_gae_lambda,
                                                 config_.cost_time_limit == CostTimeLimit::terminal);
    input.raw_cost_advantages.col(i) = ca.advantages;
    input.cost_advantages.col(i) = ca.advantages.array() - input.batch_mean(ca.advantages);
    returns.cost_returns.push_back(ca.returns);
    returns.cost_values.push_back(std::move(cv));
    // J_C of pi_k: the mean (shaped) cost of completed episodes; without one, the per-step mean
    // times the episode length
    input.episode_costs(i) = episodes.episodes > 0
                                 ? episodes.shaped_cost_sum(i) / episodes.episodes
                                 : episodes.shaped_step_sum(i) / static_cast<double>(total) * mean_length;
  }
  // with cost_window: J_C (and its standard error) over the window's episodes, this batch's included
  if (window_ && window_->size() > 0) {
    input.episode_costs = window_->mean().tail(m);
    input.episode_cost_errors = window_->standard_error().tail(m);
  }
  return input;
}

void Trainer::fit(const Eigen::MatrixXd& obs, const Advantage& returns, IterationRecord& record) {
  // Independent tasks: each value fit, each predictor fit. Each reads the batch and writes only its
  // own model, so running them at the same time on several threads gives the same result as one
  // after another. Under MPI they run in turn (every rank must enter the collectives in the same
  // order, from one thread).
  const int m = spec_.cost_count();
  const auto k = static_cast<std::uint64_t>(iteration_);
  const Eigen::Index total = config_.batch_size, offset = sampler_->share_offset(total);
  auto t = Clock::now();
  std::vector<double> value_losses(static_cast<std::size_t>(m) + 1, 0.0);
  struct Task {
    bool value;  // a value fit (else a predictor fit), for the timing split
    std::function<void()> run;
    double seconds = 0.0;
  };
  std::vector<Task> tasks;
  if (config_.value_fit_in_policy_loop) {
    // the critics stepped inside the policy's loop (update_input's hook): their losses before it
    const auto loss = [&](const Eigen::VectorXd& values, const Eigen::VectorXd& targets) {
      return comm_.sum((values - targets).squaredNorm()) / static_cast<double>(total);
    };
    value_losses[0] = loss(returns.reward_values, returns.reward_returns);
    for (int i = 0; i < m; ++i)
      value_losses[static_cast<std::size_t>(i) + 1] =
          loss(returns.cost_values[static_cast<std::size_t>(i)], returns.cost_returns[static_cast<std::size_t>(i)]);
  } else {
    tasks.push_back({true, [&] {
      value_losses[0] = reward_value_->fit(obs, returns.reward_returns, mix_seed(config_.seed, k, 0xfa1), comm_, offset,
                                           total, &returns.reward_values);
    }});
    for (int i = 0; i < m; ++i)
      tasks.push_back({true, [&, i] {
        value_losses[static_cast<std::size_t>(i) + 1] = cost_values_[static_cast<std::size_t>(i)]->fit(
            obs, returns.cost_returns[static_cast<std::size_t>(i)],
            mix_seed(config_.seed, k, 0xfa2 + static_cast<std::uint64_t>(i)), comm_, offset, total,
            &returns.cost_values[static_cast<std::size_t>(i)]);
      }});
  }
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
  record.value_loss = value_losses[0];
  record.cost_value_loss = 0.0;
  for (int i = 0; i < m; ++i) record.cost_value_loss += value_losses[static_cast<std::size_t>(i) + 1];
  t = Clock::now();
  if (config_.normalize_observations) normalizer_.update(batch_.observations, comm_);
  timing_.value = value_seconds + seconds_since(t);
}

ModelSizes Trainer::sizes() const {
  ModelSizes s;
  s.policy_parameters = policy_->parameter_count();
  s.value_parameters = reward_value_->network().parameter_count();
  s.policy_mean = policy_->mean_network().spec();
  s.value = reward_value_->network().spec();
  s.constraints = static_cast<int>(cost_values_.size());
  s.predictors = static_cast<int>(predictors_.size());
  if (!predictors_.empty()) {
    s.predictor_parameters = predictors_.front()->network().parameter_count();
    s.predictor = predictors_.front()->network().spec();
  }
  return s;
}

void Trainer::check_ranks_agree(IterationRecord& record) const {
  // data-parallel ranks must hold the same state: compared every iteration, so a divergence is
  // caught where it happens
  if (!comm_.distributed()) return;
  record.state_hash = state_hash();
  if (!comm_.agree(record.state_hash))
    throw std::runtime_error("after iteration " + std::to_string(iteration_) +
                             " the ranks hold different parameters (state hashes differ)");
}

void Trainer::iterate(std::ostream* log) {
  auto t = Clock::now();
  const auto lap = [&t] {
    const double dt = seconds_since(t);
    t = Clock::now();
    return dt;
  };
  sample_batch();
  timing_.sample = lap();
  const auto t_update = Clock::now();
  Eigen::MatrixXd obs(spec_.observation_size, batch_.size());
  Eigen::MatrixXd boot(spec_.observation_size, batch_.bootstrap_observations.cols());
  normalizer_.apply(batch_.observations, obs);
  normalizer_.apply(batch_.bootstrap_observations, boot);
  const Eigen::MatrixXd shaped = shaped_costs(obs);
  timing_.shaping = lap();

  IterationRecord record;
  record.episodes = episode_statistics(shaped);
  if (window_) {
    window_->add(record.episodes.completed);
    record.window_mean = window_->mean();
  }
  Advantage returns;
  UpdateInput input = update_input(obs, boot, shaped, record.episodes, returns);
  if (config_.value_fit_in_policy_loop) {
    // the critics step on each of the policy's minibatches, reward first (the most-used peer's order)
    const Eigen::Index offset = sampler_->share_offset(config_.batch_size);
    reward_value_->begin_steps(obs, returns.reward_returns);
    for (std::size_t i = 0; i < cost_values_.size(); ++i) cost_values_[i]->begin_steps(obs, returns.cost_returns[i]);
    input.minibatch_hook = [&, offset](const std::vector<Eigen::Index>& order, Eigen::Index start, Eigen::Index size) {
      reward_value_->step(obs, returns.reward_returns, order, start, size, comm_, offset);
      for (std::size_t i = 0; i < cost_values_.size(); ++i)
        cost_values_[i]->step(obs, returns.cost_returns[i], order, start, size, comm_, offset);
    };
  }
  record.mean_length = input.mean_episode_length;
  record.episode_costs = input.episode_costs;
  record.episode_cost_errors = input.episode_cost_errors;
  if (input.episodes_begun > 0) {
    // the constrained costs' discounted return per episode begun (Proposition 2's J_C)
    Eigen::VectorXd discounted = shaped * input.cost_discounts;
    comm_.sum(discounted);
    record.episode_cost_discounted = discounted / input.episodes_begun;
  }
  record.cost_limits = input.cost_limits;
  timing_.advantages = lap();

  passes_ = PolicyPasses{};
  input.passes = &passes_;
  record.stats = algorithm_->update(*policy_, input);
  timing_.policy = lap();
  fit(obs, returns, record);
  timing_.update_wall = seconds_since(t_update);

  ++iteration_;
  env_steps_ += config_.batch_size;
  record.samples = static_cast<double>(config_.batch_size);
  check_ranks_agree(record);
  if (!comm_.is_root()) return;  // rank 0 writes the row, the log line and the checkpoint
  if (lock_) lock_->verify(run_dir_);  // the run is still this process's to write
  write_progress(record);
  if (log != nullptr) write_log_line(record, *log);
  if (iteration_ % config_.checkpoint_every == 0 || iteration_ == config_.iterations) save_checkpoint();
}

// ---- progress.csv: one table of columns gives its header and its rows ----

namespace {

// a per-cost column's values: the main one, then with several costs one per cost; values without
// m entries (not computed) leave them empty
struct PerCost {
  double main = std::nan("");
  Eigen::VectorXd values;
};

}  // namespace

struct Trainer::ProgressColumn {
  std::string name;
  enum class Shown { always, shaping, cost_noise, window, bound } shown = Shown::always;
  std::function<std::string(const Trainer&, const IterationRecord&)> scalar;  // a column of one value
  std::function<PerCost(const IterationRecord&)> per_cost;                     // or one per cost
};

const std::vector<Trainer::ProgressColumn>& Trainer::progress_columns() {
  using Shown = ProgressColumn::Shown;
  using R = IterationRecord;
  const auto value = [](std::string name, std::function<double(const R&)> f) {
    return ProgressColumn{std::move(name), Shown::always,
                          [f](const Trainer&, const R& r) { return format(f(r)); }, nullptr};
  };
  const auto costs = [](std::string name, Shown shown, std::function<PerCost(const R&)> f) {
    return ProgressColumn{std::move(name), shown, nullptr, std::move(f)};
  };
  const auto summed = [](const Eigen::VectorXd& v) { return PerCost{v.sum(), v}; };
  const auto timing = [](std::string name, double IterationTiming::*part) {
    return ProgressColumn{std::move(name), Shown::always,
                          [part](const Trainer& t, const R&) { return format(t.timing_.*part); }, nullptr};
  };
  static const std::vector<ProgressColumn> columns = {
      ProgressColumn{"iteration", Shown::always, [](const Trainer& t, const R&) { return std::to_string(t.iteration_); },
                     nullptr},
      ProgressColumn{"env_steps", Shown::always, [](const Trainer& t, const R&) { return std::to_string(t.env_steps_); },
                     nullptr},
      ProgressColumn{"episodes", Shown::always,
                     [](const Trainer&, const R& r) {
                       return std::to_string(static_cast<std::int64_t>(r.episodes.episodes));
                     },
                     nullptr},
      value("episode_length", [](const R& r) { return r.episodes.episodes > 0 ? r.mean_length : std::nan(""); }),
      value("episode_return", [](const R& r) { return r.episodes.mean_return(); }),
      costs("episode_cost", Shown::always,
            [](const R& r) {
              const Eigen::VectorXd c = r.episodes.mean_true_cost();
              return PerCost{r.episodes.episodes > 0 ? c.sum() : std::nan(""), c};
            }),
      costs("episode_cost_shaped", Shown::shaping, [summed](const R& r) { return summed(r.episode_costs); }),
      // with cost_window: the return and true costs averaged over the window's episodes
      ProgressColumn{"episode_return_window", Shown::window,
                     [](const Trainer&, const R& r) { return format(r.window_mean.size() > 0 ? r.window_mean(0) : std::nan("")); },
                     nullptr},
      costs("episode_cost_window", Shown::window,
            [summed](const R& r) {
              const auto m = r.cost_limits.size();
              return r.window_mean.size() == 1 + 2 * m ? summed(r.window_mean.segment(1, m)) : PerCost{};
            }),
      // the standard error of J_C as the update saw it (shaped with shaping); for several costs the
      // main column is the first constraint's (errors do not add)
      costs("episode_cost_se", Shown::always,
            [](const R& r) {
              const Eigen::VectorXd& e = r.episode_cost_errors;
              return PerCost{e.size() > 0 ? e(0) : std::nan(""), e};
            }),
      value("kl", [](const R& r) { return r.stats.kl; }),
      value("entropy", [](const R& r) { return r.stats.entropy; }),
      ProgressColumn{"cpo_case", Shown::always, [](const Trainer&, const R& r) { return std::to_string(r.stats.cpo_case); },
                     nullptr},
      value("kl_multiplier", [](const R& r) { return r.stats.kl_multiplier; }),
      costs("nu", Shown::always,
            [summed](const R& r) {
              const auto m = r.cost_limits.size();
              return summed(r.stats.nu.size() == m ? r.stats.nu : Eigen::VectorXd::Zero(m));
            }),
      ProgressColumn{"line_search_steps", Shown::always,
                     [](const Trainer&, const R& r) { return std::to_string(r.stats.line_search_steps); }, nullptr},
      value("step_fraction", [](const R& r) { return r.stats.step_fraction; }),
      value("value_loss", [](const R& r) { return r.value_loss; }),
      value("cost_value_loss", [](const R& r) { return r.cost_value_loss; }),
      ProgressColumn{"policy_hash", Shown::always,
                     [](const Trainer& t, const R&) {
                       std::ostringstream s;
                       s << std::hex << parameter_hash(t.policy_->parameters());
                       return s.str();
                     },
                     nullptr},
      timing("time_sample_s", &IterationTiming::sample),
      timing("time_update_s", &IterationTiming::update_wall),
      ProgressColumn{"steps_per_second", Shown::always,
                     [](const Trainer& t, const R& r) { return format(r.samples / t.timing_.total()); }, nullptr},
      timing("time_shaping_s", &IterationTiming::shaping),
      timing("time_advantages_s", &IterationTiming::advantages),
      timing("time_policy_s", &IterationTiming::policy),
      timing("time_value_s", &IterationTiming::value),
      // CPO: c_i of its step, J_Ci - d_i with its margin and integral terms
      costs("cpo_c", Shown::always, [summed](const R& r) { return summed(r.stats.c); }),
      costs("cost_change_linear", Shown::always, [summed](const R& r) { return summed(r.stats.cost_change_linear); }),
      costs("cost_change_surrogate", Shown::always,
            [summed](const R& r) { return summed(r.stats.cost_change_surrogate); }),
      // a share is per constraint (their sum is not one): the main column is the first constraint's
      costs("cost_noise_share", Shown::cost_noise,
            [](const R& r) {
              const Eigen::VectorXd& s = r.stats.cost_noise_share;
              return PerCost{s.size() > 0 ? s(0) : std::nan(""), s};
            }),
      costs("cost_change_optimism", Shown::cost_noise,
            [summed](const R& r) { return summed(r.stats.cost_change_optimism); }),
      // Proposition 2 (CPO), in the paper's units: the constrained costs' discounted return per
      // episode, the step's surrogate of its change and the worst-case term; the next row's
      // episode_cost_discounted minus this row's is what happened
      costs("episode_cost_discounted", Shown::bound, [summed](const R& r) { return summed(r.episode_cost_discounted); }),
      costs("cost_change_discounted", Shown::bound,
            [summed](const R& r) { return summed(r.stats.cost_change_discounted); }),
      costs("cost_bound_penalty", Shown::bound, [summed](const R& r) { return summed(r.stats.cost_bound_penalty); }),
  };
  return columns;
}

bool Trainer::shows(const ProgressColumn& column) const {
  switch (column.shown) {
    case ProgressColumn::Shown::shaping: return config_.shaping;
    case ProgressColumn::Shown::cost_noise: return algorithm_->reports_cost_noise();
    case ProgressColumn::Shown::window: return config_.cost_window > 0;
    case ProgressColumn::Shown::bound: return algorithm_->reports_cost_bound();
    case ProgressColumn::Shown::always: break;
  }
  return true;
}

std::string Trainer::progress_header() const {
  std::string out;
  for (const ProgressColumn& column : progress_columns()) {
    if (!shows(column)) continue;
    out += (out.empty() ? "" : ",") + column.name;
    if (column.per_cost && spec_.cost_count() > 1)
      for (const std::string& c : spec_.cost_names) out += "," + column.name + "_" + c;
  }
  return out;
}

void Trainer::write_progress(const IterationRecord& record) const {
  const Eigen::Index m = spec_.cost_count();
  std::string row;
  for (const ProgressColumn& column : progress_columns()) {
    if (!shows(column)) continue;
    if (!row.empty()) row += ",";
    if (column.scalar) {
      row += column.scalar(*this, record);
      continue;
    }
    const PerCost v = column.per_cost(record);
    const bool known = v.values.size() == m;
    row += format(known ? v.main : std::nan(""));
    if (m > 1)
      for (Eigen::Index i = 0; i < m; ++i) row += "," + format(known ? v.values(i) : std::nan(""));
  }
  append_to_file((fs::path(run_dir_) / kProgressFile).string(), row + "\n");
  if (config_.tensorboard)
    append_to_file((fs::path(run_dir_) / kTensorBoardFile).string(),
                   tensorboard_scalars(tensorboard_wall_time(), iteration_,
                                       progress_scalars(split_csv_line(progress_header()), split_csv_line(row))));
}

void Trainer::write_log_line(const IterationRecord& r, std::ostream& log) const {
  const UpdateStats& stats = r.stats;
  log << "iter " << std::setw(4) << iteration_ << "  steps " << std::setw(9) << env_steps_ << "  return "
      << std::setw(9) << std::setprecision(4) << r.episodes.mean_return() << "  cost " << std::setw(7)
      << r.episodes.mean_true_cost().sum() << " (limit " << r.cost_limits.sum() << ")";
  if (config_.shaping) log << "  shaped " << std::setw(7) << r.episode_costs.sum();
  log << "  kl " << std::setw(8) << stats.kl;
  if (stats.cpo_case >= 0) log << "  case " << stats.cpo_case;
  else if (stats.nu.size() > 0) log << "  nu " << stats.nu.sum();
  log << "  ls " << stats.line_search_steps << (stats.accepted ? "" : " (kept theta_k)") << "  "
      << std::setprecision(3) << timing_.sample << "s+" << timing_.update() << "s";
  if (comm_.distributed()) log << "  ranks " << comm_.size() << " hash " << std::hex << r.state_hash << std::dec;
  log << std::endl;
}

namespace {

// the critics as the checkpoint names them: value.reward, then value.cost0, value.cost1, ...
std::vector<std::pair<std::string, ValueFunction*>> named_critics(
    const std::unique_ptr<ValueFunction>& reward, const std::vector<std::unique_ptr<ValueFunction>>& costs) {
  std::vector<std::pair<std::string, ValueFunction*>> out{{"value.reward", reward.get()}};
  for (std::size_t i = 0; i < costs.size(); ++i) out.emplace_back("value.cost" + std::to_string(i), costs[i].get());
  return out;
}

}  // namespace

std::uint64_t Trainer::state_hash() const {
  // the checkpoint's arrays (less the counters), hashed in turn
  std::uint64_t h = parameter_hash(policy_->parameters());
  auto mix = [&h](const Eigen::VectorXd& v) { h = mix_seed(h, parameter_hash(v)); };
  const auto critics = named_critics(reward_value_, cost_values_);
  for (const auto& [name, critic] : critics) mix(critic->network().parameters());
  // trust_region's standardisation (adam's critics have none: the hash is as before)
  for (const auto& [name, critic] : critics)
    if (critic->state().size() > 0) mix(critic->state());
  for (const auto& p : predictors_) mix(p->network().parameters());
  mix(normalizer_.mean());
  mix(normalizer_.variance());
  mix(algorithm_->state());
  if (window_) mix(window_->state());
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
  for (const auto& [name, critic] : named_critics(reward_value_, cost_values_)) {
    save_fit(name, critic->network(), critic->optimizer());
    // trust_region's standardisation; adam's critics have none, and their checkpoints are as before
    if (Eigen::VectorXd state = critic->state(); state.size() > 0) data[name + ".standardisation"] = std::move(state);
  }
  for (std::size_t i = 0; i < predictors_.size(); ++i)
    save_fit("predictor" + std::to_string(i), predictors_[i]->network(), predictors_[i]->optimizer());
  data["normalizer.mean"] = normalizer_.mean();
  data["normalizer.variance"] = normalizer_.variance();
  data["normalizer.count"] = Eigen::VectorXd::Constant(1, normalizer_.count());
  data["algorithm"] = algorithm_->state();
  if (window_) data["episode_window"] = window_->state();
  write_checkpoint((fs::path(run_dir_) / kCheckpointFile).string(), data);
}

void Trainer::load_checkpoint(const std::string& bytes) {
  const CheckpointData data = parse_checkpoint(bytes, (fs::path(run_dir_) / kCheckpointFile).string());
  // every entry is checked (its size and its values' range) before anything is changed
  const auto& policy = checkpoint_finite(data, "policy", policy_->parameter_count());
  auto check_fit = [&](const std::string& name, Mlp& net) {
    checkpoint_finite(data, name, net.parameter_count());
    checkpoint_finite(data, name + ".adam_m", net.parameter_count());
    checkpoint_finite(data, name + ".adam_v", net.parameter_count(), true);
    checkpoint_integer(data, name + ".adam_t", 0, kCheckpointMaxCounter);
  };
  const auto critics = named_critics(reward_value_, cost_values_);
  for (const auto& [name, critic] : critics) {
    check_fit(name, critic->network());
    // a standardisation (trust_region's): means, then positive deviations
    if (const Eigen::Index size = critic->state().size(); size > 0) {
      try {
        critic->check_state(checkpoint_finite(data, name + ".standardisation", size));
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error((fs::path(run_dir_) / kCheckpointFile).string() + ": " + name + ": " + e.what());
      }
    }
  }
  for (std::size_t i = 0; i < predictors_.size(); ++i) check_fit("predictor" + std::to_string(i), predictors_[i]->network());
  const int obs = spec_.observation_size;
  checkpoint_finite(data, "normalizer.mean", obs);
  checkpoint_finite(data, "normalizer.variance", obs, true);
  checkpoint_finite(data, "normalizer.count", 1, true);
  checkpoint_finite(data, "algorithm", algorithm_->state().size());
  if (window_) {
    // checked whole before anything changes: a whole number of episodes, at most the window
    EpisodeWindow check(config_.cost_window, 1 + 2 * spec_.cost_count());
    try {
      check.set_state(checkpoint_entry(data, "episode_window"));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error((fs::path(run_dir_) / kCheckpointFile).string() + ": " + e.what());
    }
  }
  const int iteration = static_cast<int>(checkpoint_integer(data, "iteration", 0, 1000000000));
  const std::int64_t env_steps = checkpoint_integer(data, "env_steps", 0, kCheckpointMaxCounter);
  // (resume names an --iterations below the checkpoint's itself)
  check_checkpoint_counters(iteration, env_steps, config_, (fs::path(run_dir_) / kCheckpointFile).string(), false);

  policy_->set_parameters(policy);
  auto load_fit = [&](const std::string& name, Mlp& net, Adam& adam) {
    net.set_parameters(data.at(name));
    adam.set_state(data.at(name + ".adam_m"), data.at(name + ".adam_v"),
                   static_cast<std::int64_t>(data.at(name + ".adam_t")(0)));
  };
  for (const auto& [name, critic] : critics) {
    load_fit(name, critic->network(), critic->optimizer());
    if (critic->state().size() > 0) critic->set_state(data.at(name + ".standardisation"));
  }
  for (std::size_t i = 0; i < predictors_.size(); ++i)
    load_fit("predictor" + std::to_string(i), predictors_[i]->network(), predictors_[i]->optimizer());
  normalizer_.set_state(data.at("normalizer.mean"), data.at("normalizer.variance"), data.at("normalizer.count")(0));
  algorithm_->set_state(data.at("algorithm"));
  if (window_) window_->set_state(data.at("episode_window"));
  iteration_ = iteration;
  env_steps_ = env_steps;
}


}  // namespace saferl
