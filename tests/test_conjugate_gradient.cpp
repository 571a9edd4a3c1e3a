#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include <saferl/core/conjugate_gradient.hpp>

namespace saferl {
namespace {

Eigen::MatrixXd random_spd(std::mt19937_64& rng, Eigen::Index n, double conditioning) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd a(n, n);
  for (Eigen::Index k = 0; k < a.size(); ++k) a.data()[k] = normal(rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  const Eigen::MatrixXd Q = qr.householderQ();
  Eigen::VectorXd eig = Eigen::VectorXd::LinSpaced(n, 0.0, std::log(conditioning)).array().exp();
  return Q * eig.asDiagonal() * Q.transpose();
}

// Tests that CG with n iterations solves an n x n SPD system to rounding, the residual it
// reports is the true residual, and the operator is only seen through products.
TEST(ConjugateGradient, SolvesSpdSystemsExactlyInNIterations) {
  std::mt19937_64 rng(1);
  for (Eigen::Index n : {1, 2, 5, 20}) {
    const Eigen::MatrixXd A = random_spd(rng, n, 50.0);
    const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
    int products = 0;
    const LinearOperator op = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
      ++products;
      out = A * v;
    };
    const auto res = conjugate_gradient(op, b, {static_cast<int>(n) + 5, 1e-24});
    const Eigen::VectorXd exact = A.llt().solve(b);
    EXPECT_LE((res.x - exact).norm(), 1e-9 * exact.norm()) << "n = " << n;
    EXPECT_TRUE(res.converged);
    EXPECT_EQ(products, res.iterations);
    EXPECT_NEAR(res.residual_norm_squared, (b - A * res.x).squaredNorm(), 1e-12);
  }
}

// Tests the stopping rules: at most max_iterations products, and an early stop at tolerance.
TEST(ConjugateGradient, StopsAtMaxIterationsOrTolerance) {
  std::mt19937_64 rng(2);
  const Eigen::MatrixXd A = random_spd(rng, 50, 1e4);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(50);
  const LinearOperator op = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) { out = A * v; };
  const auto ten = conjugate_gradient(op, b, {10, 0.0});
  EXPECT_EQ(ten.iterations, 10);
  EXPECT_FALSE(ten.converged);
  const auto loose = conjugate_gradient(op, b, {100, 1.0});
  EXPECT_TRUE(loose.converged);
  EXPECT_LE(loose.residual_norm_squared, 1.0);
  EXPECT_LT(loose.iterations, 100);
  // residual decreases in the A-norm sense: the error is smaller with more iterations
  const Eigen::VectorXd exact = A.llt().solve(b);
  const auto three = conjugate_gradient(op, b, {3, 0.0});
  EXPECT_LT((ten.x - exact).dot(A * (ten.x - exact)), (three.x - exact).dot(A * (three.x - exact)));
  // a zero right-hand side is solved by x = 0 without a single product
  const auto zero = conjugate_gradient(op, Eigen::VectorXd::Zero(50), {10, 1e-10});
  EXPECT_EQ(zero.iterations, 0);
  EXPECT_EQ(zero.x.norm(), 0.0);
}

// Tests that an operator that is not positive definite, or produces NaN, is reported instead of
// returning a meaningless solution, and that bad options are refused.
TEST(ConjugateGradient, RejectsIndefiniteOperatorsAndBadOptions) {
  const LinearOperator negative = [](const Eigen::VectorXd& v, Eigen::VectorXd& out) { out = -v; };
  EXPECT_THROW(conjugate_gradient(negative, Eigen::VectorXd::Ones(3)), std::runtime_error);
  const LinearOperator nan = [](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
    out = v * std::numeric_limits<double>::quiet_NaN();
  };
  EXPECT_THROW(conjugate_gradient(nan, Eigen::VectorXd::Ones(3)), std::runtime_error);
  const LinearOperator id = [](const Eigen::VectorXd& v, Eigen::VectorXd& out) { out = v; };
  EXPECT_THROW(conjugate_gradient(id, Eigen::VectorXd::Ones(3), {0, 1e-10}), std::invalid_argument);
  EXPECT_THROW(conjugate_gradient(id, Eigen::VectorXd::Constant(3, NAN)), std::invalid_argument);
}

}  // namespace
}  // namespace saferl
