// The sampler's partition of a batch into copy ranges (what MPI ranks sample): the ranges' batches
// put side by side are exactly the batch one sampler with every copy produces, for a batch size
// that divides neither by the copies nor by the ranges.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <saferl/config/config.hpp>
#include <saferl/rl/sampler.hpp>
#include <saferl/run/progress.hpp>
#include <saferl/tools/bench.hpp>
#include <saferl/train/trainer.hpp>

#include "temp_dir.hpp"

namespace saferl {
namespace {

TEST(CopyRange, SharesCoverEveryCopyOnce) {
  for (int total : {1, 2, 3, 7, 8, 13})
    for (int ranks = 1; ranks <= total; ++ranks) {
      int next = 0;
      for (int r = 0; r < ranks; ++r) {
        const CopyRange range = CopyRange::share(total, r, ranks);
        EXPECT_EQ(range.first, next);
        EXPECT_GE(range.count, total / ranks);
        EXPECT_LE(range.count, total / ranks + 1);
        EXPECT_EQ(range.total, total);
        next += range.count;
      }
      EXPECT_EQ(next, total);
    }
  EXPECT_THROW(CopyRange::share(2, 0, 3), std::invalid_argument);
}

TEST(Sampler, RangesTogetherAreTheWholeBatch) {
  const EnvSpec spec = env_spec("PointCircle");
  GaussianPolicy policy(GaussianPolicySpec{spec.observation_size, spec.action_size, {16}, Activation::tanh, 1.0});
  std::mt19937_64 rng(4);
  policy.initialize(rng);
  const ObservationNormalizer normalizer(spec.observation_size);
  const Eigen::Index steps = 1001;
  Sampler whole("PointCircle", 5, 1);
  Batch all;
  whole.sample(policy, normalizer, 9, 3, steps, all);

  Eigen::Index column = 0;
  std::size_t episode = 0;
  for (int r = 0; r < 3; ++r) {
    Sampler part("PointCircle", CopyRange::share(5, r, 3), 1);
    EXPECT_EQ(part.share_offset(steps), column);
    Batch share;
    part.sample(policy, normalizer, 9, 3, steps, share);
    ASSERT_EQ(share.size(), part.share_size(steps));
    const Eigen::Index n = share.size();
    EXPECT_EQ(share.observations, all.observations.middleCols(column, n));
    EXPECT_EQ(share.actions, all.actions.middleCols(column, n));
    EXPECT_EQ(share.rewards, all.rewards.segment(column, n));
    EXPECT_EQ(share.costs, all.costs.middleCols(column, n));
    for (Eigen::Index t = 0; t < n; ++t) {
      const auto i = static_cast<std::size_t>(t), j = static_cast<std::size_t>(column + t);
      EXPECT_EQ(share.terminal[i], all.terminal[j]);
      EXPECT_EQ(share.cut[i], all.cut[j]);
      EXPECT_EQ(share.ended[i], all.ended[j]);
    }
    for (std::size_t e = 0; e < share.episode_returns.size(); ++e, ++episode)
      EXPECT_EQ(share.episode_returns[e], all.episode_returns.at(episode));
    column += n;
  }
  EXPECT_EQ(column, steps);
  EXPECT_EQ(episode, all.episode_returns.size());
}

// bench's FLOP counts (its kernel rates divide by them), by hand for a 3-4-1 network: a pass is
// 2 in out per layer; the training step counts the first layer twice (forward, weight gradient)
// and later ones three times (and the input gradient); the product four times after the first
TEST(Bench, FlopCountsOfThePasses) {
  MlpSpec spec;
  spec.layer_sizes = {3, 4, 1};
  EXPECT_DOUBLE_EQ(training_step_flops(spec), 2 * (2 * 3 * 4) + 3 * (2 * 4 * 1));
  EXPECT_DOUBLE_EQ(fisher_vector_product_flops(spec), 2 * (2 * 3 * 4) + 4 * (2 * 4 * 1));
  EXPECT_DOUBLE_EQ(forward_flops(spec), 2 * 3 * 4 + 2 * 4 * 1);
}

// Tests the policy passes a trust-region update counts against what its algorithm must make:
// the means at theta_k, one gradient per surrogate (TRPO the reward's; CPO the reward's and each
// cost's), cg_iterations Fisher-vector products on the subsample per solve (one per gradient),
// and one forward pass per line-search candidate (progress.csv's line_search_steps); a first-order
// update counts none, and the bench leaves its policy arithmetic uncounted (NaN).
TEST(Bench, TrustRegionUpdatesCountTheirPasses) {
  const std::int64_t n = 3000;
  for (const auto& [algo, surrogates] : std::vector<std::pair<std::string, int>>{{"trpo", 1}, {"cpo", 2}, {"ppo", 0}}) {
    SCOPED_TRACE(algo);
    TrainConfig c = default_config("PointCircle");
    c.algo = algo;
    c.iterations = 2;
    c.batch_size = n;
    c.threads = 1;
    c.cg_residual_tol = 0.0;  // every CG iteration runs
    const std::string dir = testing::temp_dir("passes-" + algo);
    Trainer trainer(c, dir);
    for (int i = 0; i < 2; ++i) {
      trainer.iterate(nullptr);
      const PolicyPasses& p = trainer.last_policy_passes();
      const CsvTable progress = read_progress(dir);
      const double tries = progress.number(*last_progress_row(progress), "line_search_steps");
      const IterationFlops f = iteration_flops(c, trainer.sizes(), p);
      if (surrogates == 0) {
        EXPECT_EQ(p.forward + p.gradient + p.fisher, 0);
        EXPECT_TRUE(std::isnan(f.policy) && std::isnan(f.policy_fisher));
        EXPECT_TRUE(std::isfinite(f.value));
        continue;
      }
      const Eigen::Index k = std::llround(c.fvp_fraction * static_cast<double>(n));
      EXPECT_EQ(p.gradient, surrogates * n);
      EXPECT_EQ(p.fisher, surrogates * c.cg_iterations * k);
      EXPECT_EQ(p.forward, n * (1 + static_cast<Eigen::Index>(tries)));
      const MlpSpec& mean = trainer.sizes().policy_mean;
      EXPECT_DOUBLE_EQ(f.policy_fisher, fisher_vector_product_flops(mean) * static_cast<double>(p.fisher));
      EXPECT_DOUBLE_EQ(f.policy, forward_flops(mean) * static_cast<double>(p.forward) +
                                     training_step_flops(mean) * static_cast<double>(p.gradient));
    }
  }
}

// Tests the iteration's arithmetic by part, counted by hand for small networks: one constraint
// (two critics), one predictor, Adam's whole minibatches, and the trust-region fit; and the
// limit: steps at the simulator's rate plus each part at threads x its precision's rate.
TEST(Bench, IterationArithmeticAndItsLimit) {
  TrainConfig c;
  c.batch_size = 1000;
  c.value_epochs = 3;
  c.value_minibatch = 300;  // 3 whole minibatches: 900 samples an epoch
  c.shaping_steps = 2;
  c.fit_precision = Precision::float32;
  ModelSizes s;
  s.constraints = 1;
  s.predictors = 1;
  s.policy_mean.layer_sizes = {3, 4, 2};  // forward 2*(12 + 8) = 40 FLOP a sample
  s.value.layer_sizes = {3, 5, 1};        // forward 2*(15 + 5) = 40, a step 2*2*15 + 3*2*5 = 90
  s.predictor.layer_sizes = {3, 2, 1};    // forward 2*(6 + 2) = 16, a step 2*2*6 + 3*2*2 = 36
  PolicyPasses p;
  p.forward = 4000;
  p.gradient = 2000;
  p.fisher = 600;
  const IterationFlops f = iteration_flops(c, s, p);
  EXPECT_DOUBLE_EQ(f.sampling, 40.0 * 1000);
  EXPECT_DOUBLE_EQ(f.advantages, 2 * 40.0 * 1000);
  EXPECT_DOUBLE_EQ(f.shaping, 16.0 * 1000 + 2 * 36.0 * 1000);
  EXPECT_DOUBLE_EQ(f.policy, 40.0 * 4000 + (2 * 2 * 12 + 3 * 2 * 8) * 2000.0);
  EXPECT_DOUBLE_EQ(f.policy_fisher, (2 * 2 * 12 + 4 * 2 * 8) * 600.0);
  EXPECT_DOUBLE_EQ(f.value, 2 * 3 * 90.0 * 900);
  EXPECT_EQ(f.value_precision, Precision::float32);
  // the trust-region fit: the gradient over the batch, the forward pass on its 20% share, 11
  // products on it (JVP + reverse: 2*2*15 + 4*2*5 = 100 a sample), one candidate; in double
  c.value_fit = ValueFitMethod::trust_region;
  const IterationFlops t = iteration_flops(c, s, p);
  EXPECT_DOUBLE_EQ(t.value, 2 * (90.0 * 1000 + 40.0 * 200 + 11 * 100.0 * 200 + 40.0 * 1000));
  EXPECT_EQ(t.value_precision, Precision::float64);
  c.value_fit_in_policy_loop = true;
  EXPECT_TRUE(std::isnan(iteration_flops(c, s, p).value));

  c.value_fit = ValueFitMethod::adam;
  c.value_fit_in_policy_loop = false;
  c.fvp_precision = Precision::float32;
  const IterationLimit limit = iteration_limit(c, f, 500.0, 1e6, 4e6, 2);
  EXPECT_DOUBLE_EQ(limit.simulator, 1000 / 500.0);
  EXPECT_DOUBLE_EQ(limit.arithmetic, (f.sampling + f.advantages + f.policy) / 2e6 +
                                         (f.policy_fisher + f.shaping + f.value) / 8e6);
  EXPECT_DOUBLE_EQ(limit.total(), limit.simulator + limit.arithmetic);
}

// the shortest of the runs, with at least the runs asked for and until their seconds add up
TEST(Bench, FastestRunIsTheShortestOfEnoughRuns) {
  const std::vector<double> durations = {0.3, 0.1, 0.2, 0.4, 0.05};
  std::size_t calls = 0;
  const auto run = [&] { return durations[calls++ % durations.size()]; };
  EXPECT_DOUBLE_EQ(fastest_run_seconds(run, 0.0, 3), 0.1);  // three runs: 0.3, 0.1, 0.2
  EXPECT_EQ(calls, 3u);
  calls = 0;
  EXPECT_DOUBLE_EQ(fastest_run_seconds(run, 1.01, 1), 0.05);  // 0.3 + 0.1 + 0.2 + 0.4 < 1.01
  EXPECT_EQ(calls, 5u);
}

// Tests bench's (a'), the bare simulator in separate processes: two forked children measure at
// once and their summed rate comes back (a finite, positive figure; each child exits cleanly, or
// the call throws); bad requests are refused in the parent. Speeds are not asserted.
TEST(Bench, BareSimulatorInSeparateProcesses) {
  const double rate = bare_simulator_rate_in_processes("SafetyHalfCheetahVelocity-v1", 0.05, 2);
  EXPECT_TRUE(std::isfinite(rate));
  EXPECT_GT(rate, 0.0);
  EXPECT_THROW(bare_simulator_rate_in_processes("SafetyHalfCheetahVelocity-v1", 0.05, 0), std::invalid_argument);
  EXPECT_ANY_THROW(bare_simulator_rate_in_processes("NoSuchEnv-v0", 0.05, 1));
}

// An environment whose reward is the first action it is handed, to see what the sampler hands it.
class ActionEcho final : public Env {
 public:
  explicit ActionEcho(double low = -1.0, double high = 1.0, int nan_at = 0) : nan_at_(nan_at) {
    spec_.name = "ActionEcho";
    spec_.observation_size = 1;
    spec_.action_size = 1;
    spec_.action_low = Eigen::VectorXd::Constant(1, low);
    spec_.action_high = Eigen::VectorXd::Constant(1, high);
    spec_.cost_names = {"none"};
    spec_.max_episode_steps = 10;
  }
  const EnvSpec& spec() const override { return spec_; }
  void reset(std::uint64_t, Eigen::Ref<Eigen::VectorXd> observation) override { reset(observation); }
  void reset(Eigen::Ref<Eigen::VectorXd> observation) override {
    observation.setZero();
    t_ = 0;
  }
  StepOutcome step(const Eigen::Ref<const Eigen::VectorXd>& action, Eigen::Ref<Eigen::VectorXd> observation,
                   Eigen::Ref<Eigen::VectorXd> costs) override {
    observation.setZero();
    costs.setZero();
    ++t_;
    if (t_ == nan_at_) observation(0) = std::nan("");
    return StepOutcome{action(0), false, t_ >= 10};
  }
  TorsoState torso() const override { return {}; }
  Eigen::VectorXd qpos() const override { return {}; }
  Eigen::VectorXd qvel() const override { return {}; }
  void set_state(const Eigen::Ref<const Eigen::VectorXd>&, const Eigen::Ref<const Eigen::VectorXd>&) override {}
  void observation(Eigen::Ref<Eigen::VectorXd> out) const override { out.setZero(); }
  const std::string& model_xml() const override { return xml_; }

 private:
  EnvSpec spec_;
  std::string xml_;
  int t_ = 0;
  int nan_at_ = 0;  // the step whose observation is NaN (0: none)
};

// Tests set_clip_actions: by default the environment gets the sample clipped to its box, with
// clipping off the sample itself; the batch holds the sample either way.
TEST(Sampler, HandsTheEnvironmentTheClippedOrTheSampledAction) {
  GaussianPolicy policy(GaussianPolicySpec{1, 1, {4}, Activation::tanh, 5.0});  // std 5: most samples outside
  std::mt19937_64 rng(4);
  policy.initialize(rng);
  const ObservationNormalizer normalizer(1);
  for (const bool clip : {true, false}) {
    Sampler sampler([] { return std::make_unique<ActionEcho>(); }, CopyRange{0, 2, 2}, 1);
    sampler.set_clip_actions(clip);
    Batch batch;
    sampler.sample(policy, normalizer, 3, 0, 200, batch);
    const Eigen::VectorXd sampled = batch.actions.row(0).transpose();
    ASSERT_GT(sampled.cwiseAbs().maxCoeff(), 1.0);
    EXPECT_EQ(batch.rewards, clip ? Eigen::VectorXd(sampled.cwiseMax(-1.0).cwiseMin(1.0)) : sampled);
  }
}

// Tests that a training refuses an environment (a plugin's) whose action box has low > high,
// naming the environment and the dimension, before anything runs.
TEST(Sampler, AnActionBoxWithLowAboveHighIsRefused) {
  register_env("TestBadBox", [] { return std::make_unique<ActionEcho>(1.0, -1.0); });
  TrainConfig c = default_config("TestBadBox");
  c.env = "TestBadBox";
  try {
    validate(c);
    ADD_FAILURE() << "a box with low > high was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("TestBadBox's action box has low > high (or NaN) in dimension 0"),
              std::string::npos) << e.what();
  }
}

// Tests that an environment's non-finite output stops the batch with the environment and the
// step named (not "conjugate_gradient: right-hand side is not finite" later).
TEST(Sampler, ANonFiniteObservationIsNamedWhereItHappens) {
  GaussianPolicy policy(GaussianPolicySpec{1, 1, {4}, Activation::tanh, 1.0});
  std::mt19937_64 rng(4);
  policy.initialize(rng);
  const ObservationNormalizer normalizer(1);
  Sampler sampler([] { return std::make_unique<ActionEcho>(-1.0, 1.0, 3); }, CopyRange{0, 1, 1}, 1);
  Batch batch;
  try {
    sampler.sample(policy, normalizer, 3, 7, 20, batch);
    ADD_FAILURE() << "a NaN observation was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("environment ActionEcho returned a non-finite observation at step 3 of an episode "
                                         "(copy 0, iteration 7)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace saferl
