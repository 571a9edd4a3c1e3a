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
  gradient_.resize(net_.parameter_count());
  double loss_before = 0.0;
  for (int k = 0; k < options_.steps || k == 0; ++k) {
    const Eigen::MatrixXd& p = net_.forward(observations, ws_);
    const Eigen::RowVectorXd residual = p.row(0) - labels.transpose();
    if (k == 0) loss_before = comm.sum(residual.squaredNorm()) / n;
    if (k >= options_.steps) break;
    net_.backward(observations, ws_, (2.0 / n) * residual, gradient_);
    comm.sum(gradient_);
    theta_ = net_.parameters();
    adam_.step(theta_, gradient_);
    net_.set_parameters(theta_);
  }
  return loss_before;
}

}  // namespace saferl
