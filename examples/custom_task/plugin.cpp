// DotReach as a plugin for the saferl command line:
//   saferl train --plugin ./libdot_reach_plugin.so --env DotReach --cost-limit 2
#include <memory>

#include <saferl/plugin.hpp>

#include "dot_reach.hpp"

SAFERL_PLUGIN {
  saferl::register_env("DotReach", [] { return std::make_unique<dot_reach::DotReach>(); });
}
