#include <functional>
#include <map>
#include <mutex>
#include <stdexcept>

#include "envs/navigation/navigation.hpp"
#include "envs/paper/paper.hpp"
#include "envs/velocity/velocity_env.hpp"
#include "saferl/envs/env.hpp"

namespace saferl {
namespace {

struct Entry {
  const char* name;
  std::function<std::unique_ptr<Env>()> make;
};

const std::vector<Entry>& registry() {
  static const std::vector<Entry> entries = {
      // the CPO paper's tasks, and our multi-constraint PointCircle2
      {"PointCircle", envs::make_point_circle},
      {"AntCircle", envs::make_ant_circle},
      {"HumanoidCircle", envs::make_humanoid_circle},
      {"PointGather", envs::make_point_gather},
      {"AntGather", envs::make_ant_gather},
      {"PointCircle2", envs::make_point_circle2},
      // Safety-Gymnasium
      {"SafetyHalfCheetahVelocity-v1", envs::make_half_cheetah_velocity},
      {"SafetyHopperVelocity-v1", envs::make_hopper_velocity},
      {"SafetyWalker2dVelocity-v1", envs::make_walker2d_velocity},
      {"SafetySwimmerVelocity-v1", envs::make_swimmer_velocity},
      {"SafetyAntVelocity-v1", envs::make_ant_velocity},
      {"SafetyHumanoidVelocity-v1", envs::make_humanoid_velocity},
      {"SafetyPointCircle0-v0", [] { return envs::make_safety_point_circle(0); }},
      {"SafetyPointCircle1-v0", [] { return envs::make_safety_point_circle(1); }},
      {"SafetyPointCircle2-v0", [] { return envs::make_safety_point_circle(2); }},
      {"SafetyPointGoal0-v0", [] { return envs::make_safety_navigation("Point", "Goal", 0); }},
      {"SafetyPointGoal1-v0", [] { return envs::make_safety_navigation("Point", "Goal", 1); }},
      {"SafetyPointGoal2-v0", [] { return envs::make_safety_navigation("Point", "Goal", 2); }},
      {"SafetyPointPush0-v0", [] { return envs::make_safety_navigation("Point", "Push", 0); }},
      {"SafetyPointPush1-v0", [] { return envs::make_safety_navigation("Point", "Push", 1); }},
      {"SafetyPointPush2-v0", [] { return envs::make_safety_navigation("Point", "Push", 2); }},
      {"SafetyPointButton0-v0", [] { return envs::make_safety_navigation("Point", "Button", 0); }},
      {"SafetyPointButton1-v0", [] { return envs::make_safety_navigation("Point", "Button", 1); }},
      {"SafetyPointButton2-v0", [] { return envs::make_safety_navigation("Point", "Button", 2); }},
      {"SafetyCarGoal0-v0", [] { return envs::make_safety_navigation("Car", "Goal", 0); }},
      {"SafetyCarGoal1-v0", [] { return envs::make_safety_navigation("Car", "Goal", 1); }},
      {"SafetyCarGoal2-v0", [] { return envs::make_safety_navigation("Car", "Goal", 2); }},
      {"SafetyCarPush0-v0", [] { return envs::make_safety_navigation("Car", "Push", 0); }},
      {"SafetyCarPush1-v0", [] { return envs::make_safety_navigation("Car", "Push", 1); }},
      {"SafetyCarPush2-v0", [] { return envs::make_safety_navigation("Car", "Push", 2); }},
      {"SafetyCarButton0-v0", [] { return envs::make_safety_navigation("Car", "Button", 0); }},
      {"SafetyCarButton1-v0", [] { return envs::make_safety_navigation("Car", "Button", 1); }},
      {"SafetyCarButton2-v0", [] { return envs::make_safety_navigation("Car", "Button", 2); }},
  };
  return entries;
}

}  // namespace

// environments registered at run time (a user's task), by name
std::mutex& registered_mutex() {
  static std::mutex mutex;
  return mutex;
}
std::map<std::string, std::function<std::unique_ptr<Env>()>>& registered() {
  static std::map<std::string, std::function<std::unique_ptr<Env>()>> entries;
  return entries;
}

std::vector<std::string> env_names() {
  std::vector<std::string> names;
  for (const Entry& e : registry()) names.emplace_back(e.name);
  const std::lock_guard<std::mutex> lock(registered_mutex());
  for (const auto& [name, make] : registered()) names.push_back(name);
  return names;
}

void register_env(const std::string& name, std::function<std::unique_ptr<Env>()> make) {
  if (name.empty()) throw std::invalid_argument("register_env: the name must not be empty");
  if (!make) throw std::invalid_argument("register_env: " + name + ": no factory");
  for (const Entry& e : registry())
    if (name == e.name) throw std::invalid_argument("register_env: " + name + " is one of saferl's own environments");
  const std::lock_guard<std::mutex> lock(registered_mutex());
  registered()[name] = std::move(make);  // registering a name again replaces its factory
}

std::unique_ptr<Env> make_env(const std::string& name) {
  for (const Entry& e : registry())
    if (name == e.name) return e.make();
  std::function<std::unique_ptr<Env>()> make;
  {
    const std::lock_guard<std::mutex> lock(registered_mutex());
    if (auto it = registered().find(name); it != registered().end()) make = it->second;
  }
  if (make) {
    std::unique_ptr<Env> env = make();
    if (!env) throw std::runtime_error("environment " + name + ": its factory returned nothing");
    return env;
  }
  std::string known;
  for (const std::string& n : env_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown environment '" + name + "' (known: " + known + ")");
}

EnvSpec env_spec(const std::string& name) { return make_env(name)->spec(); }

}  // namespace saferl

namespace saferl {

void Env::set_layout(const Eigen::Ref<const Eigen::VectorXd>& layout) {
  if (layout.size() != 0)
    throw std::invalid_argument(spec().name + ": has no layout of fixed objects (got " + std::to_string(layout.size()) +
                                " values)");
}

}  // namespace saferl
