#include "saferl/nn/activation.hpp"

#include <stdexcept>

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

void apply_activation(Activation activation, Eigen::Ref<Eigen::MatrixXd> x) {
  switch (activation) {
    // tanh(x) = 1 - 2 / (exp(2x) + 1): Eigen vectorises exp for doubles but not tanh, and the
    // scalar tanh was most of a forward pass (measured: bench BM_PolicyForward). The error is a
    // few ulp of 1 in absolute terms (<= 4e-16), which is all an activation needs; exp overflow
    // gives exactly +-1 and NaN stays NaN.
    case Activation::tanh: x = 1.0 - 2.0 / ((2.0 * x.array()).exp() + 1.0); break;
    case Activation::relu: x = x.array().max(0.0); break;
    case Activation::sigmoid: x = (1.0 + (-x.array()).exp()).inverse(); break;
    case Activation::identity: break;
  }
}

void multiply_by_derivative(Activation activation, const Eigen::Ref<const Eigen::MatrixXd>& z,
                            const Eigen::Ref<const Eigen::MatrixXd>& y,
                            Eigen::Ref<Eigen::MatrixXd> grad) {
  switch (activation) {
    case Activation::tanh: grad.array() *= 1.0 - y.array().square(); break;
    case Activation::relu: grad.array() *= (z.array() > 0.0).cast<double>(); break;
    case Activation::sigmoid: grad.array() *= y.array() * (1.0 - y.array()); break;
    case Activation::identity: break;
  }
}

}  // namespace saferl
