#include "saferl/rl/normalizer.hpp"

#include <stdexcept>

namespace saferl {

namespace {
constexpr double kEpsilon = 1e-8;
}

ObservationNormalizer::ObservationNormalizer(int size, double clip, double std_floor)
    : mean_(Eigen::VectorXd::Zero(size)),
      variance_(Eigen::VectorXd::Ones(size)),
      inverse_std_(Eigen::VectorXd::Ones(size)),
      clip_(clip),
      std_floor_(std_floor) {
  // (inverse_std_ stays 1 until the first update: apply is the identity then, and so is export)
  if (!(std_floor >= 0.0)) throw std::invalid_argument("ObservationNormalizer: the std floor must be >= 0");
}

void ObservationNormalizer::set_inverse_std() {
  if (std_floor_ > 0.0)
    inverse_std_ = (variance_.array() + kEpsilon).sqrt().max(std_floor_).inverse().matrix();
  else
    inverse_std_ = (variance_.array() + kEpsilon).rsqrt().matrix();
}

void ObservationNormalizer::update(const Eigen::Ref<const Eigen::MatrixXd>& batch) {
  update(batch, single_process());
}

void ObservationNormalizer::update(const Eigen::Ref<const Eigen::MatrixXd>& batch, const Communicator& comm) {
  if (batch.rows() != mean_.size()) throw std::invalid_argument("ObservationNormalizer: wrong observation size");
  // the batch's mean, then its variance about that mean (two passes: no cancellation)
  Eigen::VectorXd sums(mean_.size() + 1);
  sums.head(mean_.size()) = batch.rowwise().sum();
  sums(mean_.size()) = static_cast<double>(batch.cols());
  comm.sum(sums);
  const double n = sums(mean_.size());
  if (n == 0) return;
  const Eigen::VectorXd batch_mean = sums.head(mean_.size()) / n;
  Eigen::VectorXd squares = (batch.colwise() - batch_mean).array().square().rowwise().sum().matrix();
  comm.sum(squares);
  const Eigen::VectorXd batch_var = squares / n;
  const double total = count_ + n;
  const Eigen::VectorXd delta = batch_mean - mean_;
  // combine the two populations' second moments (parallel variance)
  const Eigen::VectorXd m2 = variance_ * count_ + batch_var * n + delta.cwiseAbs2() * (count_ * n / total);
  mean_ += delta * (n / total);
  variance_ = m2 / total;
  count_ = total;
  set_inverse_std();
}

void ObservationNormalizer::apply(const Eigen::Ref<const Eigen::MatrixXd>& in,
                                  Eigen::Ref<Eigen::MatrixXd> out) const {
  if (count_ == 0) {
    out = in;
    return;
  }
  out = ((in.colwise() - mean_).array().colwise() * inverse_std_.array()).cwiseMax(-clip_).cwiseMin(clip_).matrix();
}

void ObservationNormalizer::set_state(const Eigen::VectorXd& mean, const Eigen::VectorXd& variance,
                                      double count) {
  if (mean.size() != mean_.size() || variance.size() != mean_.size() || count < 0)
    throw std::invalid_argument("ObservationNormalizer::set_state: sizes do not match");
  mean_ = mean;
  variance_ = variance;
  count_ = count;
  set_inverse_std();
}

}  // namespace saferl
