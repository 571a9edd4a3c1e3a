// Micro-benchmarks of the numerical core. Run: ./build/bench/saferl_bench
// Sizes follow the paper's Point-Circle setting: a 9 -> (64, 32) -> 2 policy, 50,000-sample
// batches, the Fisher-vector product on a 20% subsample inside CG.

#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <random>

#include <saferl/saferl.hpp>

namespace {

using namespace saferl;

GaussianPolicy point_policy(std::mt19937_64& rng) {
  GaussianPolicy policy(GaussianPolicySpec{9, 2, {64, 32}, Activation::tanh, 1.0});
  policy.initialize(rng);
  return policy;
}

Eigen::MatrixXd random_observations(std::mt19937_64& rng, Eigen::Index n) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd obs(9, n);
  for (Eigen::Index k = 0; k < obs.size(); ++k) obs.data()[k] = normal(rng);
  return obs;
}

// flops of one forward pass per sample: 2 * sum(in * out) for the matrix products
double forward_flops_per_sample(const Mlp& net) {
  double flops = 0;
  for (int l = 0; l < net.layer_count(); ++l)
    flops += 2.0 * net.spec().layer_sizes[static_cast<std::size_t>(l)] *
             net.spec().layer_sizes[static_cast<std::size_t>(l) + 1];
  return flops;
}

void BM_PolicyForward(benchmark::State& state) {
  std::mt19937_64 rng(1);
  const GaussianPolicy policy = point_policy(rng);
  const Eigen::MatrixXd obs = random_observations(rng, state.range(0));
  PolicyWorkspace ws;
  for (auto _ : state) benchmark::DoNotOptimize(policy.mean(obs, ws).data());
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["flops"] = benchmark::Counter(
      forward_flops_per_sample(policy.mean_network()) * static_cast<double>(state.range(0)),
      benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PolicyForward)->Arg(1)->Arg(64)->Arg(4096);

void BM_FisherVectorProduct(benchmark::State& state) {
  std::mt19937_64 rng(2);
  const GaussianPolicy policy = point_policy(rng);
  FisherVectorProduct fvp(policy, random_observations(rng, state.range(0)), 1e-5);
  Eigen::VectorXd v = Eigen::VectorXd::Random(policy.parameter_count()), out;
  for (auto _ : state) {
    fvp.apply(v, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  // forward-mode pass ~2x and reverse pass ~2x the forward's products
  state.counters["flops"] = benchmark::Counter(
      4.0 * forward_flops_per_sample(policy.mean_network()) * static_cast<double>(state.range(0)),
      benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_FisherVectorProduct)->Arg(50000)->Unit(benchmark::kMillisecond);

void BM_ConjugateGradient10(benchmark::State& state) {
  std::mt19937_64 rng(3);
  const GaussianPolicy policy = point_policy(rng);
  FisherVectorProduct fvp(policy, random_observations(rng, state.range(0)), 1e-5);
  const LinearOperator op = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) { fvp.apply(v, out); };
  const Eigen::VectorXd b = Eigen::VectorXd::Random(policy.parameter_count());
  for (auto _ : state) benchmark::DoNotOptimize(conjugate_gradient(op, b, {10, 0.0}).x.data());
}
BENCHMARK(BM_ConjugateGradient10)->Arg(10000)->Arg(50000)->Unit(benchmark::kMillisecond);

void BM_SurrogateGradient(benchmark::State& state) {
  std::mt19937_64 rng(4);
  const GaussianPolicy policy = point_policy(rng);
  const Eigen::MatrixXd obs = random_observations(rng, state.range(0));
  PolicyWorkspace ws;
  Eigen::MatrixXd actions;
  Eigen::VectorXd logp, grad;
  policy.sample(obs, rng, ws, actions, logp);
  const Eigen::VectorXd adv = Eigen::VectorXd::Random(state.range(0));
  for (auto _ : state)
    benchmark::DoNotOptimize(policy.surrogate(obs, actions, logp, adv, ws, &grad));
}
BENCHMARK(BM_SurrogateGradient)->Arg(50000)->Unit(benchmark::kMillisecond);

void BM_SolveCpoDual(benchmark::State& state) {
  const auto m = static_cast<Eigen::Index>(state.range(0));
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  Eigen::VectorXd g(50);
  Eigen::MatrixXd B(50, m);
  for (Eigen::Index i = 0; i < 50; ++i) g(i) = normal(rng);
  for (Eigen::Index k = 0; k < B.size(); ++k) B.data()[k] = normal(rng);
  const double delta = 0.01;
  Eigen::VectorXd c(m);
  for (Eigen::Index i = 0; i < m; ++i) c(i) = 0.5 * std::sqrt(2 * delta) * B.col(i).norm() * (i % 2 ? 1 : -1);
  const Eigen::VectorXd r = B.transpose() * g;
  const Eigen::MatrixXd S = B.transpose() * B;
  for (auto _ : state) benchmark::DoNotOptimize(solve_cpo_dual(g.squaredNorm(), r, S, c, delta).lambda);
}
BENCHMARK(BM_SolveCpoDual)->Arg(1)->Arg(4);

// the machine's double-precision matrix-multiply rate through the same Eigen build, as the
// yardstick for the figures above
void BM_ReferenceGemm(benchmark::State& state) {
  const Eigen::Index n = state.range(0);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n), b = Eigen::MatrixXd::Random(n, n);
  Eigen::MatrixXd c(n, n);
  for (auto _ : state) {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["flops"] = benchmark::Counter(2.0 * static_cast<double>(n * n * n),
                                               benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ReferenceGemm)->Arg(512);

// One step of 16 copies of SafetyPointCircle1-v0 (a cheap simulator), as saferl.make_vec steps
// them: on threads started for the step (parallel_for) or kept between steps (ThreadPool, what
// make_vec uses). Argument: the thread count. Items per second = environment steps per second.
struct VectorStep {
  std::vector<std::unique_ptr<Env>> envs;
  std::vector<Eigen::VectorXd> obs, costs;
  Eigen::VectorXd action = Eigen::VectorXd::Constant(2, 0.3);
  VectorStep() {
    for (int i = 0; i < 16; ++i) {
      envs.push_back(make_env("SafetyPointCircle1-v0"));
      obs.emplace_back(envs.back()->spec().observation_size);
      costs.emplace_back(envs.back()->spec().cost_count());
      envs.back()->reset(static_cast<std::uint64_t>(i), obs.back());
    }
  }
  void step(std::size_t i) {
    const StepOutcome s = envs[i]->step(action, obs[i], costs[i]);
    if (s.terminated || s.truncated) envs[i]->reset(obs[i]);
  }
};

void BM_VectorStepThreadsPerStep(benchmark::State& state) {
  VectorStep v;
  const int threads = static_cast<int>(state.range(0));
  for (auto _ : state) parallel_for(v.envs.size(), threads, [&](std::size_t i, std::size_t) { v.step(i); });
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(v.envs.size()));
}
BENCHMARK(BM_VectorStepThreadsPerStep)->Arg(1)->Arg(2)->UseRealTime();

void BM_VectorStepKeptThreads(benchmark::State& state) {
  VectorStep v;
  ThreadPool pool(static_cast<int>(state.range(0)));
  for (auto _ : state) pool.run(v.envs.size(), [&](std::size_t i, std::size_t) { v.step(i); });
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(v.envs.size()));
}
BENCHMARK(BM_VectorStepKeptThreads)->Arg(1)->Arg(2)->UseRealTime();

}  // namespace
