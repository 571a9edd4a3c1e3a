#pragma once
// Cost shaping (paper Section 6.3, appendix 10.3.2): a learned model P(s -> U) of the probability
// that a cost occurs within the next T steps (the current one included). The shaped cost is
// C+ = C + alpha P(s), an upper bound that smooths sparse costs and builds in a margin of safety.
// The model is an MLP with one hidden layer of 32 sigmoid units and a sigmoid output, fitted by
// full-batch Adam steps on the mean squared error to the latest batch's labels.

#include <Eigen/Core>
#include <random>

#include "saferl/core/communicator.hpp"
#include "saferl/nn/adam.hpp"
#include "saferl/nn/mlp.hpp"
#include "saferl/rl/sampler.hpp"

namespace saferl {

struct FailurePredictorOptions {
  int horizon = 5;          // T
  double alpha = 1.0;       // bonus coefficient
  int steps = 25;           // Adam steps per iteration
  double learning_rate = 1e-3;
  // the fit's passes in float32 or float64 (Adam and the parameters stay in double; predictions,
  // the shaping bonus, in double)
  Precision precision = Precision::float64;
};

class FailurePredictor {
 public:
  FailurePredictor(int observation_size, const FailurePredictorOptions& options, std::mt19937_64& init_rng);

  // P(s -> U) for each column; zeros until the first fit, as in the authors' code: an untrained
  // network's outputs (about 0.5) would be a bonus for a cost that nothing has observed
  void predict(const Eigen::Ref<const Eigen::MatrixXd>& observations, Eigen::VectorXd& out);
  // labels: 1 when the cost row `cost` of the batch is positive within the next T steps of the
  // same episode (as far as the batch saw it), else 0
  Eigen::VectorXd labels(const Batch& batch, int cost) const;
  // `steps` Adam steps on the batch; returns the loss before
  double fit(const Eigen::Ref<const Eigen::MatrixXd>& observations, const Eigen::Ref<const Eigen::VectorXd>& labels);
  // the same, data-parallel: this rank holds `observations` out of `total` columns over the
  // communicator's ranks; gradients are summed over ranks before every step
  double fit(const Eigen::Ref<const Eigen::MatrixXd>& observations, const Eigen::Ref<const Eigen::VectorXd>& labels,
             const Communicator& communicator, Eigen::Index total);

  // whether a fit has taken an Adam step (restored with the optimizer's state from a checkpoint)
  bool fitted() const { return adam_.step_count() > 0; }
  const FailurePredictorOptions& options() const { return options_; }
  Mlp& network() { return net_; }
  const Mlp& network() const { return net_; }
  Adam& optimizer() { return adam_; }

 private:
  FailurePredictorOptions options_;
  Mlp net_;
  Adam adam_;
  static constexpr Eigen::Index kBlock = 1024;  // columns per pass in fit
  // one precision's buffers for the fit's passes
  template <class Scalar>
  struct Passes {
    BasicMlpWorkspace<Scalar> workspace;
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> observations;  // float32: the batch's copy
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> labels, block_gradient;
    Eigen::Matrix<Scalar, 1, Eigen::Dynamic> residual;
  };
  // one pass over the batch in blocks: the sum of squared errors, and (when `gradient`) the
  // gradient of the mean squared error over `total` columns into gradient_
  template <class Scalar>
  double batch_pass(const BasicMlp<Scalar>& net, Passes<Scalar>& passes,
                    const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>>& observations,
                    const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>& labels, double total,
                    bool gradient);

  MlpWorkspace ws_;
  MlpFloat float_net_;  // the float32 passes' copy of net_
  Passes<double> double_passes_;
  Passes<float> float_passes_;
  Eigen::VectorXd gradient_, theta_;
};

}  // namespace saferl
