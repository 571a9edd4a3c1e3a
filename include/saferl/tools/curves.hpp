#pragma once
// Learning curves over seeds for plots and reports: each iteration's mean over the runs and a
// band around it, after optional smoothing of each run.

#include <cstdint>
#include <string>
#include <vector>

namespace saferl {

enum class BandKind {
  bootstrap,  // a percentile bootstrap confidence interval of the mean over the runs
  std_dev,    // the mean +- one standard deviation of the runs (population form)
  none,       // the mean alone (low = high = mean)
};
// "ci", "std" or "none"; std::invalid_argument naming the choices otherwise
BandKind parse_band_kind(const std::string& name);

struct CurveBand {
  std::vector<double> mean, low, high;  // one entry per iteration that every run has
};

struct BandOptions {
  BandKind kind = BandKind::bootstrap;
  int window = 1;            // trailing moving average of this many iterations (1: none)
  double confidence = 0.95;  // of the bootstrap interval
  int resamples = 2000;      // bootstrap resamples of the runs
  std::uint64_t seed = 1;    // of the resampling: the same figure every time
};

// the trailing moving average over up to `window` values ending at each index, NaNs skipped (NaN
// where the window holds none)
std::vector<double> moving_average(const std::vector<double>& values, int window);

// The band over the iterations every run has (runs of different lengths are cut to the shortest).
// Per iteration, only the runs with a finite value count; an iteration where none has one is NaN.
// Bootstrap: `resamples` draws of the runs with replacement, the mean of each, the
// (1 - confidence)/2 and (1 + confidence)/2 quantiles of those means (one run: a zero-width band).
CurveBand curve_band(const std::vector<std::vector<double>>& runs, const BandOptions& options);

// a run's value "over the final 20% of iterations": the mean of the finite values among its last
// max(1, round(share * size)) entries (NaN when there are none), as scripts/summarize.py computes it
double final_share_mean(const std::vector<double>& values, double share = 0.2);

}  // namespace saferl
