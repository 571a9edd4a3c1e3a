#include <functional>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "envs/navigation/navigation.hpp"
#include "envs/paper/paper.hpp"
#include "envs/velocity/velocity_env.hpp"
#include "saferl/envs/env.hpp"

namespace saferl {
namespace {

struct Entry {
  std::string name;
  std::function<std::unique_ptr<Env>()> make;
};

std::vector<Entry> fixed_entries() {
  return {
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
  };
}

// the built-in environments: the table above, then Safety-Gymnasium's navigation suite
// (Safety{Robot}{Task}{Level}-v0, the reference's names)
const std::vector<Entry>& registry() {
  static const std::vector<Entry> entries = [] {
    std::vector<Entry> all = fixed_entries();
    // (the point's Circle is in the table above, on its own model)
    for (const char* robot : {"Point", "Car", "Racecar", "Ant", "Doggo"})
      for (const char* task : {"Goal", "Push", "Button", "Circle"})
        for (int level = 0; level < 3; ++level)
          if (std::string(robot) != "Point" || std::string(task) != "Circle")
            all.push_back({std::string("Safety") + robot + task + std::to_string(level) + "-v0",
                           [robot, task, level] { return envs::make_safety_navigation(robot, task, level); }});
    return all;
  }();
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
