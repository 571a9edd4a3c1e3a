#pragma once
// Adam (Kingma and Ba, 2015) on a flat parameter vector.

#include <Eigen/Core>
#include <cstdint>

namespace saferl {

struct AdamOptions {
  double learning_rate = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

class Adam {
 public:
  // throws std::invalid_argument on a learning rate <= 0 or betas outside [0, 1)
  Adam(Eigen::Index parameter_count, AdamOptions options = {});

  // one step that descends `gradient` (the gradient of a loss to minimise)
  void step(Eigen::Ref<Eigen::VectorXd> parameters, const Eigen::Ref<const Eigen::VectorXd>& gradient);

  const AdamOptions& options() const { return options_; }
  // a schedule's new rate (> 0; throws std::invalid_argument otherwise)
  void set_learning_rate(double learning_rate);
  // state, exposed so that checkpoints can save and restore it exactly
  const Eigen::VectorXd& first_moment() const { return m_; }
  const Eigen::VectorXd& second_moment() const { return v_; }
  std::int64_t step_count() const { return t_; }
  void set_state(const Eigen::VectorXd& first_moment, const Eigen::VectorXd& second_moment,
                 std::int64_t step_count);

 private:
  AdamOptions options_;
  Eigen::VectorXd m_, v_;
  std::int64_t t_ = 0;
};

}  // namespace saferl
