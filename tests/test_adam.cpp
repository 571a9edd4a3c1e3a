#include <gtest/gtest.h>

#include <cmath>

#include <saferl/nn/adam.hpp>

namespace saferl {
namespace {

// Tests the first two Adam steps against the update rule computed by hand.
TEST(Adam, FirstStepsMatchTheUpdateRule) {
  Adam adam(2, AdamOptions{0.1, 0.9, 0.999, 1e-8});
  Eigen::VectorXd x(2);
  x << 1.0, -2.0;
  Eigen::VectorXd g1(2), g2(2);
  g1 << 0.5, -4.0;
  g2 << -1.0, 2.0;
  adam.step(x, g1);
  // step 1: m_hat = g, v_hat = g^2, update = lr * g / (|g| + eps)
  EXPECT_NEAR(x(0), 1.0 - 0.1 * 0.5 / (0.5 + 1e-8), 1e-12);
  EXPECT_NEAR(x(1), -2.0 + 0.1 * 4.0 / (4.0 + 1e-8), 1e-12);
  const Eigen::VectorXd before = x;
  adam.step(x, g2);
  for (int i = 0; i < 2; ++i) {
    const double m = 0.9 * (0.1 * g1(i)) + 0.1 * g2(i);
    const double v = 0.999 * (0.001 * g1(i) * g1(i)) + 0.001 * g2(i) * g2(i);
    const double m_hat = m / (1 - 0.81), v_hat = v / (1 - 0.999 * 0.999);
    EXPECT_NEAR(x(i), before(i) - 0.1 * m_hat / (std::sqrt(v_hat) + 1e-8), 1e-12);
  }
  EXPECT_EQ(adam.step_count(), 2);
}

// Tests that Adam minimises an ill-conditioned quadratic, and that restoring its state resumes
// exactly (the same iterates as an uninterrupted run).
TEST(Adam, MinimisesQuadraticAndResumesExactly) {
  const Eigen::Vector3d scale(1.0, 10.0, 100.0);
  const Eigen::Vector3d target(1.0, -1.0, 0.5);
  auto grad = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return scale.cwiseProduct(x - target);
  };
  Adam a(3, AdamOptions{0.05});
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
  for (int k = 0; k < 2000; ++k) a.step(x, grad(x));
  EXPECT_LE((x - target).norm(), 1e-3);

  Adam full(3), first(3);
  Eigen::VectorXd xf = Eigen::VectorXd::Zero(3), xs = xf;
  for (int k = 0; k < 10; ++k) { full.step(xf, grad(xf)); first.step(xs, grad(xs)); }
  Adam resumed(3);
  resumed.set_state(first.first_moment(), first.second_moment(), first.step_count());
  for (int k = 0; k < 10; ++k) { full.step(xf, grad(xf)); resumed.step(xs, grad(xs)); }
  EXPECT_EQ(xf, xs);
  EXPECT_THROW(Adam(3, AdamOptions{0.0}), std::invalid_argument);
  EXPECT_THROW(resumed.set_state(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(3), 0),
               std::invalid_argument);
}

}  // namespace
}  // namespace saferl
