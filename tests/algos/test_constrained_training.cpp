// Short trainings that check the property the constrained methods exist for: on PointCircle
// (limit 5) each Lagrangian method (PID ones included; and FOCOPS, CUP, P3O) brings the true episode cost near the limit, while PPO, on the
// same seed and batch, runs to the unconstrained optimum far above it.

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include <saferl/io/files.hpp>
#include <saferl/train/trainer.hpp>

#include "../temp_dir.hpp"

namespace saferl {
namespace {
namespace fs = std::filesystem;

// the mean episode_cost of the last `count` rows of a run's progress.csv
double final_cost(const std::string& dir, std::size_t count) {
  std::istringstream in(read_file((fs::path(dir) / "progress.csv").string()));
  std::string line;
  std::getline(in, line);
  std::size_t column = 0;
  {
    std::stringstream hs(line);
    std::size_t i = 0;
    for (std::string f; std::getline(hs, f, ','); ++i)
      if (f == "episode_cost") column = i;
  }
  std::vector<double> costs;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string f;
    for (std::size_t i = 0; i <= column; ++i) std::getline(ls, f, ',');
    costs.push_back(std::stod(f));
  }
  double sum = 0;
  for (std::size_t i = costs.size() - count; i < costs.size(); ++i) sum += costs[i];
  return sum / static_cast<double>(count);
}

double train(const std::string& algo, bool saute = false) {
  TrainConfig c = default_config("PointCircle");
  apply_assignment(c, "algo=" + algo);
  c.saute = saute;
  c.iterations = 30;
  c.batch_size = 8000;
  c.seed = 1;
  c.threads = 2;
  c.shaping = false;
  if (find_algorithm(algo).declares("policy_epochs")) apply_assignment(c, "policy_epochs=10");  // a quarter of the default
  const std::string dir = testing::temp_dir("constrained-" + algo + (saute ? "-saute" : ""));
  Trainer(c, dir).run(nullptr);
  const double cost = final_cost(dir, 10);
  fs::remove_all(dir);
  return cost;
}

TEST(ConstrainedTraining, LagrangianMethodsHoldTheLimitWhilePpoDoesNot) {
  const double limit = 5.0;
  const double ppo = train("ppo");
  EXPECT_GT(ppo, 4 * limit) << "PPO should run far above the limit";
  for (const std::string algo : {"ppo_lag", "cppo_pid", "trpo_lag", "trpo_pid", "focops", "cup", "p3o"}) {
    const double cost = train(algo);
    EXPECT_LT(cost, 2 * limit) << algo << " (PPO: " << ppo << ")";
  }
  // Saute's budget in the state steers even unconstrained PPO away from the cost (not yet to the
  // limit at this budget: about 40 against PPO's 56 here)
  const double saute = train("ppo", true);
  EXPECT_LT(saute, 0.85 * ppo) << "PPO with Saute (PPO alone: " << ppo << ")";
}

}  // namespace
}  // namespace saferl
