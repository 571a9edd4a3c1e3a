// Lagrange multipliers for the Lagrangian methods (lagrangian.hpp).
#include "saferl/algos/lagrangian.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace saferl {

Eigen::VectorXd penalised_advantages(const UpdateInput& in, const Eigen::VectorXd& multipliers) {
  return (in.reward_advantages - in.cost_advantages * multipliers) / (1.0 + multipliers.sum());
}

// ---- gradient ascent on the dual ----

LagrangeMultiplier::LagrangeMultiplier(int constraints, double initial, double learning_rate, double upper)
    : lambda_(Eigen::VectorXd::Constant(constraints, std::min(initial, upper))),
      adam_(constraints, AdamOptions{learning_rate}),
      upper_(upper) {}

const Eigen::VectorXd& LagrangeMultiplier::update(const Eigen::VectorXd& costs, const Eigen::VectorXd& limits) {
  // the loss -lambda . (J_C - d): its gradient in lambda is -(J_C - d)
  const Eigen::VectorXd gradient = -(costs - limits);
  adam_.step(lambda_, gradient);
  lambda_ = lambda_.cwiseMax(0.0).cwiseMin(upper_);
  return lambda_;
}

Eigen::VectorXd LagrangeMultiplier::state() const {
  const Eigen::Index m = lambda_.size();
  Eigen::VectorXd s(3 * m + 1);
  s << lambda_, adam_.first_moment(), adam_.second_moment(), static_cast<double>(adam_.step_count());
  return s;
}

void LagrangeMultiplier::set_state(const Eigen::VectorXd& s) {
  const Eigen::Index m = lambda_.size();
  if (s.size() != 3 * m + 1) throw std::invalid_argument("Lagrange multiplier state has the wrong size");
  if (!(s(3 * m) >= 0 && s(3 * m) == std::floor(s(3 * m))) || (s.head(m).array() < 0).any() ||
      (s.segment(2 * m, m).array() < 0).any())
    throw std::invalid_argument("Lagrange multiplier state is out of range");
  lambda_ = s.head(m);
  adam_.set_state(s.segment(m, m), s.segment(2 * m, m), static_cast<std::int64_t>(s(3 * m)));
}

std::vector<AlgorithmParameter> LagrangeMultiplier::parameters() {
  return {number_parameter("lagrangian_init", 0.001, 0.0, kAnyFinite, "the Lagrange multipliers' first value"),
          number_parameter("lagrangian_lr", 0.035, 1e-12, kAnyFinite,
                           "Adam's learning rate on the multipliers (the loss -lambda (J_C - d))")};
}

LagrangeMultiplier LagrangeMultiplier::from(const AlgorithmContext& c) {
  return LagrangeMultiplier(c.cost_count, c.number("lagrangian_init"), c.number("lagrangian_lr"));
}

// ---- the PID Lagrangian ----

PidLagrangeMultiplier::PidLagrangeMultiplier(int constraints, const PidOptions& options)
    : options_(options),
      lambda_(Eigen::VectorXd::Constant(constraints, options.initial)),
      integral_(Eigen::VectorXd::Zero(constraints)),
      proportional_(Eigen::VectorXd::Zero(constraints)),
      cost_average_(Eigen::VectorXd::Zero(constraints)) {
  history_.push_back(Eigen::VectorXd::Zero(constraints));
}

const Eigen::VectorXd& PidLagrangeMultiplier::update(const Eigen::VectorXd& costs, const Eigen::VectorXd& limits) {
  const Eigen::VectorXd delta = costs - limits;
  integral_ = (integral_ + options_.ki * delta).cwiseMax(0.0);
  proportional_ = options_.p_average * proportional_ + (1.0 - options_.p_average) * delta;
  cost_average_ = options_.d_average * cost_average_ + (1.0 - options_.d_average) * costs;
  const Eigen::VectorXd derivative = (cost_average_ - history_.front()).cwiseMax(0.0);
  lambda_ = (options_.kp * proportional_ + integral_ + options_.kd * derivative).cwiseMax(0.0);
  history_.push_back(cost_average_);
  while (static_cast<int>(history_.size()) > options_.delay) history_.pop_front();
  return lambda_;
}

Eigen::VectorXd PidLagrangeMultiplier::state() const {
  // lambda, I, P, C, the number of history entries, then the history padded to `delay` entries
  const Eigen::Index m = lambda_.size();
  const int delay = options_.delay;
  Eigen::VectorXd s = Eigen::VectorXd::Zero(4 * m + 1 + delay * m);
  s << lambda_, integral_, proportional_, cost_average_, static_cast<double>(history_.size()),
      Eigen::VectorXd::Zero(delay * m);
  for (std::size_t i = 0; i < history_.size(); ++i) s.segment(4 * m + 1 + static_cast<Eigen::Index>(i) * m, m) = history_[i];
  return s;
}

void PidLagrangeMultiplier::set_state(const Eigen::VectorXd& s) {
  const Eigen::Index m = lambda_.size();
  const int delay = options_.delay;
  if (s.size() != 4 * m + 1 + delay * m) throw std::invalid_argument("PID Lagrangian state has the wrong size");
  const double count = s(4 * m);
  if (!(count >= 1 && count <= delay && count == std::floor(count)) || (s.head(2 * m).array() < 0).any())
    throw std::invalid_argument("PID Lagrangian state is out of range");
  lambda_ = s.head(m);
  integral_ = s.segment(m, m);
  proportional_ = s.segment(2 * m, m);
  cost_average_ = s.segment(3 * m, m);
  history_.clear();
  for (int i = 0; i < static_cast<int>(count); ++i) history_.push_back(s.segment(4 * m + 1 + i * m, m));
}

std::vector<AlgorithmParameter> PidLagrangeMultiplier::parameters() {
  // (no initial value: the multipliers are computed from the first batch before the policy uses them)
  return {number_parameter("pid_kp", 0.1, 0.0, kAnyFinite, "PID Lagrangian: the proportional gain K_P"),
          number_parameter("pid_ki", 0.01, 0.0, kAnyFinite, "PID Lagrangian: the integral gain K_I"),
          number_parameter("pid_kd", 0.01, 0.0, kAnyFinite, "PID Lagrangian: the derivative gain K_D"),
          integer_parameter("pid_delay", 10, 1, 100000, "PID Lagrangian: iterations over which the cost's rise is taken"),
          number_parameter("pid_p_average", 0.95, 0.0, 0.999999, "PID Lagrangian: the proportional term's averaging"),
          number_parameter("pid_d_average", 0.95, 0.0, 0.999999, "PID Lagrangian: the cost average's (derivative term)")};
}

PidLagrangeMultiplier PidLagrangeMultiplier::from(const AlgorithmContext& c) {
  PidOptions o;
  o.kp = c.number("pid_kp");
  o.ki = c.number("pid_ki");
  o.kd = c.number("pid_kd");
  o.delay = c.integer("pid_delay");
  o.p_average = c.number("pid_p_average");
  o.d_average = c.number("pid_d_average");
  return PidLagrangeMultiplier(c.cost_count, o);
}

}  // namespace saferl
