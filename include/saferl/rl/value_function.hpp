#pragma once
// A state-value function: an MLP of the (normalised) observation, refit every iteration to its
// targets, by minibatch Adam on the squared error (epochs over the batch, shuffled from a seeded
// stream so that runs repeat exactly), or as the CPO authors' released code fits its baselines:
// one trust-region step of a Gaussian regressor (ValueFitMethod::trust_region, below).

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "saferl/core/communicator.hpp"
#include "saferl/nn/adam.hpp"
#include "saferl/nn/mlp.hpp"

namespace saferl {

// trust_region: rllab's GaussianMLPRegressor with a fixed unit std and ConjugateGradientOptimizer,
// as the authors' experiment script sets them: at each fit the inputs and targets are
// standardised by the batch's mean and standard deviation (population std + 1e-8), and the
// network of the standardised input, the mean of N(u; f(z), 1), takes one step that lowers the
// negative log-likelihood mean(0.5 (u - f)^2) with the mean KL between the old and the new
// Gaussians, mean(0.5 (f - f_old)^2), at most trust_region_kl: the direction H^-1 g by 10 CG
// iterations on the KL's Hessian (J'J, on a random 20% of the batch by default, damping 1e-5), scaled to the
// bound, backtracked by 0.8 up to 15 times until both hold, else no step. Predictions are
// y_mean + y_std f((x - x_mean) / x_std) with the last fit's statistics (the fit's state).
enum class ValueFitMethod { adam, trust_region };

struct ValueFitOptions {
  int epochs = 10;
  int minibatch = 256;
  double learning_rate = 1e-3;
  double l2 = 0.0;  // weight on |theta|^2 / 2
  // the minibatch passes (forward, gradient) in float32 or float64; Adam, its state and the
  // parameters stay in double, and predictions (the advantages' baselines) are in double
  Precision precision = Precision::float64;
  double max_grad_norm = 0.0;  // the minibatch gradient's norm clip, L2 term included (0: none)
  NetworkInit init = NetworkInit::glorot;  // the network's first draw
  ValueFitMethod method = ValueFitMethod::adam;
  double trust_region_kl = 0.01;  // trust_region: the mean KL bound of a fit's step
  double trust_region_hessian_share = 0.2;  // trust_region: the batch's share the KL's Hessian sees
};

class ValueFunction {
 public:
  ValueFunction(int observation_size, const std::vector<int>& hidden, Activation activation,
                const ValueFitOptions& options, std::mt19937_64& init_rng);

  // V(s) for each column
  void predict(const Eigen::Ref<const Eigen::MatrixXd>& observations, Eigen::VectorXd& out);
  // fits to targets; returns the mean squared error before fitting
  double fit(const Eigen::Ref<const Eigen::MatrixXd>& observations,
             const Eigen::Ref<const Eigen::VectorXd>& targets, std::uint64_t shuffle_seed);
  // the same fit, data-parallel: this rank holds columns [offset, offset + cols) of a batch of
  // `total` columns spread over the communicator's ranks. The minibatches are drawn from the whole
  // batch exactly as a single process would; each rank computes the gradient over the members it
  // holds, and the gradients are summed over ranks before every Adam step.
  // `predictions`, when given, are predict(observations) of the network as it is now (a trainer has
  // them from the advantages): the loss before fitting is computed from them instead of from
  // another pass over the batch, which is the same number.
  double fit(const Eigen::Ref<const Eigen::MatrixXd>& observations,
             const Eigen::Ref<const Eigen::VectorXd>& targets, std::uint64_t shuffle_seed,
             const Communicator& communicator, Eigen::Index offset, Eigen::Index total,
             const Eigen::VectorXd* predictions = nullptr);

  // Adam steps taken one minibatch at a time by a caller's loop (the critics on a policy's
  // minibatches, inside its epochs): begin_steps() once per batch (the batch spread over ranks as
  // in fit()), then step() per minibatch order[start, start + size), the step fit() takes for each
  // of its minibatches.
  void begin_steps(const Eigen::Ref<const Eigen::MatrixXd>& observations, const Eigen::Ref<const Eigen::VectorXd>& targets);
  void step(const Eigen::Ref<const Eigen::MatrixXd>& observations, const Eigen::Ref<const Eigen::VectorXd>& targets,
            const std::vector<Eigen::Index>& order, Eigen::Index start, Eigen::Index size,
            const Communicator& communicator, Eigen::Index offset);

  // trust_region's standardisation (x mean, x std, y mean, y std: 2 d + 2 values), restored with
  // a checkpoint; empty for adam, which has none
  Eigen::VectorXd state() const;
  void set_state(const Eigen::Ref<const Eigen::VectorXd>& state);
  // throws std::invalid_argument (its size, or a deviation not positive) as set_state would
  void check_state(const Eigen::Ref<const Eigen::VectorXd>& state) const;
  const ValueFitOptions& options() const { return options_; }

  Mlp& network() { return net_; }
  const Mlp& network() const { return net_; }
  Adam& optimizer() { return adam_; }

 private:
  // one precision's buffers for the minibatch passes (observations and targets: the batch's
  // copies in float32; float64 passes read the caller's)
  template <class Scalar>
  struct Passes {
    BasicMlpWorkspace<Scalar> workspace;
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> observations, minibatch, output_gradient;
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> targets, minibatch_targets, gradient;
  };
  // the gradient of the loss of the minibatch order[start, start + minibatch) over the members
  // this rank holds (columns offset.. of the batch) into gradient_; zero when it holds none
  template <class Scalar>
  void minibatch_gradient(const BasicMlp<Scalar>& net, Passes<Scalar>& passes,
                          const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>>& observations,
                          const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>& targets,
                          const std::vector<Eigen::Index>& order, Eigen::Index start, Eigen::Index minibatch,
                          Eigen::Index offset);

  double fit_trust_region(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                          const Eigen::Ref<const Eigen::VectorXd>& targets, std::uint64_t seed,
                          const Communicator& communicator, Eigen::Index offset, Eigen::Index total,
                          double loss_before);

  Mlp net_;
  Adam adam_;
  Eigen::VectorXd x_mean_, x_std_;  // trust_region's standardisation (0 and 1 before its first fit)
  double y_mean_ = 0.0, y_std_ = 1.0;
  ValueFitOptions options_;
  MlpWorkspace ws_;
  MlpFloat float_net_;  // the float32 passes' copy of net_, set from it at every step
  Passes<double> double_passes_;
  Passes<float> float_passes_;
  Eigen::VectorXd gradient_, theta_;
};

}  // namespace saferl
