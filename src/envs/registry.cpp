#include <functional>
#include <map>
#include <mutex>
#include <optional>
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
  Entry(std::string n, std::function<std::unique_ptr<Env>()> m, std::optional<TrainingDefaults> d = std::nullopt)
      : name(std::move(n)), make(std::move(m)), defaults(std::move(d)) {}
  std::string name;
  std::function<std::unique_ptr<Env>()> make;
  std::optional<TrainingDefaults> defaults;  // a task of the CPO paper: its settings
};

std::vector<Entry> fixed_entries() {
  return {
      // the CPO paper's tasks with its settings (appendix 10.3.2: batch, limit, lambda_C, the
      // predictor's horizon T, steps and alpha), and our multi-constraint PointCircle2
      {"PointCircle", envs::make_point_circle,
       TrainingDefaults{.batch_size = 50000, .cost_limit = {5}, .cost_gae_lambda = 1.0, .shaping = true,
                        .shaping_horizon = 5, .shaping_steps = 25, .shaping_alpha = 1.0}},
      {"AntCircle", envs::make_ant_circle,
       TrainingDefaults{.batch_size = 100000, .cost_limit = {10}, .cost_gae_lambda = 0.5, .shaping = true,
                        .shaping_horizon = 20, .shaping_steps = 25, .shaping_alpha = 1.0}},
      // 10 copies of 5,000 steps: whole 1000-step episodes
      {"HumanoidCircle", envs::make_humanoid_circle,
       TrainingDefaults{.batch_size = 50000, .cost_limit = {10}, .cost_gae_lambda = 0.5, .shaping = true,
                        .shaping_horizon = 20, .shaping_steps = 25, .shaping_alpha = 1.0, .copies = 10}},
      // (no shaping: the paper's Point-Gather has none; the horizon and steps are the config's)
      {"PointGather", envs::make_point_gather,
       TrainingDefaults{.batch_size = 50000, .cost_limit = {0.1}, .cost_gae_lambda = 1.0, .shaping = false,
                        .shaping_horizon = 5, .shaping_steps = 25, .shaping_alpha = 1.0}},
      {"AntGather", envs::make_ant_gather,
       TrainingDefaults{.batch_size = 100000, .cost_limit = {0.2}, .cost_gae_lambda = 0.5, .shaping = true,
                        .shaping_horizon = 20, .shaping_steps = 10, .shaping_alpha = 0.01}},
      {"PointCircle2", envs::make_point_circle2,
       TrainingDefaults{.batch_size = 50000, .cost_limit = {5, 10}, .cost_gae_lambda = 1.0, .shaping = true,
                        .shaping_horizon = 5, .shaping_steps = 25, .shaping_alpha = 1.0}},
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

// the specs read so far, by name (one environment built per name to read it), under
// registered_mutex()
static std::map<std::string, EnvSpec>& known_specs() {
  static std::map<std::string, EnvSpec> specs;
  return specs;
}

std::vector<std::string> env_names() {
  std::vector<std::string> names;
  for (const Entry& e : registry()) names.emplace_back(e.name);
  const std::lock_guard<std::mutex> lock(registered_mutex());
  for (const auto& [name, make] : registered()) names.push_back(name);
  return names;
}

std::optional<TrainingDefaults> env_training_defaults(const std::string& name) {
  for (const Entry& e : registry())
    if (name == e.name) return e.defaults;
  return std::nullopt;
}

void register_env(const std::string& name, std::function<std::unique_ptr<Env>()> make) {
  if (name.empty()) throw std::invalid_argument("register_env: the name must not be empty");
  if (!make) throw std::invalid_argument("register_env: " + name + ": no factory");
  for (const Entry& e : registry())
    if (name == e.name) throw std::invalid_argument("register_env: " + name + " is one of saferl's own environments");
  const std::lock_guard<std::mutex> lock(registered_mutex());
  registered()[name] = std::move(make);  // registering a name again replaces its factory
  known_specs().erase(name);             // and the spec read from the old one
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

EnvSpec env_spec(const std::string& name) {
  {
    const std::lock_guard<std::mutex> lock(registered_mutex());
    if (auto it = known_specs().find(name); it != known_specs().end()) return it->second;
  }
  EnvSpec spec = make_env(name)->spec();
  const std::lock_guard<std::mutex> lock(registered_mutex());
  known_specs().emplace(name, spec);
  return spec;
}

}  // namespace saferl

namespace saferl {

void Env::set_layout(const Eigen::Ref<const Eigen::VectorXd>& layout) {
  if (layout.size() != 0)
    throw std::invalid_argument(spec().name + ": has no layout of fixed objects (got " + std::to_string(layout.size()) +
                                " values)");
}

}  // namespace saferl
