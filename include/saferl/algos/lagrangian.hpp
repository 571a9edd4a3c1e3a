#pragma once
// Lagrange multipliers for the Lagrangian methods, one per constraint, the advantage they
// train the policy on, and the two updates on it (PenalisedPpo, PenalisedTrpo) that any
// multiplier plugs into.
//
// LagrangeMultiplier: gradient ascent on the dual, the most-used peer's form for PPO-Lag and
// TRPO-Lag: the loss -lambda_i (J_Ci - d_i) minimised by Adam (learning rate 0.035 by default),
// then lambda_i projected onto [0, inf). Updated with J_C(pi_k) before the policy update, which
// then uses the new multipliers.
//
// PidLagrangeMultiplier: the PID Lagrangian of Stooke, Achiam, Abbeel (2020), Algorithm 2, in the
// peer's form: with Delta = J_C - d,
//   I <- max(0, I + K_I Delta)
//   P <- a_p P + (1 - a_p) Delta                    (an exponential average of Delta)
//   C <- a_d C + (1 - a_d) J_C,  D = max(0, C - C_(k - delay))   (the cost's rise over `delay`)
//   lambda = max(0, K_P P + I + K_D D)
#include <Eigen/Core>
#include <deque>
#include <vector>

#include <stdexcept>
#include <string>

#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/first_order.hpp"
#include "saferl/nn/adam.hpp"

namespace saferl {

// (A_R - sum_i lambda_i A_Ci) / (1 + sum_i lambda_i): the penalised advantage of the peer's
// Lagrangian methods (reward advantages normalised, cost advantages centred), kept on the reward
// advantage's scale however large the multipliers grow
Eigen::VectorXd penalised_advantages(const UpdateInput& input, const Eigen::VectorXd& multipliers);

class LagrangeMultiplier {
 public:
  // projected onto [0, upper] after each step
  LagrangeMultiplier(int constraints, double initial, double learning_rate, double upper = kAnyFinite);
  // one dual step with the constraints' J_C(pi_k) and limits; returns the new multipliers
  const Eigen::VectorXd& update(const Eigen::VectorXd& costs, const Eigen::VectorXd& limits);
  const Eigen::VectorXd& value() const { return lambda_; }
  Eigen::VectorXd state() const;  // lambda, Adam's moments and step count
  void set_state(const Eigen::VectorXd& state);
  static std::vector<AlgorithmParameter> parameters();  // lagrangian_init, lagrangian_lr
  static LagrangeMultiplier from(const AlgorithmContext& context);

 private:
  Eigen::VectorXd lambda_;
  Adam adam_;
  double upper_;
};

struct PidOptions {
  double kp = 0.1, ki = 0.01, kd = 0.01;
  int delay = 10;
  double p_average = 0.95, d_average = 0.95;
  double initial = 0.0;  // lambda before the first update (which comes before the policy uses it)
};

class PidLagrangeMultiplier {
 public:
  PidLagrangeMultiplier(int constraints, const PidOptions& options);
  const Eigen::VectorXd& update(const Eigen::VectorXd& costs, const Eigen::VectorXd& limits);
  const Eigen::VectorXd& value() const { return lambda_; }
  Eigen::VectorXd state() const;  // lambda, I, P, C and the delay line
  void set_state(const Eigen::VectorXd& state);
  static std::vector<AlgorithmParameter> parameters();  // pid_kp, pid_ki, pid_kd, pid_delay, ...
  static PidLagrangeMultiplier from(const AlgorithmContext& context);

 private:
  PidOptions options_;
  Eigen::VectorXd lambda_, integral_, proportional_, cost_average_;
  std::deque<Eigen::VectorXd> history_;  // the last `delay` cost averages, oldest first
};

// An algorithm's checkpoint state made of two parts' states, one after the other (the
// minibatch update's, then the multipliers'), and its restore; `who` names it in errors.
template <class First, class Second>
Eigen::VectorXd joined_state(const First& first, const Second& second) {
  const Eigen::VectorXd a = first.state(), b = second.state();
  Eigen::VectorXd s(a.size() + b.size());
  s << a, b;
  return s;
}
template <class First, class Second>
void set_joined_state(First& first, Second& second, const Eigen::VectorXd& s, const std::string& who) {
  const Eigen::Index a = first.state().size();
  if (s.size() != a + second.state().size()) throw std::invalid_argument(who + ": state has the wrong size");
  first.set_state(s.head(a));
  second.set_state(s.tail(s.size() - a));
}

// A first-order update (PPO's clipped surrogate unless another objective is given) on the
// penalised advantage, the multipliers from `Multiplier` (LagrangeMultiplier,
// PidLagrangeMultiplier, ...) updated with J_C(pi_k) first: PPO-Lag, CPPO-PID, IPO, FOCOPS.
template <class Multiplier>
class PenalisedPpo final : public Algorithm {
 public:
  PenalisedPpo(std::string name, const AlgorithmContext& context)
      : PenalisedPpo(std::move(name), context, clipped_surrogate(clip_of(context)), Multiplier::from(context)) {}
  PenalisedPpo(std::string name, const AlgorithmContext& context, MinibatchObjective objective, Multiplier multiplier)
      : name_(std::move(name)),
        update_(context.policy_parameters, minibatch_options(context)),
        objective_(std::move(objective)),
        multiplier_(std::move(multiplier)) {}
  std::string name() const override { return name_; }
  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    const Eigen::VectorXd lambda = multiplier_.update(in.episode_costs, in.cost_limits);
    UpdateStats stats = update_.update(policy, in, penalised_advantages(in, lambda), objective_);
    stats.nu = lambda;
    return stats;
  }
  // the clipped update's state, then the multipliers'
  Eigen::VectorXd state() const override { return joined_state(update_, multiplier_); }
  void set_state(const Eigen::VectorXd& s) override { set_joined_state(update_, multiplier_, s, name_); }
  // the clipped update's keys and the multiplier's
  static std::vector<AlgorithmParameter> parameters() {
    std::vector<AlgorithmParameter> p = minibatch_parameters();
    p.push_back(clip_parameter());
    for (AlgorithmParameter& q : Multiplier::parameters()) p.push_back(std::move(q));
    return p;
  }

 private:
  std::string name_;
  MinibatchPolicyUpdate update_;
  MinibatchObjective objective_;
  Multiplier multiplier_;
};

// TRPO's step (natural gradient, line search: KL <= delta, the surrogate improves) on the
// penalised advantage, the multipliers from `Multiplier` updated with J_C(pi_k) first: TRPO-Lag,
// TRPO-PID. The multipliers are its whole checkpoint state.
template <class Multiplier>
class PenalisedTrpo final : public Algorithm {
 public:
  PenalisedTrpo(std::string name, const AlgorithmContext& context)
      : name_(std::move(name)), options_(context.trust_region), multiplier_(Multiplier::from(context)) {}
  std::string name() const override { return name_; }
  UpdateStats update(GaussianPolicy& policy, const UpdateInput& in) override {
    const Eigen::VectorXd lambda = multiplier_.update(in.episode_costs, in.cost_limits);
    UpdateStats stats = trpo_step(policy, in, penalised_advantages(in, lambda), options_);
    stats.nu = lambda;
    return stats;
  }
  Eigen::VectorXd state() const override { return multiplier_.state(); }
  void set_state(const Eigen::VectorXd& s) override { multiplier_.set_state(s); }
  static std::vector<AlgorithmParameter> parameters() { return Multiplier::parameters(); }

 private:
  std::string name_;
  TrustRegionOptions options_;
  Multiplier multiplier_;
};

}  // namespace saferl
