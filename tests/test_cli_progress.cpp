// The command line's progress displays (apps/saferl/progress_bar.hpp): a sweep's remaining time
// against a schedule worked by hand, and its status lines.

#include <gtest/gtest.h>

#include <cmath>

#include "progress_bar.hpp"

namespace saferl::cli {
namespace {

using State = SweepRun::State;

// Tests the sweep's estimate on a schedule worked by hand: two slots; A at 10 s/it with 10 of 20
// iterations left (100 s), B at 5 s/it with 5 left (25 s); C queued (10 iterations) at the mean
// pace 7.5 s/it takes 75 s in B's slot once B is done: 25 + 75 = 100 s, as A. A resumed run's
// pace counts only the iterations done since the sweep started it.
TEST(SweepProgress, RemainingTimeFollowsTheSchedule) {
  std::vector<SweepRun> runs = {{"A", State::running, 0, 10, 20, 100.0},
                                {"B", State::running, 0, 5, 10, 25.0},
                                {"C", State::queued, 0, 0, 10, 0.0},
                                {"D", State::finished, 0, 10, 10, 0.0}};
  EXPECT_DOUBLE_EQ(sweep_remaining_seconds(runs, 2), 100.0);
  runs[2].target = 20;  // C: 150 s after B's 25
  EXPECT_DOUBLE_EQ(sweep_remaining_seconds(runs, 2), 175.0);
  EXPECT_DOUBLE_EQ(sweep_remaining_seconds(runs, 3), 150.0);  // a free slot takes C at once
  runs[1].start = 4;  // B resumed at 4: 1 iteration in 25 s, 125 s left; mean 17.5 s/it
  EXPECT_DOUBLE_EQ(sweep_remaining_seconds(runs, 2), 100.0 + 17.5 * 20);
  // no pace yet: unknown
  const std::vector<SweepRun> fresh = {{"A", State::running, 3, 3, 20, 5.0}, {"B", State::queued, 0, 0, 5, 0.0}};
  EXPECT_TRUE(std::isnan(sweep_remaining_seconds(fresh, 2)));
}

// Tests the status block: a line per running run with its iterations, pace and time left, then
// the counts and the estimate ("?" while unknown), cut to the width.
TEST(SweepProgress, StatusLinesNameEachRunningRun) {
  const std::vector<SweepRun> runs = {{"cpo-seed0", State::running, 0, 10, 20, 100.0},
                                      {"trpo-seed0", State::queued, 0, 0, 20, 0.0},
                                      {"pdo-seed0", State::failed, 0, 2, 20, 0.0}};
  const std::vector<std::string> lines = sweep_status(runs, 1, 0);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[0].find("cpo-seed0"), std::string::npos);
  EXPECT_NE(lines[0].find("10/20 it  10.0 s/it  1:40 left"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[1], "  1 running, 1 queued, 0 finished, 1 failed; the sweep: 5:00 left (estimate)");
  EXPECT_EQ(sweep_status(runs, 1, 21)[1].size(), 20u);
  const std::vector<SweepRun> unknown = {{"a", State::running, 0, 0, 5, 1.0}};
  EXPECT_NE(sweep_status(unknown, 1, 0)[1].find("the sweep: ? left"), std::string::npos);
}

}  // namespace
}  // namespace saferl::cli
