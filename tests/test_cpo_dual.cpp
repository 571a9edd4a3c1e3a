// The CPO step solver against an independent brute-force solve of paper eq. (11).
//
// Problems are generated in whitened coordinates y = H^{1/2} x, where (11) reads
//   max g'y  s.t.  c + B'y <= 0,  (1/2)|y|^2 <= delta,
// and q = g'g, r = B'g, S = B'B are exactly what the solver receives; the solver's step is
// y = alpha g - B beta. The brute force works in the primal: for every subset of constraints
// held at equality it takes the face's nearest point and moves along the projected gradient to the
// ball's boundary (linear algebra on y; no dual variables), keeping the best feasible candidate.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include <saferl/core/cpo_dual.hpp>


namespace saferl {
namespace {

struct WhitenedProblem {
  Eigen::VectorXd g;
  Eigen::MatrixXd B;  // n x m
  Eigen::VectorXd c;
  double delta;
  double q() const { return g.squaredNorm(); }
  Eigen::VectorXd r() const { return B.transpose() * g; }
  Eigen::MatrixXd S() const { return B.transpose() * B; }
  Eigen::Index m() const { return c.size(); }
  double scale(Eigen::Index i) const {
    return std::abs(c(i)) + std::sqrt(2.0 * delta) * B.col(i).norm() + 1e-300;
  }
  bool feasible_point(const Eigen::VectorXd& y, double tol) const {
    if (0.5 * y.squaredNorm() > delta * (1.0 + tol)) return false;
    const Eigen::VectorXd v = c + B.transpose() * y;
    for (Eigen::Index i = 0; i < m(); ++i)
      if (v(i) > tol * scale(i)) return false;
    return true;
  }
};

struct BruteForce {
  bool feasible = false;
  double objective = -std::numeric_limits<double>::infinity();
  Eigen::VectorXd y;
};

BruteForce brute_force(const WhitenedProblem& p) {
  const double tol = 1e-8;
  BruteForce best;
  const Eigen::Index n = p.g.size(), m = p.m();
  for (unsigned mask = 0; mask < (1u << m); ++mask) {
    std::vector<Eigen::Index> idx;
    for (Eigen::Index i = 0; i < m; ++i)
      if (mask & (1u << i)) idx.push_back(i);
    Eigen::VectorXd y0 = Eigen::VectorXd::Zero(n), pg = p.g;
    if (!idx.empty()) {
      const auto k = static_cast<Eigen::Index>(idx.size());
      Eigen::MatrixXd At(k, n);  // rows b_i' of the constraints held at equality
      Eigen::VectorXd rhs(k);
      for (Eigen::Index a = 0; a < k; ++a) {
        At.row(a) = p.B.col(idx[static_cast<std::size_t>(a)]).transpose();
        rhs(a) = -p.c(idx[static_cast<std::size_t>(a)]);
      }
      Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(At);
      if (cod.rank() < k) continue;  // dependent normals: a smaller subset spans the same face
      y0 = cod.solve(rhs);           // minimum-norm point of the face
      if ((At * y0 - rhs).norm() > 1e-9 * (rhs.norm() + 1.0)) continue;
      pg = p.g - cod.solve(At * p.g);  // gradient projected onto the face
    }
    const double room = 2.0 * p.delta - y0.squaredNorm();
    if (room < -2.0 * p.delta * tol) continue;
    if (p.feasible_point(y0, tol)) {
      best.feasible = true;
      if (p.g.dot(y0) > best.objective) { best.objective = p.g.dot(y0); best.y = y0; }
    }
    const double pn = pg.norm();
    if (pn <= 1e-13 * (p.g.norm() + 1e-300)) continue;
    const Eigen::VectorXd y = y0 + std::sqrt(std::max(room, 0.0)) * pg / pn;
    if (p.feasible_point(y, tol)) {
      best.feasible = true;
      if (p.g.dot(y) > best.objective) { best.objective = p.g.dot(y); best.y = y; }
    }
  }
  return best;
}

Eigen::VectorXd step_of(const WhitenedProblem& p, const CpoStep& s) {
  return s.g_coefficient * p.g - p.B * s.b_coefficients;
}

enum class Degeneracy {
  none, g_zero, b_zero, g_parallel_b, g_antiparallel_b, duplicate_constraint, near_parallel,
  c_zero, tie_touching_infeasible, tie_tangent_feasible, more_constraints_than_dims,
  contradictory, count
};

WhitenedProblem random_problem(std::mt19937_64& rng, Eigen::Index n, Eigen::Index m,
                               Degeneracy kind) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);
  WhitenedProblem p;
  p.delta = std::exp(std::uniform_real_distribution<double>(std::log(1e-3), std::log(3.0))(rng));
  if (kind == Degeneracy::more_constraints_than_dims) n = std::max<Eigen::Index>(1, m - 1);
  p.g.resize(n);
  p.B.resize(n, m);
  for (Eigen::Index i = 0; i < n; ++i) p.g(i) = normal(rng);
  for (Eigen::Index k = 0; k < p.B.size(); ++k) p.B.data()[k] = normal(rng);
  p.g *= std::exp(uniform(rng));
  p.c.resize(m);
  for (Eigen::Index i = 0; i < m; ++i)
    p.c(i) = uniform(rng) * std::sqrt(2.0 * p.delta) * p.B.col(i).norm();
  const double rt = std::sqrt(2.0 * p.delta);
  switch (kind) {
    case Degeneracy::g_zero: p.g.setZero(); break;
    case Degeneracy::b_zero: p.B.col(0).setZero(); break;
    case Degeneracy::g_parallel_b: p.g = 1.7 * p.B.col(0); break;
    case Degeneracy::g_antiparallel_b: p.g = -0.6 * p.B.col(0); break;
    case Degeneracy::duplicate_constraint:
      if (m > 1) { p.B.col(1) = p.B.col(0); p.c(1) = p.c(0); }
      break;
    case Degeneracy::near_parallel:
      if (m > 1) {
        for (Eigen::Index i = 0; i < n; ++i) p.B(i, 1) = p.B(i, 0) * (1.0 + 1e-9 * normal(rng));
      }
      break;
    case Degeneracy::c_zero: p.c(0) = 0.0; break;
    case Degeneracy::tie_touching_infeasible: p.c(0) = rt * p.B.col(0).norm(); break;
    case Degeneracy::tie_tangent_feasible: p.c(0) = -rt * p.B.col(0).norm(); break;
    case Degeneracy::contradictory:
      if (m > 1) { p.B.col(1) = -p.B.col(0); p.c(1) = -p.c(0) + 0.3 * rt * p.B.col(0).norm(); }
      break;
    default: break;
  }
  return p;
}

// Tests that solve_cpo_step agrees with the brute-force solve of (11): same feasible/infeasible
// verdict, a feasible step, and the same optimal objective to 1e-6 of its natural scale
// (max(|p*|, sqrt(2 delta q)), the objective of the unconstrained step), on thousands of random
// problems with n in [2, 30], m in [1, 4], with every degenerate and tie case mixed in.
TEST(CpoDual, AgreesWithBruteForceOnRandomProblems) {
  std::mt19937_64 rng(20170806);
  std::uniform_int_distribution<Eigen::Index> dim(2, 30);
  int checked = 0, infeasible = 0;
  int kinds_seen[4] = {0, 0, 0, 0};
  for (int trial = 0; trial < 6000; ++trial) {
    const Eigen::Index m = 1 + trial % 4;
    const Eigen::Index n = dim(rng);
    const auto kind = static_cast<Degeneracy>(
        trial % 3 == 0 ? (trial / 3) % static_cast<int>(Degeneracy::count) : 0);
    const WhitenedProblem p = random_problem(rng, n, m, kind);
    SCOPED_TRACE("trial " + std::to_string(trial) + " n=" + std::to_string(n) + " m=" +
                 std::to_string(m) + " degeneracy=" + std::to_string(static_cast<int>(kind)));
    const CpoStep step = solve_cpo_step(p.q(), p.r(), p.S(), p.c, p.delta);
    const CpoDual dual = solve_cpo_dual(p.q(), p.r(), p.S(), p.c, p.delta);
    const BruteForce truth = brute_force(p);
    ++kinds_seen[static_cast<int>(step.kind)];

    ASSERT_EQ(step.kind != CpoCase::infeasible_recovery, truth.feasible);
    ASSERT_EQ(dual.feasible, truth.feasible);
    ASSERT_FALSE(std::isnan(dual.lambda));
    ASSERT_FALSE(dual.nu.hasNaN());
    const Eigen::VectorXd y = step_of(p, step);
    ASSERT_TRUE(y.allFinite());
    // the model's predictions equal the step's actual values
    ASSERT_NEAR(step.objective, p.g.dot(y), 1e-9 * (std::sqrt(2 * p.delta * p.q()) + p.c.cwiseAbs().sum() + 1));
    ASSERT_NEAR(step.trust_region_value, 0.5 * y.squaredNorm(), 1e-9 * p.delta);
    if (!truth.feasible) {
      ++infeasible;
      ASSERT_LE(0.5 * y.squaredNorm(), p.delta * (1 + 1e-9));
      continue;
    }
    ASSERT_TRUE(p.feasible_point(y, 1e-7)) << "step violates a constraint or the trust region";
    const double scale = std::max(std::abs(truth.objective), std::sqrt(2.0 * p.delta * p.q()));
    ASSERT_NEAR(p.g.dot(y), truth.objective, 1e-6 * scale + 1e-300);
    // where the dual is not degenerate, eq. (13) with (lambda, nu) reproduces the step and the
    // dual bound Q(nu)/(2 lambda) + lambda delta - nu'c equals the primal optimum (no gap)
    if (dual.lambda > 0.0 && std::isfinite(dual.lambda) && step.g_coefficient > 0.0) {
      const Eigen::VectorXd y13 = (p.g - p.B * dual.nu) / dual.lambda;
      ASSERT_LE((y13 - y).norm(), 1e-6 * std::sqrt(2.0 * p.delta));
      const double Q = (p.g - p.B * dual.nu).squaredNorm();
      const double bound = Q / (2.0 * dual.lambda) + dual.lambda * p.delta - dual.nu.dot(p.c);
      ASSERT_NEAR(bound, truth.objective, 1e-6 * scale);
      ASSERT_GE(dual.nu.minCoeff(), 0.0);
    }
    ++checked;
  }
  EXPECT_GT(checked, 2500);
  EXPECT_GT(infeasible, 300);
  for (int k = 0; k < 4; ++k) EXPECT_GT(kinds_seen[k], 100) << "case " << k << " rarely hit";
}

// Tests that no feasible point of the trust region, sampled at random, beats the solver's step
// (a check that does not rely on any enumeration), for small problems where sampling covers it.
TEST(CpoDual, NoSampledFeasiblePointBeatsTheStep) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Index n = 2 + trial % 2, m = 1 + trial % 3;
    const WhitenedProblem p = random_problem(rng, n, m, Degeneracy::none);
    const CpoStep step = solve_cpo_step(p.q(), p.r(), p.S(), p.c, p.delta);
    if (step.kind == CpoCase::infeasible_recovery) continue;
    const double best = p.g.dot(step_of(p, step));
    for (int k = 0; k < 3000; ++k) {
      Eigen::VectorXd y(n);
      for (Eigen::Index i = 0; i < n; ++i) y(i) = normal(rng);
      y *= std::sqrt(2.0 * p.delta) * std::pow(std::uniform_real_distribution<double>(0, 1)(rng),
                                               1.0 / static_cast<double>(n)) / y.norm();
      if (p.feasible_point(y, 0.0)) {
        ASSERT_LE(p.g.dot(y), best + 1e-9 * std::sqrt(p.q()));
      }
    }
  }
}

// Tests that the closed form of Theorem 2 (m = 1) and the general active-set path agree: the
// same case, the same step, and, where the dual is not degenerate, the same lambda and nu.
TEST(CpoDual, ClosedFormAgreesWithGeneralPathForOneConstraint) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<Eigen::Index> dim(2, 30);
  for (int trial = 0; trial < 4000; ++trial) {
    const auto kind = static_cast<Degeneracy>(trial % static_cast<int>(Degeneracy::count));
    const WhitenedProblem p = random_problem(rng, dim(rng), 1, kind);
    SCOPED_TRACE("trial " + std::to_string(trial));
    const CpoStep a = detail::solve_cpo_step_single(p.q(), p.r()(0), p.S()(0, 0), p.c(0), p.delta);
    const CpoStep b = detail::solve_cpo_step_general(p.q(), p.r(), p.S(), p.c, p.delta);
    ASSERT_EQ(a.kind, b.kind);
    ASSERT_LE((step_of(p, a) - step_of(p, b)).norm(), 1e-6 * std::sqrt(2.0 * p.delta));
    if (a.kind != CpoCase::infeasible_recovery && a.lambda > 0 && std::isfinite(a.lambda) &&
        a.g_coefficient > 0 && b.g_coefficient > 0 && p.S()(0, 0) > 0) {
      ASSERT_NEAR(a.lambda, b.lambda, 1e-6 * a.lambda);
      ASSERT_NEAR(a.nu(0), b.nu(0), 1e-6 * (a.nu(0) + p.r().norm() / p.S()(0, 0) + 1e-12));
    }
  }
}

// Tests the four single-constraint cases on hand-built problems, with the exact ties the
// authors' code gets wrong (c == 0 sent to recovery).
TEST(CpoDual, SingleConstraintCasesAndTies) {
  const double delta = 0.01;
  const Eigen::VectorXd r1 = Eigen::VectorXd::Constant(1, 0.0);
  const Eigen::MatrixXd S1 = Eigen::MatrixXd::Constant(1, 1, 1.0);
  auto solve = [&](double c) {
    return solve_cpo_step(1.0, r1, S1, Eigen::VectorXd::Constant(1, c), delta);
  };
  // g orthogonal to b (r = 0), |b| = 1 in the metric: the plane is at distance |c|
  EXPECT_EQ(solve(-1.0).kind, CpoCase::region_all_feasible);
  EXPECT_EQ(solve(-0.1).kind, CpoCase::constraint_cuts_region);
  EXPECT_EQ(solve(0.0).kind, CpoCase::infeasible_point_feasible_step);
  EXPECT_EQ(solve(0.1).kind, CpoCase::infeasible_point_feasible_step);
  EXPECT_EQ(solve(1.0).kind, CpoCase::infeasible_recovery);
  // c == 0 is feasible (x = 0 satisfies it): never recovery
  const CpoDual at_zero = solve_cpo_dual(1.0, r1, S1, Eigen::VectorXd::Constant(1, 0.0), delta);
  EXPECT_TRUE(at_zero.feasible);
  EXPECT_NEAR(at_zero.lambda, std::sqrt(1.0 / (2 * delta)), 1e-12);
  // the plane tangent to the region from the feasible side: still the TRPO step
  const double tangent = std::sqrt(2 * delta);
  const CpoStep t = solve(-tangent);
  EXPECT_NEAR(t.g_coefficient, 1.0 / std::sqrt(1.0 / (2 * delta)), 1e-9);
  EXPECT_NEAR(t.b_coefficients(0), 0.0, 1e-9);
  // touching from the infeasible side: the single feasible point x = -(c/s) H^-1 b
  const CpoStep touch = solve(tangent);
  EXPECT_EQ(touch.kind, CpoCase::infeasible_point_feasible_step);
  EXPECT_EQ(touch.g_coefficient, 0.0);
  EXPECT_NEAR(touch.b_coefficients(0), tangent, 1e-15);
  EXPECT_TRUE(std::isinf(solve_cpo_dual(1.0, r1, S1, Eigen::VectorXd::Constant(1, tangent), delta).lambda));
}

// Tests that the solver's convention is (1/2) x'Hx <= delta: the unconstrained step has
// (1/2) x'Hx = delta exactly and lambda = sqrt(q / (2 delta)).
TEST(CpoDual, TrustRegionConventionIsHalfQuadraticForm) {
  const double q = 3.0, delta = 0.02;
  const CpoStep s = solve_cpo_step(q, Eigen::VectorXd::Constant(1, 0.5),
                                   Eigen::MatrixXd::Constant(1, 1, 2.0),
                                   Eigen::VectorXd::Constant(1, -10.0), delta);
  EXPECT_EQ(s.kind, CpoCase::region_all_feasible);
  EXPECT_NEAR(s.lambda, std::sqrt(q / (2 * delta)), 1e-12);
  EXPECT_NEAR(s.trust_region_value, delta, 1e-14);
  EXPECT_NEAR(s.objective, std::sqrt(2 * delta * q), 1e-12);
}

// KKT certificate for y minimising max_i (c + B'y)_i over (1/2)|y|^2 <= delta: weights mu >= 0
// on the constraints attaining the maximum, summing to 1, and lambda >= 0 (0 unless the trust
// region is active) with B mu + lambda y = 0. Found by enumerating subsets of the attaining
// constraints and solving the linear system by least squares; true when one fits.
bool minimax_certificate(const WhitenedProblem& p, const Eigen::VectorXd& y, double tol) {
  const Eigen::VectorXd values = p.c + p.B.transpose() * y;
  const double worst = values.maxCoeff();
  double scale = 0.0;
  for (Eigen::Index i = 0; i < p.m(); ++i) scale = std::max(scale, p.scale(i));
  std::vector<Eigen::Index> attaining;
  for (Eigen::Index i = 0; i < p.m(); ++i)
    if (values(i) >= worst - tol * scale) attaining.push_back(i);
  const bool region_active = 0.5 * y.squaredNorm() >= p.delta * (1 - 1e-9);
  const auto a = static_cast<unsigned>(attaining.size());
  for (unsigned mask = 1; mask < (1u << a); ++mask) {
    std::vector<Eigen::Index> idx;
    for (unsigned k = 0; k < a; ++k)
      if (mask & (1u << k)) idx.push_back(attaining[k]);
    const auto k = static_cast<Eigen::Index>(idx.size());
    const Eigen::Index unknowns = k + (region_active ? 1 : 0);
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(y.size() + 1, unknowns);
    for (Eigen::Index j = 0; j < k; ++j) {
      M.col(j).head(y.size()) = p.B.col(idx[static_cast<std::size_t>(j)]);
      M(y.size(), j) = 1.0;
    }
    if (region_active) M.col(k).head(y.size()) = y;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(y.size() + 1);
    rhs(y.size()) = 1.0;
    const Eigen::VectorXd sol = M.completeOrthogonalDecomposition().solve(rhs);
    if ((M * sol - rhs).norm() <= tol * (M.norm() + 1) && sol.minCoeff() >= -tol) return true;
  }
  return false;
}

// Tests that the recovery step is eq. (14) for m = 1 (through both routes), and for m > 1
// minimises the worst linearised constraint over the trust region, shown by a KKT certificate
// computed independently from the step alone.
TEST(CpoDual, RecoveryIsEquation14AndMinimisesTheWorstConstraint) {
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<Eigen::Index> dim(2, 30);
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Index m = 1 + trial % 4;
    const WhitenedProblem p = random_problem(rng, dim(rng), m, Degeneracy::none);
    SCOPED_TRACE("trial " + std::to_string(trial));
    const CpoStep rec = cpo_recovery_step(p.q(), p.r(), p.S(), p.c, p.delta);
    EXPECT_EQ(rec.kind, CpoCase::infeasible_recovery);
    EXPECT_EQ(rec.g_coefficient, 0.0);
    const Eigen::VectorXd y = step_of(p, rec);
    ASSERT_LE(0.5 * y.squaredNorm(), p.delta * (1 + 1e-9));
    if (m == 1) {
      const Eigen::VectorXd eq14 = -std::sqrt(2 * p.delta / p.S()(0, 0)) * p.B.col(0);
      ASSERT_LE((y - eq14).norm(), 1e-12 * eq14.norm());
      const CpoStep gen = detail::cpo_recovery_step_general(p.q(), p.r(), p.S(), p.c, p.delta);
      ASSERT_LE((step_of(p, gen) - eq14).norm(), 1e-7 * eq14.norm());
    }
    ASSERT_TRUE(minimax_certificate(p, y, 1e-7));
  }
}

// Tests solve_cpo_step_with_model against the brute force: a linear model of the constraints,
// u_i = a_i g + B e_i (random, in the span the step lives in), is handed over only as its values
// r_model = U'g and S_model = U'B, while the trust region is measured with g and B. The step
// written on g and B must solve max g'y s.t. c + U'y <= 0, (1/2)|y|^2 <= delta (the brute force
// on the problem with U as the constraint normals), and minimise the worst of the model's
// constraints when that is infeasible. With U = B it is solve_cpo_step's step.
TEST(CpoDual, ModelStepSolvesTheProblemOfTheModel) {
  std::mt19937_64 rng(1214);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<Eigen::Index> dim(2, 12);
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Eigen::Index m = 1 + trial % 3;
    const Eigen::Index n = std::max<Eigen::Index>(m + 1, dim(rng));
    SCOPED_TRACE("trial " + std::to_string(trial) + " n=" + std::to_string(n) + " m=" + std::to_string(m));
    const WhitenedProblem p = random_problem(rng, n, m, Degeneracy::none);
    Eigen::VectorXd a(m);
    Eigen::MatrixXd E(m, m);
    for (Eigen::Index i = 0; i < m; ++i) a(i) = 0.3 * normal(rng) * p.B.norm() / (p.g.norm() + 1e-300);
    for (Eigen::Index k = 0; k < E.size(); ++k) E.data()[k] = (k % (m + 1) == 0 ? 1.0 : 0.0) + 0.3 * normal(rng);
    WhitenedProblem model = p;
    model.B = p.g * a.transpose() + p.B * E;  // the model's constraint normals, n x m
    const Eigen::VectorXd r_model = model.B.transpose() * p.g;
    const Eigen::MatrixXd S_model = model.B.transpose() * p.B;
    const CpoStep step = solve_cpo_step_with_model(p.q(), p.r(), p.S(), p.c, p.delta, r_model, S_model);
    const Eigen::VectorXd y = step_of(p, step);
    ASSERT_TRUE(y.allFinite());
    ASSERT_LE(0.5 * y.squaredNorm(), p.delta * (1 + 1e-8));
    const BruteForce truth = brute_force(model);
    ASSERT_EQ(step.kind != CpoCase::infeasible_recovery, truth.feasible);
    if (truth.feasible) {
      ++feasible;
      ASSERT_TRUE(model.feasible_point(y, 1e-7)) << "step violates a model constraint";
      const double scale = std::max(std::abs(truth.objective), std::sqrt(2.0 * p.delta * p.q()));
      ASSERT_NEAR(p.g.dot(y), truth.objective, 1e-6 * scale);
    } else {
      ++infeasible;
      ASSERT_TRUE(minimax_certificate(model, y, 1e-6));
    }
    // the model equal to the trust region's own directions is the plain solver
    const CpoStep plain = solve_cpo_step(p.q(), p.r(), p.S(), p.c, p.delta);
    const CpoStep same = solve_cpo_step_with_model(p.q(), p.r(), p.S(), p.c, p.delta, p.r(), p.S());
    ASSERT_EQ(same.kind, plain.kind);
    ASSERT_LE((step_of(p, same) - step_of(p, plain)).norm(), 1e-7 * std::sqrt(2.0 * p.delta));
  }
  EXPECT_GT(feasible, 1000);
  EXPECT_GT(infeasible, 200);
  // g in the span of B: the model cannot be written on the span's coordinates
  EXPECT_THROW(solve_cpo_step_with_model(1.0, Eigen::VectorXd::Constant(1, 1.0), Eigen::MatrixXd::Constant(1, 1, 1.0),
                                         Eigen::VectorXd::Constant(1, -1.0), 0.01, Eigen::VectorXd::Constant(1, 0.5),
                                         Eigen::MatrixXd::Constant(1, 1, 0.5)),
               std::invalid_argument);
}

// Tests that with g parallel to b (g = k b exactly, and g = k b + 1e-15 noise) the closed form
// and the general path both give the brute force's optimum without blowing the step up: when
// A = q - r^2/s is rounding, 1/lambda_a = sqrt(B/A) must not multiply it into the step, so the
// coefficient on H^-1 g stays of the size the trust region allows (|x| <= sqrt(2 delta)).
TEST(CpoDual, GParallelToBGivesTheNearestPointOfThePlane) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  int blown_up_before = 0;
  for (int trial = 0; trial < 400; ++trial) {
    WhitenedProblem p;
    const Eigen::Index n = 2 + trial % 20;
    p.delta = 0.01;
    p.B.resize(n, 1);
    for (Eigen::Index i = 0; i < n; ++i) p.B(i, 0) = normal(rng) * std::exp(3.0 * uniform(rng));
    const double k = (trial % 2 == 0 ? 1.0 : -1.0) * std::exp(2.0 * uniform(rng));
    p.g = k * p.B.col(0);
    if (trial % 4 >= 2)
      for (Eigen::Index i = 0; i < n; ++i) p.g(i) += 1e-15 * normal(rng) * p.g.norm();
    const double reach = std::sqrt(2.0 * p.delta) * p.B.col(0).norm();
    p.c = Eigen::VectorXd::Constant(1, 0.9 * uniform(rng) * reach);  // the plane cuts the region
    SCOPED_TRACE("trial " + std::to_string(trial) + " k=" + std::to_string(k));
    const double q = p.q(), r = p.r()(0), s = p.S()(0, 0);
    if (q - r * r / s > 0.0) ++blown_up_before;  // rounding left A > 0: the case that blew up
    const BruteForce truth = brute_force(p);
    ASSERT_TRUE(truth.feasible);
    for (const CpoStep& step : {detail::solve_cpo_step_single(q, r, s, p.c(0), p.delta),
                                detail::solve_cpo_step_general(q, p.r(), p.S(), p.c, p.delta)}) {
      ASSERT_NE(step.kind, CpoCase::infeasible_recovery);
      ASSERT_LE(std::abs(step.g_coefficient) * p.g.norm(), 2.0 * std::sqrt(2.0 * p.delta));
      const Eigen::VectorXd y = step_of(p, step);
      ASSERT_TRUE(p.feasible_point(y, 1e-9));
      ASSERT_NEAR(p.g.dot(y), truth.objective, 1e-9 * std::sqrt(2.0 * p.delta * q));
      ASSERT_NEAR(step.trust_region_value, 0.5 * y.squaredNorm(), 1e-9 * p.delta);
    }
  }
  EXPECT_GT(blown_up_before, 20);  // the rounding case was exercised
}

// Tests that bad inputs are refused with a message naming the input, and that degenerate but
// valid inputs never produce NaN.
TEST(CpoDual, BadInputsGiveClearErrors) {
  const Eigen::VectorXd one = Eigen::VectorXd::Constant(1, 1.0);
  const Eigen::MatrixXd S1 = Eigen::MatrixXd::Constant(1, 1, 1.0);
  auto message = [](auto&& f) {
    try { f(); } catch (const std::invalid_argument& e) { return std::string(e.what()); }
    return std::string("no error");
  };
  EXPECT_NE(message([&] { solve_cpo_dual(1, one, S1, one, 0.0); }).find("delta"), std::string::npos);
  EXPECT_NE(message([&] { solve_cpo_dual(1, one, S1, one, -1.0); }).find("delta"), std::string::npos);
  EXPECT_NE(message([&] { solve_cpo_dual(NAN, one, S1, one, 0.01); }).find("q"), std::string::npos);
  EXPECT_NE(message([&] { solve_cpo_dual(-1, one, S1, one, 0.01); }).find("q"), std::string::npos);
  EXPECT_NE(message([&] { solve_cpo_dual(1, Eigen::VectorXd::Constant(2, 1.0), S1, one, 0.01); })
                .find("r has size"), std::string::npos);
  EXPECT_NE(message([&] { solve_cpo_dual(1, one, Eigen::MatrixXd::Constant(2, 2, 1.0), one, 0.01); })
                .find("S must be"), std::string::npos);
  EXPECT_NE(message([&] { solve_cpo_dual(1, one, S1, Eigen::VectorXd::Constant(1, INFINITY), 0.01); })
                .find("c is not finite"), std::string::npos);
  Eigen::MatrixXd asym(2, 2);
  asym << 1, 0.5, 0.2, 1;
  EXPECT_NE(message([&] { solve_cpo_dual(1, Eigen::VectorXd::Zero(2), asym, Eigen::VectorXd::Zero(2), 0.01); })
                .find("symmetric"), std::string::npos);
  EXPECT_NE(message([&] { solve_cpo_dual(1, Eigen::VectorXd(), Eigen::MatrixXd(), Eigen::VectorXd(), 0.01); })
                .find("at least one"), std::string::npos);
  // all-zero problem: x = 0, no NaN
  const CpoDual z = solve_cpo_dual(0.0, Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Zero(1, 1),
                                   Eigen::VectorXd::Zero(1), 0.01);
  EXPECT_TRUE(z.feasible);
  EXPECT_FALSE(std::isnan(z.lambda));
  EXPECT_FALSE(z.nu.hasNaN());
}

}  // namespace
}  // namespace saferl
