#include "saferl/tools/curves.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace saferl {

BandKind parse_band_kind(const std::string& name) {
  if (name == "ci") return BandKind::bootstrap;
  if (name == "std") return BandKind::std_dev;
  if (name == "none") return BandKind::none;
  throw std::invalid_argument("band '" + name + "': one of ci (a bootstrap confidence interval of the mean), std, none");
}

std::vector<double> moving_average(const std::vector<double>& values, int window) {
  if (window < 1) throw std::invalid_argument("moving average: the window must be >= 1");
  std::vector<double> out(values.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < values.size(); ++i) {
    double sum = 0;
    int n = 0;
    for (std::size_t j = i + 1 > static_cast<std::size_t>(window) ? i + 1 - window : 0; j <= i; ++j)
      if (std::isfinite(values[j])) {
        sum += values[j];
        ++n;
      }
    if (n > 0) out[i] = sum / n;
  }
  return out;
}

namespace {

// the q-quantile of sorted values, linearly interpolated
double quantile(const std::vector<double>& sorted, double q) {
  const double at = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (at - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

}  // namespace

CurveBand curve_band(const std::vector<std::vector<double>>& runs, const BandOptions& o) {
  if (o.kind == BandKind::bootstrap && !(o.confidence > 0 && o.confidence < 1))
    throw std::invalid_argument("band: the confidence must be in (0, 1)");
  if (o.resamples < 1) throw std::invalid_argument("band: resamples must be >= 1");
  CurveBand band;
  if (runs.empty()) return band;
  std::vector<std::vector<double>> smoothed;
  std::size_t n = runs.front().size();
  for (const auto& r : runs) {
    smoothed.push_back(moving_average(r, o.window));
    n = std::min(n, r.size());
  }
  std::mt19937_64 rng(o.seed);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> values, means(static_cast<std::size_t>(o.resamples));
  for (std::size_t i = 0; i < n; ++i) {
    values.clear();
    for (const auto& r : smoothed)
      if (std::isfinite(r[i])) values.push_back(r[i]);
    if (values.empty()) {
      band.mean.push_back(nan);
      band.low.push_back(nan);
      band.high.push_back(nan);
      continue;
    }
    const double k = static_cast<double>(values.size());
    double sum = 0, squares = 0;
    for (const double v : values) {
      sum += v;
      squares += v * v;
    }
    const double mean = sum / k;
    double low = mean, high = mean;
    if (o.kind == BandKind::std_dev) {
      const double sd = std::sqrt(std::max(0.0, squares / k - mean * mean));
      low = mean - sd;
      high = mean + sd;
    } else if (o.kind == BandKind::bootstrap && values.size() > 1) {
      std::uniform_int_distribution<std::size_t> pick(0, values.size() - 1);
      for (double& m : means) {
        double s = 0;
        for (std::size_t j = 0; j < values.size(); ++j) s += values[pick(rng)];
        m = s / k;
      }
      std::sort(means.begin(), means.end());
      low = quantile(means, (1 - o.confidence) / 2);
      high = quantile(means, (1 + o.confidence) / 2);
    }
    band.mean.push_back(mean);
    band.low.push_back(low);
    band.high.push_back(high);
  }
  return band;
}

double final_share_mean(const std::vector<double>& values, double share) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  // as Python's round (0.2 n is never a half for whole n)
  const double scaled = static_cast<double>(values.size()) * share;
  const std::size_t n = std::max<std::size_t>(1, static_cast<std::size_t>(std::nearbyint(scaled)));
  double sum = 0;
  int k = 0;
  for (std::size_t i = values.size() - std::min(n, values.size()); i < values.size(); ++i)
    if (std::isfinite(values[i])) {
      sum += values[i];
      ++k;
    }
  return k > 0 ? sum / k : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace saferl
