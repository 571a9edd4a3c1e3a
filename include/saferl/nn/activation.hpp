#pragma once
// Elementwise activations of the multilayer perceptron.

#include <Eigen/Core>
#include <string>
#include <string_view>

namespace saferl {

enum class Activation { tanh, relu, sigmoid, identity };

// "tanh", "relu", "sigmoid", "identity"; throws std::invalid_argument naming the allowed values
Activation parse_activation(std::string_view name);
std::string to_string(Activation activation);

// in place: x <- f(x)
void apply_activation(Activation activation, Eigen::Ref<Eigen::MatrixXd> x);
void apply_activation(Activation activation, Eigen::Ref<Eigen::MatrixXf> x);
// in place: grad <- grad * f'(z), from the pre-activation z and the output y = f(z)
void multiply_by_derivative(Activation activation, const Eigen::Ref<const Eigen::MatrixXd>& z,
                            const Eigen::Ref<const Eigen::MatrixXd>& y,
                            Eigen::Ref<Eigen::MatrixXd> grad);
void multiply_by_derivative(Activation activation, const Eigen::Ref<const Eigen::MatrixXf>& z,
                            const Eigen::Ref<const Eigen::MatrixXf>& y,
                            Eigen::Ref<Eigen::MatrixXf> grad);

}  // namespace saferl
