// Interior-point Policy Optimization (Liu, Ding, Liu 2020): PPO's clipped surrogate plus the log
// barrier (1/t) log(d - J_C) for each constraint (their eq. 5 with the barrier phi). The barrier's
// gradient is -(1/t) grad J_C / (d - J_C), so the update is PPO on the penalised advantage with
// the penalty kappa / (d - J_C(pi_k)) (kappa = 1/t), set to its cap where the policy is infeasible
// or the penalty exceeds it (the peer's form; kappa 0.01, cap 1).
#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/lagrangian.hpp"

namespace saferl {
namespace {

// the barrier's penalty as a multiplier for PenalisedPpo (it has no state of its own)
class BarrierPenalty {
 public:
  BarrierPenalty(int constraints, double kappa, double cap)
      : kappa_(kappa), cap_(cap), value_(Eigen::VectorXd::Zero(constraints)) {}
  const Eigen::VectorXd& update(const Eigen::VectorXd& costs, const Eigen::VectorXd& limits) {
    for (Eigen::Index i = 0; i < costs.size(); ++i) {
      const double slack = limits(i) - costs(i);
      const double penalty = slack > 0 ? kappa_ / slack : cap_;
      value_(i) = penalty > cap_ ? cap_ : penalty;
    }
    return value_;
  }
  Eigen::VectorXd state() const { return {}; }
  void set_state(const Eigen::VectorXd& s) {
    if (s.size() != 0) throw std::invalid_argument("ipo: the barrier has no state");
  }
  static std::vector<AlgorithmParameter> parameters() {
    return {number_parameter("ipo_kappa", 0.01, 0.0, kAnyFinite, "IPO: the barrier's weight 1/t"),
            number_parameter("ipo_penalty_max", 1.0, 0.0, kAnyFinite,
                             "IPO: the penalty's cap (also where the policy is infeasible)")};
  }
  static BarrierPenalty from(const AlgorithmContext& c) {
    return BarrierPenalty(c.cost_count, c.number("ipo_kappa"), c.number("ipo_penalty_max"));
  }

 private:
  double kappa_, cap_;
  Eigen::VectorXd value_;
};

}  // namespace

AlgorithmEntry ipo_algorithm() {
  using Update = PenalisedPpo<BarrierPenalty>;
  return {"ipo", "Interior-point policy optimisation (PPO with a log barrier)", "Liu, Ding, Liu 2020", true,
          Update::parameters(), [](const AlgorithmContext& c) { return std::make_unique<Update>("ipo", c); }};
}

}  // namespace saferl
