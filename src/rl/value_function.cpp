#include "saferl/rl/value_function.hpp"

#include "saferl/core/conjugate_gradient.hpp"

#include <algorithm>
#include <cmath>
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
  if (options.method == ValueFitMethod::trust_region &&
      !(options.trust_region_kl > 0 && options.trust_region_hessian_share > 0 && options.trust_region_hessian_share <= 1))
    throw std::invalid_argument("value function: the trust region's KL bound must be > 0 and its Hessian's share in (0, 1]");
  net_.initialize(init_rng, options.init);
  x_mean_ = Eigen::VectorXd::Zero(observation_size);
  x_std_ = Eigen::VectorXd::Ones(observation_size);
}

void ValueFunction::predict(const Eigen::Ref<const Eigen::MatrixXd>& observations, Eigen::VectorXd& out) {
  out.resize(observations.cols());
  auto row = Eigen::Map<Eigen::MatrixXd>(out.data(), 1, out.size());
  if (options_.method == ValueFitMethod::adam) {
    net_.predict(observations, ws_, row);
    return;
  }
  const Eigen::MatrixXd z = (observations.colwise() - x_mean_).array().colwise() / x_std_.array();
  net_.predict(z, ws_, row);
  out = (y_mean_ + y_std_ * out.array()).matrix();
}

Eigen::VectorXd ValueFunction::state() const {
  if (options_.method == ValueFitMethod::adam) return {};
  const Eigen::Index d = x_mean_.size();
  Eigen::VectorXd s(2 * d + 2);
  s << x_mean_, x_std_, y_mean_, y_std_;
  return s;
}

void ValueFunction::check_state(const Eigen::Ref<const Eigen::VectorXd>& state) const {
  const Eigen::Index d = x_mean_.size();
  const Eigen::Index expected = options_.method == ValueFitMethod::adam ? 0 : 2 * d + 2;
  if (state.size() != expected)
    throw std::invalid_argument("value function: a state of " + std::to_string(state.size()) + " values, expected " +
                                std::to_string(expected));
  if (expected > 0 && (!state.allFinite() || (state.segment(d, d).array() <= 0).any() || state(2 * d + 1) <= 0))
    throw std::invalid_argument("value function: its standardisation must be finite with positive deviations");
}

void ValueFunction::set_state(const Eigen::Ref<const Eigen::VectorXd>& state) {
  check_state(state);
  if (state.size() == 0) return;
  const Eigen::Index d = x_mean_.size();
  x_mean_ = state.head(d);
  x_std_ = state.segment(d, d);
  y_mean_ = state(2 * d);
  y_std_ = state(2 * d + 1);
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
  if (options_.method == ValueFitMethod::trust_region)
    return fit_trust_region(observations, targets, shuffle_seed, comm, offset, total, loss_before);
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

double ValueFunction::fit_trust_region(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                                       const Eigen::Ref<const Eigen::VectorXd>& targets, std::uint64_t seed,
                                       const Communicator& comm, Eigen::Index offset, Eigen::Index total,
                                       double loss_before) {
  // the authors' optimiser's constants (rllab's ConjugateGradientOptimizer as their script sets it)
  constexpr int kCgIterations = 10, kBacktracks = 15;
  constexpr double kDamping = 1e-5, kBacktrackRatio = 0.8;
  const Eigen::Index n = observations.cols(), d = observations.rows();
  const Eigen::Index p = net_.parameter_count();
  const double count = static_cast<double>(total);
  const double delta = options_.trust_region_kl;
  // the batch's standardisation over every rank's share: the means, then the spread about them
  Eigen::VectorXd moments(d + 1);
  moments.head(d) = observations.rowwise().sum();
  moments(d) = targets.sum();
  comm.sum(moments);
  x_mean_ = moments.head(d) / count;
  y_mean_ = moments(d) / count;
  moments.head(d) = (observations.colwise() - x_mean_).array().square().rowwise().sum();
  moments(d) = (targets.array() - y_mean_).square().sum();
  comm.sum(moments);
  x_std_ = ((moments.head(d) / count).array().sqrt() + 1e-8).matrix();
  y_std_ = std::sqrt(moments(d) / count) + 1e-8;
  const Eigen::MatrixXd z = (observations.colwise() - x_mean_).array().colwise() / x_std_.array();
  const Eigen::RowVectorXd u = ((targets.array() - y_mean_) / y_std_).matrix().transpose();

  MlpWorkspace whole, share;
  Eigen::RowVectorXd f_old = Eigen::RowVectorXd::Zero(n);
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(p);
  if (n > 0) {
    f_old = net_.forward(z, whole).row(0);
    // d/dtheta of mean 0.5 (f - u)^2
    net_.backward(z, whole, (f_old - u) / count, gradient);
  }
  comm.sum(gradient);
  const double loss_old = comm.sum(0.5 * (u - f_old).squaredNorm()) / count;

  // the KL's Hessian on a share of the batch, drawn from the whole batch as one process would
  std::vector<Eigen::Index> order(static_cast<std::size_t>(total));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  const Eigen::Index drawn = std::max<Eigen::Index>(1, static_cast<Eigen::Index>(options_.trust_region_hessian_share * count));
  std::vector<Eigen::Index> held;
  for (Eigen::Index k = 0; k < drawn; ++k) {
    const Eigen::Index col = order[static_cast<std::size_t>(k)] - offset;
    if (col >= 0 && col < n) held.push_back(col);
  }
  Eigen::MatrixXd zs(d, static_cast<Eigen::Index>(held.size()));
  for (std::size_t k = 0; k < held.size(); ++k) zs.col(static_cast<Eigen::Index>(k)) = z.col(held[k]);
  if (!held.empty()) net_.forward(zs, share);
  Eigen::VectorXd product(p);
  const LinearOperator hessian = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
    // (1 / |S|) sum_S J' (J v) + damping v: the mean KL's Hessian at theta_old
    out.setZero(p);
    if (!held.empty()) {
      const Eigen::MatrixXd jv = net_.jvp(zs, share, v) / static_cast<double>(drawn);
      net_.backward(zs, share, jv, product);
      out = product;
    }
    comm.sum(out);
    out += kDamping * v;
  };
  ConjugateGradientOptions cg;
  cg.max_iterations = kCgIterations;
  const Eigen::VectorXd direction = conjugate_gradient(hessian, gradient, cg).x;
  Eigen::VectorXd curvature(p);
  hessian(direction, curvature);
  double scale = std::sqrt(2.0 * delta / (direction.dot(curvature) + 1e-8));
  if (!std::isfinite(scale)) scale = 1.0;
  const Eigen::VectorXd theta_old = net_.parameters();
  double ratio = 1.0;
  for (int k = 0; k < kBacktracks; ++k, ratio *= kBacktrackRatio) {
    net_.set_parameters(theta_old - (ratio * scale) * direction);
    Eigen::RowVectorXd f = Eigen::RowVectorXd::Zero(n);
    if (n > 0) f = net_.forward(z, whole).row(0);
    Eigen::VectorXd sums(2);
    sums << 0.5 * (u - f).squaredNorm(), 0.5 * (f - f_old).squaredNorm();
    comm.sum(sums);
    const double loss = sums(0) / count, kl = sums(1) / count;
    if (loss < loss_old && kl <= delta) return loss_before;
  }
  net_.set_parameters(theta_old);  // no step lowered the loss within the bound: none taken
  return loss_before;
}

}  // namespace saferl
