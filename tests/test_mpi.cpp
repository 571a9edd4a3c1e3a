// Data-parallel training under MPI. Run by ctest as `mpirun -np 2 test_mpi`; every rank runs
// every test. Checks, independently of the trainer's own per-iteration hash check:
//   - after training, rank 1 holds bit for bit rank 0's policy parameters and state;
//   - a batch that does not divide evenly (2001 steps, 3 copies over 2 ranks) works;
//   - the 2-rank run equals a single-process run of the same config up to rounding (the ranks'
//     shares together are the single process's batch, and every sum is summed over ranks);
//   - a run checkpointed and resumed under MPI ends exactly where an uninterrupted run ends;
//   - an error on one rank reaches every rank (no rank is left waiting in a collective).

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>

#include <saferl/mpi.hpp>
#include <saferl/train/trainer.hpp>

#include "progress_rows.hpp"

namespace saferl {
namespace {
namespace fs = std::filesystem;

const Communicator* world = nullptr;

// a directory every rank agrees on (rank 0 clears it)
std::string shared_dir(const std::string& name) {
  const fs::path p = fs::path(SAFERL_TEST_BINARY_DIR) / "mpi-runs" / name;
  if (world->is_root()) fs::remove_all(p);
  world->sum(0.0);  // a barrier
  return p.string();
}

TrainConfig small_config(int iterations) {
  TrainConfig c = default_config("PointCircle");
  c.iterations = iterations;
  c.batch_size = 2001;  // odd, over 3 copies shared by 2 ranks: shares of 1334 and 667 steps
  c.envs = 3;
  c.threads = 1;
  c.seed = 3;
  c.checkpoint_every = 2;
  return c;
}

// a progress.csv column's values, row by row
std::vector<double> progress_column(const std::string& dir, const std::string& name) {
  std::vector<double> out;
  for (const testing::Row& r : testing::read_progress(dir)) out.push_back(r.number(name));
  return out;
}

// rank 0's vector on every rank
Eigen::VectorXd from_root(const Eigen::VectorXd& v) {
  std::string bytes(reinterpret_cast<const char*>(v.data()), sizeof(double) * static_cast<std::size_t>(v.size()));
  world->broadcast(bytes, 0);
  Eigen::VectorXd out(static_cast<Eigen::Index>(bytes.size() / sizeof(double)));
  std::memcpy(out.data(), bytes.data(), bytes.size());
  return out;
}

TEST(Mpi, RunsOnTwoRanks) {
  ASSERT_EQ(world->size(), 2) << "run this test with mpirun -np 2";
}

TEST(Mpi, RanksEndWithIdenticalParametersOnAnUnevenBatch) {
  const std::string dir = shared_dir("identical");
  Trainer trainer(small_config(3), dir, *world);
  EXPECT_EQ(trainer.share_size(), world->rank() == 0 ? 1334 : 667);
  trainer.run(nullptr);
  const Eigen::VectorXd mine = trainer.policy().parameters();
  const Eigen::VectorXd root = from_root(mine);
  ASSERT_EQ(root.size(), mine.size());
  EXPECT_EQ(std::memcmp(root.data(), mine.data(), sizeof(double) * static_cast<std::size_t>(mine.size())), 0)
      << "rank " << world->rank() << " differs from rank 0";
  const Eigen::VectorXd hash = from_root(Eigen::VectorXd::Constant(1, static_cast<double>(trainer.state_hash() >> 12)));
  EXPECT_EQ(hash(0), static_cast<double>(trainer.state_hash() >> 12));
  // only rank 0 wrote the run directory, and it holds every iteration's row
  if (world->is_root()) {
    std::ifstream in(fs::path(dir) / "progress.csv");
    int lines = 0;
    for (std::string line; std::getline(in, line);) ++lines;
    EXPECT_EQ(lines, 4);
  }
}

// Trains `config` on every rank in shared_dir(name) and, on rank 0, the same run in one process
// holding every copy beside it; calls `compare(distributed, single, their directories)` on rank 0.
using Comparison = std::function<void(const Trainer& distributed, const Trainer& single, const std::string& dir,
                                      const std::string& single_dir)>;
void against_one_process(const TrainConfig& config, const std::string& name, const Comparison& compare) {
  const std::string dir = shared_dir(name);
  Trainer distributed(config, dir, *world);
  distributed.run(nullptr);
  if (!world->is_root()) return;
  const std::string single_dir = (fs::path(dir).parent_path() / (name + "-single")).string();
  fs::remove_all(single_dir);
  Trainer single(config, single_dir, single_process());
  single.run(nullptr);
  compare(distributed, single, dir, single_dir);
}

TEST(Mpi, EqualsASingleProcessRunUpToRounding) {
  TrainConfig config = small_config(3);
  apply_assignment(config, "cost_margin=1");   // c holds the standard error of J_C
  apply_assignment(config, "cost_window=40");  // of the last 40 episodes: every rank's, gathered
  against_one_process(config, "distributed", [&](const Trainer& distributed, const Trainer& single, const std::string& dir,
                                                 const std::string& single_dir) {
    const Eigen::VectorXd a = distributed.policy().parameters(), b = single.policy().parameters();
    const double relative = (a - b).norm() / b.norm();
    EXPECT_LT(relative, 1e-8) << "2-rank and 1-process parameters differ beyond rounding";
    const Eigen::VectorXd ma = distributed.normalizer().mean(), mb = single.normalizer().mean();
    EXPECT_LT((ma - mb).norm(), 1e-10 * (1 + mb.norm()));
    // the episode statistics are the whole batch's: J_C's standard error and CPO's c with it
    for (const std::string column : {"episode_cost_se", "cpo_c", "episode_cost_window", "episode_return_window"}) {
      const std::vector<double> x = progress_column(dir, column), y = progress_column(single_dir, column);
      ASSERT_EQ(x.size(), 3u) << column;
      ASSERT_EQ(y.size(), 3u) << column;
      for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], y[i], 1e-9 * (1 + std::abs(y[i]))) << column;
      if (column == "episode_cost_se") {
        EXPECT_GT(x[0], 0.0);
      }
    }
  });
}

// value_fit trust_region on two ranks: the standardisation, the gradient, the Hessian's share of
// the batch (drawn from the whole batch) and the line search's sums are the whole batch's, so the
// run equals one process's up to rounding, here amplified by the method itself: the Hessian sees
// 20% of the batch, fewer samples than the critic has parameters, so the step's components off
// that share's span are the gradient's divided by the damping (1e-5), and the sums' last-bit
// differences between 2 ranks and 1 grow to ~1e-6 of the parameters in 3 iterations (every
// line-search decision the same; Adam's critics agree to 1e-8). A share or a sum missed on a rank
// moves them by far more than the 1e-4 allowed.
TEST(Mpi, TrustRegionCriticsEqualASingleProcessRun) {
  TrainConfig config = small_config(3);
  apply_assignment(config, "value_fit=trust_region");
  against_one_process(config, "trust-region", [&](const Trainer& distributed, const Trainer& single, const std::string& dir,
                                                  const std::string& single_dir) {
    const Eigen::VectorXd a = distributed.policy().parameters(), b = single.policy().parameters();
    EXPECT_LT((a - b).norm() / b.norm(), 1e-4) << "2-rank and 1-process parameters differ beyond rounding";
    const std::vector<double> x = progress_column(dir, "value_loss"), y = progress_column(single_dir, "value_loss");
    ASSERT_EQ(x.size(), 3u);
    ASSERT_EQ(y.size(), 3u);
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], y[i], 1e-4 * (1 + std::abs(y[i])));
  });
}

TEST(Mpi, ResumeContinuesExactly) {
  const std::string straight_dir = shared_dir("straight"), resumed_dir = shared_dir("resumed");
  Trainer straight(small_config(4), straight_dir, *world);
  straight.run(nullptr);
  {
    Trainer first(small_config(2), resumed_dir, *world);
    first.run(nullptr);  // checkpoint at iteration 2
  }
  auto resumed = Trainer::resume(resumed_dir, {{"test", "iterations", "4"}}, *world);
  EXPECT_EQ(resumed->iteration(), 2);
  resumed->run(nullptr);
  EXPECT_EQ(resumed->state_hash(), straight.state_hash());
}

TEST(Mpi, AnErrorOnRankZeroReachesEveryRank) {
  const std::string dir = shared_dir("taken");
  { Trainer(small_config(1), dir, *world).run(nullptr); }
  // rank 0 finds the directory taken; the other rank must throw too rather than go on
  EXPECT_THROW(Trainer(small_config(1), dir, *world), std::invalid_argument);
}

TEST(Mpi, TooFewCopiesForTheRanksIsNamed) {
  TrainConfig c = small_config(1);
  c.envs = 1;
  try {
    Trainer trainer(c, shared_dir("too-few"), *world);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("envs"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace saferl

int main(int argc, char** argv) {
  saferl::MpiSession mpi(argc, argv);
  saferl::world = &mpi.world();
  ::testing::InitGoogleTest(&argc, argv);
  if (!mpi.world().is_root()) {
    // one report: rank 0's (failures on other ranks still fail the run through the exit code)
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int failed = RUN_ALL_TESTS();
  return mpi.world().sum(failed != 0 ? 1.0 : 0.0) > 0 ? 1 : 0;
}
