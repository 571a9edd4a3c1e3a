#include "saferl/rl/advantages.hpp"

#include <stdexcept>

namespace saferl {

Advantages generalized_advantages(const Batch& batch, const Eigen::Ref<const Eigen::VectorXd>& signal,
                                  const Eigen::Ref<const Eigen::VectorXd>& values,
                                  const Eigen::Ref<const Eigen::VectorXd>& bootstrap_values,
                                  double gamma, double lambda, bool time_limit_is_terminal) {
  const Eigen::Index n = batch.size();
  if (signal.size() != n || values.size() != n ||
      bootstrap_values.size() != batch.bootstrap_observations.cols())
    throw std::invalid_argument("generalized_advantages: sizes do not match the batch");
  Advantages out;
  out.advantages.resize(n);
  double running = 0.0;  // A_{t+1} of the same episode
  for (Eigen::Index t = n - 1; t >= 0; --t) {
    const auto i = static_cast<std::size_t>(t);
    double next_value;
    bool episode_ends = true;
    if (batch.terminal[i] || (time_limit_is_terminal && batch.ended[i])) {
      next_value = 0.0;
    } else if (batch.cut[i]) {
      next_value = bootstrap_values(batch.bootstrap_index[i]);
    } else {
      next_value = values(t + 1);
      episode_ends = false;
    }
    const double delta = signal(t) + gamma * next_value - values(t);
    running = delta + (episode_ends ? 0.0 : gamma * lambda * running);
    out.advantages(t) = running;
  }
  out.returns = out.advantages + values;
  return out;
}

}  // namespace saferl
