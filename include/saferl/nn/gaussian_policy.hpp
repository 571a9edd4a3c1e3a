#pragma once
// Diagonal Gaussian policy: mean from an MLP of the observation, state-independent learned
// log standard deviation. Flat parameters = [network parameters..., log_std...].

#include <Eigen/Core>
#include <memory>
#include <random>
#include <vector>

#include "saferl/nn/mlp.hpp"

namespace saferl {

struct GaussianPolicySpec {
  int observation_size = 0;
  int action_size = 0;
  std::vector<int> hidden_sizes{64, 32};  // the paper's (64, 32)
  Activation hidden_activation = Activation::tanh;
  double initial_std = 1.0;
  // the mean's output layer starts at this scale times its Glorot draw: small, so that the first
  // policy's mean is near 0 in every state (OpenAI Baselines' Gaussian head and CleanRL's PPO
  // initialise that layer with scale 0.01); 1 is plain Glorot
  double output_scale = 1.0;
  NetworkInit init = NetworkInit::glorot;  // the mean network's first draw (output_scale after it)
};

// Scratch space for the policy's passes over one batch.
struct PolicyWorkspace {
  MlpWorkspace network;
  Eigen::MatrixXd scratch;  // action_size x batch
  Eigen::VectorXd per_sample;
  Eigen::VectorXd network_gradient;
};

class GaussianPolicy {
 public:
  explicit GaussianPolicy(const GaussianPolicySpec& spec);

  // Glorot-uniform network, log_std = log(initial_std)
  void initialize(std::mt19937_64& rng);

  int observation_size() const { return mean_network_.input_size(); }
  int action_size() const { return mean_network_.output_size(); }
  Eigen::Index parameter_count() const { return mean_network_.parameter_count() + log_std_.size(); }
  const Mlp& mean_network() const { return mean_network_; }
  const Eigen::VectorXd& log_std() const { return log_std_; }

  Eigen::VectorXd parameters() const;
  void set_parameters(const Eigen::Ref<const Eigen::VectorXd>& parameters);

  // means of the action distributions (action_size x batch), held in the workspace
  const Eigen::MatrixXd& mean(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                              PolicyWorkspace& workspace) const;

  // actions = mean + std * standard normal noise, and their log-likelihoods
  void sample(const Eigen::Ref<const Eigen::MatrixXd>& observations, std::mt19937_64& rng,
              PolicyWorkspace& workspace, Eigen::MatrixXd& actions,
              Eigen::VectorXd& log_likelihoods) const;

  // log pi(a|s) for each column
  void log_likelihood(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                      const Eigen::Ref<const Eigen::MatrixXd>& actions, PolicyWorkspace& workspace,
                      Eigen::VectorXd& out) const;
  // d log pi(a_i|s_i) / d theta summed with weights w_i: sum_i w_i grad log pi(a_i|s_i)
  void weighted_log_likelihood_gradient(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                                        const Eigen::Ref<const Eigen::MatrixXd>& actions,
                                        const Eigen::Ref<const Eigen::VectorXd>& weights,
                                        PolicyWorkspace& workspace,
                                        Eigen::Ref<Eigen::VectorXd> gradient) const;

  // the same quantities from means already computed by mean() (no forward pass)
  void log_likelihood_of_means(const Eigen::Ref<const Eigen::MatrixXd>& means,
                               const Eigen::Ref<const Eigen::MatrixXd>& actions,
                               PolicyWorkspace& workspace, Eigen::VectorXd& out) const;
  double mean_kl_of_means(const Eigen::Ref<const Eigen::MatrixXd>& means,
                          const Eigen::Ref<const Eigen::MatrixXd>& old_means,
                          const Eigen::Ref<const Eigen::VectorXd>& old_log_std,
                          PolicyWorkspace& workspace) const;

  // entropy of the (state-independent) action distribution, in nats
  double entropy() const;

  // the surrogate mean_i(exp(log pi(a_i|s_i) - log_pi_old_i) * advantage_i); its gradient with
  // respect to the parameters when gradient is non-null
  double surrogate(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                   const Eigen::Ref<const Eigen::MatrixXd>& actions,
                   const Eigen::Ref<const Eigen::VectorXd>& old_log_likelihoods,
                   const Eigen::Ref<const Eigen::VectorXd>& advantages, PolicyWorkspace& workspace,
                   Eigen::VectorXd* gradient = nullptr) const;

  // mean over the batch of KL(pi_old(.|s) || pi(.|s)), the old policy given by its means
  // (action_size x batch) and log_std; its gradient when gradient is non-null
  double mean_kl(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                 const Eigen::Ref<const Eigen::MatrixXd>& old_means,
                 const Eigen::Ref<const Eigen::VectorXd>& old_log_std, PolicyWorkspace& workspace,
                 Eigen::VectorXd* gradient = nullptr) const;

 private:
  // weighted_log_likelihood_gradient once the workspace holds the forward pass on `observations`
  void gradient_after_forward(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                              const Eigen::Ref<const Eigen::MatrixXd>& actions,
                              const Eigen::Ref<const Eigen::VectorXd>& weights, PolicyWorkspace& workspace,
                              Eigen::Ref<Eigen::VectorXd> gradient) const;

  Mlp mean_network_;
  Eigen::VectorXd log_std_;
  double initial_std_;
  double output_scale_;
  NetworkInit init_ = NetworkInit::glorot;
};

// H v + damping v, where H is the Hessian at theta_k of the mean KL(pi_k || pi_theta) over a
// batch of observations. For a Gaussian the Hessian is exactly J'MJ at theta_k (the first
// derivative of the KL vanishes there): J the Jacobian of the means and log-stds, M = diag(1/std^2)
// on the means and 2 on the log-stds. J v is a forward-mode pass, J'(.) a reverse-mode pass.
// The policy's parameters at construction are theta_k; the forward pass is done once here.
class FisherVectorProduct {
 public:
  // precision float32 runs the mean network's two passes (JVP, then the reverse pass) in single
  // precision on a float copy of the network and the observations (fvp_precision: float); the
  // product is returned, damped, in double, and conjugate gradient stays in double
  FisherVectorProduct(const GaussianPolicy& policy, Eigen::MatrixXd observations, double damping,
                      Precision precision = Precision::float64);

  void apply(const Eigen::VectorXd& v, Eigen::VectorXd& out);
  Eigen::Index size() const { return policy_.parameter_count(); }
  Eigen::Index batch_size() const { return observations_.cols(); }
  double damping() const { return damping_; }
  Precision precision() const { return precision_; }

 private:
  const GaussianPolicy& policy_;
  Eigen::MatrixXd observations_;
  double damping_;
  Precision precision_;
  MlpWorkspace workspace_;
  Eigen::VectorXd inverse_variance_;
  Eigen::MatrixXd weighted_;
  Eigen::VectorXd network_part_;
  // float32: the mean network and what its passes use, in single precision
  std::unique_ptr<MlpFloat> network_float_;
  Eigen::MatrixXf observations_float_;
  MlpFloatWorkspace workspace_float_;
  Eigen::VectorXf inverse_variance_float_, direction_float_, network_part_float_;
  Eigen::MatrixXf weighted_float_;
};

}  // namespace saferl
