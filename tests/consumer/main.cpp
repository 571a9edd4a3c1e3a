// Uses the installed saferl: a policy, a Fisher-vector product solved by CG, and the CPO step.
#include <cmath>
#include <cstdio>
#include <random>

#include <saferl/saferl.hpp>
#ifdef CONSUMER_HAS_MPI
#include <saferl/mpi.hpp>
#endif

int main(int argc, char** argv) {
#ifdef CONSUMER_HAS_MPI
  // outside mpirun the session is the single process
  saferl::MpiSession mpi(argc, argv);
  if (mpi.world().size() != 1) return 1;
  std::printf("saferl::mpi linked; ranks: %d\n", mpi.world().size());
#else
  (void)argc;
  (void)argv;
#endif
  std::mt19937_64 rng(1);
  saferl::GaussianPolicy policy(saferl::GaussianPolicySpec{4, 2, {16}, saferl::Activation::tanh, 1.0});
  policy.initialize(rng);
  const Eigen::MatrixXd obs = Eigen::MatrixXd::Random(4, 256);
  saferl::FisherVectorProduct fvp(policy, obs, 1e-3);
  const Eigen::VectorXd g = Eigen::VectorXd::Ones(policy.parameter_count());
  const auto cg = saferl::conjugate_gradient(
      [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) { fvp.apply(v, out); }, g, {50, 1e-20});
  const double q = g.dot(cg.x);
  const saferl::CpoDual dual = saferl::solve_cpo_dual(q, Eigen::VectorXd::Constant(1, 0.0),
                                                      Eigen::MatrixXd::Constant(1, 1, 1.0),
                                                      Eigen::VectorXd::Constant(1, -1.0), 0.01);
  // the whole trust region is feasible here, so lambda is the TRPO value sqrt(q / (2 delta))
  const double expected = std::sqrt(q / 0.02);
  std::printf("saferl %s consumer: q = %.6g, lambda = %.6g (expected %.6g)\n", saferl::version_string,
              q, dual.lambda, expected);
  return dual.feasible && std::abs(dual.lambda - expected) <= 1e-12 * expected ? 0 : 1;
}
