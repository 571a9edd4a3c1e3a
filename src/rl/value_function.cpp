#include "saferl/rl/value_function.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <type_traits>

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
      options_(options),
      float_net_(net_.spec()) {
  if (options.epochs < 0 || options.minibatch < 1)
    throw std::invalid_argument("value function: epochs must be >= 0 and minibatch >= 1");
  net_.initialize(init_rng, options.init);
}

void ValueFunction::predict(const Eigen::Ref<const Eigen::MatrixXd>& observations, Eigen::VectorXd& out) {
  out.resize(observations.cols());
  net_.predict(observations, ws_, Eigen::Map<Eigen::MatrixXd>(out.data(), 1, out.size()));
}

double ValueFunction::fit(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                          const Eigen::Ref<const Eigen::VectorXd>& targets, std::uint64_t shuffle_seed) {
  return fit(observations, targets, shuffle_seed, single_process(), 0, observations.cols());
}

template <class Scalar>
void ValueFunction::minibatch_gradient(
    const BasicMlp<Scalar>& net, Passes<Scalar>& passes,
    const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>>& observations,
    const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>& targets, const std::vector<Eigen::Index>& order,
    Eigen::Index start, Eigen::Index minibatch, Eigen::Index offset) {
  const Eigen::Index n = observations.cols();
  // the minibatch's members held here, in minibatch order
  Eigen::Index held = 0;
  for (Eigen::Index j = 0; j < minibatch; ++j) {
    const Eigen::Index col = order[static_cast<std::size_t>(start + j)] - offset;
    if (col >= 0 && col < n) ++held;
  }
  if (held == 0) {
    gradient_.setZero();
    return;
  }
  passes.minibatch.resize(observations.rows(), held);
  passes.minibatch_targets.resize(held);
  for (Eigen::Index j = 0, k = 0; j < minibatch; ++j) {
    const Eigen::Index col = order[static_cast<std::size_t>(start + j)] - offset;
    if (col < 0 || col >= n) continue;
    passes.minibatch.col(k) = observations.col(col);
    passes.minibatch_targets(k++) = targets(col);
  }
  const auto& pred = net.forward(passes.minibatch, passes.workspace);
  // d/dV of mean (V - y)^2 = 2 (V - y) / mb
  passes.output_gradient =
      (Scalar(2) / static_cast<Scalar>(minibatch)) * (pred.row(0) - passes.minibatch_targets.transpose());
  if constexpr (std::is_same_v<Scalar, double>) {
    net.backward(passes.minibatch, passes.workspace, passes.output_gradient, gradient_);
  } else {
    passes.gradient.resize(net.parameter_count());
    net.backward(passes.minibatch, passes.workspace, passes.output_gradient, passes.gradient);
    gradient_ = passes.gradient.template cast<double>();
  }
}

double ValueFunction::fit(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                          const Eigen::Ref<const Eigen::VectorXd>& targets, std::uint64_t shuffle_seed,
                          const Communicator& comm, Eigen::Index offset, Eigen::Index total,
                          const Eigen::VectorXd* predictions) {
  const Eigen::Index n = observations.cols();
  if (offset < 0 || offset + n > total) throw std::invalid_argument("value function: the share is outside the batch");
  if (predictions != nullptr && predictions->size() != n)
    throw std::invalid_argument("value function: " + std::to_string(predictions->size()) + " predictions for " +
                                std::to_string(n) + " observations");
  Eigen::VectorXd v;
  if (predictions == nullptr) predict(observations, v);
  const Eigen::VectorXd& before = predictions != nullptr ? *predictions : v;
  const double loss_before = comm.sum((before - targets).squaredNorm()) / static_cast<double>(total);
  std::vector<Eigen::Index> order(static_cast<std::size_t>(total));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(shuffle_seed);
  const Eigen::Index mb = std::min<Eigen::Index>(options_.minibatch, total);
  begin_steps(observations, targets);
  for (int epoch = 0; epoch < options_.epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    for (Eigen::Index s = 0; s + mb <= total; s += mb) step(observations, targets, order, s, mb, comm, offset);
  }
  return loss_before;
}

void ValueFunction::begin_steps(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                                const Eigen::Ref<const Eigen::VectorXd>& targets) {
  gradient_.resize(net_.parameter_count());
  if (options_.precision == Precision::float32) {
    float_passes_.observations = observations.cast<float>();
    float_passes_.targets = targets.cast<float>();
    float_net_.set_parameters(net_.parameters().cast<float>());
  }
}

void ValueFunction::step(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                         const Eigen::Ref<const Eigen::VectorXd>& targets, const std::vector<Eigen::Index>& order,
                         Eigen::Index start, Eigen::Index size, const Communicator& comm, Eigen::Index offset) {
  const bool single = options_.precision == Precision::float32;
  if (single) {
    minibatch_gradient<float>(float_net_, float_passes_, float_passes_.observations, float_passes_.targets, order, start,
                              size, offset);
  } else {
    minibatch_gradient<double>(net_, double_passes_, observations, targets, order, start, size, offset);
  }
  comm.sum(gradient_);
  theta_ = net_.parameters();
  if (options_.l2 > 0) gradient_ += options_.l2 * theta_;
  if (options_.max_grad_norm > 0) {
    const double norm = gradient_.norm();
    if (norm > options_.max_grad_norm) gradient_ *= options_.max_grad_norm / norm;
  }
  adam_.step(theta_, gradient_);
  net_.set_parameters(theta_);
  if (single) float_net_.set_parameters(theta_.cast<float>());
}

}  // namespace saferl
