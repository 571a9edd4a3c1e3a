// The pieces between the sampler and the update, each against a hand computation: GAE with
// terminations, time-limit cuts and copy ends; the failure predictor's labels and its bonus before
// the first fit; the observation normaliser; the policy's initial output scale.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include <Eigen/Cholesky>

#include <saferl/algos/algorithm.hpp>
#include <saferl/nn/gaussian_policy.hpp>
#include <saferl/rl/advantages.hpp>
#include <saferl/rl/episode_window.hpp>
#include <saferl/rl/failure_predictor.hpp>
#include <saferl/rl/normalizer.hpp>
#include <saferl/rl/value_function.hpp>
#include <saferl/run/run_directory.hpp>
#include <saferl/train/trainer.hpp>

#include "temp_dir.hpp"

namespace saferl {
namespace {

// Seven steps of one copy: an episode of 3 steps ending in a terminal state, one of 2 steps cut by
// the time limit, then 2 steps of an episode the copy's share ends in the middle of.
Batch hand_batch() {
  Batch b;
  const int n = 7;
  b.rewards.resize(n);
  b.rewards << 1, 2, 3, 4, 5, 6, 7;
  b.costs = Eigen::MatrixXd::Zero(1, n);
  b.observations = Eigen::MatrixXd::Zero(1, n);
  b.terminal = {0, 0, 1, 0, 0, 0, 0};
  b.cut = {0, 0, 0, 0, 1, 0, 1};
  b.ended = {0, 0, 1, 0, 1, 0, 0};
  b.bootstrap_index = {0, 0, 0, 0, 0, 0, 1};
  b.bootstrap_observations = Eigen::MatrixXd::Zero(1, 2);
  return b;
}

// Tests GAE against the recursion written out by hand: A_t = delta_t + gamma lambda A_t+1 within an
// episode, delta_t = r_t + gamma V(s_t+1) - V(s_t), V(s_T) = 0 at a terminal state, the bootstrap
// value after a cut; and with time_limit_is_terminal, 0 after the time limit but still the
// bootstrap at the copy's end.
TEST(Gae, MatchesTheHandComputation) {
  const Batch b = hand_batch();
  Eigen::VectorXd v(7), boot(2);
  v << 0.5, 0.4, 0.3, 0.2, 0.1, 0.6, 0.7;
  boot << 10.0, 20.0;
  const double g = 0.9, l = 0.8;
  const auto expected = [&](double after_limit) {
    Eigen::VectorXd a(7);
    // episode 1: terminal at t = 2
    a(2) = 3 - v(2);
    a(1) = (2 + g * v(2) - v(1)) + g * l * a(2);
    a(0) = (1 + g * v(1) - v(0)) + g * l * a(1);
    // episode 2: cut by the time limit at t = 4
    a(4) = 5 + g * after_limit - v(4);
    a(3) = (4 + g * v(4) - v(3)) + g * l * a(4);
    // episode 3: the share ends at t = 6, bootstrapped from its second bootstrap observation
    a(6) = 7 + g * boot(1) - v(6);
    a(5) = (6 + g * v(6) - v(5)) + g * l * a(6);
    return a;
  };
  const Advantages out = generalized_advantages(b, b.rewards, v, boot, g, l);
  EXPECT_LT((out.advantages - expected(boot(0))).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((out.returns - (out.advantages + v)).cwiseAbs().maxCoeff(), 1e-12);
  const Advantages finite = generalized_advantages(b, b.rewards, v, boot, g, l, true);
  EXPECT_LT((finite.advantages - expected(0.0)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_THROW(generalized_advantages(b, b.rewards.head(3), v, boot, g, l), std::invalid_argument);
}

// Tests the failure predictor's labels (1 when a cost occurs within the next T steps of the same
// episode, the current one included) by hand, and that it predicts no bonus before its first fit.
TEST(FailurePredictor, LabelsByHandAndNoBonusBeforeTheFirstFit) {
  Batch b = hand_batch();
  b.costs << 0, 0, 1, 0, 1, 0, 0;
  std::mt19937_64 rng(1);
  FailurePredictor predictor(1, FailurePredictorOptions{2, 1.0, 5, 1e-2}, rng);
  Eigen::VectorXd expected(7);
  // T = 2: steps 1 and 2 see the cost at 2; step 3 and 4 see the cost at 4; the last episode none
  expected << 0, 1, 1, 1, 1, 0, 0;
  EXPECT_EQ(predictor.labels(b, 0), expected);
  Eigen::MatrixXd obs = Eigen::MatrixXd::Random(1, 7);
  Eigen::VectorXd p;
  predictor.predict(obs, p);
  EXPECT_EQ(p, Eigen::VectorXd::Zero(7)) << "an untrained predictor gives no bonus";
  EXPECT_FALSE(predictor.fitted());
  predictor.fit(obs, expected);
  EXPECT_TRUE(predictor.fitted());
  predictor.predict(obs, p);
  EXPECT_GT(p.minCoeff(), 0.0);  // a sigmoid's output once fitted
  EXPECT_LT(p.maxCoeff(), 1.0);
}

// Tests the normaliser: identity before any data, then (x - mean) / sqrt(var + 1e-8) clipped at
// +-clip, with the mean and (population) variance of everything folded in, batch after batch.
TEST(Normalizer, RunningMomentsAndClipping) {
  ObservationNormalizer norm(2, 3.0);
  Eigen::MatrixXd x(2, 4), out(2, 4);
  x << 1, 2, 3, 4, 10, 10, 10, 10;
  norm.apply(x, out);
  EXPECT_EQ(out, x);
  norm.update(x.leftCols(1));
  norm.update(x.rightCols(3));
  EXPECT_NEAR(norm.mean()(0), 2.5, 1e-12);
  EXPECT_NEAR(norm.variance()(0), 1.25, 1e-12);
  EXPECT_NEAR(norm.variance()(1), 0.0, 1e-12);
  Eigen::MatrixXd probe(2, 1), normed(2, 1);
  probe << 4, 10.001;
  norm.apply(probe, normed);
  EXPECT_NEAR(normed(0), 1.5 / std::sqrt(1.25 + 1e-8), 1e-9);
  EXPECT_EQ(normed(1), 3.0) << "clipped";
}

// Tests the std floor: an entry that was always 0 and then moves is divided by the floor, not by
// sqrt(1e-8) up to the clip; an entry whose std is above the floor is as without it; the
// floor 0 is the plain normaliser bit for bit; a negative floor is refused; the trained policy
// read back from its run applies its config's floor.
TEST(Normalizer, StdFloorKeepsNearlyConstantEntriesInRange) {
  Eigen::MatrixXd x(2, 4);
  x << 0, 0, 0, 0, 1, 2, 3, 4;
  ObservationNormalizer plain(2), zero_floor(2, ObservationNormalizer::kDefaultClip, 0.0),
      floored(2, ObservationNormalizer::kDefaultClip, 0.5);
  for (ObservationNormalizer* n : {&plain, &zero_floor, &floored}) n->update(x);
  Eigen::MatrixXd probe(2, 1), a(2, 1), b(2, 1), c(2, 1);
  probe << 0.2, 4;
  plain.apply(probe, a);
  zero_floor.apply(probe, b);
  floored.apply(probe, c);
  EXPECT_EQ(a(0), 10.0) << "0.2 / 1e-4, clipped";
  EXPECT_DOUBLE_EQ(c(0), 0.2 / 0.5);
  EXPECT_EQ(c(1), a(1)) << "std 1.118 > 0.5: untouched";
  EXPECT_EQ(a, b);
  EXPECT_EQ(plain.inverse_std(), zero_floor.inverse_std());
  EXPECT_THROW(ObservationNormalizer(2, 10.0, -1.0), std::invalid_argument);

  TrainConfig config = default_config("PointCircle");
  config.iterations = 1;
  config.batch_size = 500;
  config.observation_std_floor = 3.0;
  const std::string dir = testing::temp_dir("std-floor");
  Trainer(config, dir).run(nullptr);
  const TrainedPolicy trained = load_trained_policy(dir);
  EXPECT_EQ(trained.normalizer.std_floor(), 3.0);
  EXPECT_LE(trained.normalizer.inverse_std().maxCoeff(), 1.0 / 3.0);
}

// Tests the policy's initial output scale: the mean's last layer is that share of its Glorot draw
// (the other layers and the log-std untouched), so the first policy's mean is near zero.
TEST(GaussianPolicyInit, OutputScaleShrinksTheLastLayerOnly) {
  GaussianPolicySpec spec{9, 2, {64, 32}, Activation::tanh, 1.0};
  GaussianPolicy plain(spec);
  spec.output_scale = 0.01;
  GaussianPolicy small(spec);
  std::mt19937_64 a(5), b(5);
  plain.initialize(a);
  small.initialize(b);
  const Mlp& p = plain.mean_network();
  const Mlp& s = small.mean_network();
  for (int layer = 0; layer + 1 < p.layer_count(); ++layer) EXPECT_EQ(p.weight(layer), s.weight(layer));
  const int last = p.layer_count() - 1;
  EXPECT_LT((s.weight(last) - 0.01 * p.weight(last)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(plain.log_std(), small.log_std());
  Eigen::MatrixXd obs = Eigen::MatrixXd::Random(9, 500);
  PolicyWorkspace ws;
  EXPECT_LT(small.mean(obs, ws).cwiseAbs().maxCoeff(), 0.05);
  spec.output_scale = 0.0;
  EXPECT_THROW(GaussianPolicy{spec}, std::invalid_argument);
}

// Tests fit_precision: float for the value fit: the same fit as in double up to float rounding
// (its predictions after six fits within 1e-5 of the double fit's, 4e-7 here, while those fits
// move them by 1.9), the parameters and Adam still in double, and it repeats exactly.
TEST(ValueFunction, FloatFitTracksTheDoubleFit) {
  Eigen::MatrixXd obs = Eigen::MatrixXd::Random(4, 2000);
  const Eigen::VectorXd targets = (obs.row(0).array() + 0.5 * obs.row(1).array().square()).matrix().transpose();
  ValueFitOptions single_options{5, 64, 1e-2, 1e-3};
  single_options.precision = Precision::float32;
  std::mt19937_64 init_d(8), init_f(8), init_g(8);
  ValueFunction d(4, {32, 32}, Activation::tanh, ValueFitOptions{5, 64, 1e-2, 1e-3}, init_d);
  ValueFunction f(4, {32, 32}, Activation::tanh, single_options, init_f);
  ValueFunction g(4, {32, 32}, Activation::tanh, single_options, init_g);
  Eigen::VectorXd start, vd, vf;
  d.predict(obs, start);
  double first_d = 0, first_f = 0;
  for (int round = 0; round < 6; ++round) {
    const double ld = d.fit(obs, targets, 11 + round), lf = f.fit(obs, targets, 11 + round);
    g.fit(obs, targets, 11 + round);
    if (round == 0) first_d = ld, first_f = lf;
  }
  EXPECT_EQ(first_f, first_d);  // the loss before fitting is a double prediction in both
  d.predict(obs, vd);
  f.predict(obs, vf);
  EXPECT_GT((vd - start).cwiseAbs().maxCoeff(), 0.5);
  EXPECT_LT((vf - vd).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_NE(f.network().parameters(), d.network().parameters());  // float rounding did happen
  EXPECT_EQ(f.network().parameters(), g.network().parameters());
}

// Tests fit_precision: float for the failure predictor: the same Adam steps as in double up to
// float rounding (predictions within 1e-6, 2e-8 here, after 200 steps that move them by 0.7).
TEST(FailurePredictor, FloatFitTracksTheDoubleFit) {
  Eigen::MatrixXd obs = Eigen::MatrixXd::Random(6, 3000);
  Eigen::VectorXd labels = (obs.row(0).array() > 0.3).cast<double>().matrix().transpose();
  FailurePredictorOptions options{5, 1.0, 200, 1e-2};
  FailurePredictorOptions single_options = options;
  single_options.precision = Precision::float32;
  std::mt19937_64 init_d(4), init_f(4);
  FailurePredictor d(6, options, init_d), f(6, single_options, init_f);
  Eigen::VectorXd start;
  {
    MlpWorkspace ws;
    start = d.network().forward(obs, ws).row(0).transpose();
  }
  const double ld = d.fit(obs, labels), lf = f.fit(obs, labels);
  EXPECT_NEAR(lf, ld, 1e-6 * ld);
  Eigen::VectorXd pd, pf;
  d.predict(obs, pd);
  f.predict(obs, pf);
  EXPECT_GT((pd - start).cwiseAbs().maxCoeff(), 0.05);
  EXPECT_LT((pf - pd).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NE(f.network().parameters(), d.network().parameters());
}

}  // namespace
}  // namespace saferl

namespace saferl {
namespace {

// Tests the Fisher-vector product's subsample by hand: k = round(fraction * total) columns at
// j * total / k, and shares of the batch (as MPI ranks hold it) that together return exactly the
// whole batch's subsample, in order.
TEST(FisherSubsample, EvenlySpreadAndTheSameOverShares) {
  Eigen::MatrixXd obs(1, 10);
  for (int i = 0; i < 10; ++i) obs(0, i) = i;
  Eigen::Index k = 0;
  const Eigen::MatrixXd whole = fisher_subsample(obs, 0.3, 0, 10, k);
  EXPECT_EQ(k, 3);
  ASSERT_EQ(whole.cols(), 3);
  EXPECT_EQ(whole(0, 0), 0);  // 0 * 10 / 3
  EXPECT_EQ(whole(0, 1), 3);  // 1 * 10 / 3
  EXPECT_EQ(whole(0, 2), 6);  // 2 * 10 / 3
  for (const Eigen::Index split : {1, 3, 4, 7, 9}) {
    const Eigen::MatrixXd a = fisher_subsample(obs.leftCols(split), 0.3, 0, 10, k);
    const Eigen::MatrixXd b = fisher_subsample(obs.rightCols(10 - split), 0.3, split, 10, k);
    Eigen::MatrixXd joined(1, a.cols() + b.cols());
    joined << a, b;
    EXPECT_EQ(joined, whole) << "split at " << split;
  }
  EXPECT_EQ(fisher_subsample(obs, 1e-6, 0, 10, k).cols(), 1);  // at least one column
  EXPECT_EQ(fisher_subsample(obs, 1.0, 0, 10, k).cols(), 10);
}

// Tests the value fit: it lowers the squared error to its targets (here a smooth function of the
// observation), reports the error before fitting, and repeats exactly for the same shuffle seed.
TEST(ValueFunction, FitLowersTheErrorAndRepeatsExactly) {
  std::mt19937_64 rng(3);
  Eigen::MatrixXd obs = Eigen::MatrixXd::Random(4, 2000);
  const Eigen::VectorXd targets = (obs.row(0).array() + 0.5 * obs.row(1).array().square()).matrix().transpose();
  std::mt19937_64 init_a(8), init_b(8);
  ValueFunction a(4, {32, 32}, Activation::tanh, ValueFitOptions{5, 64, 1e-2, 0.0}, init_a);
  ValueFunction b(4, {32, 32}, Activation::tanh, ValueFitOptions{5, 64, 1e-2, 0.0}, init_b);
  Eigen::VectorXd before;
  a.predict(obs, before);
  const double first = a.fit(obs, targets, 11);
  EXPECT_NEAR(first, (before - targets).squaredNorm() / 2000.0, 1e-12);
  double loss = first;
  for (int round = 0; round < 5; ++round) loss = a.fit(obs, targets, 12 + round);
  EXPECT_LT(loss, 0.1 * first);
  b.fit(obs, targets, 11);
  for (int round = 0; round < 5; ++round) b.fit(obs, targets, 12 + round);
  EXPECT_EQ(a.network().parameters(), b.network().parameters());
}

// predict goes over the batch in chunks: each value is the whole-batch forward's, bit for bit
TEST(ValueFunction, PredictIsTheForwardOverTheWholeBatch) {
  std::mt19937_64 init(4);
  ValueFunction value(5, {64, 64}, Activation::tanh, ValueFitOptions{}, init);
  const Eigen::MatrixXd obs = Eigen::MatrixXd::Random(5, 2500);  // two whole chunks and a part
  MlpWorkspace ws;
  const Eigen::VectorXd whole = value.network().forward(obs, ws).row(0).transpose();
  Eigen::VectorXd chunked;
  value.predict(obs, chunked);
  EXPECT_EQ(chunked, whole);
  value.predict(obs.leftCols(7), chunked);  // a short batch after a long one
  MlpWorkspace short_ws;
  EXPECT_EQ(chunked, value.network().forward(obs.leftCols(7), short_ws).row(0).transpose().eval());
}

// A trainer hands the fit the predictions it made for the advantages: the fit then skips its own
// pass over the batch, and its loss and its steps are those of the fit that makes the pass.
TEST(ValueFunction, FitFromTheCallersPredictionsIsTheSameFit) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd obs(4, 700);
  for (Eigen::Index i = 0; i < obs.size(); ++i) obs.data()[i] = normal(rng);
  const Eigen::VectorXd targets = obs.row(2).transpose();
  for (const Precision precision : {Precision::float64, Precision::float32}) {
    ValueFitOptions options{3, 64, 1e-2, 1e-3};
    options.precision = precision;
    std::mt19937_64 init_a(8), init_b(8);
    ValueFunction a(4, {16, 16}, Activation::tanh, options, init_a), b(4, {16, 16}, Activation::tanh, options, init_b);
    for (int round = 0; round < 3; ++round) {
      Eigen::VectorXd before;
      b.predict(obs, before);
      const double la = a.fit(obs, targets, 20 + round);
      const double lb = b.fit(obs, targets, 20 + round, single_process(), 0, obs.cols(), &before);
      EXPECT_EQ(la, lb);
      EXPECT_EQ(a.network().parameters(), b.network().parameters());
    }
    const Eigen::VectorXd wrong = Eigen::VectorXd::Zero(699);
    EXPECT_THROW(b.fit(obs, targets, 1, single_process(), 0, obs.cols(), &wrong), std::invalid_argument);
  }
}

// Tests the episode window against a direct computation over the last N columns: the mean, the
// standard error by the two-pass formula, the oldest episodes leaving first, and its state.
TEST(EpisodeWindow, HoldsTheLastEpisodesAndTheirStatistics) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd all(3, 23);
  for (Eigen::Index k = 0; k < all.size(); ++k) all.data()[k] = 10.0 + normal(rng);
  EpisodeWindow window(7, 3);
  EXPECT_TRUE(window.mean().array().isNaN().all());
  window.add(all.leftCols(4));
  EXPECT_EQ(window.size(), 4);
  window.add(all.middleCols(4, 10));
  window.add(all.rightCols(9));
  ASSERT_EQ(window.size(), 7);
  const Eigen::MatrixXd last = all.rightCols(7);
  const Eigen::VectorXd mean = last.rowwise().mean();
  EXPECT_LT((window.mean() - mean).norm(), 1e-12);
  for (Eigen::Index r = 0; r < 3; ++r) {
    double squares = 0.0;
    for (Eigen::Index k = 0; k < 7; ++k) squares += (last(r, k) - mean(r)) * (last(r, k) - mean(r));
    EXPECT_NEAR(window.standard_error()(r), std::sqrt(squares / 6.0 / 7.0), 1e-12);
  }
  EpisodeWindow copy(7, 3);
  copy.set_state(window.state());
  EXPECT_EQ(copy.state(), window.state());
  copy.add(all.leftCols(1));
  window.add(all.leftCols(1));
  EXPECT_EQ(copy.mean(), window.mean());
  EXPECT_THROW(copy.set_state(Eigen::VectorXd::Zero(4)), std::invalid_argument);   // not whole episodes
  EXPECT_THROW(copy.set_state(Eigen::VectorXd::Zero(24)), std::invalid_argument);  // more than the window
  EpisodeWindow one(3, 1);
  one.add(Eigen::MatrixXd::Constant(1, 1, 2.0));
  EXPECT_EQ(one.standard_error()(0), 0.0);
}

// Tests the value fit's gradient clip: above every minibatch gradient's norm it changes nothing
// (bit for bit), below it changes the fit.
TEST(ValueFunction, GradientClipChangesOnlyWhatItClips) {
  Eigen::MatrixXd obs = Eigen::MatrixXd::Random(4, 1000);
  const Eigen::VectorXd targets = 50.0 * (obs.row(0).array() + obs.row(1).array().square()).matrix().transpose();
  const auto fitted = [&](double clip) {
    std::mt19937_64 init(8);
    ValueFitOptions o{3, 64, 1e-2, 0.0};
    o.max_grad_norm = clip;
    ValueFunction v(4, {16, 16}, Activation::tanh, o, init);
    v.fit(obs, targets, 11);
    return Eigen::VectorXd(v.network().parameters());
  };
  EXPECT_EQ(fitted(0.0), fitted(1e12));
  EXPECT_NE(fitted(0.0), fitted(1.0));
}

// Tests the step-by-step interface against fit(): begin_steps and one step per minibatch in fit's
// order are fit, bit for bit.
TEST(ValueFunction, StepsInFitsOrderAreTheFit) {
  Eigen::MatrixXd obs = Eigen::MatrixXd::Random(4, 640);
  const Eigen::VectorXd targets = (obs.row(0).array() + obs.row(2).array().square()).matrix().transpose();
  std::mt19937_64 init_a(8), init_b(8);
  const ValueFitOptions o{2, 64, 1e-2, 1e-3};
  ValueFunction a(4, {16, 16}, Activation::tanh, o, init_a), b(4, {16, 16}, Activation::tanh, o, init_b);
  a.fit(obs, targets, 21);
  std::vector<Eigen::Index> order(640);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(21);
  b.begin_steps(obs, targets);
  for (int epoch = 0; epoch < 2; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    for (Eigen::Index s = 0; s < 640; s += 64) b.step(obs, targets, order, s, 64, single_process(), 0);
  }
  EXPECT_EQ(a.network().parameters(), b.network().parameters());
}

ValueFitOptions trust_region_options(double kl, double hessian_share) {
  ValueFitOptions o;
  o.method = ValueFitMethod::trust_region;
  o.trust_region_kl = kl;
  o.trust_region_hessian_share = hessian_share;
  return o;
}

// The trust-region fit against a brute-force route on a small problem (10 parameters, the whole
// batch in the Hessian so that nothing is drawn): the batch's standardisation (population std
// + 1e-8), the Jacobian of the network's outputs by central finite differences, the gradient
// J'(f - u) / N, the KL's Hessian J'J / N + 1e-5 I as a matrix and 10 CG iterations on it, the step scaled to
// sqrt(2 delta / d'Hd) and backtracked by 0.8 until the loss falls and the mean KL is within delta:
// the fit's parameters and predictions are that step's.
TEST(ValueFunction, TrustRegionFitIsTheAuthorsStep) {
  const int n = 40;
  std::mt19937_64 data(7);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd obs(1, n);
  Eigen::VectorXd targets(n);
  for (int i = 0; i < n; ++i) {
    obs(0, i) = 3.0 + 2.0 * normal(data);
    targets(i) = 10.0 + 5.0 * std::sin(obs(0, i)) + 0.1 * normal(data);
  }
  for (const double delta : {0.01, 0.05, 0.2}) {
    std::mt19937_64 init(2), same(2);
    ValueFunction value(1, {3}, Activation::tanh, trust_region_options(delta, 1.0), init);
    Mlp net = value.network();  // the network before the fit
    ASSERT_EQ(net.parameter_count(), 10);
    value.fit(obs, targets, 5);

    const double x_mean = obs.mean(), y_mean = targets.mean();
    const double x_std = std::sqrt((obs.array() - x_mean).square().mean()) + 1e-8;
    const double y_std = std::sqrt((targets.array() - y_mean).square().mean()) + 1e-8;
    const Eigen::MatrixXd z = (obs.array() - x_mean) / x_std;
    const Eigen::RowVectorXd u = ((targets.array() - y_mean) / y_std).matrix().transpose();
    const auto outputs = [&](const Eigen::VectorXd& theta) {
      Mlp probe = net;
      probe.set_parameters(theta);
      MlpWorkspace ws;
      return Eigen::RowVectorXd(probe.forward(z, ws).row(0));
    };
    const Eigen::VectorXd theta0 = net.parameters();
    const Eigen::RowVectorXd f0 = outputs(theta0);
    Eigen::MatrixXd jacobian(n, 10);
    for (int k = 0; k < 10; ++k) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(10);
      e(k) = 1e-6;
      jacobian.col(k) = ((outputs(theta0 + e) - outputs(theta0 - e)) / 2e-6).transpose();
    }
    const Eigen::VectorXd g = jacobian.transpose() * (f0 - u).transpose() / n;
    const Eigen::MatrixXd h = jacobian.transpose() * jacobian / n + 1e-5 * Eigen::MatrixXd::Identity(10, 10);
    // the authors' 10 conjugate-gradient iterations (x0 = 0, stop at r'r < 1e-10) on the explicit
    // matrix; the exact solve, for comparison, is within a few 1e-3 of it on this ill-conditioned H
    Eigen::VectorXd d = Eigen::VectorXd::Zero(10), r = g, q = g;
    for (int it = 0; it < 10 && r.squaredNorm() >= 1e-10; ++it) {
      const Eigen::VectorXd hq = h * q;
      const double alpha = r.squaredNorm() / q.dot(hq);
      d += alpha * q;
      const Eigen::VectorXd next = r - alpha * hq;
      q = next + (next.squaredNorm() / r.squaredNorm()) * q;
      r = next;
    }
    ASSERT_LT((d - h.ldlt().solve(g)).norm(), 0.01 * d.norm());
    const double scale = std::sqrt(2 * delta / (d.dot(h * d) + 1e-8));
    const double loss0 = 0.5 * (u - f0).squaredNorm() / n;
    Eigen::VectorXd expected = theta0;
    double ratio = 1.0;
    for (int k = 0; k < 15; ++k, ratio *= 0.8) {
      const Eigen::VectorXd theta = theta0 - ratio * scale * d;
      const Eigen::RowVectorXd f = outputs(theta);
      const double loss = 0.5 * (u - f).squaredNorm() / n, kl = 0.5 * (f - f0).squaredNorm() / n;
      // each decision clear of its threshold, so that rounding cannot turn it
      ASSERT_GT(std::abs(kl / delta - 1), 1e-4) << "delta " << delta << ", try " << k;
      ASSERT_GT(std::abs(loss / loss0 - 1), 1e-4) << "delta " << delta << ", try " << k;
      if (loss < loss0 && kl <= delta) {
        expected = theta;
        break;
      }
    }
    ASSERT_NE(expected, theta0) << "the brute force takes no step: the test would not test the step";
    EXPECT_LT((value.network().parameters() - expected).norm(), 1e-6 * expected.norm()) << "delta " << delta;
    // predictions in the targets' units, through the fit's standardisation
    Eigen::VectorXd predicted;
    value.predict(obs, predicted);
    const Eigen::VectorXd by_hand = (y_mean + y_std * outputs(value.network().parameters()).array()).matrix().transpose();
    EXPECT_LT((predicted - by_hand).cwiseAbs().maxCoeff(), 1e-9);
    const Eigen::VectorXd state = value.state();
    ASSERT_EQ(state.size(), 4);
    EXPECT_NEAR(state(0), x_mean, 1e-12);
    EXPECT_NEAR(state(1), x_std, 1e-12);
    EXPECT_NEAR(state(2), y_mean, 1e-12);
    EXPECT_NEAR(state(3), y_std, 1e-12);
  }
}

// On a bigger problem with the authors' share (20% of the batch in the Hessian): every fit keeps
// the mean KL between the old and new predictive Gaussians within its bound and lowers the loss,
// repeated fits learn the targets, a second value function from the same seeds repeats them bit
// for bit, and one restored from state() predicts the same.
TEST(ValueFunction, TrustRegionFitsStayInTheirBoundAndLearn) {
  Eigen::MatrixXd obs = Eigen::MatrixXd::Random(4, 3000);
  const Eigen::VectorXd targets =
      (50.0 + 20.0 * obs.row(0).array() + 10.0 * obs.row(1).array().square()).matrix().transpose();
  std::mt19937_64 init_a(8), init_b(8), init_c(9);
  ValueFunction a(4, {32, 32}, Activation::tanh, trust_region_options(0.01, 0.2), init_a);
  ValueFunction b(4, {32, 32}, Activation::tanh, trust_region_options(0.01, 0.2), init_b);
  double first = 0, last = 0;
  for (int round = 0; round < 30; ++round) {
    Eigen::VectorXd before;
    a.predict(obs, before);
    // the KL is measured in the standardisation this fit computes (the same batch every round)
    const double loss = a.fit(obs, targets, 100 + round);
    if (round == 0) first = loss;
    last = loss;
    EXPECT_NEAR(loss, (before - targets).squaredNorm() / 3000.0, 1e-9 * loss);
    if (round > 0) {
      const double y_std = a.state()(9);
      Eigen::VectorXd after;
      a.predict(obs, after);
      const double kl = 0.5 * ((after - before) / y_std).squaredNorm() / 3000.0;
      EXPECT_LE(kl, 0.01 * (1 + 1e-9)) << "round " << round;
      EXPECT_LE((after - targets).squaredNorm(), (before - targets).squaredNorm()) << "round " << round;
    }
    b.fit(obs, targets, 100 + round);
  }
  EXPECT_LT(last, 0.05 * first);
  EXPECT_EQ(a.network().parameters(), b.network().parameters());
  ValueFunction c(4, {32, 32}, Activation::tanh, trust_region_options(0.01, 0.2), init_c);
  c.network().set_parameters(a.network().parameters());
  c.set_state(a.state());
  Eigen::VectorXd pa, pc;
  a.predict(obs, pa);
  c.predict(obs, pc);
  EXPECT_EQ(pa, pc);
  EXPECT_THROW(c.set_state(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  std::mt19937_64 init_d(1);
  EXPECT_EQ(ValueFunction(4, {8}, Activation::tanh, ValueFitOptions{}, init_d).state().size(), 0);
}

}  // namespace
}  // namespace saferl
