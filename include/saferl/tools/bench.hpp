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

}  // namespace saferl
