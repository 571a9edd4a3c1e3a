// Learning-curve statistics (saferl/tools/curves.hpp) against hand computations and the
// bootstrap's known limits.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <saferl/tools/curves.hpp>

namespace saferl {
namespace {

const double nan = std::numeric_limits<double>::quiet_NaN();

// Tests the trailing moving average by hand, NaNs skipped, and a window of 1 as the identity.
TEST(Curves, MovingAverageByHand) {
  const std::vector<double> v = {1, 2, nan, 4, 10};
  const std::vector<double> m = moving_average(v, 3);
  EXPECT_DOUBLE_EQ(m[0], 1.0);
  EXPECT_DOUBLE_EQ(m[1], 1.5);
  EXPECT_DOUBLE_EQ(m[2], 1.5);       // (1 + 2) / 2: the NaN skipped
  EXPECT_DOUBLE_EQ(m[3], 3.0);       // (2 + 4) / 2
  EXPECT_DOUBLE_EQ(m[4], 7.0);       // (4 + 10) / 2
  EXPECT_TRUE(std::isnan(moving_average({nan, nan}, 2)[1]));
  EXPECT_EQ(moving_average(v, 1)[4], 10.0);
  EXPECT_THROW(moving_average(v, 0), std::invalid_argument);
}

// Tests the std band by hand, the cut to the shortest run, and an iteration without values.
TEST(Curves, StandardDeviationBandByHand) {
  BandOptions o;
  o.kind = BandKind::std_dev;
  const CurveBand b = curve_band({{1, 10, nan}, {3, 20, nan, 7}}, o);
  ASSERT_EQ(b.mean.size(), 3u);
  EXPECT_DOUBLE_EQ(b.mean[0], 2.0);
  EXPECT_DOUBLE_EQ(b.low[0], 1.0);
  EXPECT_DOUBLE_EQ(b.high[1], 20.0);
  EXPECT_TRUE(std::isnan(b.mean[2]));
}

// Tests the bootstrap interval: one run gives a zero-width band; two runs a and b give means of
// a, (a+b)/2 or b with chances 1/4, 1/2, 1/4, so the 95% interval is [a, b]; for 400 normal draws
// it is close to the normal interval mean +- 1.96 sd / sqrt(n); and it is the same every time.
TEST(Curves, BootstrapIntervalMatchesItsKnownLimits) {
  BandOptions o;
  const CurveBand one = curve_band({{5.0}}, o);
  EXPECT_EQ(one.low[0], 5.0);
  EXPECT_EQ(one.high[0], 5.0);
  const CurveBand two = curve_band({{1.0}, {3.0}}, o);
  EXPECT_DOUBLE_EQ(two.mean[0], 2.0);
  EXPECT_DOUBLE_EQ(two.low[0], 1.0);
  EXPECT_DOUBLE_EQ(two.high[0], 3.0);

  std::mt19937_64 rng(4);
  std::normal_distribution<double> normal(10.0, 2.0);
  std::vector<std::vector<double>> runs;
  double sum = 0, squares = 0;
  for (int i = 0; i < 400; ++i) {
    runs.push_back({normal(rng)});
    sum += runs.back()[0];
    squares += runs.back()[0] * runs.back()[0];
  }
  const double mean = sum / 400, sd = std::sqrt(squares / 400 - mean * mean), half = 1.96 * sd / 20.0;
  const CurveBand many = curve_band(runs, o);
  EXPECT_NEAR(many.low[0], mean - half, 0.15 * half);
  EXPECT_NEAR(many.high[0], mean + half, 0.15 * half);
  EXPECT_EQ(curve_band(runs, o).low, many.low);
  o.confidence = 1.5;
  EXPECT_THROW(curve_band(runs, o), std::invalid_argument);
  EXPECT_EQ(parse_band_kind("std"), BandKind::std_dev);
  EXPECT_THROW(parse_band_kind("sem"), std::invalid_argument);
}

// Tests the final-20% mean as scripts/summarize.py takes it: the last round(0.2 n) rows (at least
// one), empty cells skipped.
TEST(Curves, FinalShareMeanAsTheSummaryTakesIt) {
  std::vector<double> v(10);
  for (int i = 0; i < 10; ++i) v[i] = i;
  EXPECT_DOUBLE_EQ(final_share_mean(v), 8.5);  // the last 2 of 10
  v.resize(3);
  EXPECT_DOUBLE_EQ(final_share_mean(v), 2.0);  // round(0.6) = 1
  std::vector<double> twelve(12, 1.0);  // round(2.4) = 2
  twelve[11] = 3.0;
  twelve[10] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_DOUBLE_EQ(final_share_mean(twelve), 3.0);  // the NaN of the last 2 skipped
  EXPECT_TRUE(std::isnan(final_share_mean({})));
}

}  // namespace
}  // namespace saferl
