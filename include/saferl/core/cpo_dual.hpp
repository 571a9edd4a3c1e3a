#pragma once
// The CPO step subproblem (paper eq. 11) and its dual (eq. 12-13), with recovery (eq. 14).
//
// Convention used throughout saferl (and tested): the trust region is (1/2) x'Hx <= delta, as in
// eq. (11), with delta = delta_KL (0.01 in the paper). Appendix 10.2 writes x'Hx <= delta and
// minimises g'x; its formulas are translated here with g -> -g and delta -> 2 delta, so that
//   lambda_a = sqrt((q - r^2/s) / (2 delta - c^2/s)),  lambda_b = sqrt(q / (2 delta)),
//   nu = max(0, (lambda c + r) / s),                     x* = (1/lambda) H^-1 (g - nu b).

#include <Eigen/Core>

namespace saferl {

// Paper eq. (11): maximise g'x  s.t.  c_i + b_i'x <= 0 (i = 1..m),  (1/2) x'Hx <= delta.
// Inputs: q = g'H^-1 g, r = B'H^-1 g (m), S = B'H^-1 B (m x m), c (m), delta > 0.
// When feasible, the solution is x* = (1/lambda) H^-1 (g - B nu)   (paper eq. 13).
//
// feasible is false exactly when no x in the trust region satisfies every linear constraint;
// then lambda = 0 and nu = 0, and cpo_recovery_step() gives the step to take.
// Two degenerate feasible problems have no finite dual solution that reproduces x* through
// eq. (13): g = B nu for some nu >= 0 in the H^-1 metric (including g = 0), reported as
// lambda = 0, and a feasible set that is a single point (the constraint planes just touch the
// trust region), reported as lambda = +infinity. In every case the values are never NaN, and
// solve_cpo_step() gives the finite step.
struct CpoDual {
  bool feasible;
  double lambda;
  Eigen::VectorXd nu;
};

CpoDual solve_cpo_dual(double q, const Eigen::VectorXd& r, const Eigen::MatrixXd& S,
                       const Eigen::VectorXd& c, double delta);

// The feasibility cases of the single-constraint update, numbered as in the authors' code so
// that logs compare; for m > 1 the natural generalisation (see solve_cpo_step).
enum class CpoCase : int {
  infeasible_recovery = 0,         // no feasible step: recovery (eq. 14)
  infeasible_point_feasible_step = 1,  // some c_i >= 0, but the trust region reaches feasibility
  constraint_cuts_region = 2,      // all c_i < 0, some constraint plane cuts the trust region
  region_all_feasible = 3,         // every point of the trust region is feasible: TRPO step
};

// The proposed step written on the two directions CG computes, always finite:
//   x = g_coefficient * H^-1 g - H^-1 B b_coefficients.
// Feasible: g_coefficient = 1/lambda, b_coefficients = nu/lambda (their limits when degenerate).
// Recovery: g_coefficient = 0.
struct CpoStep {
  CpoCase kind = CpoCase::infeasible_recovery;
  double lambda = 0.0;
  Eigen::VectorXd nu;
  double g_coefficient = 0.0;
  Eigen::VectorXd b_coefficients;
  // predictions of the linear/quadratic model at x, from q, r, S alone
  double objective = 0.0;               // g'x
  Eigen::VectorXd constraint_values;    // c + B'x
  double trust_region_value = 0.0;      // (1/2) x'Hx
};

// Solves (11): the optimal step when feasible, the recovery step otherwise.
// m = 1 uses the closed form of Theorem 2; m > 1 enumerates active sets of the dual (12)
// (2^m small systems: meant for a handful of constraints; m <= 16 is accepted).
// Throws std::invalid_argument, naming the input, on non-finite values, mismatched sizes,
// delta <= 0, a non-symmetric S, or q or diag(S) clearly negative.
CpoStep solve_cpo_step(double q, const Eigen::VectorXd& r, const Eigen::MatrixXd& S,
                       const Eigen::VectorXd& c, double delta);

// Recovery proposal when (11) is infeasible. m = 1: eq. (14),
//   x = -sqrt(2 delta / s) H^-1 b,
// the trust-region step that decreases the constraint most. m > 1: the trust-region step that
// minimises the worst linearised constraint, min_x max_i (c_i + b_i'x) s.t. (1/2) x'Hx <= delta,
// which is eq. (14) again for m = 1. A constraint with b_i = 0 cannot be moved and is left as it
// is. Valid for any input (also feasible ones), so callers may use it on its own.
CpoStep cpo_recovery_step(double q, const Eigen::VectorXd& r, const Eigen::MatrixXd& S,
                          const Eigen::VectorXd& c, double delta);

// (11) with a different linear model of the constraints than the trust region's directions:
// the step x = a H^-1 g - H^-1 B beta on the span CG computes that maximises g'x subject to
// (1/2) x'Hx <= delta (measured with q, r, S as above) and c_i + r_model_i a - (S_model beta)_i <= 0,
// where r_model and S_model are the model's values of b_i'H^-1 g and b_i'H^-1 b_j (S_model need
// not be symmetric: row i is constraint i). With r_model = r and S_model = S it is solve_cpo_step.
// Solved exactly by writing the model's constraint functionals as vectors u_i in the span,
// <u_i, H^-1 g>_H = r_model_i and <u_i, H^-1 b_j>_H = S_model_ij, and calling solve_cpo_step
// with them; kind, lambda and nu are those of that problem, the coefficients are on g and B.
// Needs the Gram matrix [[q, r'], [r, S]] positive definite (H^-1 g not in the span of H^-1 B);
// throws std::invalid_argument otherwise.
CpoStep solve_cpo_step_with_model(double q, const Eigen::VectorXd& r, const Eigen::MatrixXd& S,
                                  const Eigen::VectorXd& c, double delta, const Eigen::VectorXd& r_model,
                                  const Eigen::MatrixXd& S_model);

namespace detail {
// The two solution routes, exposed so that tests can hold one against the other.
CpoStep solve_cpo_step_single(double q, double r, double s, double c, double delta);
CpoStep solve_cpo_step_general(double q, const Eigen::VectorXd& r, const Eigen::MatrixXd& S,
                               const Eigen::VectorXd& c, double delta);
CpoStep cpo_recovery_step_general(double q, const Eigen::VectorXd& r, const Eigen::MatrixXd& S,
                                  const Eigen::VectorXd& c, double delta);
}  // namespace detail

}  // namespace saferl
