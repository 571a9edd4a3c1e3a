// saferl bench: (a) bare simulator, (b) environment interface, (c) sampler with the policy,
// (d) a full training iteration split into its parts, for each thread count; then the update's
// two heavy kernels (Fisher-vector product, value fit) against the machine's matrix multiply, and
// (e) the iteration against its limit: the simulator's rate plus its arithmetic at that multiply's.
#include "bench_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <thread>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <saferl/algos/algorithm.hpp>
#include <saferl/io/files.hpp>
#include <saferl/nn/gaussian_policy.hpp>
#include <saferl/rl/value_function.hpp>
#include <saferl/tools/bench.hpp>
#include <saferl/train/trainer.hpp>

namespace saferl::cli {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Row {
  int threads;
  double bare, bare_processes, env, sampler;
  IterationTiming iteration;
  double iteration_rate;
  IterationFlops flops;  // the measured iterations' mean
  IterationLimit limit;
};

// adds x's members m / n to mean's: one iteration's share of a mean over n
template <class T, class... Member>
void add_share(T& mean, const T& x, int n, Member T::*... m) {
  ((mean.*m += x.*m / n), ...);
}

// the iteration's parts, averaged over `iterations` after a warm-up one, on this rank; `sizes`
// gets the trainer's network sizes, `flops` the iterations' mean arithmetic
IterationTiming measure_iterations(const TrainConfig& base, int threads, int iterations, const Communicator& comm,
                                   ModelSizes& sizes, IterationFlops& flops) {
  TrainConfig config = base;
  config.threads = threads;
  config.iterations = iterations + 1;
  config.checkpoint_every = 1000000;  // the final checkpoint only
  std::string dir = comm.is_root() ? (fs::temp_directory_path() / ("saferl-bench-" + std::to_string(::getpid()) + "-" +
                                                                   std::to_string(threads)))
                                         .string()
                                   : std::string();
  comm.broadcast(dir, 0);
  if (comm.is_root()) fs::remove_all(dir);
  IterationTiming mean;
  {
    Trainer trainer(config, dir, comm);
    sizes = trainer.sizes();
    trainer.iterate(nullptr);  // warm-up
    for (int i = 0; i < iterations; ++i) {
      trainer.iterate(nullptr);
      add_share(mean, trainer.last_timing(), iterations, &IterationTiming::sample, &IterationTiming::shaping,
                &IterationTiming::advantages, &IterationTiming::policy, &IterationTiming::value,
                &IterationTiming::update_wall);
      const IterationFlops f = iteration_flops(config, sizes, trainer.last_policy_passes());
      add_share(flops, f, iterations, &IterationFlops::sampling, &IterationFlops::shaping, &IterationFlops::advantages,
                &IterationFlops::policy, &IterationFlops::policy_fisher, &IterationFlops::value);
      flops.value_precision = f.value_precision;
    }
  }
  if (comm.is_root()) fs::remove_all(dir);
  return mean;
}

}  // namespace

int run_bench(const BenchOptions& o, const Communicator& comm) {
  ConfigSources sources;
  sources.flags = {{"--env", "env", o.env}, {"--algo", "algo", o.algo}};
  if (o.batch_size > 0) sources.flags.push_back({"--batch-size", "batch_size", std::to_string(o.batch_size)});
  for (const std::string& a : o.set) sources.sets.push_back(parse_set(a));
  const TrainConfig config = resolve_config(sources);
  if (!(o.seconds > 0)) throw std::invalid_argument("--seconds must be > 0");
  if (o.iterations < 1) throw std::invalid_argument("--iterations must be >= 1");
  if (!o.out.empty()) check_output_path(o.out, "--out");
  const int hardware = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<int> thread_counts = o.threads;
  if (thread_counts.empty())
    for (int t = 1; t <= std::max(1, hardware / comm.local_size()); ++t) thread_counts.push_back(t);
  for (int t : thread_counts)
    if (t < 1) throw std::invalid_argument("--threads: every count must be >= 1");
  const bool root = comm.is_root();
  const EnvSpec spec = env_spec(config.env);
  const CopyRange range = CopyRange::share(config.envs, comm.rank(), comm.size());
  if (root)
    std::printf("saferl bench: %s, %s, batch %lld over %d copies, %d rank(s), %d hardware thread(s) here\n",
                config.env.c_str(), config.algo.c_str(), static_cast<long long>(config.batch_size), config.envs,
                comm.size(), hardware);

  // the matrix multiply's rate on one thread, before any other thread runs: the arithmetic limit's
  double gemm = 0, gemm_float = 0;
  if (root) {
    gemm = matmul_rate(512, o.seconds);
    gemm_float = matmul_rate(512, o.seconds, Precision::float32);
  }
  std::vector<Row> rows;
  ModelSizes sizes;
  for (int threads : thread_counts) {
    Row r{};
    r.threads = threads;
    // (a') first, while this process runs no other thread (forked children); under MPI the ranks
    // are the separate processes, and (a) with one thread each is that figure
    r.bare_processes = comm.size() == 1 ? bare_simulator_rate_in_processes(config.env, o.seconds, threads)
                                        : std::nan("");
    // every rank measures at once; the group's rate is the sum
    r.bare = comm.sum(bare_simulator_rate(config.env, o.seconds, threads));
    r.env = comm.sum(environment_rate(config.env, o.seconds, threads));
    r.sampler = comm.sum(sampler_rate(config, config.batch_size, threads, o.seconds, range));
    r.iteration = measure_iterations(config, threads, o.iterations, comm, sizes, r.flops);
    r.iteration_rate = static_cast<double>(config.batch_size) / r.iteration.total();
    // one process only: under mpirun the passes counted are this rank's share. The stepping's
    // limit is bare mj_step's (a'), or whichever of (b) and (c) stepped faster: a kinematic robot
    // (PointCircle's) steps without mj_step, and the random controls of (a') can make more
    // contacts than a policy's first actions
    if (comm.size() == 1)
      r.limit = iteration_limit(config, r.flops, std::max({r.bare_processes, r.env, r.sampler}), gemm, gemm_float,
                                threads);
    else r.limit.simulator = r.limit.arithmetic = std::nan("");
    rows.push_back(r);
  }

  if (root) {
    std::printf("\nsteps per second (ratio to (a), the bare simulator on as many threads; (a') the same in as many\n"
                "separate processes, the simulator's limit, and (c) against it)\n");
    std::printf("%7s %14s %14s %14s %7s %14s %7s %7s %14s %7s\n", "threads", "(a) bare sim", "(a') processes",
                "(b) env", "b/a", "(c) sampler", "c/a", "c/a'", "(d) training", "d/a");
    for (const Row& r : rows)
      std::printf("%7d %14.0f %14.0f %14.0f %6.1f%% %14.0f %6.1f%% %6.1f%% %14.0f %6.1f%%\n", r.threads, r.bare,
                  r.bare_processes, r.env, 100 * r.env / r.bare, r.sampler, 100 * r.sampler / r.bare,
                  100 * r.sampler / r.bare_processes, r.iteration_rate, 100 * r.iteration_rate / r.bare);
    if (comm.size() > 1) std::printf("(under mpirun (a') is not measured: the ranks are the processes)\n");
    std::printf("\n(d) one training iteration, seconds (share of the iteration); with one rank and several threads\n"
                "    the policy update, value fits and predictor fit run side by side, so the parts overlap\n");
    std::printf("%7s %9s %16s %16s %16s %16s %16s %16s\n", "threads", "total", "sampling", "update (wall)", "shaping",
                "advantages", "policy update", "value fits");
    auto part = [](double x, double total) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.3f (%4.1f%%)", x, 100 * x / total);
      return std::string(buf);
    };
    for (const Row& r : rows) {
      const IterationTiming& t = r.iteration;
      std::printf("%7d %9.3f %16s %16s %16s %16s %16s %16s\n", r.threads, t.total(), part(t.sample, t.total()).c_str(),
                  part(t.update(), t.total()).c_str(), part(t.shaping, t.total()).c_str(), part(t.advantages, t.total()).c_str(),
                  part(t.policy, t.total()).c_str(), part(t.value, t.total()).c_str());
    }
    if (comm.size() == 1) {
      std::printf("\n(e) the iteration against its limit: its steps at (a'), the simulator's limit (or at (b) or (c)\n"
                  "    where faster), plus its matrix products at the matrix multiply's one-thread rate (below) times\n"
                  "    the threads, in each part's precision; GFLOP per iteration counted from the update's passes\n");
      std::printf("%7s %9s %9s %10s %10s %9s %9s %9s %9s %9s %9s\n", "threads", "limit s", "sim s", "arith s",
                  "measured", "of limit", "GFLOP", "policy", "fisher", "values", "shaping");
      for (const Row& r : rows) {
        const IterationFlops& f = r.flops;
        std::printf("%7d %9.3f %9.3f %10.3f %10.3f %8.1f%% %9.2f %9.2f %9.2f %9.2f %9.2f\n", r.threads,
                    r.limit.total(), r.limit.simulator, r.limit.arithmetic, r.iteration.total(),
                    100 * r.limit.total() / r.iteration.total(), f.total() * 1e-9, f.policy * 1e-9,
                    f.policy_fisher * 1e-9, f.value * 1e-9, f.shaping * 1e-9);
      }
    }
  }

  // the update's kernels on one thread of rank 0, against the machine's matrix multiply
  double fvp_rate = 0, fvp_float_rate = 0, fvp_flops = 0, value_flops = 0;
  double value_rate[2] = {0, 0};  // the value fit in double, in float
  Eigen::Index fisher_batch = 0;
  if (root) {
    GaussianPolicy policy(GaussianPolicySpec{spec.observation_size, spec.action_size, config.policy_hidden,
                                             config.activation, config.initial_std, config.policy_output_scale});
    std::mt19937_64 rng(config.seed);
    policy.initialize(rng);
    // observations of a real batch, normalised by its own statistics
    Sampler sampler(config.env, config.envs, 1);
    Batch batch;
    ObservationNormalizer normalizer(spec.observation_size);
    sampler.sample(policy, normalizer, config.seed, 0, config.batch_size, batch);
    normalizer.update(batch.observations);
    Eigen::MatrixXd obs(spec.observation_size, batch.size());
    normalizer.apply(batch.observations, obs);
    Eigen::Index fisher_total = 0;
    const Eigen::MatrixXd fisher_obs = fisher_subsample(obs, config.fvp_fraction, 0, obs.cols(), fisher_total);
    fisher_batch = fisher_obs.cols();
    fvp_flops = fisher_vector_product_flops(policy.mean_network().spec()) * static_cast<double>(fisher_batch);
    const Eigen::VectorXd v = Eigen::VectorXd::Random(policy.parameter_count());
    // the product in both precisions (fvp_precision), on the same subsample
    const auto product_rate = [&](Precision precision) {
      FisherVectorProduct fvp(policy, fisher_obs, config.damping, precision);
      Eigen::VectorXd out;
      fvp.apply(v, out);  // warm-up
      return fvp_flops / fastest_run_seconds(
                             [&] {
                               const auto t0 = Clock::now();
                               fvp.apply(v, out);
                               return since(t0);
                             },
                             o.seconds);
    };
    fvp_rate = product_rate(Precision::float64);
    fvp_float_rate = product_rate(Precision::float32);

    // the value fit in both precisions (fit_precision), from the same initial network
    const Eigen::VectorXd targets = Eigen::VectorXd::Random(obs.cols());
    for (const Precision precision : {Precision::float64, Precision::float32}) {
      std::mt19937_64 init(config.seed);
      ValueFunction value(spec.observation_size, config.value_hidden, config.activation,
                          ValueFitOptions{config.value_epochs, config.value_minibatch, config.value_lr, config.value_l2,
                                          precision},
                          init);
      const MlpSpec& vspec = value.network().spec();
      // whole minibatches, of at most the batch (ValueFunction::fit)
      const Eigen::Index minibatch = std::min<Eigen::Index>(config.value_minibatch, obs.cols());
      const Eigen::Index used = obs.cols() / minibatch * minibatch;
      // the fit as a training calls it: its loss before comes from the advantages' predictions
      value_flops = training_step_flops(vspec) * static_cast<double>(used) * config.value_epochs;
      // as the product above: one untimed fit first (its first call sizes the fit's buffers, which
      // a training allocates once), then the fastest of whole fits
      Eigen::VectorXd before;
      std::uint64_t seed = 1;
      const auto fit = [&] {
        value.predict(obs, before);
        const auto t0 = Clock::now();
        value.fit(obs, targets, seed++, single_process(), 0, obs.cols(), &before);
        return since(t0);
      };
      fit();
      value_rate[precision == Precision::float32] = value_flops / fastest_run_seconds(fit, o.seconds);
    }
    std::printf("\nupdate kernels, one thread (GFLOP/s and share of the matrix multiply in the same precision)\n");
    std::printf("  matrix multiply 512^3:          %7.2f GFLOP/s double, %7.2f float\n", gemm * 1e-9, gemm_float * 1e-9);
    std::printf("  Fisher-vector product (%lld samples, %.3g FLOP):\n", static_cast<long long>(fisher_batch), fvp_flops);
    std::printf("    fvp_precision double: %7.2f GFLOP/s  %5.1f%%\n", fvp_rate * 1e-9, 100 * fvp_rate / gemm);
    std::printf("    fvp_precision float:  %7.2f GFLOP/s  %5.1f%% (%.2fx the double product)\n", fvp_float_rate * 1e-9,
                100 * fvp_float_rate / gemm_float, fvp_float_rate / fvp_rate);
    std::printf("  value fit (%lld samples x %d epochs, minibatch %d, %.3g FLOP):\n", static_cast<long long>(obs.cols()),
                config.value_epochs, config.value_minibatch, value_flops);
    std::printf("    fit_precision double: %7.2f GFLOP/s  %5.1f%%\n", value_rate[0] * 1e-9, 100 * value_rate[0] / gemm);
    std::printf("    fit_precision float:  %7.2f GFLOP/s  %5.1f%% (%.2fx the double fit)\n", value_rate[1] * 1e-9,
                100 * value_rate[1] / gemm_float, value_rate[1] / value_rate[0]);
  }

  if (root && !o.out.empty()) {
    // the columns, each its name and its value in one row: the header and the rows from one list
    const std::string value_fit = YAML::Load(to_yaml(config))["value_fit"].as<std::string>();
    using Write = std::function<void(std::ostream&, const Row&)>;
    const auto same = [](auto value) { return Write([value](std::ostream& out, const Row&) { out << value; }); };
    const std::vector<std::pair<const char*, Write>> columns{
        {"env", same(config.env)},
        {"algo", same(config.algo)},
        {"batch", same(config.batch_size)},
        {"ranks", same(comm.size())},
        {"threads", [](std::ostream& out, const Row& r) { out << r.threads; }},
        {"bare_sim_steps_s", [](std::ostream& out, const Row& r) { out << r.bare; }},
        {"bare_processes_steps_s", [](std::ostream& out, const Row& r) { out << r.bare_processes; }},
        {"env_steps_s", [](std::ostream& out, const Row& r) { out << r.env; }},
        {"sampler_steps_s", [](std::ostream& out, const Row& r) { out << r.sampler; }},
        {"training_steps_s", [](std::ostream& out, const Row& r) { out << r.iteration_rate; }},
        {"iteration_s", [](std::ostream& out, const Row& r) { out << r.iteration.total(); }},
        {"sample_s", [](std::ostream& out, const Row& r) { out << r.iteration.sample; }},
        {"update_s", [](std::ostream& out, const Row& r) { out << r.iteration.update(); }},
        {"shaping_s", [](std::ostream& out, const Row& r) { out << r.iteration.shaping; }},
        {"advantages_s", [](std::ostream& out, const Row& r) { out << r.iteration.advantages; }},
        {"policy_s", [](std::ostream& out, const Row& r) { out << r.iteration.policy; }},
        {"value_s", [](std::ostream& out, const Row& r) { out << r.iteration.value; }},
        {"matmul_flops", same(gemm)},
        {"fvp_flops_s", same(fvp_rate)},
        {"value_fit_flops_s", same(value_rate[0])},
        {"matmul_float_flops", same(gemm_float)},
        {"value_fit_float_flops_s", same(value_rate[1])},
        {"copies", same(config.envs)},
        {"constraints", same(sizes.constraints)},
        {"predictors", same(sizes.predictors)},
        {"policy_parameters", same(sizes.policy_parameters)},
        {"value_parameters", same(sizes.value_parameters)},
        {"predictor_parameters", same(sizes.predictor_parameters)},
        {"value_minibatch", same(config.value_minibatch)},
        {"value_epochs", same(config.value_epochs)},
        {"cg_iterations", same(config.cg_iterations)},
        {"fvp_fraction", same(config.fvp_fraction)},
        {"shaping_steps", same(config.shaping_steps)},
        {"fvp_float_flops_s", same(fvp_float_rate)},
        {"value_fit", same(value_fit)},
        {"iteration_flop", [](std::ostream& out, const Row& r) { out << r.flops.total(); }},
        {"limit_s", [](std::ostream& out, const Row& r) { out << r.limit.total(); }},
        {"limit_simulator_s", [](std::ostream& out, const Row& r) { out << r.limit.simulator; }},
        {"limit_arithmetic_s", [](std::ostream& out, const Row& r) { out << r.limit.arithmetic; }},
    };
    std::ostringstream csv;
    csv.precision(10);
    for (std::size_t c = 0; c < columns.size(); ++c) csv << (c ? "," : "") << columns[c].first;
    csv << '\n';
    for (const Row& r : rows) {
      for (std::size_t c = 0; c < columns.size(); ++c) {
        if (c) csv << ',';
        columns[c].second(csv, r);
      }
      csv << '\n';
    }
    write_file_atomically(o.out, csv.str());
    std::printf("wrote %s\n", o.out.c_str());
  }
  return 0;
}

}  // namespace saferl::cli
