// The registry of algorithms: entries are checked, every algorithm's keys reach the config (and
// only its own), the docs' table is the registry's, and every registered algorithm trains on two
// constraints and resumes exactly. The tests below that loop over algorithms() cover an algorithm
// added later without a line changed.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <saferl/algos/algorithm.hpp>
#include <saferl/config/config.hpp>
#include <saferl/io/files.hpp>
#include <saferl/train/trainer.hpp>

#include "../temp_dir.hpp"

namespace saferl {
namespace {
namespace fs = std::filesystem;

std::string message(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

AlgorithmEntry entry(std::string name, std::vector<AlgorithmParameter> parameters) {
  return {std::move(name), "t", "r", true, std::move(parameters), [](const AlgorithmContext&) { return nullptr; }};
}

// Tests that the registry refuses what would make the config ambiguous.
TEST(Registry, RefusesTwoNamesAConflictingSharedKeyAndADefaultOutOfRange) {
  const auto a = number_parameter("k", 1.0, 0.0, 2.0, "h");
  EXPECT_NE(message([&] { check_registry({entry("x", {a}), entry("x", {})}); }).find("'x' is empty or taken twice"),
            std::string::npos);
  EXPECT_EQ(message([&] { check_registry({entry("x", {a}), entry("y", {a})}); }), "(no exception)");  // shared alike
  // each algorithm its own default of a shared key, but one range, kind and meaning
  const auto b = number_parameter("k", 1.5, 0.0, 2.0, "h");
  EXPECT_EQ(message([&] { check_registry({entry("x", {a}), entry("y", {b})}); }), "(no exception)");
  const auto c = number_parameter("k", 1.0, 0.0, 3.0, "h");
  EXPECT_NE(message([&] { check_registry({entry("x", {a}), entry("y", {c})}); }).find("declared otherwise"),
            std::string::npos);
  EXPECT_NE(message([&] { check_registry({entry("x", {number_parameter("k", 3.0, 0.0, 2.0, "h")})}); })
                .find("default is outside its range"),
            std::string::npos);
  auto aliased = number_parameter("j", 1.0, 0.0, 2.0, "h");
  aliased.aliases = {"k"};
  EXPECT_NE(message([&] { check_registry({entry("x", {a, aliased})}); }).find("taken by"), std::string::npos);
  EXPECT_NO_THROW(check_registry(algorithms()));
}

// Tests that each algorithm's keys are written to config.yaml for it and for no other, read back
// to the same config, and that another algorithm's key set away from its default is refused.
TEST(Registry, EveryAlgorithmsKeysReachTheConfigAndOnlyItsOwn) {
  for (const AlgorithmEntry& a : algorithms()) {
    TrainConfig c = default_config("PointCircle");
    apply_assignment(c, "algo=" + a.name);
    const std::string yaml = to_yaml(c);
    for (const AlgorithmParameter& p : algorithm_parameters()) {
      const bool written = yaml.find("\n" + p.key + ":") != std::string::npos;
      EXPECT_EQ(written, a.declares(p.key)) << a.name << " / " << p.key;
      if (a.declares(p.key)) continue;
      TrainConfig other = c;
      const std::string value = p.kind == AlgorithmParameter::Kind::choice    ? p.choices.back()
                                : p.kind == AlgorithmParameter::Kind::integer ? std::to_string(static_cast<long long>(p.high))
                                                                              : [&] {
                                                                                  std::ostringstream t;
                                                                                  t.precision(17);
                                                                                  t << p.low;
                                                                                  return t.str();
                                                                                }();
      apply_value(other, p.key, value, "--set");
      if (other.parameter(p.key) == p.value) continue;  // the value is the default: accepted
      EXPECT_NE(message([&] { validate(other); }).find(p.key + ": a setting of"), std::string::npos) << a.name;
    }
    TrainConfig back = default_config("PointCircle");
    apply_yaml(back, yaml, "roundtrip");
    EXPECT_EQ(to_yaml(back), yaml) << a.name;
  }
  // an older name reads into the new key
  TrainConfig fpo = default_config("PointCircle");
  apply_yaml(fpo, "algo: fpo\nfpo_lambda: 5\n", "old.yaml");
  EXPECT_EQ(fpo.parameter("fpo_penalty"), 5.0);
  EXPECT_NE(message([&] { apply_yaml(fpo, "fpo_lambda: 5\nfpo_penalty: 5\n", "both.yaml"); }).find("appears twice"),
            std::string::npos);
}

// Tests an algorithm's own default of a shared key (CUP's KL target 0.01, PPO's 0.02): the config
// reads it for the run's algorithm, writes it to config.yaml, a set value wins, resume reads it
// back, and the docs name both.
TEST(Registry, AnAlgorithmsOwnDefaultOfASharedKey) {
  EXPECT_EQ(find_algorithm("cup").default_of("policy_target_kl"), 0.01);
  EXPECT_EQ(find_algorithm("ppo").default_of("policy_target_kl"), 0.02);
  EXPECT_NE(message([] { find_algorithm("cpo").default_of("policy_target_kl"); }).find("does not declare"),
            std::string::npos);
  TrainConfig c = default_config("SafetyHalfCheetahVelocity-v1");
  apply_assignment(c, "algo=ppo");
  EXPECT_EQ(c.parameter("policy_target_kl"), 0.02);
  apply_assignment(c, "algo=cup");
  EXPECT_EQ(c.parameter("policy_target_kl"), 0.01);
  EXPECT_NE(to_yaml(c).find("\npolicy_target_kl: 0.01\n"), std::string::npos) << to_yaml(c);
  TrainConfig back = default_config("SafetyHalfCheetahVelocity-v1");
  apply_yaml(back, to_yaml(c), "config.yaml");
  EXPECT_EQ(back.parameter("policy_target_kl"), 0.01);
  EXPECT_NO_THROW(validate(back));
  apply_assignment(c, "policy_target_kl=0.02");
  EXPECT_EQ(c.parameter("policy_target_kl"), 0.02);
  // set for an algorithm that does not read it: refused unless it is the first declaration's
  TrainConfig trpo = default_config("SafetyHalfCheetahVelocity-v1");
  apply_assignment(trpo, "algo=trpo");
  apply_assignment(trpo, "policy_target_kl=0.01");
  EXPECT_NE(message([&] { validate(trpo); }).find("policy_target_kl: a setting of"), std::string::npos);
  EXPECT_NE(algorithms_markdown().find("default 0.02 (cup: 0.01)"), std::string::npos);
}

// Tests that docs/algorithms.md holds the registry's table as saferl algos --markdown prints it.
TEST(Registry, TheDocsTableIsTheRegistrys) {
  const std::string doc = read_file(SAFERL_SOURCE_DIR "/docs/algorithms.md");
  EXPECT_NE(doc.find(algorithms_markdown()), std::string::npos)
      << "docs/algorithms.md is out of date: paste the output of saferl algos --markdown into it";
}

// progress.csv's rows without the columns of wall time (time_*, steps_per_second)
std::vector<std::string> progress_rows(const std::string& dir) {
  std::istringstream in(read_file((fs::path(dir) / "progress.csv").string()));
  const auto split = [](const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream ls(line);
    for (std::string f; std::getline(ls, f, ',');) fields.push_back(f);
    return fields;
  };
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = split(line);
    std::string kept;
    for (std::size_t i = 0; i < fields.size(); ++i)
      if (header.at(i).rfind("time_", 0) != 0 && header.at(i) != "steps_per_second") kept += header[i] + "=" + fields[i] + ",";
    rows.push_back(kept);
  }
  return rows;
}

// Tests every registered algorithm on the two-constraint PointCircle2 (one constraint where its
// paper has one, after the two are refused): it trains (finite rows),
// and a run of 4 iterations stopped after 2 and resumed gives the rows of an uninterrupted run, so
// whatever state the algorithm carries (multipliers, optimiser moments) is in its checkpoint. The
// second half runs on 2 threads (the fits side by side, the update's passes in chunks) and the
// uninterrupted run on one: the rows do not depend on the thread count either.
TEST(Registry, EveryAlgorithmTrainsOnTwoConstraintsAndResumesExactly) {
  for (const AlgorithmEntry& a : algorithms()) {
    TrainConfig c = default_config("PointCircle2");
    if (a.max_constraints == 1) {
      // refused by name on two constraints, then tested on one
      TrainConfig two = c;
      apply_assignment(two, "algo=" + a.name);
      EXPECT_NE(message([&] { validate(two); }).find(a.name + " handles 1 constraint(s)"), std::string::npos);
      c = default_config("PointCircle");
    }
    apply_assignment(c, "algo=" + a.name);
    c.iterations = 4;
    c.batch_size = 1200;
    c.envs = 4;
    c.threads = 1;
    c.checkpoint_every = 2;
    if (a.declares("policy_epochs")) apply_assignment(c, "policy_epochs=3");
    const std::string straight = testing::temp_dir("reg-" + a.name + "-straight"),
                      stopped = testing::temp_dir("reg-" + a.name + "-stopped");
    Trainer(c, straight).run(nullptr);
    {
      Trainer first_half(c, stopped);
      first_half.iterate(nullptr);
      first_half.iterate(nullptr);  // checkpointed (checkpoint_every 2), then the process "stops"
    }
    Trainer::resume(stopped, {{"test", "threads", "2"}})->run(nullptr);
    const auto x = progress_rows(straight), y = progress_rows(stopped);
    ASSERT_EQ(x.size(), 4u) << a.name;
    EXPECT_EQ(x, y) << a.name;
    EXPECT_EQ(x.back().find("nan"), std::string::npos) << a.name << ": " << x.back();
    fs::remove_all(straight);
    fs::remove_all(stopped);
  }
}

}  // namespace
}  // namespace saferl
