#pragma once
// Loading plugins (saferl/plugin.hpp): shared libraries that register environments.
#include <string>
#include <vector>

namespace saferl::cli {

// loads each library (dlopen) and calls its saferl_plugin_register, once per path; then puts
// every path loaded into SAFERL_PLUGINS, so that the runs a sweep starts load them too; throws
// std::runtime_error naming the library when it does not load or has no such function
void load_plugins(const std::vector<std::string>& paths);
// the paths listed in SAFERL_PLUGINS (separated by ':'), none when it is unset
std::vector<std::string> plugins_from_environment();

}  // namespace saferl::cli
