#pragma once
// `saferl envs` and `saferl rollout`.

#include <cstdint>
#include <string>

namespace saferl::cli {

// the table of environments, or with xml_of non-empty the MJCF of that environment
int run_envs(const std::string& xml_of);

struct RolloutOptions {
  std::string env;
  std::string policy = "random";
  int episodes = 1;
  std::uint64_t seed = 0;
  std::string out;
};
int run_rollout(const RolloutOptions& options);

}  // namespace saferl::cli
