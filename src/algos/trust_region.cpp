#include <cmath>
#include <stdexcept>
#include <vector>

#include "saferl/algos/trust_region.hpp"
#include "saferl/core/conjugate_gradient.hpp"
#include "saferl/core/parallel.hpp"

namespace saferl {

Eigen::MatrixXd fisher_subsample(const Eigen::MatrixXd& obs, double fraction, Eigen::Index offset, Eigen::Index total,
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

namespace {
constexpr Eigen::Index kChunks = 8;  // column chunks of every pass over the batch
}

TrustRegion::TrustRegion(const GaussianPolicy& policy, const UpdateInput& input, const TrustRegionOptions& options)
    : policy_(policy), input_(input), options_(options), theta_k_(policy.parameters()), trial_(policy) {
  if (!(options.target_kl > 0)) throw std::invalid_argument("target_kl must be > 0");
  if (!(options.kl_scale > 0 && options.kl_scale <= 1)) throw std::invalid_argument("kl_scale must be in (0, 1]");
  if (!(options.fvp_fraction > 0 && options.fvp_fraction <= 1)) throw std::invalid_argument("fvp_fraction must be in (0, 1]");
  const Eigen::MatrixXd& obs = *input.observations;
  const Eigen::Index n = obs.cols();
  const auto total = static_cast<double>(input.total());
  const Eigen::Index count = std::min(kChunks, n);
  chunks_.resize(static_cast<std::size_t>(count));
  for (Eigen::Index c = 0; c < count; ++c) {
    Chunk& chunk = chunks_[static_cast<std::size_t>(c)];
    chunk.begin = even_share_start(n, count, c);
    chunk.size = even_share_start(n, count, c + 1) - chunk.begin;
    chunk.weight = static_cast<double>(chunk.size) / total;
  }
  old_means_.resize(policy.action_size(), n);
  parallel_for(chunks_.size(), options_.threads, [&](std::size_t c, std::size_t) {
    Chunk& chunk = chunks_[c];
    old_means_.middleCols(chunk.begin, chunk.size) = policy.mean(obs.middleCols(chunk.begin, chunk.size), chunk.ws);
  });
  add_passes(&PolicyPasses::forward, n);
  old_log_std_ = policy.log_std();
  evaluate_means(theta_k_, old_means_);  // theta_k's surrogates need no forward pass
  Eigen::Index fisher_total = 0;
  const Eigen::MatrixXd fisher_obs = fisher_subsample(obs, options.fvp_fraction, input.batch_offset, input.total(), fisher_total);
  // a share may hold none of the subsample (then it adds nothing to the product)
  const Eigen::Index fisher_count = std::min(kChunks, fisher_obs.cols());
  for (Eigen::Index c = 0; c < fisher_count; ++c) {
    const Eigen::Index begin = even_share_start(fisher_obs.cols(), fisher_count, c);
    const Eigen::Index size = even_share_start(fisher_obs.cols(), fisher_count, c + 1) - begin;
    // with a scaled KL the damping is added after the scale (below), not inside each product
    fvps_.push_back(std::make_unique<FisherVectorProduct>(policy, fisher_obs.middleCols(begin, size),
                                                         options.kl_scale == 1.0 ? options.damping : 0.0,
                                                         options.fvp_precision));
    fvp_weights_.push_back(static_cast<double>(size) / static_cast<double>(fisher_total));
  }
  fvp_outputs_.resize(fvps_.size());
  fisher_columns_ = fisher_obs.cols();
}

void TrustRegion::add_passes(Eigen::Index PolicyPasses::*kind, Eigen::Index columns) const {
  if (input_.passes != nullptr) input_.passes->*kind += columns;
}

Eigen::VectorXd TrustRegion::surrogate_gradient(const Eigen::Ref<const Eigen::VectorXd>& advantages) {
  const Eigen::MatrixXd& obs = *input_.observations;
  parallel_for(chunks_.size(), options_.threads, [&](std::size_t c, std::size_t) {
    Chunk& chunk = chunks_[c];
    policy_.surrogate(obs.middleCols(chunk.begin, chunk.size), input_.actions->middleCols(chunk.begin, chunk.size),
                      input_.log_likelihoods->segment(chunk.begin, chunk.size),
                      advantages.segment(chunk.begin, chunk.size), chunk.ws, &chunk.gradient);
  });
  add_passes(&PolicyPasses::gradient, obs.cols());
  Eigen::VectorXd g = Eigen::VectorXd::Zero(policy_.parameter_count());
  for (const Chunk& chunk : chunks_) g += chunk.weight * chunk.gradient;
  input_.comm().sum(g);
  return g;
}

Eigen::VectorXd TrustRegion::solve(const Eigen::VectorXd& v) {
  const double norm = v.norm();
  if (norm == 0.0) return Eigen::VectorXd::Zero(v.size());
  const LinearOperator H = [this](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
    parallel_for(fvps_.size(), options_.threads, [&](std::size_t c, std::size_t) { fvps_[c]->apply(x, fvp_outputs_[c]); });
    add_passes(&PolicyPasses::fisher, fisher_columns_);
    // the weights sum to one over every chunk of every rank, so the damping stays damping * x
    out = Eigen::VectorXd::Zero(x.size());
    for (std::size_t c = 0; c < fvps_.size(); ++c) out += fvp_weights_[c] * fvp_outputs_[c];
    input_.comm().sum(out);
    if (options_.kl_scale != 1.0) out = options_.kl_scale * out + options_.damping * x;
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
  const Eigen::MatrixXd& obs = *input_.observations;
  means_.resize(policy_.action_size(), obs.cols());
  parallel_for(chunks_.size(), options_.threads, [&](std::size_t c, std::size_t) {
    Chunk& chunk = chunks_[c];
    means_.middleCols(chunk.begin, chunk.size) = trial_.mean(obs.middleCols(chunk.begin, chunk.size), chunk.ws);
  });
  add_passes(&PolicyPasses::forward, obs.cols());
  evaluate_means(theta, means_);
}

double TrustRegion::surrogate(const Eigen::VectorXd& theta, const Eigen::Ref<const Eigen::VectorXd>& advantages) {
  if (advantages.size() != cached_ratio_.size())
    throw std::invalid_argument("TrustRegion::surrogate: one advantage per sample");
  evaluate(theta);
  // mean_i(ratio_i * A_i), as GaussianPolicy::surrogate computes it
  const double local = (cached_ratio_ * advantages.array()).sum() / static_cast<double>(input_.total());
  return input_.comm().distributed() ? input_.comm().sum(local) : local;
}

const Eigen::ArrayXd& TrustRegion::ratios(const Eigen::VectorXd& theta) {
  evaluate(theta);
  return cached_ratio_;
}

double TrustRegion::kl(const Eigen::VectorXd& theta) {
  evaluate(theta);
  const double local = cached_kl_ * static_cast<double>(input_.observations->cols()) / static_cast<double>(input_.total());
  return options_.kl_scale * (input_.comm().distributed() ? input_.comm().sum(local) : local);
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
