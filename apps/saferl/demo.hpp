#pragma once
// `saferl demo`: one CPO update on a synthetic batch, exercising every numerical piece.

#include <cstdint>
#include <vector>

namespace saferl::cli {

struct DemoOptions {
  std::int64_t samples = 50000;
  std::vector<double> c{0.05};  // c_i = J_Ci - d_i, one per constraint
  double delta = 0.01;
  double damping = 1e-5;
  double fvp_fraction = 0.2;
  int cg_iterations = 10;
  std::uint64_t seed = 0;
};

int run_demo(const DemoOptions& options);

}  // namespace saferl::cli
