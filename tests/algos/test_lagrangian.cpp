// The Lagrange multipliers (lagrangian.hpp) against closed forms: Adam's dual step, and the PID
// controller's response to a step in cost.

#include <gtest/gtest.h>

#include <cmath>

#include <saferl/algos/lagrangian.hpp>

namespace saferl {
namespace {

// Tests the dual ascent: Adam's first step has the size of its learning rate whatever the
// violation's size (bias-corrected moments), in its direction; a satisfied constraint's
// multiplier falls and stops at 0; the state round-trips.
TEST(LagrangeMultiplier, AdamAscentMovesTowardTheViolationAndStaysNonNegative) {
  LagrangeMultiplier lag(2, 0.001, 0.035);
  const Eigen::Vector2d limits(25, 10);
  const Eigen::VectorXd first = lag.update(Eigen::Vector2d(125, 9), limits);  // violated by 100, met by 1
  EXPECT_NEAR(first(0), 0.001 + 0.035, 1e-9);
  EXPECT_DOUBLE_EQ(first(1), 0.0);  // 0.001 - 0.035 projected
  LagrangeMultiplier copy(2, 0.5, 0.035);  // the rate is the config's; the rest is state
  copy.set_state(lag.state());
  for (int k = 0; k < 20; ++k) {
    lag.update(Eigen::Vector2d(30, 5), limits);
    copy.update(Eigen::Vector2d(30, 5), limits);
  }
  EXPECT_EQ(lag.value(), copy.value());
  EXPECT_GT(lag.value()(0), first(0) + 0.2);  // steady violation: it keeps rising
  EXPECT_EQ(lag.value()(1), 0.0);
  EXPECT_THROW(copy.set_state(Eigen::VectorXd::Zero(2)), std::invalid_argument);
}

// Tests the PID multiplier's response to a step in cost (J = d + Delta from the first update on):
// with K_D = 0 it is K_P Delta (1 - a_p^k) + K_I Delta k (the averaged proportional term and the
// integral); with K_P = K_I = 0 the derivative term is C_k - C_(k-delay), C_k = J (1 - a_d^k), which
// rises with the cost and vanishes once the average has settled.
TEST(PidLagrangian, StepResponseMatchesTheClosedForm) {
  const double d = 25, delta = 8;
  PidOptions o;
  o.kp = 0.3;
  o.ki = 0.02;
  o.kd = 0.0;
  o.p_average = 0.9;
  PidLagrangeMultiplier pi(1, o);
  for (int k = 1; k <= 40; ++k) {
    const double lambda = pi.update(Eigen::VectorXd::Constant(1, d + delta), Eigen::VectorXd::Constant(1, d))(0);
    EXPECT_NEAR(lambda, o.kp * delta * (1 - std::pow(o.p_average, k)) + o.ki * delta * k, 1e-12) << "k = " << k;
  }
  // the integral winds down but never below 0 when the cost falls under the limit
  for (int k = 0; k < 100; ++k) pi.update(Eigen::VectorXd::Constant(1, d - 50), Eigen::VectorXd::Constant(1, d));
  EXPECT_EQ(pi.value()(0), 0.0);

  PidOptions od;
  od.kp = od.ki = 0.0;
  od.kd = 1.0;
  od.delay = 5;
  od.d_average = 0.8;
  PidLagrangeMultiplier dd(1, od);
  const double J = d + delta;
  const auto average = [&](int k) { return k <= 0 ? 0.0 : J * (1 - std::pow(od.d_average, k)); };
  for (int k = 1; k <= 60; ++k) {
    const double lambda = dd.update(Eigen::VectorXd::Constant(1, J), Eigen::VectorXd::Constant(1, d))(0);
    EXPECT_NEAR(lambda, average(k) - average(k - od.delay), 1e-9) << "k = " << k;
  }
  EXPECT_LT(dd.value()(0), 1e-3);  // settled
  // and the state, delay line included, round-trips
  PidLagrangeMultiplier copy(1, od);
  copy.set_state(dd.state());
  for (double cost : {10.0, 40.0, 80.0, 20.0}) {
    dd.update(Eigen::VectorXd::Constant(1, cost), Eigen::VectorXd::Constant(1, d));
    copy.update(Eigen::VectorXd::Constant(1, cost), Eigen::VectorXd::Constant(1, d));
    EXPECT_EQ(dd.value(), copy.value());
  }
}

}  // namespace
}  // namespace saferl
