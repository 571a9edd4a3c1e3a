// Tests the exported policy header: compiled on its own by the C++ compiler (no saferl, no
// Eigen), its act() gives the library's mean action for the same observations.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <saferl/tools/export.hpp>

#include "error_message.hpp"
#include "temp_dir.hpp"

namespace saferl {
namespace {

TrainedPolicy random_policy(Activation hidden, bool normalised) {
  TrainedPolicy t;
  t.config = default_config("PointCircle");
  t.policy = std::make_unique<GaussianPolicy>(GaussianPolicySpec{9, 2, {16, 8}, hidden, 0.5});
  std::mt19937_64 rng(4);
  t.policy->initialize(rng);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::VectorXd theta = t.policy->parameters();
  for (Eigen::Index i = 0; i < theta.size(); ++i) theta(i) = 0.5 * n(rng);  // biases too
  t.policy->set_parameters(theta);
  t.normalizer = ObservationNormalizer(9);
  if (normalised) {
    Eigen::VectorXd mean(9), var(9);
    for (int i = 0; i < 9; ++i) mean(i) = n(rng), var(i) = 0.001 + std::abs(n(rng));  // small ones clip
    t.normalizer.set_state(mean, var, 100.0);
  }
  return t;
}

// compiles the header with a driver reading observations from a file, returns the actions
Eigen::MatrixXd run_header(const std::string& header, const Eigen::MatrixXd& observations, const std::string& dir) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/policy.hpp") << header;
  std::ofstream(dir + "/driver.cpp") << R"(#include <cstdio>
#include "policy.hpp"
int main(int, char** argv) {
  std::FILE* in = std::fopen(argv[1], "r");
  double obs[exported::kObservationSize], act[exported::kActionSize];
  for (;;) {
    for (double& x : obs) if (std::fscanf(in, "%lf", &x) != 1) return 0;
    exported::act(obs, act);
    for (double a : act) std::printf("%.17g ", a);
    std::printf("\n");
  }
})";
  std::ofstream obs(dir + "/obs.txt");
  obs.precision(17);
  for (Eigen::Index c = 0; c < observations.cols(); ++c)
    for (Eigen::Index r = 0; r < observations.rows(); ++r) obs << observations(r, c) << "\n";
  obs.close();
  const std::string compile = std::string(SAFERL_CXX_COMPILER) + " -std=c++17 -O2 -Wall -Werror -o " + dir + "/driver " +
                              dir + "/driver.cpp";
  if (std::system(compile.c_str()) != 0) throw std::runtime_error("the header does not compile: " + compile);
  const std::string run = dir + "/driver " + dir + "/obs.txt > " + dir + "/act.txt";
  if (std::system(run.c_str()) != 0) throw std::runtime_error("the driver failed");
  std::ifstream act(dir + "/act.txt");
  Eigen::MatrixXd out(2, observations.cols());
  for (Eigen::Index c = 0; c < out.cols(); ++c)
    for (Eigen::Index r = 0; r < out.rows(); ++r) act >> out(r, c);
  std::filesystem::remove_all(dir);
  return out;
}

TEST(Export, HeaderActsAsTheLibrary) {
  for (const bool normalised : {true, false}) {
    for (const Activation a : {Activation::tanh, Activation::relu}) {
      const TrainedPolicy t = random_policy(a, normalised);
      Eigen::MatrixXd obs = 3.0 * Eigen::MatrixXd::Random(9, 200);
      obs(0, 0) = 1e6;  // far outside: the normaliser's clip
      Eigen::MatrixXd normalized(9, 200);
      t.normalizer.apply(obs, normalized);
      PolicyWorkspace ws;
      const Eigen::MatrixXd library = t.policy->mean(normalized, ws);
      const Eigen::MatrixXd header = run_header(policy_header(t, "exported", "a test"), obs,
                                                testing::temp_dir("export-" + to_string(a) + (normalised ? "-n" : "")));
      const double scale = library.cwiseAbs().maxCoeff();
      EXPECT_LE((header - library).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, scale))
          << to_string(a) << (normalised ? " with" : " without") << " the normaliser";
    }
  }
}

TEST(Export, NamespaceMustBeAnIdentifier) {
  const TrainedPolicy t = random_policy(Activation::tanh, false);
  EXPECT_NE(testing::error_message([&] { policy_header(t, "my-policy", "x"); }).find("'my-policy' is not a C++ identifier"),
            std::string::npos);
}

}  // namespace
}  // namespace saferl
