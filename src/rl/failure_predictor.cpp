#include "saferl/rl/failure_predictor.hpp"

#include <stdexcept>

namespace saferl {

FailurePredictor::FailurePredictor(int observation_size, const FailurePredictorOptions& options,
                                   std::mt19937_64& init_rng)
    : options_(options),
      net_(MlpSpec{{observation_size, 32, 1}, Activation::sigmoid, Activation::sigmoid}),
      adam_(net_.parameter_count(), AdamOptions{options.learning_rate}) {
  if (options.horizon < 1) throw std::invalid_argument("failure predictor: horizon must be >= 1");
  if (options.steps < 0) throw std::invalid_argument("failure predictor: steps must be >= 0");
  if (!(options.alpha >= 0)) throw std::invalid_argument("failure predictor: alpha must be >= 0");
  net_.initialize_glorot(init_rng);
}

void FailurePredictor::predict(const Eigen::Ref<const Eigen::MatrixXd>& observations, Eigen::VectorXd& out) {
  if (!fitted()) {
    out.setZero(observations.cols());
    return;
  }
  out = net_.forward(observations, ws_).row(0).transpose();
}

Eigen::VectorXd FailurePredictor::labels(const Batch& batch, int cost) const {
  const Eigen::Index n = batch.size();
  Eigen::VectorXd y(n);
  // steps until the next cost within the episode, scanning backwards; large when none
  Eigen::Index until_cost = n + options_.horizon;
  for (Eigen::Index t = n - 1; t >= 0; --t) {
    const auto i = static_cast<std::size_t>(t);
    if (batch.terminal[i] || batch.cut[i]) until_cost = n + options_.horizon;  // a new episode ends here
    if (batch.costs(cost, t) > 0) until_cost = 0; else ++until_cost;
    y(t) = until_cost < options_.horizon ? 1.0 : 0.0;
  }
  return y;
}

double FailurePredictor::fit(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                             const Eigen::Ref<const Eigen::VectorXd>& labels) {
  return fit(observations, labels, single_process(), observations.cols());
}

double FailurePredictor::fit(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                             const Eigen::Ref<const Eigen::VectorXd>& labels, const Communicator& comm,
                             Eigen::Index total) {
  const auto n = static_cast<double>(total);
  const Eigen::Index cols = observations.cols();
  gradient_.resize(net_.parameter_count());
  block_gradient_.resize(net_.parameter_count());
  double loss_before = 0.0;
  for (int k = 0; k < options_.steps || k == 0; ++k) {
    // over blocks of columns, so that a block's activations stay in cache between the forward and
    // the reverse pass (measured: the full-batch passes were memory-bound); gradients add up
    gradient_.setZero();
    double squared_error = 0.0;
    for (Eigen::Index start = 0; start < cols; start += kBlock) {
      const Eigen::Index width = std::min(kBlock, cols - start);
      const auto block = observations.middleCols(start, width);
      const Eigen::MatrixXd& p = net_.forward(block, ws_);
      residual_ = p.row(0) - labels.segment(start, width).transpose();
      squared_error += residual_.squaredNorm();
      if (k >= options_.steps) continue;
      residual_ *= 2.0 / n;
      net_.backward(block, ws_, residual_, block_gradient_);
      gradient_ += block_gradient_;
    }
    if (k == 0) loss_before = comm.sum(squared_error) / n;
    if (k >= options_.steps) break;
    comm.sum(gradient_);
    theta_ = net_.parameters();
    adam_.step(theta_, gradient_);
    net_.set_parameters(theta_);
  }
  return loss_before;
}

}  // namespace saferl
