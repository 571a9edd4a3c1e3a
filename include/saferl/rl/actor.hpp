#pragma once
// A policy acting: observations through the normaliser, the policy's mean, and unless
// deterministic a draw around it, mean + std * eps, eps = normal() for each action entry, column
// by column. The sampler (training and evaluation), the CLI's rollout and render and Python's act
// all act through this; clipping to the action box stays theirs (the batch keeps the sample).

#include <Eigen/Core>

#include "saferl/nn/gaussian_policy.hpp"
#include "saferl/rl/normalizer.hpp"

namespace saferl {

class PolicyActor {
 public:
  // the policy and normaliser as they are now (the standard deviations are read once, here);
  // `workspace` holds the mean's buffers, so a reused one makes acting allocation-free
  PolicyActor(const GaussianPolicy& policy, const ObservationNormalizer& normalizer, PolicyWorkspace& workspace);

  // actions for `observations` (one per column) drawn around the mean with `normal`, a callable
  // returning standard normal draws; returns the sum of the draws' squares (for one column, what
  // its log-likelihood needs: log_constant() - 0.5 * sum)
  template <class Normal>
  double act(const Eigen::Ref<const Eigen::MatrixXd>& observations, Normal&& normal, Eigen::Ref<Eigen::MatrixXd> actions) {
    const Eigen::MatrixXd& mean = means(observations);
    double squared = 0.0;
    for (Eigen::Index c = 0; c < mean.cols(); ++c)
      for (Eigen::Index j = 0; j < mean.rows(); ++j) {
        const double eps = normal();
        actions(j, c) = mean(j, c) + std_dev_(j) * eps;
        squared += eps * eps;
      }
    return squared;
  }

  // the mean actions (the deterministic policy)
  void act_mean(const Eigen::Ref<const Eigen::MatrixXd>& observations, Eigen::Ref<Eigen::MatrixXd> actions) {
    actions = means(observations);
  }

  // log pi(a|s) = log_constant() - 0.5 * sum of the draws' squares
  double log_constant() const { return log_constant_; }

 private:
  const Eigen::MatrixXd& means(const Eigen::Ref<const Eigen::MatrixXd>& observations);

  const GaussianPolicy& policy_;
  const ObservationNormalizer& normalizer_;
  PolicyWorkspace& workspace_;
  Eigen::ArrayXd std_dev_;
  double log_constant_;
  Eigen::MatrixXd normalized_;
};

}  // namespace saferl
