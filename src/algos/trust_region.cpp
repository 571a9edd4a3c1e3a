#include <cmath>
#include <stdexcept>
#include <vector>

#include "saferl/algos/algorithm.hpp"
#include "saferl/core/conjugate_gradient.hpp"

namespace saferl {

namespace {
// The Fisher-vector product's subsample: k = fraction * total columns evenly spread over the whole
// batch (global column j * total / k), of which this share [offset, offset + n) holds some. The
// whole-batch definition makes a data-parallel update the same as a single process's.
Eigen::MatrixXd subsample(const Eigen::MatrixXd& obs, double fraction, Eigen::Index offset, Eigen::Index total,
                          Eigen::Index& k) {
  const Eigen::Index n = obs.cols();
  k = std::max<Eigen::Index>(1, static_cast<Eigen::Index>(std::llround(fraction * static_cast<double>(total))));
  if (k >= total) {
    k = total;
    return obs;
  }
  std::vector<Eigen::Index> columns;
  // j * total / k >= offset  <=>  j >= ceil(offset * k / total)
  for (Eigen::Index j = (offset * k + total - 1) / total; j < k; ++j) {
    const Eigen::Index col = j * total / k - offset;
    if (col >= n) break;
    columns.push_back(col);
  }
  Eigen::MatrixXd out(obs.rows(), static_cast<Eigen::Index>(columns.size()));
  for (std::size_t j = 0; j < columns.size(); ++j) out.col(static_cast<Eigen::Index>(j)) = obs.col(columns[j]);
  return out;
}
}  // namespace

double UpdateInput::batch_mean(const Eigen::Ref<const Eigen::VectorXd>& values) const {
  const Communicator& c = comm();
  if (!c.distributed()) return values.mean();
  Eigen::Vector2d sums(values.sum(), static_cast<double>(values.size()));
  c.sum(sums);
  return sums(0) / sums(1);
}

UpdateStats line_search_stats(const LineSearchResult& result, double kl, double improvement,
                              const GaussianPolicy& policy) {
  UpdateStats stats;
  stats.line_search_steps = result.steps_tried;
  stats.accepted = result.accepted;
  stats.step_fraction = result.fraction;
  stats.kl = result.accepted ? kl : 0.0;
  stats.surrogate_improvement = result.accepted ? improvement : 0.0;
  stats.entropy = policy.entropy();
  return stats;
}

TrustRegion::TrustRegion(const GaussianPolicy& policy, const UpdateInput& input, const TrustRegionOptions& options)
    : policy_(policy), input_(input), options_(options), theta_k_(policy.parameters()), trial_(policy) {
  if (!(options.target_kl > 0)) throw std::invalid_argument("target_kl must be > 0");
  if (!(options.fvp_fraction > 0 && options.fvp_fraction <= 1)) throw std::invalid_argument("fvp_fraction must be in (0, 1]");
  old_means_ = policy.mean(*input.observations, ws_);
  old_log_std_ = policy.log_std();
  evaluate_means(theta_k_, old_means_);  // theta_k's surrogates need no forward pass
  Eigen::Index fisher_total = 0;
  Eigen::MatrixXd fisher_obs = subsample(*input.observations, options.fvp_fraction, input.batch_offset, input.total(),
                                         fisher_total);
  // a share may hold none of the subsample (then it adds nothing to the product)
  if (fisher_obs.cols() > 0) fvp_ = std::make_unique<FisherVectorProduct>(policy, std::move(fisher_obs), options.damping);
  if (input.comm().distributed()) {
    // every mean over samples is this rank's local mean times its share of the whole, summed
    batch_weight_ = static_cast<double>(input.observations->cols()) / static_cast<double>(input.total());
    fisher_weight_ = fvp_ ? static_cast<double>(fvp_->batch_size()) / static_cast<double>(fisher_total) : 0.0;
  }
}

Eigen::VectorXd TrustRegion::surrogate_gradient(const Eigen::Ref<const Eigen::VectorXd>& advantages) {
  Eigen::VectorXd g;
  policy_.surrogate(*input_.observations, *input_.actions, *input_.log_likelihoods, advantages, ws_, &g);
  if (input_.comm().distributed()) {
    g *= batch_weight_;
    input_.comm().sum(g);
  }
  return g;
}

Eigen::VectorXd TrustRegion::solve(const Eigen::VectorXd& v) {
  const double norm = v.norm();
  if (norm == 0.0) return Eigen::VectorXd::Zero(v.size());
  const LinearOperator H = [this](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
    if (fvp_)
      fvp_->apply(x, out);
    else
      out = Eigen::VectorXd::Zero(x.size());
    if (input_.comm().distributed()) {
      // the weights sum to one, so the damping term stays damping * x
      out *= fisher_weight_;
      input_.comm().sum(out);
    }
  };
  const Eigen::VectorXd unit = v / norm;
  return norm * conjugate_gradient(H, unit, {options_.cg_iterations, options_.cg_residual_tolerance}).x;
}

void TrustRegion::evaluate_means(const Eigen::VectorXd& theta, const Eigen::MatrixXd& means) {
  trial_.set_parameters(theta);
  trial_.log_likelihood_of_means(means, *input_.actions, ws_, scratch_);
  cached_ratio_ = (scratch_ - *input_.log_likelihoods).array().exp();
  cached_kl_ = trial_.mean_kl_of_means(means, old_means_, old_log_std_, ws_);
  cached_theta_ = theta;
}

void TrustRegion::evaluate(const Eigen::VectorXd& theta) {
  if (theta.size() == cached_theta_.size() && theta == cached_theta_) return;
  trial_.set_parameters(theta);
  evaluate_means(theta, trial_.mean(*input_.observations, ws_));
}

double TrustRegion::surrogate(const Eigen::VectorXd& theta, const Eigen::Ref<const Eigen::VectorXd>& advantages) {
  if (advantages.size() != cached_ratio_.size() && cached_ratio_.size() > 0)
    throw std::invalid_argument("TrustRegion::surrogate: one advantage per sample");
  evaluate(theta);
  // mean_i(ratio_i * A_i), as GaussianPolicy::surrogate computes it
  const double local = (cached_ratio_ * advantages.array() / static_cast<double>(advantages.size())).sum();
  return input_.comm().distributed() ? input_.comm().sum(batch_weight_ * local) : local;
}

double TrustRegion::kl(const Eigen::VectorXd& theta) {
  evaluate(theta);
  return input_.comm().distributed() ? input_.comm().sum(batch_weight_ * cached_kl_) : cached_kl_;
}

LineSearchResult TrustRegion::line_search(GaussianPolicy& policy, const Eigen::VectorXd& full_step,
                                          const std::function<bool(const Eigen::VectorXd&)>& accept) {
  Eigen::VectorXd theta_new;
  const LineSearchResult result = backtracking_line_search(
      theta_k_, full_step, [&](const Eigen::VectorXd& theta, double) { return accept(theta); }, theta_new,
      options_.line_search);
  policy.set_parameters(theta_new);
  return result;
}

}  // namespace saferl
