#include "saferl/rl/value_function.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace saferl {

namespace {
MlpSpec value_spec(int observation_size, const std::vector<int>& hidden, Activation activation) {
  MlpSpec spec;
  spec.layer_sizes.push_back(observation_size);
  for (int h : hidden) spec.layer_sizes.push_back(h);
  spec.layer_sizes.push_back(1);
  spec.hidden_activation = activation;
  return spec;
}
}  // namespace

ValueFunction::ValueFunction(int observation_size, const std::vector<int>& hidden, Activation activation,
                             const ValueFitOptions& options, std::mt19937_64& init_rng)
    : net_(value_spec(observation_size, hidden, activation)),
      adam_(net_.parameter_count(), AdamOptions{options.learning_rate}),
      options_(options) {
  if (options.epochs < 0 || options.minibatch < 1)
    throw std::invalid_argument("value function: epochs must be >= 0 and minibatch >= 1");
  net_.initialize_glorot(init_rng);
}

void ValueFunction::predict(const Eigen::Ref<const Eigen::MatrixXd>& observations, Eigen::VectorXd& out) {
  out = net_.forward(observations, ws_).row(0).transpose();
}

double ValueFunction::fit(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                          const Eigen::Ref<const Eigen::VectorXd>& targets, std::uint64_t shuffle_seed) {
  const Eigen::Index n = observations.cols();
  Eigen::VectorXd v;
  predict(observations, v);
  const double loss_before = (v - targets).squaredNorm() / static_cast<double>(n);
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(shuffle_seed);
  const Eigen::Index mb = std::min<Eigen::Index>(options_.minibatch, n);
  gradient_.resize(net_.parameter_count());
  for (int epoch = 0; epoch < options_.epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    for (Eigen::Index s = 0; s + mb <= n; s += mb) {
      minibatch_obs_.resize(observations.rows(), mb);
      Eigen::VectorXd y(mb);
      for (Eigen::Index j = 0; j < mb; ++j) {
        minibatch_obs_.col(j) = observations.col(order[static_cast<std::size_t>(s + j)]);
        y(j) = targets(order[static_cast<std::size_t>(s + j)]);
      }
      const Eigen::MatrixXd& pred = net_.forward(minibatch_obs_, minibatch_ws_);
      // d/dV of mean (V - y)^2 = 2 (V - y) / mb
      gradient_out_ = (2.0 / static_cast<double>(mb)) * (pred.row(0) - y.transpose());
      net_.backward(minibatch_obs_, minibatch_ws_, gradient_out_, gradient_);
      theta_ = net_.parameters();
      if (options_.l2 > 0) gradient_ += options_.l2 * theta_;
      adam_.step(theta_, gradient_);
      net_.set_parameters(theta_);
    }
  }
  return loss_before;
}

}  // namespace saferl
