#include "saferl/nn/activation.hpp"

#include <stdexcept>
#include <type_traits>

namespace saferl {

Activation parse_activation(std::string_view name) {
  if (name == "tanh") return Activation::tanh;
  if (name == "relu") return Activation::relu;
  if (name == "sigmoid") return Activation::sigmoid;
  if (name == "identity") return Activation::identity;
  throw std::invalid_argument("unknown activation '" + std::string(name) +
                              "' (allowed: tanh, relu, sigmoid, identity)");
}

std::string to_string(Activation activation) {
  switch (activation) {
    case Activation::tanh: return "tanh";
    case Activation::relu: return "relu";
    case Activation::sigmoid: return "sigmoid";
    case Activation::identity: return "identity";
  }
  return "unknown";
}

namespace {
template <class Matrix>
void apply(Activation activation, Eigen::Ref<Matrix> x) {
  using Scalar = typename Matrix::Scalar;
  const Scalar one(1), two(2), zero(0);
  switch (activation) {
    // double: tanh(x) = 1 - 2 / (exp(2x) + 1): Eigen vectorises exp but not tanh in double, and
    // the scalar tanh was most of a forward pass (measured: bench BM_PolicyForward). The error is
    // a few ulp of 1 in absolute terms (<= 4e-16), which is all an activation needs; exp overflow
    // gives exactly +-1 and NaN stays NaN. float: Eigen's own vectorised tanh (a rational
    // approximation, exact to a few ulp, +-1 beyond |x| ~ 8), which has no division by exp and
    // made the float value fit faster (docs/PERFORMANCE.md, "The fits in single precision").
    case Activation::tanh:
      if constexpr (std::is_same_v<Scalar, float>) {
        x = x.array().tanh();
      } else {
        x = one - two / ((two * x.array()).exp() + one);
      }
      break;
    case Activation::relu: x = x.array().max(zero); break;
    case Activation::sigmoid: x = (one + (-x.array()).exp()).inverse(); break;
    case Activation::identity: break;
  }
}

template <class Matrix>
void derivative(Activation activation, const Eigen::Ref<const Matrix>& z, const Eigen::Ref<const Matrix>& y,
                Eigen::Ref<Matrix> grad) {
  using Scalar = typename Matrix::Scalar;
  const Scalar one(1), zero(0);
  switch (activation) {
    case Activation::tanh: grad.array() *= one - y.array().square(); break;
    case Activation::relu: grad.array() *= (z.array() > zero).template cast<Scalar>(); break;
    case Activation::sigmoid: grad.array() *= y.array() * (one - y.array()); break;
    case Activation::identity: break;
  }
}
}  // namespace

void apply_activation(Activation activation, Eigen::Ref<Eigen::MatrixXd> x) { apply<Eigen::MatrixXd>(activation, x); }
void apply_activation(Activation activation, Eigen::Ref<Eigen::MatrixXf> x) { apply<Eigen::MatrixXf>(activation, x); }

void multiply_by_derivative(Activation activation, const Eigen::Ref<const Eigen::MatrixXd>& z,
                            const Eigen::Ref<const Eigen::MatrixXd>& y, Eigen::Ref<Eigen::MatrixXd> grad) {
  derivative<Eigen::MatrixXd>(activation, z, y, grad);
}
void multiply_by_derivative(Activation activation, const Eigen::Ref<const Eigen::MatrixXf>& z,
                            const Eigen::Ref<const Eigen::MatrixXf>& y, Eigen::Ref<Eigen::MatrixXf> grad) {
  derivative<Eigen::MatrixXf>(activation, z, y, grad);
}

}  // namespace saferl
