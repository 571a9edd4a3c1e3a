#include "saferl/nn/adam.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace saferl {

Adam::Adam(Eigen::Index parameter_count, AdamOptions options)
    : options_(options),
      m_(Eigen::VectorXd::Zero(parameter_count)),
      v_(Eigen::VectorXd::Zero(parameter_count)) {
  if (!(options_.learning_rate > 0.0))
    throw std::invalid_argument("Adam: learning_rate must be > 0");
  if (!(options_.beta1 >= 0.0 && options_.beta1 < 1.0))
    throw std::invalid_argument("Adam: beta1 must be in [0, 1)");
  if (!(options_.beta2 >= 0.0 && options_.beta2 < 1.0))
    throw std::invalid_argument("Adam: beta2 must be in [0, 1)");
  if (!(options_.epsilon > 0.0)) throw std::invalid_argument("Adam: epsilon must be > 0");
}

void Adam::step(Eigen::Ref<Eigen::VectorXd> parameters,
                const Eigen::Ref<const Eigen::VectorXd>& gradient) {
  if (parameters.size() != m_.size() || gradient.size() != m_.size())
    throw std::invalid_argument("Adam::step: expected " + std::to_string(m_.size()) +
                                " parameters and gradient entries");
  ++t_;
  m_ = options_.beta1 * m_ + (1.0 - options_.beta1) * gradient;
  v_ = options_.beta2 * v_ + (1.0 - options_.beta2) * gradient.cwiseAbs2();
  const double correction1 = 1.0 - std::pow(options_.beta1, static_cast<double>(t_));
  const double correction2 = 1.0 - std::pow(options_.beta2, static_cast<double>(t_));
  const double step_size = options_.learning_rate * std::sqrt(correction2) / correction1;
  // lr * m_hat / (sqrt(v_hat) + eps) with m_hat = m / correction1, v_hat = v / correction2,
  // rearranged so that the update is one pass over the vectors
  parameters.array() -= step_size * m_.array() /
                        (v_.array().sqrt() + options_.epsilon * std::sqrt(correction2));
}

void Adam::set_state(const Eigen::VectorXd& first_moment, const Eigen::VectorXd& second_moment,
                     std::int64_t step_count) {
  if (first_moment.size() != m_.size() || second_moment.size() != v_.size() || step_count < 0)
    throw std::invalid_argument("Adam::set_state: state does not match the parameter count");
  m_ = first_moment;
  v_ = second_moment;
  t_ = step_count;
}

}  // namespace saferl

namespace saferl {

void Adam::set_learning_rate(double learning_rate) {
  if (!(learning_rate > 0.0)) throw std::invalid_argument("Adam: learning_rate must be > 0");
  options_.learning_rate = learning_rate;
}

}  // namespace saferl
