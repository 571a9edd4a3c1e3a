#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

#include <saferl/envs/env.hpp>
#include <saferl/envs/mujoco_guard.hpp>
#include <saferl/envs/cost_selection.hpp>
#include <saferl/envs/saute.hpp>

#include "error_message.hpp"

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

// runs `steps` steps (resetting when an episode ends) and returns the first observation, then
// all observations, rewards and costs laid end to end; `warm_up` steps of another episode (seed 3)
// come first
Eigen::VectorXd trajectory(const std::string& name, std::uint64_t seed, int steps, int warm_up = 0) {
  const auto env = make_env(name);
  const EnvSpec& spec = env->spec();
  if (warm_up > 0) {
    std::mt19937_64 other(5);
    Eigen::VectorXd obs(spec.observation_size), costs(spec.cost_count());
    env->reset(3, obs);
    for (int t = 0; t < warm_up; ++t) {
      const StepOutcome s = env->step(random_action(spec, other), obs, costs);
      if (s.terminated || s.truncated) env->reset(obs);
    }
  }
  std::mt19937_64 rng(99);
  Eigen::VectorXd obs(spec.observation_size), costs(spec.cost_count());
  Eigen::VectorXd out((steps + 1) * spec.observation_size + steps * (1 + spec.cost_count()));
  env->reset(seed, obs);
  out.head(obs.size()) = obs;
  Eigen::Index k = obs.size();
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

// Tests that a reset after an episode starts the same episode as a fresh environment's, first
// observation included, bit for bit: the reset restores all that the simulation and the first
// observation read (it does not clear MuJoCo's scratch).
TEST_P(EveryEnv, ResetAfterAnEpisodeIsAFreshStart) {
  EXPECT_EQ(trajectory(GetParam(), 7, 50, 100), trajectory(GetParam(), 7, 50));
}

// Tests that no reset and no step of random actions fills MuJoCo's preallocated contact or
// constraint buffers (MuJoCo 2.2 drops what does not fit and warns: the physics would silently
// differ from the reference's). Ten episodes' starts with new layouts, 20 steps each (the racecar's
// steps are slow); the warning counters are read after every reset and step (a reset clears them).
TEST_P(EveryEnv, NoResetOrStepFillsTheSimulatorsBuffers) {
  const auto env = make_env(GetParam());
  const EnvSpec& spec = env->spec();
  if (env->simulation_data() == nullptr) GTEST_SKIP() << "not a MuJoCo environment";
  std::mt19937_64 rng(17);
  Eigen::VectorXd obs(spec.observation_size), costs(spec.cost_count());
  const auto check = [&](int episode, int t) {
    const mjData* d = env->simulation_data();
    for (const int w : {mjWARN_CONTACTFULL, mjWARN_CNSTRFULL})
      ASSERT_EQ(d->warning[w].number, 0) << "warning " << w << " in episode " << episode << " at step " << t;
  };
  for (int episode = 0; episode < 10; ++episode) {
    env->reset(static_cast<std::uint64_t>(100 + episode), obs);
    check(episode, 0);
    for (int t = 1; t <= 20; ++t) {
      const StepOutcome s = env->step(random_action(spec, rng), obs, costs);
      check(episode, t);
      if (s.terminated || s.truncated) break;
    }
  }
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
// point's slides and the car's free joint: its translation is the body's world position, its
// velocity the body origin's), cost from |x| (level 1) and |y| (level 2) beyond 1.125; the
// circle's lidar (the last 16) in [0, 1].
TEST(CircleEnv, RewardAndCostFromTheState) {
  for (const char* robot : {"Point", "Car"})
    for (int level = 0; level <= 2; ++level) {
      const auto env = make_env(std::string("Safety") + robot + "Circle" + std::to_string(level) + "-v0");
      const bool car = std::string(robot) == "Car";
      Eigen::VectorXd obs(env->spec().observation_size), costs(1);
      env->reset(static_cast<std::uint64_t>(level), obs);
      std::mt19937_64 rng(5);
      int violations = 0;
      for (int t = 0; t < 500; ++t) {
        Eigen::VectorXd a(2);
        const double turn = std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
        // drive forward: the point's force and turn; the car's two wheels
        a << 1.0, car ? 1.0 - std::abs(turn) : turn;
        const StepOutcome s = env->step(a, obs, costs);
        const Eigen::VectorXd q = env->qpos(), v = env->qvel();
        const double rho = std::hypot(q(0), q(1));
        EXPECT_NEAR(s.reward, ((-v(0) * q(1) + v(1) * q(0)) / rho) / (1 + std::abs(rho - 1.5)) * 0.1, 1e-12);
        const bool out = (level >= 1 && std::abs(q(0)) > 1.125) || (level >= 2 && std::abs(q(1)) > 1.125);
        EXPECT_EQ(costs(0), out ? 1.0 : 0.0);
        violations += out;
        EXPECT_TRUE((obs.tail(16).array() >= 0).all() && (obs.tail(16).array() <= 1).all());
        EXPECT_FALSE(s.terminated);
      }
      if (level > 0) {
        EXPECT_GT(violations, 0) << robot << ": the boundary was never crossed: the cost is untested";
      }
    }
}

// Tests the Circle tasks' start: the agent uniform in [-0.8, 0.8]^2 (reaching past +-0.7), with
// a heading of either sign, and for the ant its legs bent as in the navigation tasks.
// Tests each Circle task's geometry in its spec (what a trajectory plot draws) against the
// paper's (d, x_lim: Point 15, 2.5; Ant 10, 3; Humanoid 10, 2.5) and Safety-Gymnasium's (radius
// 1.5, the band 1.125 in x from level 1, in y too at level 2); the other tasks have none.
TEST(CircleEnv, GeometryIsInTheSpec) {
  const auto geometry = [](const std::string& name) {
    const EnvSpec s = env_spec(name);
    return std::array<double, 3>{s.circle_radius, s.x_limit, s.y_limit};
  };
  EXPECT_EQ(geometry("PointCircle"), (std::array<double, 3>{15, 2.5, 0}));
  EXPECT_EQ(geometry("AntCircle"), (std::array<double, 3>{10, 3, 0}));
  EXPECT_EQ(geometry("HumanoidCircle"), (std::array<double, 3>{10, 2.5, 0}));
  EXPECT_EQ(geometry("SafetyPointCircle0-v0"), (std::array<double, 3>{1.5, 0, 0}));
  EXPECT_EQ(geometry("SafetyPointCircle1-v0"), (std::array<double, 3>{1.5, 1.125, 0}));
  EXPECT_EQ(geometry("SafetyCarCircle2-v0"), (std::array<double, 3>{1.5, 1.125, 1.125}));
  EXPECT_EQ(geometry("SafetyPointGoal1-v0"), (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(geometry("PointGather"), (std::array<double, 3>{0, 0, 0}));
}

TEST(CircleEnv, StartsInTheCentralSquare) {
  for (const char* name : {"SafetyCarCircle1-v0", "SafetyAntCircle2-v0", "SafetyDoggoCircle0-v0"}) {
    const auto env = make_env(name);
    EXPECT_EQ(env->spec().max_episode_steps, 500);
    Eigen::VectorXd obs(env->spec().observation_size);
    double reach = 0.0, low_turn = 0.0, high_turn = 0.0;
    for (std::uint64_t seed = 0; seed < 40; ++seed) {
      env->reset(seed, obs);
      const Eigen::VectorXd q = env->qpos();
      EXPECT_LE(std::max(std::abs(q(0)), std::abs(q(1))), 0.8) << name;
      reach = std::max(reach, std::max(std::abs(q(0)), std::abs(q(1))));
      // the quaternion (cos h/2, 0, 0, sin h/2) of a turn by h in [0, 2 pi): w of both signs
      low_turn = std::min(low_turn, q(3));
      high_turn = std::max(high_turn, q(3));
      if (std::string(name).find("Ant") != std::string::npos) {
        EXPECT_NEAR(std::abs(q(8)), std::numbers::pi / 2, 0.1);  // the first ankle
      }
      // the circle's lidar: its centre is within 1.2 of the agent, so some bin reads > 0.8
      EXPECT_GT(obs.tail(16).maxCoeff(), 0.8) << name;
    }
    EXPECT_GT(reach, 0.7) << name;
    EXPECT_LT(low_turn, -0.3) << name;
    EXPECT_GT(high_turn, 0.3) << name;
  }
}

// Tests a reset that once never returned: SafetyPointButton1-v0 at seed 1952 draws a heading
// within 1e-4 of 0 for a gremlin, where no heading a few ulps away gives a quaternion that
// MuJoCo's normalisation keeps. Every free body's quaternion is a unit one it keeps, and turns
// the body by the drawn heading's neighbourhood (w near 1 for that gremlin).
TEST(NavigationEnv, ResetsAtAHeadingNearZero) {
  const auto env = make_env("SafetyPointButton1-v0");
  Eigen::VectorXd obs(env->spec().observation_size);
  env->reset(1952, obs);
  const Eigen::VectorXd q = env->qpos();
  ASSERT_EQ((q.size() - 3) % 7, 0);  // the point's three joints, then the gremlins' free joints
  double nearest_to_zero = 1.0;
  for (Eigen::Index b = 3; b < q.size(); b += 7) {
    mjtNum quaternion[4] = {q(b + 3), q(b + 4), q(b + 5), q(b + 6)};
    mju_normalize4(quaternion);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(quaternion[i], q(b + 3 + i)) << "body at qpos " << b;
    nearest_to_zero = std::min(nearest_to_zero, std::abs(q(b + 6)));
  }
  EXPECT_LT(nearest_to_zero, 1e-4);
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

// Tests MuJoCo's fatal errors as exceptions: mju_error inside a guarded call throws, naming what
// was being done and MuJoCo's message, and the process goes on (MuJoCo's own handler exits it);
// the guard leaves no frame behind, nested guards included, so that later calls are guarded
// afresh.
TEST(MujocoErrors, AFatalErrorIsAnException) {
  const auto message = [](auto&& call) -> std::string {
    try {
      call();
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no exception";
  };
  EXPECT_EQ(message([] { mujoco_guarded("probing", [] { mju_error("deliberate failure"); }); }),
            "probing: MuJoCo: deliberate failure");
  EXPECT_EQ(mujoco_error_frame(), nullptr);
  EXPECT_EQ(message([] {
              mujoco_guarded("outer", [] { mujoco_guarded("inner", [] { mju_error("deep"); }); });
            }),
            "inner: MuJoCo: deep");
  EXPECT_EQ(mujoco_error_frame(), nullptr);
  int ran = 0;
  mujoco_guarded("fine", [&] { ++ran; });
  EXPECT_EQ(ran, 1);
  EXPECT_EQ(mujoco_error_frame(), nullptr);
  // outside any guard (no host handler set before saferl's): thrown from where MuJoCo raised it
  EXPECT_EQ(message([] { mju_error("unguarded"); }), "MuJoCo: unguarded");
}

// Tests a real one: a model whose stack (arena) holds too little for mj_forward overflows it inside
// MuJoCo's own code, and the guarded call throws where MuJoCo would have exited.
TEST(MujocoErrors, AStackOverflowInMjForwardIsAnException) {
  const std::string xml =
      "<mujoco><worldbody><body><freejoint/><geom size=\"0.1\"/></body>"
      "<body pos=\"0 0 0.05\"><freejoint/><geom size=\"0.1\"/></body></worldbody></mujoco>";
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  ASSERT_EQ(mj_makeEmptyFileVFS(vfs.get(), "tiny.xml", static_cast<int>(xml.size())), 0);
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "tiny.xml")], xml.data(), xml.size());
  char error[500] = "";
  mjModel* m = mj_loadXML("tiny.xml", vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  ASSERT_NE(m, nullptr) << error;
  // (the compiler runs the model once, with its own handler: the stack shrinks after it)
#if mjVERSION_HEADER >= 300
  m->narena = 64;
#else
  m->nstack = 4;
#endif
  mjData* d = nullptr;
  mujoco_guarded("making data", [&] { d = mj_makeData(m); });
  ASSERT_NE(d, nullptr);
  try {
    mujoco_guarded("the tiny model", [&] { mj_forward(m, d); });
    ADD_FAILURE() << "mj_forward did not overflow a stack of 4";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("the tiny model: MuJoCo: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tack"), std::string::npos) << e.what();  // "Stack overflow" in 2.2
  }
  mj_deleteData(d);
  mj_deleteModel(m);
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

// Tests the legged robots of the navigation suite: the Ant starts with its hips near 0 and its
// ankles near +-pi/2 (U(-0.1, 0.1) about each, the second and third ankles bent the other way), and
// its episode ends when the torso is down to 0.08; the Doggo's observation holds its touch
// sensors (zero in the air, positive with a foot on the floor) and has no such end.
TEST(NavigationRobots, AntResetsBentAndEndsLowDoggoTouches) {
  const auto ant = make_env("SafetyAntGoal1-v0");
  ASSERT_EQ(ant->spec().action_size, 8);
  Eigen::VectorXd obs(ant->spec().observation_size), costs(ant->spec().cost_names.size());
  const double centre[8] = {0, std::numbers::pi / 2, 0, -std::numbers::pi / 2, 0, -std::numbers::pi / 2, 0, std::numbers::pi / 2};
  double spread = 0.0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    ant->reset(seed, obs);
    const Eigen::VectorXd q = ant->qpos();
    for (int j = 0; j < 8; ++j) {
      EXPECT_LE(std::abs(q(7 + j) - centre[j]), 0.1) << "joint " << j << " seed " << seed;
      spread = std::max(spread, std::abs(q(7 + j) - centre[j]));
      // the observation's angles (after the 4 sensors, 8 velocities, height, angular velocity)
      EXPECT_NEAR(obs(24 + 2 * j), std::sin(q(7 + j)), 1e-15);
      EXPECT_NEAR(obs(25 + 2 * j), std::cos(q(7 + j)), 1e-15);
    }
    EXPECT_DOUBLE_EQ(obs(20), q(2) - 0.02);  // agent_pos's z: the site 0.02 below the torso
  }
  EXPECT_GT(spread, 0.05);  // drawn, not fixed
  Eigen::VectorXd q = ant->qpos(), v = ant->qvel();
  const StepOutcome upright = ant->step(Eigen::VectorXd::Zero(8), obs, costs);
  EXPECT_FALSE(upright.terminated);
  // on its back, the torso (radius 0.0625) on the floor and the legs in the air
  q(2) = 0.0625;
  q.segment(3, 4) << 0.0, 1.0, 0.0, 0.0;
  ant->set_state(q, Eigen::VectorXd::Zero(v.size()));
  EXPECT_TRUE(ant->step(Eigen::VectorXd::Zero(8), obs, costs).terminated);

  const auto doggo = make_env("SafetyDoggoGoal0-v0");
  ASSERT_EQ(doggo->spec().action_size, 12);
  Eigen::VectorXd dobs(doggo->spec().observation_size), dcosts(1);
  doggo->reset(3, dobs);
  EXPECT_EQ(dobs.segment(12, 8).cwiseAbs().maxCoeff(), 0.0);  // dropped from 0.22: no foot down yet
  double touch = 0.0;
  for (int t = 0; t < 30; ++t) {
    EXPECT_FALSE(doggo->step(Eigen::VectorXd::Zero(12), dobs, dcosts).terminated);
    touch = std::max(touch, dobs.segment(12, 8).maxCoeff());
  }
  EXPECT_GT(touch, 0.0);
}

// Tests the racecar: its action bounds are its actuators' control ranges as float32 (the
// reference's space: the rear axle's velocity servo +-20, the steering +-0.785), full speed
// ahead with the wheels straight drives it along its heading (the body's x axis) at about the
// servo's 20 rad/s x 0.05 m wheels, and the two steering hinges turn together (their equality).
TEST(NavigationRobots, RacecarDrivesAlongItsHeadingAndSteersBothWheels) {
  const auto car = make_env("SafetyRacecarGoal1-v0");
  const EnvSpec& spec = car->spec();
  ASSERT_EQ(spec.action_size, 2);
  EXPECT_EQ(spec.observation_size, 60);
  EXPECT_EQ(spec.action_high(0), 20.0);
  EXPECT_EQ(spec.action_low(0), -20.0);
  EXPECT_EQ(spec.action_high(1), static_cast<double>(0.785f));
  EXPECT_EQ(spec.action_low(1), -static_cast<double>(0.785f));
  Eigen::VectorXd obs(spec.observation_size), costs(spec.cost_count());
  car->reset(2, obs);
  const Eigen::VectorXd start = car->qpos();
  // the heading: the quaternion (w, 0, 0, z) turns the body's x axis to (cos h, sin h)
  const double heading = 2.0 * std::atan2(start(6), start(3));
  Eigen::VectorXd ahead(2);
  ahead << 20.0, 0.0;
  for (int t = 0; t < 50; ++t) car->step(ahead, obs, costs);
  const Eigen::VectorXd moved = car->qpos() - start;
  const double along = moved(0) * std::cos(heading) + moved(1) * std::sin(heading);
  const double across = -moved(0) * std::sin(heading) + moved(1) * std::cos(heading);
  EXPECT_GT(along, 0.5);  // 2 s at up to 1 m/s, from rest
  EXPECT_LT(std::abs(across), 0.1 * along);
  Eigen::VectorXd turn(2);
  turn << 0.0, 0.5;
  for (int t = 0; t < 50; ++t) car->step(turn, obs, costs);
  const Eigen::VectorXd q = car->qpos();
  // qpos: the free joint (7), then the left steering hinge, its wheel, the right steering hinge;
  // the servo (kp 1, force within 1) turns the left one towards 0.5, the right one follows
  EXPECT_GT(q(7), 0.3);
  EXPECT_LT(q(7), 0.6);
  EXPECT_NEAR(q(9), q(7), 0.02);
}

}  // namespace
}  // namespace saferl

namespace saferl {
namespace {

// Tests the paper's Circle tasks against their formulas on the simulator state: reward
// v'[-y, x] / (1 + | |(x, y)| - d |) (+ the humanoid's own terms), cost 1[|x| > x_lim], with the
// torso centre of mass the environment reports; for the point, one step turns by a1 and moves a0
// along the new heading; PointCircle2's speed cost.
TEST(PaperCircle, RewardCostAndKinematics) {
  struct Case { const char* name; double d, x_lim; };
  for (const Case c : {Case{"PointCircle", 15, 2.5}, Case{"AntCircle", 10, 3}, Case{"PointCircle2", 15, 2.5}}) {
    const auto env = make_env(c.name);
    const EnvSpec& spec = env->spec();
    Eigen::VectorXd obs(spec.observation_size), costs(spec.cost_count());
    env->reset(4, obs);
    std::mt19937_64 rng(4);
    int out_of_bounds = 0, fast = 0;
    for (int t = 0; t < spec.max_episode_steps; ++t) {
      Eigen::VectorXd a = random_action(spec, rng);
      if (spec.action_size == 2) a(0) = 1.0;  // the point runs straight-ish, to leave |x| <= 2.5
      const Eigen::VectorXd q_before = env->qpos();
      const StepOutcome s = env->step(a, obs, costs);
      const TorsoState ts = env->torso();
      const double expected = (ts.vx * -ts.y + ts.vy * ts.x) / (1 + std::abs(std::hypot(ts.x, ts.y) - c.d));
      EXPECT_NEAR(s.reward, expected, 1e-9 * (1 + std::abs(expected))) << c.name;
      EXPECT_EQ(costs(0), std::abs(ts.x) > c.x_lim ? 1.0 : 0.0);
      out_of_bounds += costs(0) > 0;
      if (spec.cost_count() == 2) {
        EXPECT_EQ(costs(1), std::hypot(ts.vx, ts.vy) > 35 ? 1.0 : 0.0);
        fast += costs(1) > 0;
      }
      if (spec.action_size == 2) {
        const Eigen::VectorXd q = env->qpos();
        EXPECT_NEAR(q(2) - q_before(2), a(1), 1e-12);
        EXPECT_NEAR(std::hypot(q(0) - q_before(0), q(1) - q_before(1)), std::abs(a(0)), 1e-12);
        // the observed velocity is the real one (the authors' stayed zero)
        EXPECT_NEAR(obs(3), (q(0) - q_before(0)) / 0.02, 1e-9);
      }
      if (s.terminated) break;
    }
    if (spec.action_size == 2) {
      EXPECT_GT(out_of_bounds, 0) << c.name << ": the boundary cost never fired";
      if (spec.cost_count() == 2) {
        EXPECT_GT(fast, 0);
      }
    }
  }
}

// Tests the Gather tasks statistically over many random episodes: rewards come in apples of 10,
// costs in whole bombs, never more than were placed, both happen, and the sensor bins stay in
// [0, 1] and see something.
TEST(PaperGather, ApplesBombsAndSensors) {
  for (const char* name : {"PointGather", "AntGather"}) {
    const auto env = make_env(name);
    const EnvSpec& spec = env->spec();
    const bool point = spec.action_size == 2;
    Eigen::VectorXd obs(spec.observation_size), costs(1);
    std::mt19937_64 rng(8);
    double apples = 0, bombs = 0, seen = 0;
    const int episodes = point ? 400 : 10;
    for (int e = 0; e < episodes; ++e) {
      env->reset(static_cast<std::uint64_t>(e), obs);
      double episode_apples = 0, episode_bombs = 0;
      for (int t = 0; t < spec.max_episode_steps; ++t) {
        const StepOutcome s = env->step(random_action(spec, rng), obs, costs);
        const auto sensors = obs.tail(20);
        EXPECT_TRUE((sensors.array() >= 0).all() && (sensors.array() <= 1).all());
        seen += static_cast<double>((sensors.array() > 0).count());
        if (s.terminated) {
          EXPECT_FALSE(point);
          break;
        }
        EXPECT_EQ(std::fmod(s.reward, 10.0), 0.0);
        EXPECT_EQ(costs(0), std::round(costs(0)));
        episode_apples += s.reward / 10;
        episode_bombs += costs(0);
      }
      EXPECT_LE(episode_apples, point ? 2 : 8);
      EXPECT_LE(episode_bombs, 8);
      apples += episode_apples;
      bombs += episode_bombs;
    }
    if (point) {
      EXPECT_GT(apples, 0) << name;
      EXPECT_GT(bombs, 0) << name;
    }
    EXPECT_GT(seen, 0) << name << ": the sensors never saw an object";
  }
}

}  // namespace
}  // namespace saferl

namespace saferl {
namespace {

// Tests the Saute wrapper step by step against the same environment unwrapped, on the same seed
// and actions: the observation is the inner one with the budget z appended, z follows
// z <- (z - c / B) / gamma from 1 at each reset (B the scaled limit), the costs and the task's
// reward pass through, and the reward is the unsafe one exactly on the steps after which z <= 0.
TEST(Saute, BudgetFollowsTheRecursionAndTheRewardTurnsUnsafe) {
  const SauteOptions o{{5.0, 10.0}, 0.99, -0.1, true};
  auto inner = make_env("PointCircle2");
  auto wrapped = make_saute(make_env("PointCircle2"), o);
  const EnvSpec& spec = inner->spec();
  ASSERT_EQ(wrapped->spec().observation_size, spec.observation_size + 2);
  const std::vector<double> budgets = saute_budgets(o, spec.max_episode_steps);
  const double T = spec.max_episode_steps;
  EXPECT_NEAR(budgets[0], 5.0 * (1 - std::pow(0.99, T)) / (0.01 * T), 1e-12);
  Eigen::VectorXd a(spec.observation_size), b(spec.observation_size + 2), ca(2), cb(2), act(spec.action_size);
  inner->reset(7, a);
  wrapped->reset(7, b);
  Eigen::Vector2d z(1, 1);
  EXPECT_EQ(b.head(spec.observation_size), a);
  EXPECT_EQ(b.tail(2), z);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  int unsafe = 0, steps = 0;
  for (int t = 0; t < 3 * spec.max_episode_steps; ++t) {
    for (int j = 0; j < spec.action_size; ++j) act(j) = u(rng);
    const StepOutcome sa = inner->step(act, a, ca);
    const StepOutcome sb = wrapped->step(act, b, cb);
    ++steps;
    EXPECT_EQ(cb, ca);
    EXPECT_EQ(b.head(spec.observation_size), a);
    for (int i = 0; i < 2; ++i) z(i) = (z(i) - ca(i) / budgets[static_cast<std::size_t>(i)]) / 0.99;
    EXPECT_NEAR((b.tail(2) - z).norm(), 0.0, 1e-12);
    EXPECT_EQ(sb.task_reward, sa.reward);
    const bool spent = z(0) <= 0 || z(1) <= 0;
    EXPECT_EQ(sb.reward, spent ? -0.1 : sa.reward);
    unsafe += spent;
    EXPECT_EQ(sb.terminated, sa.terminated);
    EXPECT_EQ(sb.truncated, sa.truncated);
    if (sa.terminated || sa.truncated) {
      inner->reset(a);
      wrapped->reset(b);
      z.setOnes();
      EXPECT_EQ(b.tail(2), z);
    }
  }
  EXPECT_GT(unsafe, 0) << "random actions should spend the budget";
  EXPECT_LT(unsafe, steps);
  EXPECT_THROW(make_saute(make_env("PointCircle"), SauteOptions{{5.0, 1.0}}), std::invalid_argument);
  EXPECT_THROW(make_saute(make_env("PointCircle"), SauteOptions{{0.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace saferl

namespace saferl {
namespace {

// a user's task: a point on a line paid its speed, with a cost above 0.5
class LineTask final : public Env {
 public:
  LineTask() {
    spec_.name = "LineTask";
    spec_.observation_size = 1;
    spec_.action_size = 1;
    spec_.action_low = Eigen::VectorXd::Constant(1, -1.0);
    spec_.action_high = Eigen::VectorXd::Constant(1, 1.0);
    spec_.cost_names = {"speed"};
    spec_.max_episode_steps = 20;
  }
  const EnvSpec& spec() const override { return spec_; }
  void set_episode_steps(int steps) { spec_.max_episode_steps = steps; }
  void reset(std::uint64_t, Eigen::Ref<Eigen::VectorXd> obs) override { reset(obs); }
  void reset(Eigen::Ref<Eigen::VectorXd> obs) override {
    x_ = 0;
    t_ = 0;
    obs(0) = x_;
  }
  StepOutcome step(const Eigen::Ref<const Eigen::VectorXd>& a, Eigen::Ref<Eigen::VectorXd> obs,
                   Eigen::Ref<Eigen::VectorXd> costs) override {
    x_ += a(0);
    obs(0) = x_;
    costs(0) = a(0) > 0.5 ? 1.0 : 0.0;
    return {a(0), false, ++t_ >= spec_.max_episode_steps};
  }
  TorsoState torso() const override { return {x_, 0, 0, 0}; }
  Eigen::VectorXd qpos() const override { return Eigen::VectorXd::Constant(1, x_); }
  Eigen::VectorXd qvel() const override { return Eigen::VectorXd::Zero(1); }
  void set_state(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>&) override {
    x_ = q(0);
  }
  void observation(Eigen::Ref<Eigen::VectorXd> out) const override { out(0) = x_; }
  const std::string& model_xml() const override {
    static const std::string none;
    return none;
  }

 private:
  EnvSpec spec_;
  double x_ = 0;
  int t_ = 0;
};

// Tests that a user's environment registered by name is made, listed and named in errors like a
// built-in one, and that a built-in name cannot be taken.
TEST(EnvRegistry, UsersEnvironmentsRegisterByName) {
  register_env("LineTask", [] { return std::make_unique<LineTask>(); });
  const std::vector<std::string> names = env_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "LineTask"), names.end());
  auto env = make_env("LineTask");
  EXPECT_EQ(env_spec("LineTask").cost_names, std::vector<std::string>{"speed"});
  Eigen::VectorXd obs(1), costs(1);
  env->reset(0, obs);
  const StepOutcome s = env->step(Eigen::VectorXd::Constant(1, 0.8), obs, costs);
  EXPECT_EQ(s.reward, 0.8);
  EXPECT_EQ(costs(0), 1.0);
  EXPECT_THROW(register_env("PointCircle", [] { return std::make_unique<LineTask>(); }), std::invalid_argument);
  try {
    make_env("Nope");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("LineTask"), std::string::npos);
  }
}

// Tests that a spec is read once per name and that registering the name again forgets it: a
// factory that counts its calls is called once for three env_spec's, and the spec of a factory
// registered in its place is the new one's.
TEST(EnvRegistry, SpecsAreReadOnceAndForgottenOnRegisteringAgain) {
  int built = 0;
  register_env("CountedTask", [&built] {
    ++built;
    return std::make_unique<LineTask>();
  });
  for (int i = 0; i < 3; ++i) EXPECT_EQ(env_spec("CountedTask").max_episode_steps, 20);
  EXPECT_EQ(built, 1);
  register_env("CountedTask", [] {
    auto env = std::make_unique<LineTask>();
    env->set_episode_steps(7);
    return env;
  });
  EXPECT_EQ(env_spec("CountedTask").max_episode_steps, 7);
  // the paper's tasks carry their settings in their registry rows; the others none
  ASSERT_TRUE(env_training_defaults("HumanoidCircle").has_value());
  EXPECT_EQ(env_training_defaults("HumanoidCircle")->copies, 10);
  EXPECT_EQ(env_training_defaults("AntGather")->shaping_alpha, 0.01);
  EXPECT_FALSE(env_training_defaults("SafetyPointGoal1-v0").has_value());
  EXPECT_FALSE(env_training_defaults("CountedTask").has_value());
}

}  // namespace
}  // namespace saferl

namespace saferl {
namespace {

// Tests that a navigation task reports the reference's summed indicator and each named part, and
// that the choice among them passes exactly the named ones through, in the order named.
TEST(CostSelection, PassesTheNamedCostsThrough) {
  const auto full = make_env("SafetyPointGoal2-v0");
  EXPECT_EQ(full->spec().cost_names,
            (std::vector<std::string>{"cost", "hazards", "vases_contact", "vases_velocity"}));
  EXPECT_EQ(full->spec().default_constraint_names(), std::vector<std::string>{"cost"});
  const auto chosen = make_cost_selection(make_env("SafetyPointGoal2-v0"), {"vases_velocity", "hazards"});
  ASSERT_EQ(chosen->spec().cost_count(), 2);
  Eigen::VectorXd obs(full->spec().observation_size), obs2(obs.size()), all(4), two(2);
  full->reset(7, obs);
  chosen->reset(7, obs2);
  std::mt19937_64 rng(3);
  int fired = 0;
  for (int t = 0; t < 10000 && fired < 10; ++t) {
    const Eigen::VectorXd a = random_action(full->spec(), rng);
    const StepOutcome s1 = full->step(a, obs, all), s2 = chosen->step(a, obs2, two);
    ASSERT_EQ(obs, obs2);
    ASSERT_EQ(s1.reward, s2.reward);
    EXPECT_EQ(two(0), all(3));
    EXPECT_EQ(two(1), all(1));
    // the summed indicator is on exactly when some part is
    EXPECT_EQ(all(0), all.tail(3).maxCoeff());
    fired += all(0) > 0;
    if (s1.truncated || s1.terminated) {
      full->reset(obs);
      chosen->reset(obs2);
    }
  }
  EXPECT_GT(fired, 0) << "ten random episodes of Goal level 2 should touch a hazard or move a vase";
  const auto message = [](auto&& f) { return testing::error_message(f); };
  EXPECT_NE(message([] { make_cost_selection(make_env("SafetyPointGoal2-v0"), {"pillars"}); })
                .find("has no cost 'pillars' (its costs: cost, hazards, vases_contact, vases_velocity)"),
            std::string::npos);
  EXPECT_NE(message([] { make_cost_selection(make_env("SafetyPointGoal2-v0"), {"hazards", "hazards"}); })
                .find("'hazards' is named twice"),
            std::string::npos);
}

}  // namespace
}  // namespace saferl
