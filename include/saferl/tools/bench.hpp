#pragma once
// Speed measurements behind `saferl bench`: how close each layer of the training loop comes to the
// simulator's own speed, and how fast the update's kernels run against the machine's
// matrix-multiply throughput. Each function measures for about `seconds` of wall-clock time and
// returns a rate; `threads` runs that many independent copies side by side (rates summed).

#include <Eigen/Core>
#include <functional>
#include <string>

#include "saferl/config/config.hpp"
#include "saferl/nn/mlp.hpp"
#include "saferl/rl/sampler.hpp"
#include "saferl/train/trainer.hpp"

namespace saferl {

// (a) bare MuJoCo: mj_step x frame_skip on the environment's own compiled model, random controls,
// restarted as often as the task's episodes; environment steps per second
double bare_simulator_rate(const std::string& env, double seconds, int threads);
// (a') the same as (a) on one thread in each of `processes` separate processes at once (forked
// from this one, which must have no other thread running: call it before starting any, and not
// under MPI), summed: the simulator's limit with nothing shared but the machine
double bare_simulator_rate_in_processes(const std::string& env, double seconds, int processes);
// (b) the environment through saferl's interface with uniformly random actions
double environment_rate(const std::string& env, double seconds, int threads);
// (c) the sampler with an (untrained) policy of the config: this range's share of `batch` steps
// over config.envs copies, on `threads` threads, sampled repeatedly for about `seconds`
double sampler_rate(const TrainConfig& config, Eigen::Index batch, int threads, double seconds,
                    const CopyRange& range);

// The shortest of repeated runs: `timed_run` does one run and returns the seconds it measured;
// it is called at least `min_runs` times and until the runs' seconds add up to `seconds`. The
// kernels' rates are taken from it, so that a run slowed by another process on a shared machine
// does not count against the kernel, and the matrix multiply they are compared with is taken the
// same way.
double fastest_run_seconds(const std::function<double()>& timed_run, double seconds, int min_runs = 3);

// n x n x n matrix product (Eigen) in the given precision, FLOP/s
double matmul_rate(int n, double seconds, Precision precision = Precision::float64);
// floating-point operations of the matrix products of one pass over one sample
double fisher_vector_product_flops(const MlpSpec& spec);  // forward-mode JVP + reverse pass
double training_step_flops(const MlpSpec& spec);          // forward + reverse pass (weights and inputs)
double forward_flops(const MlpSpec& spec);                // forward pass

// The matrix products' floating-point operations of one training iteration of `batch` steps,
// by part: the policy update's from the passes it counted, the others as the trainer makes them
// for `config` (the elementwise work beside the products, GAE, the Gaussian's likelihoods, the
// normaliser, and the critics' predictions at the few cut-off steps are not counted). NaN for
// what is not counted: a first-order update (it counts no passes) and critics stepped
// inside its loop (value_fit_in_policy_loop). value_fit trust_region's line search is counted as
// one candidate, its fewest.
struct IterationFlops {
  double sampling = 0;       // the policy's mean at each step
  double shaping = 0;        // the failure predictors' predictions and fits (in fit_precision)
  double advantages = 0;     // the critics' predictions
  double policy = 0;         // the update's forward and gradient passes
  double policy_fisher = 0;  // its Fisher-vector products (in fvp_precision)
  double value = 0;          // the critics' fits, in value_precision
  Precision value_precision = Precision::float64;  // fit_precision (trust_region: double)
  double total() const { return sampling + shaping + advantages + policy + policy_fisher + value; }
};
IterationFlops iteration_flops(const TrainConfig& config, const ModelSizes& sizes, const PolicyPasses& passes);

// The least seconds an iteration of `batch` steps can take on `threads` threads: its steps at
// the simulator's limit `simulator_rate` (steps/s: bare mj_step in as many processes), plus its
// products at `threads` times the one-thread matrix-multiply rate in each part's precision
// (`double_rate`, `float_rate`, FLOP/s)
struct IterationLimit {
  double simulator = 0, arithmetic = 0;
  double total() const { return simulator + arithmetic; }
};
IterationLimit iteration_limit(const TrainConfig& config, const IterationFlops& flops, double simulator_rate,
                               double double_rate, double float_rate, int threads);

}  // namespace saferl
