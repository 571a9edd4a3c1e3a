#include "saferl/rl/actor.hpp"

#include <cmath>
#include <numbers>

namespace saferl {

PolicyActor::PolicyActor(const GaussianPolicy& policy, const ObservationNormalizer& normalizer,
                         PolicyWorkspace& workspace)
    : policy_(policy),
      normalizer_(normalizer),
      workspace_(workspace),
      std_dev_(policy.log_std().array().exp()),
      log_constant_(-policy.log_std().sum() - policy.action_size() * 0.5 * std::log(2.0 * std::numbers::pi)),
      normalized_(policy.observation_size(), 1) {}

const Eigen::MatrixXd& PolicyActor::means(const Eigen::Ref<const Eigen::MatrixXd>& observations) {
  if (normalized_.cols() != observations.cols()) normalized_.resize(observations.rows(), observations.cols());
  normalizer_.apply(observations, normalized_);
  return policy_.mean(normalized_, workspace_);
}

}  // namespace saferl
