#pragma once
// A fresh, empty path under the system's temporary directory for one test's run directory
// (named by the test and the process, so parallel test processes never share one).

#include <unistd.h>

#include <filesystem>
#include <string>

namespace saferl::testing {

inline std::string temp_dir(const std::string& name) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("saferl-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  return p.string();
}

}  // namespace saferl::testing
