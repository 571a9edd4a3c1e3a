#include "saferl/tools/bench.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "saferl/core/parallel.hpp"
#include "saferl/envs/bare_simulation.hpp"
#include "saferl/rl/sampler.hpp"
#include "saferl/rl/value_function.hpp"

namespace saferl {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// runs `work(thread index)` -> steps per second on `threads` threads at once; the sum
template <class Work>
double on_threads(int threads, Work&& work) {
  if (threads < 1) throw std::invalid_argument("bench: threads must be >= 1");
  std::vector<double> rates(static_cast<std::size_t>(threads), 0.0);
  parallel_for(rates.size(), threads, [&](std::size_t t, std::size_t) { rates[t] = work(static_cast<int>(t)); });
  double sum = 0;
  for (double r : rates) sum += r;
  return sum;
}

// uniformly random actions in the environment's box, 4096 of them reused in turn
Eigen::MatrixXd random_actions(const EnvSpec& spec, std::uint64_t seed) {
  Eigen::MatrixXd actions(spec.action_size, 4096);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (Eigen::Index j = 0; j < actions.cols(); ++j)
    for (int i = 0; i < spec.action_size; ++i)
      actions(i, j) = spec.action_low(i) + (spec.action_high(i) - spec.action_low(i)) * u(rng);
  return actions;
}

}  // namespace

double bare_simulator_rate(const std::string& name, double seconds, int threads) {
  return on_threads(threads, [&](int t) {
    const auto env = make_env(name);
    return envs::bare_step_rate(*env, random_actions(env->spec(), 1 + static_cast<std::uint64_t>(t)), seconds);
  });
}

double bare_simulator_rate_in_processes(const std::string& name, double seconds, int processes) {
  if (processes < 1) throw std::invalid_argument("bench: processes must be >= 1");
  {
    const auto env = make_env(name);  // refused here, by name, rather than in every child
    if (env->simulation_model() == nullptr) throw std::invalid_argument("bench: " + name + " is not a MuJoCo environment");
  }
  const auto fail = [](const std::string& what) {
    throw std::runtime_error("bench: " + what + ": " + std::strerror(errno));
  };
  // the children wait on `start` until every one exists, then measure at once
  int start[2];
  if (::pipe(start) != 0) fail("pipe");
  std::vector<pid_t> children;
  std::vector<int> results;
  for (int p = 0; p < processes; ++p) {
    int result[2];
    if (::pipe(result) != 0) fail("pipe");
    const pid_t pid = ::fork();
    if (pid < 0) fail("fork");
    if (pid == 0) {
      ::close(start[1]);
      ::close(result[0]);
      char byte;
      while (::read(start[0], &byte, 1) < 0 && errno == EINTR) {
      }
      double rate = std::nan("");
      try {
        rate = bare_simulator_rate(name, seconds, 1);
      } catch (...) {
      }
      const bool written = ::write(result[1], &rate, sizeof rate) == static_cast<ssize_t>(sizeof rate);
      ::_exit(written && std::isfinite(rate) ? 0 : 1);
    }
    ::close(result[1]);
    children.push_back(pid);
    results.push_back(result[0]);
  }
  ::close(start[0]);
  ::close(start[1]);  // end of file on `start`: every child begins
  double sum = 0;
  bool failed = false;
  for (std::size_t p = 0; p < children.size(); ++p) {
    double rate = std::nan("");
    ssize_t got = 0;
    do {
      got = ::read(results[p], &rate, sizeof rate);
    } while (got < 0 && errno == EINTR);
    ::close(results[p]);
    int status = 0;
    while (::waitpid(children[p], &status, 0) < 0 && errno == EINTR) {
    }
    if (got != static_cast<ssize_t>(sizeof rate) || !std::isfinite(rate) || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
      failed = true;
    else
      sum += rate;
  }
  if (failed) throw std::runtime_error("bench: a process measuring " + name + "'s bare simulator failed");
  return sum;
}

double environment_rate(const std::string& name, double seconds, int threads) {
  return on_threads(threads, [&](int t) {
    const auto env = make_env(name);
    const EnvSpec& spec = env->spec();
    Eigen::VectorXd obs(spec.observation_size), costs(spec.cost_count());
    const Eigen::MatrixXd actions = random_actions(spec, 1 + static_cast<std::uint64_t>(t));
    env->reset(static_cast<std::uint64_t>(t), obs);
    long steps = 0;
    const auto t0 = Clock::now();
    do {
      for (int k = 0; k < 500; ++k, ++steps) {
        const StepOutcome s = env->step(actions.col(steps % actions.cols()), obs, costs);
        if (s.terminated || s.truncated) env->reset(obs);
      }
    } while (since(t0) < seconds);
    return static_cast<double>(steps) / since(t0);
  });
}

double sampler_rate(const TrainConfig& config, Eigen::Index batch, int threads, double seconds,
                    const CopyRange& range) {
  const EnvSpec spec = env_spec(config.env);
  GaussianPolicy policy(GaussianPolicySpec{spec.observation_size, spec.action_size, config.policy_hidden,
                                           config.activation, config.initial_std, config.policy_output_scale});
  std::mt19937_64 rng(config.seed);
  policy.initialize(rng);
  ObservationNormalizer normalizer(spec.observation_size);
  Sampler sampler(config.env, range, threads);
  Batch out;
  sampler.sample(policy, normalizer, config.seed, 0, batch, out);  // warm-up: first touch of the buffers
  long steps = 0;
  const auto t0 = Clock::now();
  for (int it = 1; steps == 0 || since(t0) < seconds; ++it) {
    sampler.sample(policy, normalizer, config.seed, it, batch, out);
    steps += out.size();
  }
  return static_cast<double>(steps) / since(t0);
}

double fastest_run_seconds(const std::function<double()>& timed_run, double seconds, int min_runs) {
  double fastest = std::numeric_limits<double>::infinity(), total = 0;
  for (int run = 0; run < min_runs || total < seconds; ++run) {
    const double s = timed_run();
    fastest = std::min(fastest, s);
    total += s;
  }
  return fastest;
}

namespace {
template <class Matrix>
double matmul_rate_in(int n, double seconds) {
  const Matrix a = Matrix::Random(n, n), b = Matrix::Random(n, n);
  Matrix c(n, n);
  c.noalias() = a * b;  // warm-up
  const double fastest = fastest_run_seconds(
      [&] {
        const auto t0 = Clock::now();
        c.noalias() = a * b;
        return since(t0);
      },
      seconds);
  const double rate = 2.0 * n * n * static_cast<double>(n) / fastest;
  return c(0, 0) == c(0, 0) ? rate : 0.0;  // reads the result so the products stay
}
}  // namespace

double matmul_rate(int n, double seconds, Precision precision) {
  return precision == Precision::float32 ? matmul_rate_in<Eigen::MatrixXf>(n, seconds)
                                         : matmul_rate_in<Eigen::MatrixXd>(n, seconds);
}

namespace {
// 2 * in * out per layer, each counted `first` times for the first layer and `other` times after
double layer_flops(const MlpSpec& spec, double first, double other) {
  double flops = 0;
  for (std::size_t l = 0; l + 1 < spec.layer_sizes.size(); ++l)
    flops += (l == 0 ? first : other) * 2.0 * spec.layer_sizes[l] * spec.layer_sizes[l + 1];
  return flops;
}
}  // namespace

// JVP: dW a (+ W t after the first layer); reverse: dz a' (+ W' dz after the first layer)
double fisher_vector_product_flops(const MlpSpec& spec) { return layer_flops(spec, 2, 4); }
// forward, then dz a' (+ W' dz after the first layer)
double training_step_flops(const MlpSpec& spec) { return layer_flops(spec, 2, 3); }
double forward_flops(const MlpSpec& spec) { return layer_flops(spec, 1, 1); }

IterationFlops iteration_flops(const TrainConfig& config, const ModelSizes& sizes, const PolicyPasses& passes) {
  const auto n = static_cast<double>(config.batch_size);
  const double critics = 1.0 + sizes.constraints;
  IterationFlops f;
  f.sampling = forward_flops(sizes.policy_mean) * n;
  if (sizes.predictors > 0) {
    // the predictions over the batch, then its fit: `shaping_steps` full-batch steps (none: the
    // loss alone)
    const double fit = config.shaping_steps > 0 ? config.shaping_steps * training_step_flops(sizes.predictor) * n
                                                : forward_flops(sizes.predictor) * n;
    f.shaping = sizes.predictors * (forward_flops(sizes.predictor) * n + fit);
  }
  f.advantages = critics * forward_flops(sizes.value) * n;
  if (passes.forward > 0) {  // a trust-region update's (it evaluates the means at theta_k first)
    f.policy = forward_flops(sizes.policy_mean) * static_cast<double>(passes.forward) +
               training_step_flops(sizes.policy_mean) * static_cast<double>(passes.gradient);
    f.policy_fisher = fisher_vector_product_flops(sizes.policy_mean) * static_cast<double>(passes.fisher);
  } else {
    f.policy = f.policy_fisher = std::nan("");
  }
  if (config.value_fit_in_policy_loop) {
    f.value = std::nan("");
  } else if (config.value_fit == ValueFitMethod::trust_region) {
    // ValueFunction::fit_trust_region: the gradient over the batch, the forward pass over the
    // Hessian's share, 10 CG products and one for the step's curvature on it, one candidate
    const double share = std::max(1.0, std::floor(ValueFitOptions{}.trust_region_hessian_share * n));
    f.value = critics * (training_step_flops(sizes.value) * n + forward_flops(sizes.value) * share +
                         11.0 * fisher_vector_product_flops(sizes.value) * share + forward_flops(sizes.value) * n);
  } else {
    f.value_precision = config.fit_precision;
    // whole minibatches, of at most the batch, each epoch (ValueFunction::fit)
    const double minibatch = std::min<double>(config.value_minibatch, n);
    f.value = critics * config.value_epochs * training_step_flops(sizes.value) * std::floor(n / minibatch) * minibatch;
  }
  return f;
}

IterationLimit iteration_limit(const TrainConfig& config, const IterationFlops& flops, double simulator_rate,
                               double double_rate, double float_rate, int threads) {
  const auto rate = [&](Precision p) { return threads * (p == Precision::float32 ? float_rate : double_rate); };
  IterationLimit limit;
  limit.simulator = static_cast<double>(config.batch_size) / simulator_rate;
  limit.arithmetic = (flops.sampling + flops.advantages + flops.policy) / rate(Precision::float64) +
                     flops.policy_fisher / rate(config.fvp_precision) +
                     flops.shaping / rate(config.fit_precision) + flops.value / rate(flops.value_precision);
  return limit;
}

}  // namespace saferl
