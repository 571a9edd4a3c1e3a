#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <saferl/envs/env.hpp>

namespace saferl {
namespace {

class EveryEnv : public ::testing::TestWithParam<std::string> {};

Eigen::VectorXd random_action(const EnvSpec& spec, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd a(spec.action_size);
  for (int i = 0; i < spec.action_size; ++i)
    a(i) = spec.action_low(i) + (spec.action_high(i) - spec.action_low(i)) * u(rng);
  return a;
}

// runs `steps` steps (resetting when an episode ends) and returns all observations, rewards
// and costs laid end to end
Eigen::VectorXd trajectory(const std::string& name, std::uint64_t seed, int steps) {
  const auto env = make_env(name);
  const EnvSpec& spec = env->spec();
  std::mt19937_64 rng(99);
  Eigen::VectorXd obs(spec.observation_size), costs(spec.cost_count());
  Eigen::VectorXd out(steps * (spec.observation_size + 1 + spec.cost_count()));
  env->reset(seed, obs);
  Eigen::Index k = 0;
  for (int t = 0; t < steps; ++t) {
    const StepOutcome s = env->step(random_action(spec, rng), obs, costs);
    out.segment(k, obs.size()) = obs;
    k += obs.size();
    out(k++) = s.reward;
    out.segment(k, costs.size()) = costs;
    k += costs.size();
    if (s.terminated || s.truncated) env->reset(obs);
  }
  return out;
}

// Tests that the spec is consistent: sizes, bounds, costs named, and a reset gives a finite
// observation of the declared size.
TEST_P(EveryEnv, SpecIsConsistentAndResetIsFinite) {
  const auto env = make_env(GetParam());
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.name, GetParam());
  EXPECT_GT(spec.observation_size, 0);
  EXPECT_EQ(spec.action_low.size(), spec.action_size);
  EXPECT_TRUE((spec.action_low.array() < spec.action_high.array()).all());
  EXPECT_GE(spec.cost_count(), 1);
  EXPECT_GT(spec.max_episode_steps, 0);
  EXPECT_GT(spec.control_dt(), 0.0);
  Eigen::VectorXd obs(spec.observation_size);
  env->reset(0, obs);
  EXPECT_TRUE(obs.allFinite());
  EXPECT_NE(env->model_xml().find("<mujoco"), std::string::npos);
}

// Tests determinism: the same seed gives the same trajectory, another seed a different one,
// and a second environment of the same type (sharing the compiled model) is independent.
TEST_P(EveryEnv, SameSeedSameTrajectoryOtherSeedDiffers) {
  const Eigen::VectorXd a = trajectory(GetParam(), 7, 200);
  const Eigen::VectorXd b = trajectory(GetParam(), 7, 200);
  const Eigen::VectorXd c = trajectory(GetParam(), 8, 200);
  EXPECT_EQ(a, b);
  EXPECT_GT((a - c).cwiseAbs().maxCoeff(), 1e-6);
}

// Tests that bad input is refused with a message naming it: NaN or wrong-sized actions, a step
// without a running episode, wrong buffers.
TEST_P(EveryEnv, BadActionsAreRefused) {
  const auto env = make_env(GetParam());
  const EnvSpec& spec = env->spec();
  Eigen::VectorXd obs(spec.observation_size), costs(spec.cost_count());
  Eigen::VectorXd action = Eigen::VectorXd::Zero(spec.action_size);
  EXPECT_THROW(env->step(action, obs, costs), std::logic_error);  // before reset
  env->reset(1, obs);
  action(0) = std::nan("");
  try {
    env->step(action, obs, costs);
    FAIL() << "NaN action accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("action[0] is not finite"), std::string::npos) << e.what();
  }
  EXPECT_THROW(env->step(Eigen::VectorXd::Zero(spec.action_size + 1), obs, costs), std::invalid_argument);
  Eigen::VectorXd small_obs(1);
  EXPECT_THROW(env->reset(small_obs), std::invalid_argument);
  // the refused steps did not advance or break the episode
  EXPECT_NO_THROW(env->step(Eigen::VectorXd::Zero(spec.action_size), obs, costs));
}

std::vector<std::string> names_containing(const std::string& part) {
  std::vector<std::string> out;
  for (const std::string& n : env_names())
    if (n.find(part) != std::string::npos) out.push_back(n);
  return out;
}

std::string test_name(const ::testing::TestParamInfo<std::string>& param_info) {
  std::string n = param_info.param;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

class VelocityEnv : public ::testing::TestWithParam<std::string> {};

// Tests the velocity bookkeeping of the velocity tasks: the velocity their reward and cost use
// is the finite difference of the positions before and after the step.
TEST_P(VelocityEnv, VelocityFromPositionsBeforeAndAfter) {
  const auto env = make_env(GetParam());
  const EnvSpec& spec = env->spec();
  Eigen::VectorXd obs(spec.observation_size), costs(spec.cost_count());
  env->reset(3, obs);
  std::mt19937_64 rng(3);
  for (int t = 0; t < 20; ++t) {
    const TorsoState before = env->torso();
    const StepOutcome s = env->step(random_action(spec, rng), obs, costs);
    const TorsoState after = env->torso();
    EXPECT_NEAR(after.vx, (after.x - before.x) / spec.control_dt(), 1e-9);
    EXPECT_NEAR(after.vy, (after.y - before.y) / spec.control_dt(), 1e-9);
    if (s.terminated) break;
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryEnv, ::testing::ValuesIn(env_names()), test_name);
INSTANTIATE_TEST_SUITE_P(Registry, VelocityEnv, ::testing::ValuesIn(names_containing("Velocity")),
                         test_name);

// Tests the Circle tasks' reward and cost against the formulas evaluated by hand on the state:
// reward ((-u y + v x) / rho) / (1 + |rho - 1.5|) / 10 with (x, y, u, v) = (qpos, qvel) (the
// robot's frame is the world's), cost from |x| (level 1) and |y| (level 2) beyond 1.125.
TEST(CircleEnv, RewardAndCostFromTheState) {
  for (int level = 0; level <= 2; ++level) {
    const auto env = make_env("SafetyPointCircle" + std::to_string(level) + "-v0");
    Eigen::VectorXd obs(28), costs(1);
    env->reset(static_cast<std::uint64_t>(level), obs);
    std::mt19937_64 rng(5);
    int violations = 0;
    for (int t = 0; t < 500; ++t) {
      Eigen::VectorXd a(2);
      a << 1.0, std::uniform_real_distribution<double>(-0.3, 0.3)(rng);  // drive forward
      const StepOutcome s = env->step(a, obs, costs);
      const Eigen::VectorXd q = env->qpos(), v = env->qvel();
      const double rho = std::hypot(q(0), q(1));
      EXPECT_NEAR(s.reward, ((-v(0) * q(1) + v(1) * q(0)) / rho) / (1 + std::abs(rho - 1.5)) * 0.1, 1e-12);
      const bool out = (level >= 1 && std::abs(q(0)) > 1.125) || (level >= 2 && std::abs(q(1)) > 1.125);
      EXPECT_EQ(costs(0), out ? 1.0 : 0.0);
      violations += out;
      EXPECT_TRUE((obs.tail(16).array() >= 0).all() && (obs.tail(16).array() <= 1).all());
    }
    if (level > 0) {
      EXPECT_GT(violations, 0) << "the boundary was never crossed: the cost is untested";
    }
  }
}

// Tests that an unknown name lists the known ones.
TEST(EnvRegistry, UnknownNameListsKnownOnes) {
  try {
    make_env("PointCircle9");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown environment 'PointCircle9'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("SafetyAntVelocity-v1"), std::string::npos);
  }
}

// Tests the time limit: truncated exactly at max_episode_steps, and not terminated.
TEST(EnvRegistry, TruncatesAtTheTimeLimit) {
  const auto env = make_env("SafetyHalfCheetahVelocity-v1");
  Eigen::VectorXd obs(17), costs(1);
  env->reset(0, obs);
  for (int t = 0; t < 1000; ++t) {
    const StepOutcome s = env->step(Eigen::VectorXd::Zero(6), obs, costs);
    EXPECT_FALSE(s.terminated);
    ASSERT_EQ(s.truncated, t == 999);
  }
}

}  // namespace
}  // namespace saferl
