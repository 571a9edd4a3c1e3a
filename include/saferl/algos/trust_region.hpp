#pragma once
// The trust-region machinery the second-order algorithms combine in a few lines: surrogate
// gradients, Fisher-vector products on a subsample, conjugate gradient, KL, backtracking line
// search; and TRPO's step, on any advantages (TRPO, the Lagrangian methods, PCPO's first half).

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <vector>

#include "saferl/algos/update.hpp"
#include "saferl/core/line_search.hpp"
#include "saferl/nn/gaussian_policy.hpp"

namespace saferl {

struct TrustRegionOptions {
  double target_kl = 0.01;       // delta_KL
  double damping = 1e-5;         // Fisher-vector product damping (the authors')
  int cg_iterations = 10;
  double cg_residual_tolerance = 1e-10;
  double fvp_fraction = 0.2;     // share of the batch the Fisher-vector product uses
  LineSearchOptions line_search{0.8, 15};
  int threads = 1;               // threads for the passes over the batch (results do not depend on it)
  Precision fvp_precision = Precision::float64;  // the Fisher-vector product's network passes
  // the KL the trust region measures, as a multiple of the mean KL summed over action dimensions:
  // 1, or 1/k to average over the k dimensions (the most-used peer's); the Fisher product is then
  // kl_scale H + damping
  double kl_scale = 1.0;
};

// TRPO's step (natural gradient, then the line search: KL <= delta, surrogate improves) on the
// given advantages; the engine of TRPO, PDO and FPO
UpdateStats trpo_step(GaussianPolicy& policy, const UpdateInput& input, const Eigen::VectorXd& advantages,
                      const TrustRegionOptions& options);
// TRPO on the Lagrangian reward r - sum_i penalties_i C_i (C+ with shaping), its advantages
// normalised after they are formed: the step of PDO (penalties = its dual variables) and FPO
// (fixed penalties), so that nu means the same in both (reward per unit of cost, per step)
UpdateStats lagrangian_trpo_step(GaussianPolicy& policy, const UpdateInput& input, const Eigen::VectorXd& penalties,
                                 const TrustRegionOptions& options);

// the stats every trust-region update reports, from its line search and the last candidate's
// KL and surrogate improvement (zero when theta_k was kept)
UpdateStats line_search_stats(const LineSearchResult& result, double kl, double improvement,
                              const GaussianPolicy& policy);

// The Fisher-vector product's subsample: k = fraction * total columns (at least one) evenly spread
// over the whole batch (global column j * total / k), of which a share holding global columns
// [offset, offset + obs.cols()) returns the ones it holds, in order. Defined on the whole batch so
// that a data-parallel update is the same as a single process's.
Eigen::MatrixXd fisher_subsample(const Eigen::MatrixXd& obs, double fraction, Eigen::Index offset, Eigen::Index total,
                                 Eigen::Index& k);

// The trust-region machinery at theta_k on one batch.
class TrustRegion {
 public:
  TrustRegion(const GaussianPolicy& policy, const UpdateInput& input, const TrustRegionOptions& options);

  // gradient at theta_k of the surrogate mean(ratio * advantage)
  Eigen::VectorXd surrogate_gradient(const Eigen::Ref<const Eigen::VectorXd>& advantages);
  // H^-1 v by conjugate gradient, computed as |v| CG(v / |v|) (the authors' scale safeguard)
  Eigen::VectorXd solve(const Eigen::VectorXd& v);
  // the surrogate and the mean KL at a candidate parameter vector
  double surrogate(const Eigen::VectorXd& theta, const Eigen::Ref<const Eigen::VectorXd>& advantages);
  double kl(const Eigen::VectorXd& theta);
  // pi_theta(a|s) / pi_k(a|s) of each of this share's samples
  const Eigen::ArrayXd& ratios(const Eigen::VectorXd& theta);
  const Eigen::VectorXd& theta_k() const { return theta_k_; }
  // backtracking from theta_k; the predicate sees the candidate (the policy evaluation helpers
  // above may be called on it); the policy ends at the accepted candidate or at theta_k
  LineSearchResult line_search(GaussianPolicy& policy, const Eigen::VectorXd& full_step,
                               const std::function<bool(const Eigen::VectorXd&)>& accept);
  const TrustRegionOptions& options() const { return options_; }

 private:
  // Passes over the batch go chunk by chunk: a fixed number of column ranges (it depends on the
  // batch size only), each a mean weighted by its share of the whole batch (every rank's), summed
  // in chunk order. The chunks run on options.threads threads, so the result is the same for any
  // thread count, and under MPI the ranks' weighted sums add up to the whole batch's mean.
  struct Chunk {
    Eigen::Index begin = 0, size = 0;
    double weight = 0.0;  // size / columns of the whole batch
    PolicyWorkspace ws;
    Eigen::VectorXd gradient;
  };
  // the last candidate evaluated: one forward pass gives its KL and every surrogate
  void evaluate(const Eigen::VectorXd& theta);
  void evaluate_means(const Eigen::VectorXd& theta, const Eigen::MatrixXd& means);
  // adds `columns` to the input's pass count of this kind, when it keeps one
  void add_passes(Eigen::Index PolicyPasses::*kind, Eigen::Index columns) const;

  const GaussianPolicy& policy_;
  const UpdateInput& input_;
  TrustRegionOptions options_;
  Eigen::VectorXd theta_k_;
  Eigen::MatrixXd old_means_, means_;
  Eigen::VectorXd old_log_std_;
  GaussianPolicy trial_;
  PolicyWorkspace ws_;
  std::vector<Chunk> chunks_;
  std::vector<std::unique_ptr<FisherVectorProduct>> fvps_;  // one per chunk of the subsample
  std::vector<double> fvp_weights_;
  std::vector<Eigen::VectorXd> fvp_outputs_;
  Eigen::Index fisher_columns_ = 0;  // this share's columns of the subsample
  Eigen::VectorXd cached_theta_;
  Eigen::ArrayXd cached_ratio_;  // pi_theta(a|s) / pi_k(a|s) per sample
  double cached_kl_ = 0.0;
  Eigen::VectorXd scratch_;
};

}  // namespace saferl
