#pragma once
// Central finite differences, the independent route that analytic derivatives are checked on.

#include <Eigen/Core>
#include <algorithm>
#include <functional>

namespace saferl::testing {

inline Eigen::VectorXd numerical_gradient(const std::function<double(const Eigen::VectorXd&)>& f,
                                          Eigen::VectorXd x, double h = 1e-5) {
  Eigen::VectorXd grad(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double saved = x(i);
    x(i) = saved + h;
    const double up = f(x);
    x(i) = saved - h;
    const double down = f(x);
    x(i) = saved;
    grad(i) = (up - down) / (2.0 * h);
  }
  return grad;
}

// |a - b| / max(|a|, |b|), norm-wise
inline double relative_error(const Eigen::Ref<const Eigen::MatrixXd>& a,
                             const Eigen::Ref<const Eigen::MatrixXd>& b) {
  const double scale = std::max(a.norm(), b.norm());
  return scale == 0.0 ? 0.0 : (a - b).norm() / scale;
}

}  // namespace saferl::testing
