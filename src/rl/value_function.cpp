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
  return fit(observations, targets, shuffle_seed, single_process(), 0, observations.cols());
}

double ValueFunction::fit(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                          const Eigen::Ref<const Eigen::VectorXd>& targets, std::uint64_t shuffle_seed,
                          const Communicator& comm, Eigen::Index offset, Eigen::Index total) {
  const Eigen::Index n = observations.cols();
  if (offset < 0 || offset + n > total) throw std::invalid_argument("value function: the share is outside the batch");
  Eigen::VectorXd v;
  predict(observations, v);
  const double loss_before = comm.sum((v - targets).squaredNorm()) / static_cast<double>(total);
  std::vector<Eigen::Index> order(static_cast<std::size_t>(total));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(shuffle_seed);
  const Eigen::Index mb = std::min<Eigen::Index>(options_.minibatch, total);
  gradient_.resize(net_.parameter_count());
  Eigen::VectorXd y;
  for (int epoch = 0; epoch < options_.epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    for (Eigen::Index s = 0; s + mb <= total; s += mb) {
      // the minibatch's members held here, in minibatch order
      Eigen::Index held = 0;
      for (Eigen::Index j = 0; j < mb; ++j) {
        const Eigen::Index col = order[static_cast<std::size_t>(s + j)] - offset;
        if (col >= 0 && col < n) ++held;
      }
      minibatch_obs_.resize(observations.rows(), held);
      y.resize(held);
      for (Eigen::Index j = 0, k = 0; j < mb; ++j) {
        const Eigen::Index col = order[static_cast<std::size_t>(s + j)] - offset;
        if (col < 0 || col >= n) continue;
        minibatch_obs_.col(k) = observations.col(col);
        y(k++) = targets(col);
      }
      if (held > 0) {
        const Eigen::MatrixXd& pred = net_.forward(minibatch_obs_, minibatch_ws_);
        // d/dV of mean (V - y)^2 = 2 (V - y) / mb
        gradient_out_ = (2.0 / static_cast<double>(mb)) * (pred.row(0) - y.transpose());
        net_.backward(minibatch_obs_, minibatch_ws_, gradient_out_, gradient_);
      } else {
        gradient_.setZero();
      }
      comm.sum(gradient_);
      theta_ = net_.parameters();
      if (options_.l2 > 0) gradient_ += options_.l2 * theta_;
      adam_.step(theta_, gradient_);
      net_.set_parameters(theta_);
    }
  }
  return loss_before;
}

}  // namespace saferl
