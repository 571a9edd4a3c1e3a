#include "saferl/core/cpo_dual.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace saferl {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// relative band in which "the constraint planes just touch the trust region" counts as a tie;
// far above rounding (1e-16) and far below what changes the step (its effect is sqrt of this)
constexpr double kTieTolerance = 1e-12;
// relative slack allowed when checking that a candidate step is feasible
constexpr double kFeasibilityTolerance = 1e-9;
// q - r'S^-1 r below this fraction of q: g lies in the span of the active b_i (in the H^-1
// metric) and 1/lambda would only multiply rounding error
constexpr double kSpanTolerance = 1e-14;
// active-set systems worse conditioned than this are skipped: a subset with independent
// gradients describes the same face (Caratheodory), so nothing is lost
constexpr double kMinReciprocalCondition = 1e-12;
constexpr int kMaxConstraints = 16;

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("solve_cpo_step: " + message);
}

struct Problem {
  double q;
  Eigen::VectorXd r;
  Eigen::MatrixXd S;
  Eigen::VectorXd c;
  double delta;
  Eigen::Index m() const { return c.size(); }
};

// checks the inputs and removes rounding noise (tiny negative q or diag(S), asymmetry)
Problem validated(double q, const Eigen::VectorXd& r, const Eigen::MatrixXd& S,
                  const Eigen::VectorXd& c, double delta) {
  const Eigen::Index m = c.size();
  require(m >= 1, "c must have at least one constraint");
  require(m <= kMaxConstraints, "at most " + std::to_string(kMaxConstraints) +
                                    " constraints are supported, got " + std::to_string(m));
  require(r.size() == m, "r has size " + std::to_string(r.size()) + " but c has size " +
                             std::to_string(m));
  require(S.rows() == m && S.cols() == m,
          "S must be " + std::to_string(m) + " x " + std::to_string(m));
  require(std::isfinite(delta) && delta > 0.0, "delta must be finite and > 0");
  require(std::isfinite(q), "q is not finite");
  require(r.allFinite(), "r is not finite");
  require(S.allFinite(), "S is not finite");
  require(c.allFinite(), "c is not finite");
  const double diag_scale = S.diagonal().cwiseAbs().maxCoeff();
  require(q >= -1e-8 * std::max(1.0, std::abs(q)), "q = g'H^-1 g must be >= 0");
  require((S - S.transpose()).cwiseAbs().maxCoeff() <= 1e-8 * std::max(diag_scale, 1e-300),
          "S = B'H^-1 B must be symmetric");
  for (Eigen::Index i = 0; i < m; ++i) {
    require(S(i, i) >= -1e-8 * std::max(diag_scale, 1e-300),
            "S(" + std::to_string(i) + "," + std::to_string(i) + ") must be >= 0");
  }
  Problem p{std::max(q, 0.0), r, 0.5 * (S + S.transpose()), c, delta};
  for (Eigen::Index i = 0; i < m; ++i) p.S(i, i) = std::max(p.S(i, i), 0.0);
  return p;
}

// fills the model's predictions for x = alpha H^-1 g - H^-1 B beta
void predict(const Problem& p, CpoStep& step) {
  const double alpha = step.g_coefficient;
  const Eigen::VectorXd& beta = step.b_coefficients;
  const Eigen::VectorXd s_beta = p.S * beta;
  step.objective = alpha * p.q - p.r.dot(beta);
  step.constraint_values = p.c + alpha * p.r - s_beta;
  step.trust_region_value =
      std::max(0.0, 0.5 * (alpha * alpha * p.q - 2.0 * alpha * p.r.dot(beta) + beta.dot(s_beta)));
}

double constraint_scale(const Problem& p, Eigen::Index i) {
  return std::abs(p.c(i)) + std::sqrt(2.0 * p.delta * p.S(i, i)) + 1e-300;
}

bool is_feasible_prediction(const Problem& p, const CpoStep& step) {
  if (step.trust_region_value > p.delta * (1.0 + kFeasibilityTolerance)) return false;
  for (Eigen::Index i = 0; i < p.m(); ++i) {
    if (step.constraint_values(i) > kFeasibilityTolerance * constraint_scale(p, i)) return false;
  }
  return true;
}

// does constraint i's plane cut (or touch) the trust region? c^2/s <= 2 delta, within the tie
bool plane_reaches_region(double c, double s, double delta) {
  return c * c <= 2.0 * delta * s * (1.0 + kTieTolerance);
}

CpoCase feasible_case(const Problem& p) {
  bool any_cut = false;
  for (Eigen::Index i = 0; i < p.m(); ++i) {
    if (p.c(i) >= 0.0) return CpoCase::infeasible_point_feasible_step;
    if (p.S(i, i) > 0.0 && plane_reaches_region(p.c(i), p.S(i, i), p.delta)) any_cut = true;
  }
  return any_cut ? CpoCase::constraint_cuts_region : CpoCase::region_all_feasible;
}

CpoStep empty_step(Eigen::Index m) {
  CpoStep step;
  step.nu = Eigen::VectorXd::Zero(m);
  step.b_coefficients = Eigen::VectorXd::Zero(m);
  return step;
}

// the unconstrained trust-region step: lambda = sqrt(q / (2 delta)), nu = 0
CpoStep trpo_step(const Problem& p) {
  CpoStep step = empty_step(p.m());
  if (p.q > 0.0) {
    step.lambda = std::sqrt(p.q / (2.0 * p.delta));
    step.g_coefficient = 1.0 / step.lambda;
  }
  return step;
}

// x = -H^-1 B_A beta_A where the feasible set is one point: the dual optimum is not attained
// (lambda -> infinity); nu is reported as +infinity where the constraint is active
CpoStep single_point_step(const Problem& p, const Eigen::VectorXd& beta) {
  CpoStep step = empty_step(p.m());
  step.kind = CpoCase::infeasible_point_feasible_step;
  step.lambda = kInfinity;
  step.b_coefficients = beta;
  for (Eigen::Index i = 0; i < p.m(); ++i) step.nu(i) = beta(i) > 0.0 ? kInfinity : 0.0;
  return step;
}

// ---- m = 1: Theorem 2 in closed form ------------------------------------------------------

CpoStep recovery_single(const Problem& p) {
  CpoStep step = empty_step(1);
  step.kind = CpoCase::infeasible_recovery;
  const double s = p.S(0, 0);
  // eq. (14): x = -sqrt(2 delta / s) H^-1 b; with b = 0 nothing moves the constraint
  if (s > 0.0) step.b_coefficients(0) = std::sqrt(2.0 * p.delta / s);
  predict(p, step);
  return step;
}

CpoStep single(const Problem& p) {
  const double q = p.q, r = p.r(0), s = p.S(0, 0), c = p.c(0), delta = p.delta;
  if (!(s > 0.0)) {
    // b = 0: the constraint is c <= 0 whatever the step
    if (c > 0.0) return recovery_single(p);
    CpoStep step = trpo_step(p);
    step.kind = c < 0.0 ? CpoCase::region_all_feasible : CpoCase::infeasible_point_feasible_step;
    predict(p, step);
    return step;
  }
  const bool reaches = plane_reaches_region(c, s, delta);
  if (c > 0.0 && !reaches) return recovery_single(p);
  if (c < 0.0 && !reaches) {
    CpoStep step = trpo_step(p);
    step.kind = CpoCase::region_all_feasible;
    predict(p, step);
    return step;
  }
  const double B = 2.0 * delta - c * c / s;  // >= -tie here
  if (c > 0.0 && B <= kTieTolerance * 2.0 * delta) {
    // the plane touches the trust region: its touching point x = -(c/s) H^-1 b is all there is
    CpoStep step = single_point_step(p, Eigen::VectorXd::Constant(1, c / s));
    predict(p, step);
    return step;
  }

  CpoStep step = empty_step(1);
  step.kind = c >= 0.0 ? CpoCase::infeasible_point_feasible_step : CpoCase::constraint_cuts_region;
  if (q <= 0.0) {
    // g = 0: every feasible step is optimal; take the smallest, x = 0 or the plane's nearest point
    step.b_coefficients(0) = c > 0.0 ? c / s : 0.0;
    predict(p, step);
    return step;
  }
  const double A = std::max(0.0, q - r * r / s);  // >= 0 by Cauchy-Schwarz, up to rounding
  const double Bp = std::max(B, 0.0);

  // Lambda_a = {lambda >= 0 : lambda c + r > 0} (constraint active), Lambda_b its complement;
  // both are intervals split at lambda = -r/c
  struct Interval { bool empty; double lo, hi; };
  Interval La{true, 0.0, 0.0}, Lb{true, 0.0, 0.0};
  if (c > 0.0) {
    const double mid = -r / c;
    La = {false, std::max(0.0, mid), kInfinity};
    if (mid >= 0.0) Lb = {false, 0.0, mid};
  } else if (c < 0.0) {
    const double mid = -r / c;
    if (mid > 0.0) La = {false, 0.0, mid};
    Lb = {false, std::max(0.0, mid), kInfinity};
  } else if (r > 0.0) {
    La = {false, 0.0, kInfinity};
  } else {
    Lb = {false, 0.0, kInfinity};
  }
  auto project = [](double x, const Interval& I) { return std::max(I.lo, std::min(I.hi, x)); };
  // f_a(l) = -A/(2l) - l B/2 + rc/s and f_b(l) = -(q/(2l) + l delta): the dual (12) with nu
  // eliminated on each piece (appendix 10.2, in this file's convention)
  auto f_a = [&](double l) {
    if (!std::isfinite(l)) return Bp > 0.0 ? -kInfinity : r * c / s;
    const double first = A > 0.0 ? (l > 0.0 ? -A / (2.0 * l) : -kInfinity) : 0.0;
    return first - 0.5 * l * Bp + r * c / s;
  };
  auto f_b = [&](double l) {
    if (!std::isfinite(l)) return -kInfinity;
    return l > 0.0 ? -(q / (2.0 * l) + l * delta) : -kInfinity;
  };
  const double lambda_a_raw = A > 0.0 ? (Bp > 0.0 ? std::sqrt(A / Bp) : kInfinity) : 0.0;
  const double lambda_b_raw = std::sqrt(q / (2.0 * delta));
  double lambda_a = 0.0, lambda_b = 0.0, value_a = -kInfinity, value_b = -kInfinity;
  if (!La.empty) { lambda_a = project(lambda_a_raw, La); value_a = f_a(lambda_a); }
  if (!Lb.empty) { lambda_b = project(lambda_b_raw, Lb); value_b = f_b(lambda_b); }
  const bool use_a = !La.empty && (Lb.empty || value_a > value_b);
  const double lambda = use_a ? lambda_a : lambda_b;
  step.lambda = lambda;

  if (use_a && A <= kSpanTolerance * q) {
    // g is parallel to b (in the H^-1 metric): A is rounding, and lambda_a = sqrt(A/B) with it;
    // 1/lambda would multiply that rounding into the step. As in the general path, lambda sits at
    // the interval's lower end: 0 gives the plane's nearest point x = -(c/s) H^-1 b (nu = r/s)
    step.lambda = La.lo;
    step.nu(0) = std::max(0.0, (La.lo * c + r) / s);
    step.b_coefficients(0) = c / s;
    if (La.lo > 0.0) {
      step.g_coefficient = 1.0 / La.lo;
      step.b_coefficients(0) = step.nu(0) / La.lo;
    }
  } else {
    step.nu(0) = std::max(0.0, (lambda * c + r) / s);
    step.g_coefficient = 1.0 / lambda;
    step.b_coefficients(0) = step.nu(0) / lambda;
  }
  predict(p, step);
  return step;
}

// ---- m >= 1: active-set enumeration of the dual ---------------------------------------------

// for every subset A of the constraints (bit mask), the inverse of S_AA when well conditioned
struct SubsetSystems {
  std::vector<std::vector<Eigen::Index>> indices;
  std::vector<Eigen::MatrixXd> inverses;  // empty matrix: subset skipped
};

SubsetSystems subset_systems(const Eigen::MatrixXd& S) {
  const Eigen::Index m = S.rows();
  const std::size_t count = std::size_t{1} << m;
  SubsetSystems sys;
  sys.indices.resize(count);
  sys.inverses.resize(count);
  for (std::size_t mask = 1; mask < count; ++mask) {
    std::vector<Eigen::Index>& idx = sys.indices[mask];
    for (Eigen::Index i = 0; i < m; ++i) {
      if (mask & (std::size_t{1} << i)) idx.push_back(i);
    }
    const auto k = static_cast<Eigen::Index>(idx.size());
    Eigen::MatrixXd sub(k, k);
    for (Eigen::Index a = 0; a < k; ++a)
      for (Eigen::Index b = 0; b < k; ++b) sub(a, b) = S(idx[a], idx[b]);
    if (!(sub.diagonal().minCoeff() > 0.0)) continue;
    // condition number from the eigenvalues: exact for these tiny symmetric systems
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sub);
    const double lo = eig.eigenvalues().minCoeff(), hi = eig.eigenvalues().maxCoeff();
    if (!(lo > kMinReciprocalCondition * hi)) continue;
    sys.inverses[mask] = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
                         eig.eigenvectors().transpose();
  }
  return sys;
}

Eigen::VectorXd gather(const Eigen::VectorXd& v, const std::vector<Eigen::Index>& idx) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(idx.size()));
  for (std::size_t a = 0; a < idx.size(); ++a) out(static_cast<Eigen::Index>(a)) = v(idx[a]);
  return out;
}

Eigen::VectorXd scatter(const Eigen::VectorXd& v, const std::vector<Eigen::Index>& idx,
                        Eigen::Index m) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(m);
  for (std::size_t a = 0; a < idx.size(); ++a) out(idx[a]) = v(static_cast<Eigen::Index>(a));
  return out;
}

// min (1/2) x'Hx s.t. c_i + b_i'x <= 0: the nearest feasible point of the linearised constraints,
// x = -H^-1 B mu, found over the active sets (any feasible candidate bounds the minimum from
// above, and the optimal active set is among them). exists = false when the linear constraints
// contradict one another.
struct NearestFeasible { bool exists = false; double value = 0.0; Eigen::VectorXd mu; };

NearestFeasible nearest_feasible(const Problem& p, const SubsetSystems& sys) {
  NearestFeasible best;
  const Eigen::Index m = p.m();
  for (std::size_t mask = 0; mask < sys.indices.size(); ++mask) {
    if (mask != 0 && sys.inverses[mask].size() == 0) continue;
    CpoStep cand = empty_step(m);
    if (mask != 0) {
      const auto& idx = sys.indices[mask];
      cand.b_coefficients = scatter(sys.inverses[mask] * gather(p.c, idx), idx, m);
    }
    predict(p, cand);
    bool ok = true;
    for (Eigen::Index i = 0; i < m && ok; ++i)
      ok = cand.constraint_values(i) <= kFeasibilityTolerance * constraint_scale(p, i);
    if (ok && (!best.exists || cand.trust_region_value < best.value)) {
      best.exists = true;
      best.value = cand.trust_region_value;
      best.mu = cand.b_coefficients;
    }
  }
  return best;
}

CpoStep general(const Problem& p, const SubsetSystems& sys, const NearestFeasible& nearest) {
  const Eigen::Index m = p.m();
  if (nearest.value >= p.delta * (1.0 - kTieTolerance)) {
    CpoStep step = single_point_step(p, nearest.mu);
    predict(p, step);
    return step;
  }
  const double objective_scale = std::sqrt(2.0 * p.delta * p.q) + p.c.cwiseAbs().sum() + 1e-300;
  CpoStep best;
  bool have_best = false;
  for (std::size_t mask = 0; mask < sys.indices.size(); ++mask) {
    CpoStep cand = empty_step(m);
    if (mask == 0) {
      cand = trpo_step(p);
    } else {
      if (sys.inverses[mask].size() == 0) continue;
      const auto& idx = sys.indices[mask];
      const Eigen::MatrixXd& inv = sys.inverses[mask];
      const Eigen::VectorXd rA = gather(p.r, idx), cA = gather(p.c, idx);
      // with the active constraints held at equality and the trust region active,
      // nu_A = u + lambda w and lambda = sqrt(A / B), the same form as Theorem 2
      const Eigen::VectorXd u = inv * rA, w = inv * cA;
      const double A = std::max(0.0, p.q - rA.dot(u));
      const double B = 2.0 * p.delta - cA.dot(w);
      if (B <= kTieTolerance * 2.0 * p.delta) continue;  // face misses the region (or touches)
      if (p.q <= 0.0 || A <= kSpanTolerance * p.q) {
        cand.lambda = 0.0;
        cand.nu = scatter(u, idx, m).cwiseMax(0.0);
        cand.b_coefficients = scatter(w, idx, m);
      } else {
        cand.lambda = std::sqrt(A / B);
        const Eigen::VectorXd nuA = u + cand.lambda * w;
        cand.nu = scatter(nuA, idx, m).cwiseMax(0.0);
        cand.g_coefficient = 1.0 / cand.lambda;
        cand.b_coefficients = scatter(nuA / cand.lambda, idx, m);
      }
    }
    predict(p, cand);
    if (!is_feasible_prediction(p, cand)) continue;
    if (!have_best || cand.objective > best.objective + 1e-12 * objective_scale) {
      best = cand;
      have_best = true;
    }
  }
  if (!have_best) {
    // rounding left no candidate passing: the nearest feasible point is still feasible
    best = empty_step(m);
    best.b_coefficients = nearest.mu;
    predict(p, best);
  }
  best.kind = feasible_case(p);
  return best;
}

// min_t such that the constraints c_i - t (with b_i != 0) are reachable within the trust region;
// the nearest point at that t is the minimax step. Bisection on t: the nearest-point norm is
// monotone in t, and each evaluation is a handful of tiny solves.
CpoStep recovery_general(const Problem& p) {
  const Eigen::Index m = p.m();
  std::vector<Eigen::Index> movable;
  for (Eigen::Index i = 0; i < m; ++i)
    if (p.S(i, i) > 0.0) movable.push_back(i);
  CpoStep step = empty_step(m);
  step.kind = CpoCase::infeasible_recovery;
  if (movable.empty()) {
    predict(p, step);
    return step;
  }
  const auto k = static_cast<Eigen::Index>(movable.size());
  Problem sub{p.q, gather(p.r, movable), Eigen::MatrixXd(k, k), gather(p.c, movable), p.delta};
  for (Eigen::Index a = 0; a < k; ++a)
    for (Eigen::Index b = 0; b < k; ++b) sub.S(a, b) = p.S(movable[a], movable[b]);
  const SubsetSystems sys = subset_systems(sub.S);

  double t_hi = sub.c.maxCoeff();  // x = 0 achieves it
  double t_lo = -kInfinity;         // no step reaches below c_i - sqrt(2 delta s_i) for any i
  for (Eigen::Index a = 0; a < k; ++a)
    t_lo = std::max(t_lo, sub.c(a) - std::sqrt(2.0 * p.delta * sub.S(a, a)));
  Eigen::VectorXd mu = Eigen::VectorXd::Zero(k);
  const Eigen::VectorXd c0 = sub.c;
  const double tolerance = 1e-15 * (std::abs(t_hi) + std::abs(t_lo) + 1e-300);
  for (int it = 0; it < 200 && t_hi - t_lo > tolerance; ++it) {
    const double t = 0.5 * (t_lo + t_hi);
    sub.c = c0.array() - t;
    const NearestFeasible nf = nearest_feasible(sub, sys);
    if (nf.exists && nf.value <= p.delta) {
      t_hi = t;
      mu = nf.mu;
    } else {
      t_lo = t;
    }
  }
  step.b_coefficients = scatter(mu, movable, m);
  predict(p, step);
  return step;
}

CpoStep solve(const Problem& p, bool closed_form_for_one) {
  if (closed_form_for_one && p.m() == 1) return single(p);
  const SubsetSystems sys = subset_systems(p.S);
  const NearestFeasible nearest = nearest_feasible(p, sys);
  if (!nearest.exists || nearest.value > p.delta * (1.0 + kTieTolerance)) {
    return closed_form_for_one && p.m() == 1 ? recovery_single(p) : recovery_general(p);
  }
  return general(p, sys, nearest);
}

}  // namespace

CpoStep solve_cpo_step(double q, const Eigen::VectorXd& r, const Eigen::MatrixXd& S,
                       const Eigen::VectorXd& c, double delta) {
  return solve(validated(q, r, S, c, delta), true);
}

CpoDual solve_cpo_dual(double q, const Eigen::VectorXd& r, const Eigen::MatrixXd& S,
                       const Eigen::VectorXd& c, double delta) {
  const CpoStep step = solve_cpo_step(q, r, S, c, delta);
  if (step.kind == CpoCase::infeasible_recovery)
    return CpoDual{false, 0.0, Eigen::VectorXd::Zero(c.size())};
  return CpoDual{true, step.lambda, step.nu};
}

CpoStep cpo_recovery_step(double q, const Eigen::VectorXd& r, const Eigen::MatrixXd& S,
                          const Eigen::VectorXd& c, double delta) {
  const Problem p = validated(q, r, S, c, delta);
  return p.m() == 1 ? recovery_single(p) : recovery_general(p);
}

CpoStep solve_cpo_step_with_model(double q, const Eigen::VectorXd& r, const Eigen::MatrixXd& S,
                                  const Eigen::VectorXd& c, double delta, const Eigen::VectorXd& r_model,
                                  const Eigen::MatrixXd& S_model) {
  const Eigen::Index m = c.size();
  validated(q, r, S, c, delta);
  if (r_model.size() != m || S_model.rows() != m || S_model.cols() != m)
    throw std::invalid_argument("cpo model: r_model and S_model must be m and m x m for m = " + std::to_string(m));
  if (!r_model.allFinite() || !S_model.allFinite())
    throw std::invalid_argument("cpo model: r_model and S_model must be finite");
  // Gram matrix of (H^-1 g, H^-1 b_1..m) in the H inner product
  Eigen::MatrixXd G(m + 1, m + 1);
  G(0, 0) = q;
  G.block(1, 0, m, 1) = r;
  G.block(0, 1, 1, m) = r.transpose();
  G.block(1, 1, m, m) = S;
  // column i: <u_i, H^-1 g>, <u_i, H^-1 b_j>  ->  u_i's coordinates (a_i, e_i) on (H^-1 g, H^-1 B)
  Eigen::MatrixXd rhs(m + 1, m);
  rhs.row(0) = r_model.transpose();
  rhs.bottomRows(m) = S_model.transpose();
  const Eigen::LLT<Eigen::MatrixXd> llt(G);
  if (llt.info() != Eigen::Success || !(G.diagonal().minCoeff() > 0.0))
    throw std::invalid_argument("cpo model: H^-1 g lies in the span of H^-1 B (Gram matrix not positive definite)");
  const Eigen::MatrixXd coords = llt.solve(rhs);
  if (!coords.allFinite())
    throw std::invalid_argument("cpo model: Gram matrix too ill-conditioned to express the model");
  Eigen::MatrixXd S_u = rhs.transpose() * coords;  // <u_i, u_j>
  S_u = 0.5 * (S_u + S_u.transpose());
  CpoStep step = solve_cpo_step(q, r_model, S_u, c, delta);
  // x = g_u H^-1 g - U b_u with U = H^-1 g a' + H^-1 B E
  const Eigen::VectorXd a = coords.row(0).transpose();
  const Eigen::MatrixXd E = coords.bottomRows(m);
  step.g_coefficient -= a.dot(step.b_coefficients);
  step.b_coefficients = (E * step.b_coefficients).eval();
  return step;
}

namespace detail {
CpoStep solve_cpo_step_single(double q, double r, double s, double c, double delta) {
  return single(validated(q, Eigen::VectorXd::Constant(1, r), Eigen::MatrixXd::Constant(1, 1, s),
                          Eigen::VectorXd::Constant(1, c), delta));
}
CpoStep solve_cpo_step_general(double q, const Eigen::VectorXd& r, const Eigen::MatrixXd& S,
                               const Eigen::VectorXd& c, double delta) {
  return solve(validated(q, r, S, c, delta), false);
}
CpoStep cpo_recovery_step_general(double q, const Eigen::VectorXd& r, const Eigen::MatrixXd& S,
                                  const Eigen::VectorXd& c, double delta) {
  return recovery_general(validated(q, r, S, c, delta));
}
}  // namespace detail

}  // namespace saferl
