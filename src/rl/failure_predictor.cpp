#include "saferl/rl/failure_predictor.hpp"

#include <algorithm>
#include <stdexcept>
#include <type_traits>

namespace saferl {

FailurePredictor::FailurePredictor(int observation_size, const FailurePredictorOptions& options,
                                   std::mt19937_64& init_rng)
    : options_(options),
      net_(MlpSpec{{observation_size, 32, 1}, Activation::sigmoid, Activation::sigmoid}),
      adam_(net_.parameter_count(), AdamOptions{options.learning_rate}),
      float_net_(net_.spec()) {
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
  out.resize(observations.cols());
  net_.predict(observations, ws_, Eigen::Map<Eigen::MatrixXd>(out.data(), 1, out.size()));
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

template <class Scalar>
double FailurePredictor::batch_pass(
    const BasicMlp<Scalar>& net, Passes<Scalar>& passes,
    const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>>& observations,
    const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>& labels, double total, bool gradient) {
  // over blocks of columns, so that a block's activations stay in cache between the forward and
  // the reverse pass (measured: the full-batch passes were memory-bound); gradients add up
  const Eigen::Index cols = observations.cols();
  if (gradient) gradient_.setZero();
  passes.block_gradient.resize(net.parameter_count());
  double squared_error = 0.0;
  for (Eigen::Index start = 0; start < cols; start += kBlock) {
    const Eigen::Index width = std::min(kBlock, cols - start);
    const auto block = observations.middleCols(start, width);
    const auto& p = net.forward(block, passes.workspace);
    passes.residual = p.row(0) - labels.segment(start, width).transpose();
    squared_error += static_cast<double>(passes.residual.squaredNorm());
    if (!gradient) continue;
    passes.residual *= static_cast<Scalar>(2.0 / total);
    net.backward(block, passes.workspace, passes.residual, passes.block_gradient);
    if constexpr (std::is_same_v<Scalar, double>) {
      gradient_ += passes.block_gradient;
    } else {
      gradient_ += passes.block_gradient.template cast<double>();
    }
  }
  return squared_error;
}

double FailurePredictor::fit(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                             const Eigen::Ref<const Eigen::VectorXd>& labels, const Communicator& comm,
                             Eigen::Index total) {
  const auto n = static_cast<double>(total);
  gradient_.resize(net_.parameter_count());
  const bool single = options_.precision == Precision::float32;
  if (single) {
    float_passes_.observations = observations.cast<float>();
    float_passes_.labels = labels.cast<float>();
    float_net_.set_parameters(net_.parameters().cast<float>());
  }
  double loss_before = 0.0;
  for (int k = 0; k < options_.steps || k == 0; ++k) {
    const bool step = k < options_.steps;
    const double squared_error =
        single ? batch_pass<float>(float_net_, float_passes_, float_passes_.observations, float_passes_.labels, n, step)
               : batch_pass<double>(net_, double_passes_, observations, labels, n, step);
    if (k == 0) loss_before = comm.sum(squared_error) / n;
    if (!step) break;
    comm.sum(gradient_);
    theta_ = net_.parameters();
    adam_.step(theta_, gradient_);
    net_.set_parameters(theta_);
    if (single) float_net_.set_parameters(theta_.cast<float>());
  }
  return loss_before;
}

}  // namespace saferl
