#include <cmath>
#include <stdexcept>

#include "saferl/algos/algorithm.hpp"
#include "saferl/core/conjugate_gradient.hpp"

namespace saferl {

namespace {
// an evenly spread subsample of the batch's columns for the Fisher-vector product
Eigen::MatrixXd subsample(const Eigen::MatrixXd& obs, double fraction) {
  const Eigen::Index n = obs.cols();
  const Eigen::Index k = std::max<Eigen::Index>(1, static_cast<Eigen::Index>(std::llround(fraction * static_cast<double>(n))));
  if (k >= n) return obs;
  Eigen::MatrixXd out(obs.rows(), k);
  for (Eigen::Index j = 0; j < k; ++j) out.col(j) = obs.col(j * n / k);
  return out;
}
}  // namespace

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
  fvp_ = std::make_unique<FisherVectorProduct>(policy, subsample(*input.observations, options.fvp_fraction), options.damping);
}

Eigen::VectorXd TrustRegion::surrogate_gradient(const Eigen::Ref<const Eigen::VectorXd>& advantages) {
  Eigen::VectorXd g;
  policy_.surrogate(*input_.observations, *input_.actions, *input_.log_likelihoods, advantages, ws_, &g);
  return g;
}

Eigen::VectorXd TrustRegion::solve(const Eigen::VectorXd& v) {
  const double norm = v.norm();
  if (norm == 0.0) return Eigen::VectorXd::Zero(v.size());
  const LinearOperator H = [this](const Eigen::VectorXd& x, Eigen::VectorXd& out) { fvp_->apply(x, out); };
  const Eigen::VectorXd unit = v / norm;
  return norm * conjugate_gradient(H, unit, {options_.cg_iterations, options_.cg_residual_tolerance}).x;
}

double TrustRegion::surrogate(const Eigen::VectorXd& theta, const Eigen::Ref<const Eigen::VectorXd>& advantages) {
  trial_.set_parameters(theta);
  return trial_.surrogate(*input_.observations, *input_.actions, *input_.log_likelihoods, advantages, ws_);
}

double TrustRegion::kl(const Eigen::VectorXd& theta) {
  trial_.set_parameters(theta);
  return trial_.mean_kl(*input_.observations, old_means_, old_log_std_, ws_);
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
