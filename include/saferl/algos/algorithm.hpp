#pragma once
// The policy-update algorithms (CPO, TRPO, PDO, FPO) and what they share: one interface, and the
// trust-region machinery (surrogate gradients, Fisher-vector products on a subsample, conjugate
// gradient, KL, backtracking line search) that each algorithm combines in a few lines.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "saferl/core/communicator.hpp"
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
};

// What an update sees of an iteration: the batch at theta_k (normalised observations), the
// advantages, and the constraints in per-episode units. Under data-parallel training the batch
// arrays hold this rank's share only; the episode costs, limits and length are the whole batch's.
struct UpdateInput {
  const Communicator* communicator = nullptr;          // null: this process holds the whole batch
  Eigen::Index batch_offset = 0;                       // this share's first column in the whole batch
  Eigen::Index batch_total = 0;                        // columns of the whole batch (0: this share's)
  const Eigen::MatrixXd* observations = nullptr;       // normalised, obs x N
  const Eigen::MatrixXd* actions = nullptr;            // act x N
  const Eigen::VectorXd* log_likelihoods = nullptr;    // log pi_k(a|s)
  Eigen::VectorXd reward_advantages;                   // normalised (mean 0, std 1)
  Eigen::MatrixXd cost_advantages;                     // N x m, mean-centred
  Eigen::VectorXd raw_reward_advantages;               // before normalisation (for FPO)
  Eigen::MatrixXd raw_cost_advantages;                 // before centring (for FPO)
  Eigen::VectorXd episode_costs;                       // J_Ci(pi_k): mean episode cost (shaped if on)
  Eigen::VectorXd cost_limits;                         // d_i
  double mean_episode_length = 1.0;                    // turns per-step cost gradients into per-episode ones

  const Communicator& comm() const { return communicator != nullptr ? *communicator : single_process(); }
  Eigen::Index total() const { return batch_total > 0 ? batch_total : observations->cols(); }
  // the mean over the whole batch (every rank's share) of a per-sample vector of this share
  double batch_mean(const Eigen::Ref<const Eigen::VectorXd>& values) const;
};

struct UpdateStats {
  double kl = 0.0;               // mean KL(pi_k || pi_k+1) on the batch
  double entropy = 0.0;
  int cpo_case = -1;             // CPO only: 0..3 as in the authors' code
  double lambda = 0.0;           // CPO: trust-region multiplier
  Eigen::VectorXd nu;            // CPO: constraint multipliers; PDO: the dual variables
  int line_search_steps = 0;     // candidates evaluated
  bool accepted = false;         // false: theta_k kept
  double step_fraction = 0.0;
  double surrogate_improvement = 0.0;
  // CPO: what the update predicted for each J_Ci (episode units) at the step it took:
  // b_i . (theta_k+1 - theta_k) of the linear model, and the sample surrogate's rise
  // L * (mean(ratio * A_Ci) - mean(A_Ci)); the next batch's J_Ci - J_Ci(pi_k) is what happened.
  // Empty for the other algorithms.
  Eigen::VectorXd cost_change_linear, cost_change_surrogate;
  // CPO with cost_noise_estimate: the share of s_i = b_i' H^-1 b_i that is sampling noise,
  // tr(H^-1 Cov(b_i)) / s_i, and the part of cost_change_linear that the noise alone makes the
  // linear model expect (its optimism: the expected difference between the prediction from the
  // sample's b_i and from the true b_i, for this step). Estimated from two half batches.
  Eigen::VectorXd cost_noise_share, cost_change_optimism;
  // CPO: eq. (12)'s coefficients q = g'H^-1 g, r_i = b_i'H^-1 g, s_i = b_i'H^-1 b_i and c, and the
  // model's predictions at the full step (g'x, (1/2) x'Hx, c + B'x), for reports such as the demo
  double q = 0.0;
  Eigen::VectorXd r, s, c;
  double model_objective = 0.0, model_trust_region = 0.0;
  Eigen::VectorXd model_constraints;
};

class Algorithm {
 public:
  virtual ~Algorithm() = default;
  virtual std::string name() const = 0;
  // updates the policy in place (or leaves it at theta_k when the line search rejects every step)
  virtual UpdateStats update(GaussianPolicy& policy, const UpdateInput& input) = 0;
  // state carried from iteration to iteration (PDO's dual variables), for checkpoints
  virtual Eigen::VectorXd state() const { return {}; }
  virtual void set_state(const Eigen::VectorXd&) {}
};

struct AlgorithmOptions {
  TrustRegionOptions trust_region;
  int cost_count = 1;
  double pdo_nu0 = 0.0;
  double pdo_learning_rate = 0.01;
  double fpo_lambda = 1.0;
  // CPO: estimate the sampling noise of the cost model (UpdateStats::cost_noise_share and
  // cost_change_optimism); with correct, also take the step and line search of the corrected model
  bool cost_noise_estimate = false;
  bool cost_noise_correct = false;
};

// "cpo", "trpo", "pdo", "fpo"; throws std::invalid_argument naming the allowed values
std::unique_ptr<Algorithm> make_algorithm(const std::string& name, const AlgorithmOptions& options);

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
  Eigen::VectorXd cached_theta_;
  Eigen::ArrayXd cached_ratio_;  // pi_theta(a|s) / pi_k(a|s) per sample
  double cached_kl_ = 0.0;
  Eigen::VectorXd scratch_;
};

}  // namespace saferl
