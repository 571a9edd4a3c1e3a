#pragma once
// A state-value function: an MLP of the (normalised) observation, refit every iteration by
// minibatch Adam on the squared error to its GAE targets (epochs over the batch, shuffled from a
// seeded stream so that runs repeat exactly).

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "saferl/core/communicator.hpp"
#include "saferl/nn/adam.hpp"
#include "saferl/nn/mlp.hpp"

namespace saferl {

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

  Mlp net_;
  Adam adam_;
  ValueFitOptions options_;
  MlpWorkspace ws_;
  MlpFloat float_net_;  // the float32 passes' copy of net_, set from it at every step
  Passes<double> double_passes_;
  Passes<float> float_passes_;
  Eigen::VectorXd gradient_, theta_;
};

}  // namespace saferl
