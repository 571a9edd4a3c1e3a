// First-Order Constrained Optimization in Policy Space (Zhang, Vuong, Ross 2020), Algorithm 1:
// the multipliers first, nu <- clip(nu + step (J_C - d), 0, nu_max) (here the peer's Adam step on
// the dual, lagrangian.hpp, capped at focops_nu_max), then epochs of minibatch steps on the
// loss of their eq. (9)-(10),
//   L(theta) = mean_j [ KL(pi_theta || pi_k)[s_j] - (1/lambda) r_j A_j ] 1{ KL(pi_theta || pi_k)[s_j] <= eta },
// with r_j = pi_theta(a_j|s_j) / pi_k(a_j|s_j), A_j the penalised advantage
// (A_R - nu A_C) / (1 + nu) (the peer's form of the paper's A - nu A_C), and the indicator on the
// per-state KL taken as a constant. lambda (focops_lam) sets how far the step goes toward the
// optimal update policy pi* of their eq. (5); eta (focops_eta) drops the states the policy has
// already moved far on.
#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/first_order.hpp"
#include "saferl/algos/lagrangian.hpp"

namespace saferl {

AlgorithmEntry focops_algorithm() {
  using Update = PenalisedPpo<LagrangeMultiplier>;
  std::vector<AlgorithmParameter> p = minibatch_parameters();
  for (AlgorithmParameter& q : LagrangeMultiplier::parameters()) p.push_back(std::move(q));
  p.push_back(number_parameter("focops_lam", 1.5, 1e-6, kAnyFinite, "FOCOPS: the temperature lambda of its eq. (5)"));
  p.push_back(number_parameter("focops_eta", 0.02, 0.0, kAnyFinite,
                               "FOCOPS: states whose KL(pi_theta || pi_k) exceeds it leave the loss"));
  p.push_back(number_parameter("focops_nu_max", 2.0, 0.0, kAnyFinite, "FOCOPS: the multipliers' upper bound"));
  return {"focops", "First-order constrained optimisation in policy space", "Zhang, Vuong, Ross 2020", true, p,
          [](const AlgorithmContext& c) {
            LagrangeMultiplier nu(c.cost_count, c.number("lagrangian_init"), c.number("lagrangian_lr"),
                                  c.number("focops_nu_max"));
            return std::make_unique<Update>("focops", c, kl_regularised_surrogate(c.number("focops_lam"), c.number("focops_eta")),
                                            std::move(nu));
          }};
}

}  // namespace saferl
