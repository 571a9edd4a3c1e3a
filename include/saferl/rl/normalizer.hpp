#pragma once
// Running mean and variance of observations (Chan et al.'s parallel update), applied as
// (x - mean) / sqrt(var + eps) and clipped; with a std floor f > 0, (x - mean) / max(sqrt(var +
// eps), f), so that an entry that is nearly always the same (a contact force that is almost
// always 0) is not blown up to the clip when it moves. Its statistics are part of a trained
// policy; the floor is its run's config.

#include <Eigen/Core>

#include "saferl/core/communicator.hpp"

namespace saferl {

class ObservationNormalizer {
 public:
  static constexpr double kDefaultClip = 10.0;
  explicit ObservationNormalizer(int size = 0, double clip = kDefaultClip, double std_floor = 0.0);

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
  // what apply multiplies by: 1 / sqrt(variance + 1e-8), or 1 / max(sqrt(variance + 1e-8), floor)
  const Eigen::VectorXd& inverse_std() const { return inverse_std_; }
  double clip() const { return clip_; }
  double std_floor() const { return std_floor_; }
  void set_state(const Eigen::VectorXd& mean, const Eigen::VectorXd& variance, double count);

 private:
  void set_inverse_std();

  Eigen::VectorXd mean_, variance_, inverse_std_;
  double count_ = 0.0;
  double clip_;
  double std_floor_ = 0.0;
};

}  // namespace saferl
