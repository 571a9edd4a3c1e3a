#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <saferl/core/line_search.hpp>

namespace saferl {
namespace {

// Tests that the fractions tried are ratio^k from the full step, in order, and that the first
// acceptable candidate is returned with its fraction.
TEST(LineSearch, TriesGeometricFractionsAndReturnsFirstAccepted) {
  const Eigen::VectorXd theta = Eigen::VectorXd::Constant(2, 1.0);
  const Eigen::VectorXd step = Eigen::VectorXd::Constant(2, 2.0);
  std::vector<double> seen;
  // accept once the candidate's first coordinate is at most 2.1 (fraction <= 0.55)
  const LineSearchAcceptance accept = [&](const Eigen::VectorXd& cand, double fraction) {
    seen.push_back(fraction);
    EXPECT_NEAR(cand(0), 1.0 + 2.0 * fraction, 1e-15);
    return cand(0) <= 2.1;
  };
  Eigen::VectorXd out;
  const LineSearchResult res = backtracking_line_search(theta, step, accept, out, {0.8, 15});
  ASSERT_TRUE(res.accepted);
  ASSERT_EQ(seen.size(), 4u);  // 1, 0.8, 0.64, 0.512
  for (std::size_t k = 0; k < seen.size(); ++k)
    EXPECT_DOUBLE_EQ(seen[k], std::pow(0.8, static_cast<double>(k)));
  EXPECT_DOUBLE_EQ(res.fraction, 0.512);
  EXPECT_EQ(res.steps_tried, 4);
  EXPECT_NEAR(out(1), 1.0 + 2.0 * 0.512, 1e-15);
}

// Tests that when every fraction is rejected the result says so and theta_k is kept exactly,
// whatever the last candidate was (never the smallest rejected step).
TEST(LineSearch, RejectionKeepsThetaK) {
  const Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(4, -1.0, 1.0);
  const Eigen::VectorXd step = Eigen::VectorXd::Ones(4);
  int calls = 0;
  Eigen::VectorXd out = Eigen::VectorXd::Constant(4, 99.0);
  const LineSearchResult res = backtracking_line_search(
      theta, step, [&](const Eigen::VectorXd&, double) { ++calls; return false; }, out, {0.5, 7});
  EXPECT_FALSE(res.accepted);
  EXPECT_EQ(res.fraction, 0.0);
  EXPECT_EQ(calls, 7);
  EXPECT_EQ(res.steps_tried, 7);
  EXPECT_EQ(out, theta);
}

// Tests that a non-finite step is rejected without being evaluated, and bad options refused.
TEST(LineSearch, NonFiniteStepAndBadOptions) {
  const Eigen::VectorXd theta = Eigen::VectorXd::Zero(3);
  Eigen::VectorXd step = Eigen::VectorXd::Ones(3);
  step(1) = NAN;
  Eigen::VectorXd out;
  bool called = false;
  const auto accept = [&](const Eigen::VectorXd&, double) { called = true; return true; };
  const LineSearchResult res = backtracking_line_search(theta, step, accept, out);
  EXPECT_FALSE(res.accepted);
  EXPECT_FALSE(called);
  EXPECT_EQ(out, theta);
  EXPECT_THROW(backtracking_line_search(theta, Eigen::VectorXd::Ones(3), accept, out, {1.0, 5}),
               std::invalid_argument);
  EXPECT_THROW(backtracking_line_search(theta, Eigen::VectorXd::Ones(3), accept, out, {0.5, 0}),
               std::invalid_argument);
  EXPECT_THROW(backtracking_line_search(theta, Eigen::VectorXd::Ones(2), accept, out),
               std::invalid_argument);
}

}  // namespace
}  // namespace saferl
