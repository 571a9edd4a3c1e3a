// Loading plugins (plugins.hpp).
#include "plugins.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <set>
#include <sstream>
#include <stdexcept>

#include <saferl/plugin.hpp>

namespace saferl::cli {

namespace {
#define SAFERL_STRINGIFY_(x) #x
#define SAFERL_STRINGIFY(x) SAFERL_STRINGIFY_(x)
constexpr const char* kEntry = SAFERL_STRINGIFY(SAFERL_PLUGIN_FUNCTION);
}  // namespace

std::vector<std::string> plugins_from_environment() {
  std::vector<std::string> out;
  const char* list = std::getenv("SAFERL_PLUGINS");
  if (list == nullptr) return out;
  std::stringstream s(list);
  for (std::string path; std::getline(s, path, ':');)
    if (!path.empty()) out.push_back(path);
  return out;
}

void load_plugins(const std::vector<std::string>& paths) {
  static std::set<std::string> loaded;
  for (const std::string& path : paths) {
    if (loaded.count(path)) continue;
    // RTLD_NOW: a missing symbol is an error here, not a crash later
    void* library = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (library == nullptr) {
      const char* why = ::dlerror();
      throw std::runtime_error("plugin " + path + " does not load: " + (why ? why : "unknown reason"));
    }
    auto* entry = reinterpret_cast<void (*)()>(::dlsym(library, kEntry));
    if (entry == nullptr)
      throw std::runtime_error("plugin " + path + " has no function " + kEntry +
                               " (define it with SAFERL_PLUGIN from saferl/plugin.hpp)");
    entry();
    loaded.insert(path);
  }
  std::string list;
  for (const std::string& p : loaded) list += (list.empty() ? "" : ":") + p;
  if (!list.empty()) ::setenv("SAFERL_PLUGINS", list.c_str(), 1);
}

}  // namespace saferl::cli
