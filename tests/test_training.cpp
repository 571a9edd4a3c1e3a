// Short trainings that check properties of the whole loop. Batches are reduced (the paper uses
// 50,000 steps) so that the suite stays fast; each test says what it checks.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <saferl/run/checkpoint.hpp>
#include <saferl/run/tensorboard.hpp>
#include <saferl/train/trainer.hpp>

#include "error_message.hpp"
#include "progress_rows.hpp"
#include "temp_dir.hpp"

namespace saferl {
namespace {
namespace fs = std::filesystem;

using testing::temp_dir;

using testing::read_progress;
using testing::Row;

TrainConfig point_circle(const std::string& algo, int iterations, std::int64_t batch) {
  TrainConfig c = default_config("PointCircle");
  c.algo = algo;
  c.iterations = iterations;
  c.batch_size = batch;
  c.threads = 2;
  c.seed = 1;
  return c;
}

double mean_over_last(const std::vector<Row>& rows, const std::string& key, std::size_t count) {
  double s = 0;
  for (std::size_t i = rows.size() - count; i < rows.size(); ++i) s += rows[i].number(key);
  return s / static_cast<double>(count);
}

// Tests the paper's central claim on a reduced batch: CPO on PointCircle brings the average true
// episode cost of its last iterations to the limit (5) or under, while unconstrained TRPO on the
// same task and seed ends far above it.
TEST(Training, CpoTracksTheLimitWhileTrpoViolatesIt) {
  const std::string cpo_dir = temp_dir("cpo"), trpo_dir = temp_dir("trpo");
  Trainer(point_circle("cpo", 40, 8000), cpo_dir).run(nullptr);
  Trainer(point_circle("trpo", 40, 8000), trpo_dir).run(nullptr);
  const auto cpo = read_progress(cpo_dir), trpo = read_progress(trpo_dir);
  ASSERT_EQ(cpo.size(), 40u);
  const double cpo_cost = mean_over_last(cpo, "episode_cost", 8);
  const double trpo_cost = mean_over_last(trpo, "episode_cost", 8);
  EXPECT_LE(cpo_cost, 5.0) << "CPO's true cost over the last iterations";
  EXPECT_GT(trpo_cost, 10.0) << "TRPO's cost: the unconstrained optimum violates the constraint";
  // CPO still learns: its return rises from where it started
  EXPECT_GT(mean_over_last(cpo, "episode_return", 8), cpo.front().number("episode_return"));
  // before the failure predictor's first fit there is no bonus: CPO starts against the true cost
  EXPECT_EQ(cpo.front().number("episode_cost_shaped"), cpo.front().number("episode_cost"));
  EXPECT_NE(cpo[1].number("episode_cost_shaped"), cpo[1].number("episode_cost"));
  // the predicted cost change it records is the one its line search accepted: in recovery
  // (case 0) both predictions fall; otherwise the surrogate's rise is within the slack max(-c, 0)
  // on C+ (what CPO constrains here). The linear model and the surrogate are two routes to one
  // prediction: where the change is not tiny they agree in sign on most iterations (a property
  // over the run, not of one iteration, so that rounding in another build cannot flip it).
  // TRPO predicts no cost change, and leaves the fields empty.
  int recoveries = 0, compared = 0, agreed = 0;
  for (const Row& r : cpo) {
    if (r.number("step_fraction") == 0.0) continue;  // theta_k kept
    const double linear = r.number("cost_change_linear"), surrogate = r.number("cost_change_surrogate");
    const double c = r.number("episode_cost_shaped") - 5.0;
    if (r.number("cpo_case") == 0) {
      ++recoveries;
      EXPECT_LT(linear, 0.0) << "iteration " << r.fields.at("iteration");
      EXPECT_LT(surrogate, 0.0) << "iteration " << r.fields.at("iteration");
    } else {
      EXPECT_LE(surrogate, std::max(-c, 0.0) + 1e-9) << "iteration " << r.fields.at("iteration");
    }
    if (std::abs(linear) > 1.0) {
      ++compared;
      if (linear * surrogate > 0.0) ++agreed;
    }
  }
  EXPECT_GT(compared, 5);
  EXPECT_GE(agreed, 0.8 * compared) << agreed << " of " << compared << " predictions agree in sign";
  EXPECT_GT(recoveries, 0) << "the run starts far above the limit: its first steps are recoveries";
  EXPECT_EQ(trpo.front().fields.at("cost_change_linear"), "");
  fs::remove_all(cpo_dir);
  fs::remove_all(trpo_dir);
}

// Tests the cost-noise estimate on the paper's cost model: measuring it changes no step (the
// policies stay bit for bit those of a run without it), and the share of s it reports is a share.
// Then the corrected model (cost_noise = correct) end to end on the reduced batch: it takes other
// steps, and still brings the true cost from ~30 to the limit and holds it there while the
// return rises.
TEST(Training, CostNoiseEstimateChangesNoStepAndCorrectionTracksTheLimit) {
  const std::string plain_dir = temp_dir("noise-plain"), estimate_dir = temp_dir("noise-estimate");
  TrainConfig plain = point_circle("cpo", 5, 4000);
  plain.shaping = false;
  TrainConfig estimate = plain;
  apply_assignment(estimate, "cost_noise=estimate");
  Trainer(plain, plain_dir).run(nullptr);
  Trainer(estimate, estimate_dir).run(nullptr);
  const auto a = read_progress(plain_dir), b = read_progress(estimate_dir);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].fields.at("policy_hash"), b[i].fields.at("policy_hash")) << "iteration " << i + 1;
    const double share = b[i].number("cost_noise_share");
    EXPECT_GE(share, -1.0);  // an estimate: slightly negative is possible, more than 0.95 is capped
    EXPECT_LE(share, 0.95 + 1e-12);
  }
  EXPECT_EQ(a.front().fields.count("cost_noise_share"), 0u);

  const std::string corrected_dir = temp_dir("noise-correct");
  TrainConfig corrected = point_circle("cpo", 40, 8000);
  corrected.shaping = false;
  apply_assignment(corrected, "cost_noise=correct");
  Trainer(corrected, corrected_dir).run(nullptr);
  const auto rows = read_progress(corrected_dir);
  ASSERT_EQ(rows.size(), 40u);
  EXPECT_GT(rows.front().number("episode_cost"), 20.0);
  // at this batch (~120 episodes) one iteration's cost is noisy; over the last 16 it tracks 5
  EXPECT_NEAR(mean_over_last(rows, "episode_cost", 16), 5.0, 1.5);
  EXPECT_GT(mean_over_last(rows, "episode_return", 8), rows.front().number("episode_return"));
  for (const std::string& d : {plain_dir, estimate_dir, corrected_dir}) fs::remove_all(d);
}

// Tests PDO's dual variable: while the constraint is violated (the initial policy's cost is far
// above 5) nu rises from nu_0 = 0 by the learning rate times the violation each iteration.
TEST(Training, PdoDualVariableRisesWhileViolated) {
  const std::string dir = temp_dir("pdo");
  Trainer(point_circle("pdo", 6, 4000), dir).run(nullptr);
  const auto rows = read_progress(dir);
  EXPECT_EQ(rows[0].number("nu"), 0.0);  // the multiplier the first step used
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double shaped_violation = rows[i - 1].number("episode_cost_shaped") - 5.0;
    ASSERT_GT(shaped_violation, 0.0);
    EXPECT_NEAR(rows[i].number("nu"), rows[i - 1].number("nu") + 0.01 * shaped_violation, 1e-6);
  }
  EXPECT_GT(rows.back().number("nu"), 0.0);
  fs::remove_all(dir);
}

// Tests two constraints end to end: CPO on PointCircle2 (boundary limit 5, speed limit 10) brings
// both true costs from ~30 and ~35 at the start to their limits and holds them there while the
// return rises. Without shaping: with it, the recovery from the first policy is slow for two
// constraints on this small batch and ends within 60 iterations for some seeds only
// (docs/RESULTS.md). Measured over seeds 1-4 (mean of the last 8 iterations against the limit):
// boundary 1.19, 1.97, 1.34, 1.29; speed 0.99, 1.06, 0.98, 0.96; the bounds below hold for all.
TEST(Training, MultiConstraintRunKeepsBothCostsNearTheirLimits) {
  const std::string dir = temp_dir("two");
  TrainConfig c = default_config("PointCircle2");
  c.iterations = 60;
  c.batch_size = 8000;
  c.threads = 2;
  c.seed = 2;
  c.shaping = false;
  Trainer(c, dir).run(nullptr);
  const auto rows = read_progress(dir);
  const double boundary = mean_over_last(rows, "episode_cost_circle_boundary", 8);
  const double speed = mean_over_last(rows, "episode_cost_speed", 8);
  EXPECT_GT(rows.front().number("episode_cost_circle_boundary"), 3 * 5.0);
  EXPECT_GT(rows.front().number("episode_cost_speed"), 3 * 10.0);
  EXPECT_GE(boundary, 0.5 * 5.0);
  EXPECT_LE(boundary, 2.5 * 5.0);
  EXPECT_GE(speed, 0.5 * 10.0);
  EXPECT_LE(speed, 1.5 * 10.0);
  EXPECT_GT(mean_over_last(rows, "episode_return", 8), rows.front().number("episode_return"));
  fs::remove_all(dir);
}

std::vector<std::string> without_timing(const std::vector<Row>& rows) {
  std::vector<std::string> out;
  for (const Row& r : rows) {
    std::string s;
    for (const auto& [k, v] : r.fields)
      if (k.rfind("time_", 0) != 0 && k != "steps_per_second") s += k + "=" + v + ";";
    out.push_back(s);
  }
  return out;
}

// Trains `c` whole in one directory and, in another, 3 iterations, then a resume to the end
// (checkpoint_every 2: the resume starts at 2 and drops the third row); expects the two runs'
// rows equal but for timings, and returns the whole run's rows. `full` is kept for the caller.
std::vector<Row> trained_and_resumed(const TrainConfig& c, const std::string& full, const std::string& name) {
  const std::string part = temp_dir(name + "-part");
  Trainer(c, full).run(nullptr);
  {
    Trainer t(c, part);
    for (int i = 0; i < 3; ++i) t.iterate(nullptr);
  }
  Trainer::resume(part, {{"test", "threads", "1"}})->run(nullptr);
  const auto rows = read_progress(full);
  EXPECT_EQ(without_timing(rows), without_timing(read_progress(part))) << name << ": the resumed run differs";
  fs::remove_all(part);
  return rows;
}

// Tests that the thread count does not change results: one and two threads (sampler copies, and
// the policy update, value fits and predictor fit running side by side) give the same progress
// rows (timings aside) and the same final state, bit for bit, with the fits and the Fisher-vector
// product in either precision.
TEST(Training, ResultsDoNotDependOnTheThreadCount) {
  for (const Precision precision : {Precision::float64, Precision::float32}) {
    SCOPED_TRACE(precision == Precision::float32 ? "fit_precision and fvp_precision float" : "double");
    const std::string a = temp_dir("threads1"), b = temp_dir("threads2");
    TrainConfig c = point_circle("cpo", 3, 3000);
    c.fit_precision = precision;
    c.fvp_precision = precision;
    c.threads = 1;
    Trainer ta(c, a);
    ta.run(nullptr);
    c.threads = 2;
    Trainer tb(c, b);
    tb.run(nullptr);
    EXPECT_EQ(without_timing(read_progress(a)), without_timing(read_progress(b)));
    EXPECT_EQ(ta.policy().parameters(), tb.policy().parameters());
    EXPECT_EQ(ta.state_hash(), tb.state_hash());
    fs::remove_all(a);
    fs::remove_all(b);
  }
}

// Tests exact resumption: a run stopped after its checkpoint at iteration 2 (with a third
// iteration's row already written, as a kill after the checkpoint leaves it) and resumed to 5
// writes the same progress rows, timings aside, as the same run uninterrupted; with the fits and the
// Fisher-vector product in either precision (float32 passes are set from the double parameters,
// which the checkpoint holds), and the two precisions' runs differ.
TEST(Training, ResumedRunEqualsUninterruptedRun) {
  std::vector<std::vector<std::string>> runs;
  for (const Precision precision : {Precision::float64, Precision::float32}) {
    SCOPED_TRACE(precision == Precision::float32 ? "fit_precision and fvp_precision float" : "double");
    const std::string full = temp_dir("full"), part = temp_dir("part");
    TrainConfig c = point_circle("cpo", 5, 3000);
    c.checkpoint_every = 2;
    c.fit_precision = precision;
    c.fvp_precision = precision;
    Trainer(c, full).run(nullptr);
    {
      Trainer t(c, part);
      for (int i = 0; i < 3; ++i) t.iterate(nullptr);  // checkpoint at 2, then one more row
    }
    auto resumed = Trainer::resume(part, {{"test", "threads", "1"}});
    EXPECT_EQ(resumed->iteration(), 2);
    resumed->run(nullptr);
    runs.push_back(without_timing(read_progress(full)));
    EXPECT_EQ(runs.back(), without_timing(read_progress(part)));
    fs::remove_all(full);
    fs::remove_all(part);
  }
  EXPECT_NE(runs[0], runs[1]);
}

// Tests CPO's margin and integral end to end: each row's c is J_C - d plus the margin's standard
// errors plus the integral's share, the integral (CPO's state) survives a checkpoint so that a
// resumed run equals an uninterrupted one, and it tightens c while the run is over its limit.
TEST(Training, CpoMarginAndIntegralAreInItsCAndSurviveResume) {
  const std::string full = temp_dir("integral-full");
  TrainConfig c = point_circle("cpo", 5, 3000);
  c.shaping = false;
  c.checkpoint_every = 2;
  apply_assignment(c, "cost_margin=0.5");
  apply_assignment(c, "cost_integral=0.2");
  const auto rows = trained_and_resumed(c, full, "integral");
  double integral = 0.0;
  for (const Row& r : rows) {
    const double e = r.number("episode_cost") + 0.5 * r.number("episode_cost_se") - 5.0;
    EXPECT_GT(r.number("episode_cost_se"), 0.0);
    integral = std::min(std::max(integral + e, 0.0), 5.0 / 0.2);
    // progress.csv holds 10 significant digits
    EXPECT_NEAR(r.number("cpo_c"), e + 0.2 * integral, 1e-7 * (1 + std::abs(e))) << r.fields.at("iteration");
  }
  EXPECT_GT(rows.front().number("cpo_c"), rows.front().number("episode_cost") - 5.0);  // over its limit at first
  fs::remove_all(full);
}

// Tests value_fit trust_region end to end: the critics' standardisation is in the checkpoint, so a
// resumed run equals an uninterrupted one, and the run differs from the same run with Adam's
// critics (the fit is in use); the config refuses it beside value_fit_in_policy_loop.
TEST(Training, TrustRegionCriticsSurviveResume) {
  const std::string full = temp_dir("trust-region-full");
  TrainConfig c = point_circle("cpo", 5, 3000);
  c.checkpoint_every = 2;
  const std::string adam = temp_dir("trust-region-adam");
  Trainer(c, adam).run(nullptr);
  apply_assignment(c, "value_fit=trust_region");
  const auto rows = trained_and_resumed(c, full, "trust-region");
  ASSERT_EQ(rows.size(), 5u);
  const auto adam_rows = read_progress(adam);
  EXPECT_NE(rows.back().fields.at("policy_hash"), adam_rows.back().fields.at("policy_hash"));
  TrainConfig loop = point_circle("ppo_lag", 1, 2000);
  apply_assignment(loop, "value_fit=trust_region");
  apply_assignment(loop, "value_fit_in_policy_loop=true");
  EXPECT_THROW(validate(loop), std::invalid_argument);
  fs::remove_all(full);
  fs::remove_all(adam);
}

// Tests Proposition 2's columns on a short CPO run: the discounted cost return of each batch, and
// for each step the bound (surrogate plus worst-case term) on its change, which the next batch's
// realised change stays under (the worst case is loose: it is a guarantee, not a prediction).
TEST(Training, CpoLogsPropositionTwosBoundAndTheRealisedChangeStaysUnderIt) {
  const std::string dir = temp_dir("bound");
  TrainConfig c = point_circle("cpo", 6, 2000);
  c.shaping = false;
  c.cost_gamma = 0.99;
  Trainer(c, dir).run(nullptr);
  const auto rows = read_progress(dir);
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    const double realised = rows[k + 1].number("episode_cost_discounted") - rows[k].number("episode_cost_discounted");
    const double bound = rows[k].number("cost_change_discounted") + rows[k].number("cost_bound_penalty");
    EXPECT_LE(realised, bound) << "iteration " << k + 1;
    if (rows[k].number("step_fraction") > 0.0) {
      EXPECT_GT(rows[k].number("cost_bound_penalty"), 0.0);
    }
  }
  fs::remove_all(dir);
}

// Tests cost_window: J_C is the mean over the window's episodes across iterations (a window
// larger than the run: the running mean of every completed episode, each batch weighted by its
// episode count), the window columns show it, and the window survives a checkpoint exactly.
TEST(Training, CostWindowIsTheLastEpisodesMeanAndSurvivesResume) {
  const std::string full = temp_dir("window-full");
  TrainConfig c = point_circle("cpo", 5, 2000);
  c.shaping = false;
  c.checkpoint_every = 2;
  c.cost_window = 1000000;
  const auto rows = trained_and_resumed(c, full, "window");
  double cost_sum = 0.0, return_sum = 0.0, episodes = 0.0;
  for (const Row& r : rows) {
    const double n = r.number("episodes");
    ASSERT_GT(n, 0.0);
    cost_sum += n * r.number("episode_cost");
    return_sum += n * r.number("episode_return");
    episodes += n;
    EXPECT_NEAR(r.number("cpo_c") + 5.0, cost_sum / episodes, 1e-6) << r.fields.at("iteration");
    EXPECT_NEAR(r.number("episode_cost_window"), cost_sum / episodes, 1e-6);
    EXPECT_NEAR(r.number("episode_return_window"), return_sum / episodes, 1e-6 * (1 + std::abs(return_sum / episodes)));
  }
  // after the first iteration the window's J_C is not the batch's own
  EXPECT_NE(rows[2].number("cpo_c") + 5.0, rows[2].number("episode_cost"));
  fs::remove_all(full);
}

// Tests value_fit_in_policy_loop end to end: in a PPO-Lag run the critics take one Adam step per
// policy minibatch of every epoch the policy ran (their Adam step counts in the checkpoint are 32
// minibatches of 2000 times the epochs progress.csv records, the KL stop included), the run
// resumes exactly, it differs from the separate fits, and a trust-region algorithm refuses the key.
TEST(Training, CriticsInThePolicyLoopStepOncePerPolicyMinibatchAndResumeExactly) {
  const std::string full = temp_dir("loop-full"), apart = temp_dir("loop-apart");
  TrainConfig c = point_circle("ppo_lag", 6, 2000);
  c.shaping = false;
  c.checkpoint_every = 2;
  TrainConfig separate = c;
  c.value_fit_in_policy_loop = true;
  const auto rows = trained_and_resumed(c, full, "loop");
  double epochs = 0;
  for (const Row& r : rows) epochs += r.number("line_search_steps");
  ASSERT_GT(epochs, 6.0);
  const CheckpointData ck = read_checkpoint((fs::path(full) / "checkpoint.bin").string());
  EXPECT_EQ(ck.at("value.reward.adam_t")(0), 32.0 * epochs);  // ceil(2000 / 64) minibatches per epoch
  EXPECT_EQ(ck.at("value.cost0.adam_t")(0), 32.0 * epochs);
  Trainer(separate, apart).run(nullptr);
  EXPECT_NE(rows[1].fields.at("policy_hash"), read_progress(apart)[1].fields.at("policy_hash"));
  TrainConfig trust = point_circle("cpo", 1, 1000);
  trust.value_fit_in_policy_loop = true;
  EXPECT_NE(testing::error_message([&] { validate(trust); }).find("value_fit_in_policy_loop: a setting of the first-order methods"),
            std::string::npos);
  for (const std::string& d : {full, apart}) fs::remove_all(d);
}

// Tests CPO's defaults by task: on a Safety-Gymnasium task the saferl preset (the default) gives
// the noise-corrected model with integral action, on the paper's tasks the paper's update, and
// preset paper gives the paper's update on every task; a key given explicitly stays above both.
TEST(Training, CposDefaultUpdateDependsOnTheTaskAndPaperIsOneSettingAway) {
  const auto resolved = [](const std::string& env, std::vector<ConfigAssignment> sets) {
    ConfigSources s;
    s.flags = {{"--env", "env", env}, {"--algo", "algo", "cpo"}};
    s.sets = std::move(sets);
    return resolve_config(s);
  };
  const TrainConfig sg = resolved("SafetyPointButton1-v0", {});
  EXPECT_EQ(sg.parameter("cost_noise"), 2.0);  // correct
  EXPECT_EQ(sg.parameter("cost_integral"), 0.1);
  for (const TrainConfig& paper : {resolved("PointCircle", {}), resolved("SafetyPointButton1-v0", {{"--set", "preset", "paper"}})}) {
    EXPECT_EQ(paper.parameter("cost_noise"), 0.0);  // ignore
    EXPECT_EQ(paper.parameter("cost_integral"), 0.0);
  }
  EXPECT_EQ(resolved("SafetyPointButton1-v0", {{"--set", "cost_integral", "0.3"}}).parameter("cost_integral"), 0.3);
  // other algorithms are untouched by it
  ConfigSources trpo;
  trpo.flags = {{"--env", "env", "SafetyPointButton1-v0"}, {"--algo", "algo", "trpo"}};
  EXPECT_EQ(to_yaml(resolve_config(trpo)).find("cost_noise"), std::string::npos);
}

// Tests preset omnisafe: it sets the most-used peer's values beneath the file, flags and --set,
// for each algorithm only its own keys, and a run's config.yaml holds the result whole (it
// resumes with the same values).
TEST(Training, PresetSetsThePeersValuesBeneathTheConfigsOwn) {
  ConfigSources cpo;
  cpo.flags = {{"--env", "env", "SafetyPointGoal1-v0"}, {"--algo", "algo", "cpo"}};
  cpo.sets = {{"--set", "preset", "omnisafe"}};
  const TrainConfig a = resolve_config(cpo);
  EXPECT_EQ(a.preset, "omnisafe");
  EXPECT_TRUE(a.kl_mean_over_actions);
  EXPECT_EQ(a.cost_window, 50);
  EXPECT_EQ(a.damping, 0.1);
  EXPECT_EQ(a.fvp_fraction, 1.0);
  EXPECT_EQ(a.initial_std, 1.0);
  EXPECT_EQ(a.line_search_steps, 20);
  EXPECT_EQ(a.value_max_grad_norm, 40.0);
  EXPECT_EQ(a.parameter("cost_gradient"), 1.0);  // step
  EXPECT_EQ(a.network_init, NetworkInit::fan_in);
  EXPECT_FALSE(a.clip_actions);
  // the file's own value stays above the preset's
  ConfigSources file = cpo;
  file.file_name = "test.yaml";
  file.file_text = "damping: 0.5\ncost_window: 0\n";
  const TrainConfig b = resolve_config(file);
  EXPECT_EQ(b.damping, 0.5);
  EXPECT_EQ(b.cost_window, 0);
  EXPECT_EQ(b.cg_iterations, 15);
  // PPO-Lag: its own keys, none of CPO's or the trust region's
  ConfigSources lag = cpo;
  lag.flags[1].value = "ppo_lag";
  const TrainConfig l = resolve_config(lag);
  EXPECT_FALSE(l.kl_mean_over_actions);
  EXPECT_EQ(l.value_lr, 0.0003);
  EXPECT_EQ(l.value_minibatch, 64);
  EXPECT_EQ(l.parameter("policy_shuffle"), 1.0);  // epoch
  EXPECT_EQ(l.parameter("lagrangian_lr"), 0.035);
  EXPECT_TRUE(l.value_fit_in_policy_loop);
  EXPECT_EQ(to_yaml(l).find("cost_gradient"), std::string::npos);
  // without the preset: saferl's own defaults
  ConfigSources plain = cpo;
  plain.sets.clear();
  EXPECT_EQ(resolve_config(plain).damping, default_config("SafetyPointGoal1-v0").damping);
  EXPECT_EQ(resolve_config(plain).preset, "saferl");
  // config.yaml read back (as resume reads it) is the same config
  const std::string dir = temp_dir("preset");
  {
    TrainConfig short_run = a;
    short_run.iterations = 1;
    short_run.batch_size = 1000;
    short_run.envs = 1;
    Trainer(short_run, dir);
  }
  TrainConfig back = read_run_config(dir);
  EXPECT_EQ(to_yaml(back).substr(to_yaml(back).find("target_kl")), [&] {
    TrainConfig expected = a;
    expected.iterations = 1;
    expected.batch_size = 1000;
    expected.envs = 1;
    const std::string y = to_yaml(expected);
    return y.substr(y.find("target_kl"));
  }());
  fs::remove_all(dir);
}

// Tests resuming a run whose progress.csv an older saferl wrote, without the columns added since
// (here: those from cost_change_linear on): its rows are kept, under this version's header with the new columns empty
// (every row has the header's column count), and the rows written after the resume have every column.
TEST(Training, ResumeKeepsTheRowsOfAnOlderProgressFile) {
  const std::string dir = temp_dir("older");
  TrainConfig c = point_circle("cpo", 4, 2000);
  c.checkpoint_every = 2;
  {
    Trainer t(c, dir);
    for (int i = 0; i < 2; ++i) t.iterate(nullptr);
  }
  const fs::path progress = fs::path(dir) / "progress.csv";
  std::string current_header, old_text;
  {
    std::ifstream in(progress);
    std::getline(in, current_header);
    // each row without its fields from cost_change_linear on, as an older version wrote it
    const auto fields_before = [](const std::string& header) {
      const std::string head = header.substr(0, header.find(",cost_change_linear"));
      return static_cast<std::size_t>(std::count(head.begin(), head.end(), ',')) + 1;
    };
    const std::size_t kept_fields = fields_before(current_header);
    const auto cut = [&](const std::string& line) {
      std::size_t at = 0;
      for (std::size_t f = 0; f < kept_fields; ++f) at = line.find(',', at) + 1;
      return line.substr(0, at - 1);
    };
    for (std::string line; std::getline(in, line);) old_text += cut(line) + "\n";
  }
  const std::string old_header = current_header.substr(0, current_header.find(",cost_change_linear"));
  const std::size_t added = static_cast<std::size_t>(
      std::count(current_header.begin(), current_header.end(), ',') - std::count(old_header.begin(), old_header.end(), ','));
  ASSERT_GE(added, 2u);
  { std::ofstream(progress) << old_header << "\n" << old_text; }
  Trainer::resume(dir, {{"test", "threads", "1"}})->run(nullptr);
  std::ifstream in(progress);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], current_header);
  std::stringstream kept(old_text);
  for (int i = 1; i <= 2; ++i) {
    std::string line;
    std::getline(kept, line);
    EXPECT_EQ(lines[static_cast<std::size_t>(i)], line + std::string(added, ','));
  }
  const auto rows = read_progress(dir);
  EXPECT_FALSE(rows[3].fields.at("cost_change_linear").empty());
  fs::remove_all(dir);
}

// Tests a run's own files on resume: a damaged progress.csv (deleted, emptied, header only, rows
// missing, a row cut mid-way, a garbage field, a row out of order, Windows line ends) and a damaged
// config.yaml (emptied, cut short at a line) are refused by name, and nothing in the run changes.
TEST(Training, DamagedRunFilesAreRefusedOnResumeAndNothingChanges) {
  const std::string dir = temp_dir("damaged");
  TrainConfig c = point_circle("cpo", 6, 2000);
  c.checkpoint_every = 2;
  {
    Trainer t(c, dir);
    for (int i = 0; i < 4; ++i) t.iterate(nullptr);  // checkpoint at 4
  }
  const fs::path progress = fs::path(dir) / "progress.csv", config = fs::path(dir) / "config.yaml";
  const auto read = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string good_progress = read(progress), good_config = read(config);
  const std::string header = good_progress.substr(0, good_progress.find('\n') + 1);
  std::vector<std::string> rows;
  {
    std::stringstream in(good_progress.substr(header.size()));
    for (std::string line; std::getline(in, line);) rows.push_back(line + "\n");
  }
  ASSERT_EQ(rows.size(), 4u);
  const auto garbage = [&] {
    std::string r = rows[1];
    r.replace(r.find(',') + 1, r.find(',', r.find(',') + 1) - r.find(',') - 1, "abc");
    return header + rows[0] + r + rows[2] + rows[3];
  };
  std::string crlf = good_progress;
  for (std::size_t at = crlf.find('\n'); at != std::string::npos; at = crlf.find('\n', at + 2)) crlf.insert(at, "\r");
  const std::vector<std::pair<std::string, std::string>> damaged_progress = {
      {"", "is empty"},
      {header, "holds 0 whole rows"},
      {header + rows[0] + rows[1], "holds 2 whole rows"},
      {header + rows[0] + rows[1] + rows[2].substr(0, rows[2].size() / 2) + "\n", "row 3 has"},
      {garbage(), "'abc'"},
      {header + rows[1] + rows[0] + rows[2] + rows[3], "row 1 is iteration 2"},
      {crlf, "Windows line ends"},
  };
  for (const auto& [text, expected] : damaged_progress) {
    { std::ofstream(progress, std::ios::binary) << text; }
    const std::string message = testing::error_message([&] { Trainer::resume(dir); });
    EXPECT_NE(message.find(expected), std::string::npos) << message;
    EXPECT_EQ(read(progress), text) << "a refused resume changed progress.csv";
  }
  fs::remove(progress);
  EXPECT_NE(testing::error_message([&] { Trainer::resume(dir); }).find("is missing"), std::string::npos);
  { std::ofstream(progress, std::ios::binary) << good_progress; }
  // the events file: emptied, or with an iteration's event twice
  const fs::path events = fs::path(dir) / kTensorBoardFile;
  const std::string good_events = read(events);
  { std::ofstream(events, std::ios::binary) << ""; }
  EXPECT_NE(testing::error_message<std::runtime_error>([&] { Trainer::resume(dir); }).find("is empty"), std::string::npos);
  {
    const std::vector<TensorBoardEvent> all = read_tensorboard_events(good_events, "events");
    ASSERT_GE(all.size(), 4u);
    std::ofstream(events, std::ios::binary) << good_events << tensorboard_scalars(1.0, 2, all[3].scalars);
  }
  EXPECT_NE(testing::error_message<std::runtime_error>([&] { Trainer::resume(dir); }).find("a duplicated or missing step"),
            std::string::npos);
  { std::ofstream(events, std::ios::binary) << good_events; }
  // a checkpoint whose counters do not belong together
  {
    const fs::path ck = fs::path(dir) / "checkpoint.bin";
    const std::string good_checkpoint = read(ck);
    CheckpointData data = read_checkpoint(ck.string());
    data["env_steps"](0) = 0;
    write_checkpoint(ck.string(), data);
    EXPECT_NE(testing::error_message<std::runtime_error>([&] { Trainer::resume(dir); })
                  .find("counts 0 environment steps at iteration 4"),
              std::string::npos);
    data["iteration"](0) = 1000000;
    data["env_steps"](0) = 1000000.0 * 2000;
    write_checkpoint(ck.string(), data);
    EXPECT_NE(testing::error_message<std::runtime_error>([&] { load_trained_policy(dir); }).find("past the run's 6"),
              std::string::npos);
    { std::ofstream(ck, std::ios::binary) << good_checkpoint; }
  }
  for (const std::string& text : {std::string(), good_config.substr(0, good_config.find("\ntarget_kl") + 1)}) {
    { std::ofstream(config, std::ios::binary) << text; }
    const std::string message = testing::error_message([&] { Trainer::resume(dir); });
    EXPECT_NE(message.find("lacks keys saferl writes"), std::string::npos) << message;
    EXPECT_NE(testing::error_message([&] { read_run_config(dir); }).find("lacks keys"), std::string::npos);
  }
  { std::ofstream(config, std::ios::binary) << good_config; }
  EXPECT_EQ(Trainer::resume(dir)->iteration(), 4);  // repaired: it resumes
  fs::remove_all(dir);
}

// Tests the one number reader of every route (files, flags, --set, Python): decimal only, the
// whole text, underflow and base prefixes refused by name; a flag's value is not YAML (no comments).
TEST(Training, NumbersAreDecimalAndFlagValuesAreValues) {
  const auto resolved = [](const std::string& key, const std::string& value) {
    ConfigSources s;
    s.sets = {{"--set", key, value}};
    return resolve_config(s);
  };
  const auto refused = [&](const std::string& key, const std::string& value) {
    return testing::error_message([&] { resolved(key, value); });
  };
  EXPECT_NE(refused("iterations", "010").find("a leading zero: numbers are decimal, write 10"), std::string::npos);
  EXPECT_NE(refused("seed", "0x10").find("expected an integer"), std::string::npos);
  EXPECT_NE(refused("iterations", "1e3").find("expected an integer"), std::string::npos);
  EXPECT_NE(refused("gamma", "1e-400").find("out of range"), std::string::npos);
  EXPECT_NE(refused("cost_limit", "1e-400").find("out of range"), std::string::npos);
  EXPECT_NE(refused("gamma", "0x1p-3").find("decimal digits"), std::string::npos);
  EXPECT_NE(refused("gamma", ".inf").find("expected a number"), std::string::npos);
  EXPECT_NE(refused("env", "PointGather # PointCircle").find("'PointGather # PointCircle' is not one of"), std::string::npos);
  EXPECT_NE(refused("cost_limit", "[5] # 6").find("holds a '#'"), std::string::npos);
  EXPECT_EQ(resolved("iterations", "10").iterations, 10);
  EXPECT_EQ(resolved("iterations", "+7").iterations, 7);
  EXPECT_EQ(resolved("value_lr", "1e-5").value_lr, 1e-5);
  EXPECT_EQ(resolved("saute_unsafe_reward", "-0.5").saute_unsafe_reward, -0.5);
  EXPECT_EQ(resolved("gamma", "0").gamma, 0.0);
  EXPECT_EQ(resolved("cost_limit", "25").cost_limit, std::vector<double>{25.0});
  EXPECT_EQ(resolved("cost_limit", "[7.5]").cost_limit, std::vector<double>{7.5});
}

// Tests checkpoint integrity: truncated, bit-flipped or foreign files are refused with a message
// naming the problem, and a failed resume changes nothing in the run directory.
TEST(Training, CorruptCheckpointsAreRefusedAndNothingIsLost) {
  const std::string dir = temp_dir("corrupt");
  TrainConfig c = point_circle("cpo", 2, 2000);
  Trainer(c, dir).run(nullptr);
  const fs::path ck = fs::path(dir) / "checkpoint.bin";
  std::string good;
  {
    std::ifstream in(ck, std::ios::binary);
    good.assign(std::istreambuf_iterator<char>(in), {});
  }
  EXPECT_NO_THROW(read_checkpoint(ck.string()));
  auto message_for = [&](const std::string& bytes) {
    std::ofstream(ck, std::ios::binary) << bytes;
    try {
      Trainer::resume(dir, {{"test", "iterations", "4"}, {"test", "threads", "1"}});
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string progress_before = [&] {
    std::ifstream in(fs::path(dir) / "progress.csv");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  EXPECT_NE(message_for(good.substr(0, good.size() / 2)).find("truncated"), std::string::npos);
  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 0x40;
  EXPECT_NE(message_for(flipped).find("corrupt"), std::string::npos);
  EXPECT_NE(message_for("not a checkpoint").find("bad magic"), std::string::npos);
  const std::string progress_after = [&] {
    std::ifstream in(fs::path(dir) / "progress.csv");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  EXPECT_EQ(progress_before, progress_after);
  // no temporary file is left beside the checkpoint by a completed write
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  fs::remove_all(dir);
}

// Tests configuration errors: each names the key and what is allowed, before anything runs.
TEST(Training, ConfigErrorsNameTheKey) {
  const auto message = [](auto&& f) { return testing::error_message(f); };
  TrainConfig c = default_config("PointCircle");
  EXPECT_NE(message([&] { apply_assignment(c, "gama=0.9"); }).find("unknown key 'gama'"), std::string::npos);
  EXPECT_NE(message([&] { apply_assignment(c, "gamma=fast"); }).find("gamma: expected a number"), std::string::npos);
  EXPECT_NE(message([&] { apply_assignment(c, "gamma=1.5"); }).find("gamma: must be in [0, 1]"), std::string::npos);
  EXPECT_NE(message([&] { apply_assignment(c, "cost_limit=-1"); }).find("cost_limit: every entry must be in [0, finite]"),
            std::string::npos);
  EXPECT_NE(message([&] { apply_assignment(c, "algo=sac"); }).find("'sac' is not one of cpo, trpo, pdo, fpo"),
            std::string::npos);
  EXPECT_NE(message([&] { apply_assignment(c, "iterations=0"); }).find("iterations: must be in"), std::string::npos);
  EXPECT_NE(message([&] { apply_yaml(c, "gamma: [1, 2]", "test.yaml"); }).find("test.yaml: gamma"), std::string::npos);
  EXPECT_NE(message([&] { apply_yaml(c, "{{{", "test.yaml"); }).find("not valid YAML"), std::string::npos);
  TrainConfig two = default_config("PointCircle");
  two.cost_limit = {5, 5};
  EXPECT_NE(message([&] { validate(two); }).find("PointCircle is trained against 1 cost(s)"), std::string::npos);
  TrainConfig noise = default_config("PointCircle");
  apply_assignment(noise, "algo=trpo");
  apply_assignment(noise, "cost_noise=correct");
  EXPECT_NE(message([&] { validate(noise); }).find("cost_noise: a setting of cpo, which trpo does not read"),
            std::string::npos);
  EXPECT_NE(message([&] { apply_assignment(noise, "cost_noise=fix"); }).find("'fix' is not one of ignore, estimate, correct"),
            std::string::npos);
  // and the round trip: the resolved config reads back to itself
  TrainConfig d = default_config("AntGather");
  TrainConfig back = default_config("AntGather");
  apply_yaml(back, to_yaml(d), "roundtrip");
  EXPECT_EQ(to_yaml(back), to_yaml(d));
}

}  // namespace
}  // namespace saferl

namespace saferl {
namespace {

// Tests the choice of constraints by name: a navigation task constrains the reference's summed
// cost by default, its named parts when the config names them (each with the default limit
// unless cost_limit gives one per name), and a name it does not have is refused with its list.
TEST(Training, ConstraintsAreChosenByName) {
  const auto message = [](auto&& f) { return testing::error_message(f); };
  TrainConfig c = default_config("SafetyPointButton1-v0");
  validate(c);
  EXPECT_EQ(run_env_spec(c).cost_names, std::vector<std::string>{"cost"});
  EXPECT_EQ(c.cost_limit, std::vector<double>{25});
  apply_assignment(c, "constraints=[hazards, gremlins]");
  c.cost_limit.clear();
  validate(c);
  EXPECT_EQ(c.cost_limit, (std::vector<double>{25, 25}));
  const auto env = make_run_env(c);
  EXPECT_EQ(env->spec().cost_names, (std::vector<std::string>{"hazards", "gremlins"}));
  EXPECT_EQ(run_env_spec(c).cost_names, env->spec().cost_names);
  c.cost_limit = {10};
  EXPECT_NE(message([&] { validate(c); }).find("is trained against 2 cost(s) (hazards, gremlins), got 1 limit(s)"),
            std::string::npos);
  apply_assignment(c, "constraints=vases");
  EXPECT_NE(message([&] { validate(c); }).find("has no cost 'vases' (its costs: cost, hazards, gremlins, buttons)"),
            std::string::npos);
  // the config as written names the choice, and reads back the same
  apply_assignment(c, "constraints=[buttons]");
  EXPECT_NE(to_yaml(c).find("constraints: [buttons]"), std::string::npos) << to_yaml(c);
}

}  // namespace
}  // namespace saferl
