#pragma once
// A state-value function: an MLP of the (normalised) observation, refit every iteration by
// minibatch Adam on the squared error to its GAE targets (epochs over the batch, shuffled from a
// seeded stream so that runs repeat exactly).

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "saferl/core/communicator.hpp"
#include "saferl/nn/adam.hpp"
#include "saferl/nn/mlp.hpp"

namespace saferl {

struct ValueFitOptions {
  int epochs = 10;
  int minibatch = 256;
  double learning_rate = 1e-3;
  double l2 = 0.0;  // weight on |theta|^2 / 2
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
  double fit(const Eigen::Ref<const Eigen::MatrixXd>& observations,
             const Eigen::Ref<const Eigen::VectorXd>& targets, std::uint64_t shuffle_seed,
             const Communicator& communicator, Eigen::Index offset, Eigen::Index total);

  Mlp& network() { return net_; }
  const Mlp& network() const { return net_; }
  Adam& optimizer() { return adam_; }

 private:
  Mlp net_;
  Adam adam_;
  ValueFitOptions options_;
  MlpWorkspace ws_, minibatch_ws_;
  Eigen::MatrixXd minibatch_obs_, gradient_out_;
  Eigen::VectorXd gradient_, theta_;
};

}  // namespace saferl
