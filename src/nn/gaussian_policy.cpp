#include "saferl/nn/gaussian_policy.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace saferl {
namespace {

MlpSpec mean_network_spec(const GaussianPolicySpec& spec) {
  if (spec.observation_size < 1 || spec.action_size < 1)
    throw std::invalid_argument("GaussianPolicy: observation_size and action_size must be >= 1");
  if (!(spec.initial_std > 0.0) || !std::isfinite(spec.initial_std))
    throw std::invalid_argument("GaussianPolicy: initial_std must be finite and > 0");
  if (!(spec.output_scale > 0.0) || !std::isfinite(spec.output_scale))
    throw std::invalid_argument("GaussianPolicy: output_scale must be finite and > 0");
  MlpSpec net;
  net.layer_sizes.push_back(spec.observation_size);
  for (int h : spec.hidden_sizes) net.layer_sizes.push_back(h);
  net.layer_sizes.push_back(spec.action_size);
  net.hidden_activation = spec.hidden_activation;
  net.output_activation = Activation::identity;
  return net;
}

void check_batch(const char* what, Eigen::Index rows, Eigen::Index expected_rows,
                 Eigen::Index cols, Eigen::Index expected_cols) {
  if (rows != expected_rows || cols != expected_cols)
    throw std::invalid_argument(std::string("GaussianPolicy: ") + what + " is " +
                                std::to_string(rows) + " x " + std::to_string(cols) +
                                ", expected " + std::to_string(expected_rows) + " x " +
                                std::to_string(expected_cols));
}

const double kHalfLogTwoPi = 0.5 * std::log(2.0 * std::numbers::pi);

}  // namespace

GaussianPolicy::GaussianPolicy(const GaussianPolicySpec& spec)
    : mean_network_(mean_network_spec(spec)),
      log_std_(Eigen::VectorXd::Constant(spec.action_size, std::log(spec.initial_std))),
      initial_std_(spec.initial_std),
      output_scale_(spec.output_scale),
      init_(spec.init) {}

void GaussianPolicy::initialize(std::mt19937_64& rng) {
  mean_network_.initialize(rng, init_);
  if (output_scale_ != 1.0) {
    Eigen::VectorXd theta = mean_network_.parameters();
    const int last = mean_network_.layer_count() - 1;
    const Eigen::Index size = mean_network_.weight(last).size();
    const Eigen::Index offset = mean_network_.weight(last).data() - mean_network_.parameters().data();
    theta.segment(offset, size) *= output_scale_;
    mean_network_.set_parameters(theta);
  }
  log_std_.setConstant(std::log(initial_std_));
}

Eigen::VectorXd GaussianPolicy::parameters() const {
  Eigen::VectorXd theta(parameter_count());
  theta << mean_network_.parameters(), log_std_;
  return theta;
}

void GaussianPolicy::set_parameters(const Eigen::Ref<const Eigen::VectorXd>& parameters) {
  if (parameters.size() != parameter_count())
    throw std::invalid_argument("GaussianPolicy::set_parameters: got " +
                                std::to_string(parameters.size()) + " values, the policy has " +
                                std::to_string(parameter_count()));
  const Eigen::Index n = mean_network_.parameter_count();
  mean_network_.set_parameters(parameters.head(n));
  log_std_ = parameters.tail(log_std_.size());
}

const Eigen::MatrixXd& GaussianPolicy::mean(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                                            PolicyWorkspace& workspace) const {
  return mean_network_.forward(observations, workspace.network);
}

void GaussianPolicy::sample(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                            std::mt19937_64& rng, PolicyWorkspace& workspace,
                            Eigen::MatrixXd& actions, Eigen::VectorXd& log_likelihoods) const {
  const Eigen::MatrixXd& mu = mean(observations, workspace);
  const Eigen::Index n = observations.cols();
  actions.resize(action_size(), n);
  log_likelihoods.resize(n);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::ArrayXd std_dev = log_std_.array().exp();
  const double constant = -log_std_.sum() - action_size() * kHalfLogTwoPi;
  for (Eigen::Index i = 0; i < n; ++i) {
    double squared = 0.0;
    for (Eigen::Index j = 0; j < action_size(); ++j) {
      const double noise = normal(rng);
      actions(j, i) = mu(j, i) + std_dev(j) * noise;
      squared += noise * noise;
    }
    log_likelihoods(i) = constant - 0.5 * squared;
  }
}

void GaussianPolicy::log_likelihood(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                                    const Eigen::Ref<const Eigen::MatrixXd>& actions,
                                    PolicyWorkspace& workspace, Eigen::VectorXd& out) const {
  check_batch("actions", actions.rows(), action_size(), actions.cols(), observations.cols());
  log_likelihood_of_means(mean(observations, workspace), actions, workspace, out);
}

void GaussianPolicy::log_likelihood_of_means(const Eigen::Ref<const Eigen::MatrixXd>& mu,
                                             const Eigen::Ref<const Eigen::MatrixXd>& actions,
                                             PolicyWorkspace& workspace, Eigen::VectorXd& out) const {
  check_batch("actions", actions.rows(), action_size(), actions.cols(), mu.cols());
  const Eigen::ArrayXd inv_std = (-log_std_.array()).exp();
  workspace.scratch = ((actions - mu).array().colwise() * inv_std).matrix();
  out = -0.5 * workspace.scratch.colwise().squaredNorm().transpose();
  out.array() += -log_std_.sum() - action_size() * kHalfLogTwoPi;
}

void GaussianPolicy::weighted_log_likelihood_gradient(
    const Eigen::Ref<const Eigen::MatrixXd>& observations,
    const Eigen::Ref<const Eigen::MatrixXd>& actions,
    const Eigen::Ref<const Eigen::VectorXd>& weights, PolicyWorkspace& workspace,
    Eigen::Ref<Eigen::VectorXd> gradient) const {
  check_batch("actions", actions.rows(), action_size(), actions.cols(), observations.cols());
  if (weights.size() != observations.cols() || gradient.size() != parameter_count())
    throw std::invalid_argument("GaussianPolicy: weights or gradient have the wrong size");
  mean(observations, workspace);
  gradient_after_forward(observations, actions, weights, workspace, gradient);
}

void GaussianPolicy::gradient_after_forward(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                                            const Eigen::Ref<const Eigen::MatrixXd>& actions,
                                            const Eigen::Ref<const Eigen::VectorXd>& weights,
                                            PolicyWorkspace& workspace, Eigen::Ref<Eigen::VectorXd> gradient) const {
  const Eigen::MatrixXd& mu = workspace.network.post.back();
  const Eigen::ArrayXd inv_std = (-log_std_.array()).exp();
  // standardised residuals z = (a - mu) / std
  workspace.scratch = ((actions - mu).array().colwise() * inv_std).matrix();
  const Eigen::Index n_net = mean_network_.parameter_count();
  // d log pi / d log_std_j = z_j^2 - 1
  gradient.tail(action_size()) =
      (workspace.scratch.array().square() - 1.0).matrix() * weights;
  // d log pi / d mu = z / std, weighted per sample
  workspace.scratch = (workspace.scratch.array().colwise() * inv_std).matrix() * weights.asDiagonal();
  mean_network_.backward(observations, workspace.network, workspace.scratch,
                         gradient.head(n_net));
}

double GaussianPolicy::entropy() const {
  return log_std_.sum() + action_size() * (0.5 + kHalfLogTwoPi);
}

double GaussianPolicy::surrogate(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                                 const Eigen::Ref<const Eigen::MatrixXd>& actions,
                                 const Eigen::Ref<const Eigen::VectorXd>& old_log_likelihoods,
                                 const Eigen::Ref<const Eigen::VectorXd>& advantages,
                                 PolicyWorkspace& workspace, Eigen::VectorXd* gradient) const {
  const Eigen::Index n = observations.cols();
  if (old_log_likelihoods.size() != n || advantages.size() != n)
    throw std::invalid_argument("GaussianPolicy::surrogate: old log-likelihoods and advantages "
                                "need one entry per observation");
  log_likelihood(observations, actions, workspace, workspace.per_sample);
  // per-sample weight ratio_i * A_i / n: the surrogate is their sum, and its gradient is
  // sum_i (ratio_i A_i / n) grad log pi(a_i|s_i)
  workspace.per_sample = ((workspace.per_sample - old_log_likelihoods).array().exp() *
                          advantages.array() / static_cast<double>(n)).matrix();
  const double value = workspace.per_sample.sum();
  if (gradient != nullptr) {
    gradient->resize(parameter_count());
    // log_likelihood left the forward pass in the workspace
    gradient_after_forward(observations, actions, workspace.per_sample, workspace, *gradient);
  }
  return value;
}

double GaussianPolicy::mean_kl(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                               const Eigen::Ref<const Eigen::MatrixXd>& old_means,
                               const Eigen::Ref<const Eigen::VectorXd>& old_log_std,
                               PolicyWorkspace& workspace, Eigen::VectorXd* gradient) const {
  const Eigen::Index n = observations.cols();
  check_batch("old_means", old_means.rows(), action_size(), old_means.cols(), n);
  if (old_log_std.size() != action_size())
    throw std::invalid_argument("GaussianPolicy::mean_kl: old_log_std has the wrong size");
  const Eigen::MatrixXd& mu = mean(observations, workspace);
  const double value = mean_kl_of_means(mu, old_means, old_log_std, workspace);
  if (gradient != nullptr) {
    const Eigen::ArrayXd inv_var = (-2.0 * log_std_.array()).exp();
    const Eigen::ArrayXd old_var = (2.0 * old_log_std.array()).exp();
    const Eigen::ArrayXd mean_square_diff =
        workspace.scratch.array().square().rowwise().sum() / static_cast<double>(n);
    gradient->resize(parameter_count());
    const Eigen::Index n_net = mean_network_.parameter_count();
    // d/d log s_j: 1 - (s_o^2 + mean (mu_o - mu)^2) / s^2
    gradient->tail(action_size()) = (1.0 - inv_var * (old_var + mean_square_diff)).matrix();
    // d/d mu: (mu - mu_o) / s^2 / n
    workspace.scratch =
        (workspace.scratch.array().colwise() * (inv_var / static_cast<double>(n))).matrix();
    mean_network_.backward(observations, workspace.network, workspace.scratch,
                           gradient->head(n_net));
  }
  return value;
}

double GaussianPolicy::mean_kl_of_means(const Eigen::Ref<const Eigen::MatrixXd>& mu,
                                        const Eigen::Ref<const Eigen::MatrixXd>& old_means,
                                        const Eigen::Ref<const Eigen::VectorXd>& old_log_std,
                                        PolicyWorkspace& workspace) const {
  const Eigen::Index n = mu.cols();
  check_batch("old_means", old_means.rows(), action_size(), old_means.cols(), n);
  if (old_log_std.size() != action_size())
    throw std::invalid_argument("GaussianPolicy::mean_kl: old_log_std has the wrong size");
  const Eigen::ArrayXd inv_var = (-2.0 * log_std_.array()).exp();
  const Eigen::ArrayXd old_var = (2.0 * old_log_std.array()).exp();
  // KL(N(mu_o, s_o^2) || N(mu, s^2)) = log s - log s_o + (s_o^2 + (mu_o - mu)^2) / (2 s^2) - 1/2
  workspace.scratch = mu - old_means;  // mu - mu_o, left in the workspace for mean_kl's gradient
  const Eigen::ArrayXd mean_square_diff =
      workspace.scratch.array().square().rowwise().sum() / static_cast<double>(n);
  return (log_std_ - old_log_std).sum() + (0.5 * inv_var * (old_var + mean_square_diff)).sum() -
         0.5 * static_cast<double>(action_size());
}

FisherVectorProduct::FisherVectorProduct(const GaussianPolicy& policy, Eigen::MatrixXd observations, double damping,
                                         Precision precision)
    : policy_(policy), observations_(std::move(observations)), damping_(damping), precision_(precision) {
  if (!(damping >= 0.0) || !std::isfinite(damping))
    throw std::invalid_argument("FisherVectorProduct: damping must be finite and >= 0");
  if (observations_.rows() != policy.observation_size() || observations_.cols() < 1)
    throw std::invalid_argument("FisherVectorProduct: observations must be observation_size x "
                                "batch with a non-empty batch");
  const Mlp& net = policy_.mean_network();
  inverse_variance_ = (-2.0 * policy_.log_std().array()).exp().matrix();
  network_part_.resize(net.parameter_count());
  if (precision_ == Precision::float64) {
    net.forward(observations_, workspace_);
    return;
  }
  network_float_ = std::make_unique<MlpFloat>(net.spec());
  network_float_->set_parameters(net.parameters().cast<float>());
  observations_float_ = observations_.cast<float>();
  network_float_->forward(observations_float_, workspace_float_);
  inverse_variance_float_ = inverse_variance_.cast<float>();
  direction_float_.resize(net.parameter_count());
  network_part_float_.resize(net.parameter_count());
}

void FisherVectorProduct::apply(const Eigen::VectorXd& v, Eigen::VectorXd& out) {
  const Mlp& net = policy_.mean_network();
  const Eigen::Index n_net = net.parameter_count();
  const Eigen::Index n_act = policy_.action_size();
  if (v.size() != n_net + n_act)
    throw std::invalid_argument("FisherVectorProduct: vector has size " + std::to_string(v.size()) +
                                ", expected " + std::to_string(n_net + n_act));
  // mean block: J_mu' diag(1/s^2) J_mu v / n
  const double inv_n = 1.0 / static_cast<double>(observations_.cols());
  if (precision_ == Precision::float64) {
    const Eigen::MatrixXd& jv = net.jvp(observations_, workspace_, v.head(n_net));
    weighted_ = (jv.array().colwise() * (inverse_variance_.array() * inv_n)).matrix();
    net.backward(observations_, workspace_, weighted_, network_part_);
  } else {
    direction_float_ = v.head(n_net).cast<float>();
    const Eigen::MatrixXf& jv = network_float_->jvp(observations_float_, workspace_float_, direction_float_);
    weighted_float_ = (jv.array().colwise() * (inverse_variance_float_.array() * static_cast<float>(inv_n))).matrix();
    network_float_->backward(observations_float_, workspace_float_, weighted_float_, network_part_float_);
    network_part_ = network_part_float_.cast<double>();
  }
  out.resize(v.size());
  out.head(n_net) = network_part_ + damping_ * v.head(n_net);
  // log-std block: the KL's second derivative in log s is 2 at theta_k, for every sample
  out.tail(n_act) = (2.0 + damping_) * v.tail(n_act);
}

}  // namespace saferl
