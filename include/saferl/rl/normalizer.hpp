#pragma once
// Running mean and variance of observations (Chan et al.'s parallel update), applied as
// (x - mean) / sqrt(var + eps) and clipped. Its statistics are part of a trained policy.

#include <Eigen/Core>

#include "saferl/core/communicator.hpp"

namespace saferl {

class ObservationNormalizer {
 public:
  explicit ObservationNormalizer(int size = 0, double clip = 10.0);

  // folds a batch (one observation per column) into the statistics
  void update(const Eigen::Ref<const Eigen::MatrixXd>& batch);
  // folds the union of every rank's batch into the statistics (the same on every rank)
  void update(const Eigen::Ref<const Eigen::MatrixXd>& batch, const Communicator& communicator);
  // normalised copy of `in` (columns are observations); identity while count() == 0
  void apply(const Eigen::Ref<const Eigen::MatrixXd>& in, Eigen::Ref<Eigen::MatrixXd> out) const;

  int size() const { return static_cast<int>(mean_.size()); }
  double count() const { return count_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::VectorXd& variance() const { return variance_; }
  // what apply multiplies by: 1 / sqrt(variance + 1e-8)
  const Eigen::VectorXd& inverse_std() const { return inverse_std_; }
  double clip() const { return clip_; }
  void set_state(const Eigen::VectorXd& mean, const Eigen::VectorXd& variance, double count);

 private:
  Eigen::VectorXd mean_, variance_, inverse_std_;
  double count_ = 0.0;
  double clip_;
};

}  // namespace saferl
