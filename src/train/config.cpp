#include "saferl/train/config.hpp"

#include <yaml-cpp/yaml.h>

#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "saferl/envs/env.hpp"

namespace saferl {
namespace {

[[noreturn]] void fail(const std::string& where, const std::string& key, const std::string& what) {
  throw std::invalid_argument(where + ": " + key + ": " + what);
}

template <class T>
T scalar(const YAML::Node& node, const std::string& where, const std::string& key, const char* type) {
  if (!node.IsScalar()) fail(where, key, std::string("expected ") + type);
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    fail(where, key, std::string("expected ") + type + ", got '" + node.Scalar() + "'");
  }
}

struct Key {
  std::string name;
  std::string help;
  std::function<void(TrainConfig&, const YAML::Node&, const std::string&)> set;
  std::function<void(const TrainConfig&, YAML::Emitter&)> emit;
};

template <class T>
Key number(std::string name, T TrainConfig::*field, T low, T high, std::string help) {
  const char* type = std::is_integral_v<T> ? "an integer" : "a number";
  return Key{name, help,
             [=](TrainConfig& c, const YAML::Node& n, const std::string& where) {
               const T v = scalar<T>(n, where, name, type);
               if (!(v >= low && v <= high)) {
                 std::ostringstream s;
                 s << "must be in [" << low << ", " << high << "], got " << v;
                 fail(where, name, s.str());
               }
               c.*field = v;
             },
             [=](const TrainConfig& c, YAML::Emitter& e) { e << YAML::Key << name << YAML::Value << c.*field; }};
}

Key flag(std::string name, bool TrainConfig::*field, std::string help) {
  return Key{name, help,
             [=](TrainConfig& c, const YAML::Node& n, const std::string& where) {
               c.*field = scalar<bool>(n, where, name, "true or false");
             },
             [=](const TrainConfig& c, YAML::Emitter& e) { e << YAML::Key << name << YAML::Value << c.*field; }};
}

Key choice(std::string name, std::string TrainConfig::*field, std::vector<std::string> allowed, std::string help) {
  return Key{name, help,
             [=](TrainConfig& c, const YAML::Node& n, const std::string& where) {
               const std::string v = scalar<std::string>(n, where, name, "a name");
               if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
                 std::string list;
                 for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
                 fail(where, name, "'" + v + "' is not one of " + list);
               }
               c.*field = v;
             },
             [=](const TrainConfig& c, YAML::Emitter& e) { e << YAML::Key << name << YAML::Value << c.*field; }};
}

template <class T>
Key list(std::string name, std::vector<T> TrainConfig::*field, T low, bool allow_empty, std::string help) {
  const char* type = std::is_integral_v<T> ? "a list of integers" : "a list of numbers";
  return Key{name, help,
             [=](TrainConfig& c, const YAML::Node& n, const std::string& where) {
               std::vector<T> values;
               if (n.IsScalar()) {
                 values.push_back(scalar<T>(n, where, name, type));  // one value for one cost
               } else if (n.IsSequence()) {
                 for (const YAML::Node& item : n) values.push_back(scalar<T>(item, where, name, type));
               } else {
                 fail(where, name, std::string("expected ") + type);
               }
               if (values.empty() && !allow_empty) fail(where, name, "must not be empty");
               for (T v : values) {
                 if (!(v >= low)) {
                   std::ostringstream s;
                   s << "every entry must be >= " << low << ", got " << v;
                   fail(where, name, s.str());
                 }
               }
               c.*field = values;
             },
             [=](const TrainConfig& c, YAML::Emitter& e) {
               e << YAML::Key << name << YAML::Value << YAML::Flow << c.*field;
             }};
}

const std::vector<Key>& keys() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  static const std::vector<Key> table = {
      choice("env", &TrainConfig::env, env_names(), "environment (saferl envs lists them)"),
      choice("algo", &TrainConfig::algo, {"cpo", "trpo", "pdo", "fpo"}, "algorithm"),
      number<std::uint64_t>("seed", &TrainConfig::seed, 0, std::numeric_limits<std::uint64_t>::max(), "random seed"),
      number<int>("iterations", &TrainConfig::iterations, 1, 1000000000, "training iterations"),
      number<std::int64_t>("batch_size", &TrainConfig::batch_size, 1, std::int64_t{1} << 40, "environment steps per iteration"),
      number<int>("envs", &TrainConfig::envs, 1, 4096, "environment copies"),
      number<int>("threads", &TrainConfig::threads, 0, 4096, "sampler threads (0: all hardware threads)"),
      list<double>("cost_limit", &TrainConfig::cost_limit, 0.0, true, "limit d_i on each expected episode cost"),
      number<double>("gamma", &TrainConfig::gamma, 0.0, 1.0, "discount"),
      number<double>("lambda", &TrainConfig::lambda, 0.0, 1.0, "GAE lambda for rewards"),
      number<double>("cost_gamma", &TrainConfig::cost_gamma, 0.0, 1.0, "discount for costs"),
      number<double>("cost_lambda", &TrainConfig::cost_lambda, 0.0, 1.0, "GAE lambda for costs"),
      list<int>("policy_hidden", &TrainConfig::policy_hidden, 1, true, "policy hidden layer sizes"),
      list<int>("value_hidden", &TrainConfig::value_hidden, 1, true, "value function hidden layer sizes"),
      choice("activation", &TrainConfig::activation, {"tanh", "relu", "sigmoid"}, "hidden activation"),
      number<double>("initial_std", &TrainConfig::initial_std, 1e-6, 1e6, "initial policy standard deviation"),
      flag("normalize_observations", &TrainConfig::normalize_observations, "running observation normalisation"),
      number<double>("target_kl", &TrainConfig::target_kl, 1e-8, 10.0, "trust region size delta_KL"),
      number<double>("damping", &TrainConfig::damping, 0.0, 1e6, "Fisher-vector product damping"),
      number<int>("cg_iterations", &TrainConfig::cg_iterations, 1, 1000, "conjugate gradient iterations"),
      number<double>("cg_residual_tol", &TrainConfig::cg_residual_tol, 0.0, 1.0, "conjugate gradient tolerance on r'r"),
      number<double>("fvp_fraction", &TrainConfig::fvp_fraction, 1e-6, 1.0, "share of the batch for Fisher-vector products"),
      number<double>("line_search_ratio", &TrainConfig::line_search_ratio, 1e-6, 0.999999, "backtracking ratio"),
      number<int>("line_search_steps", &TrainConfig::line_search_steps, 1, 1000, "backtracking tries"),
      number<int>("value_epochs", &TrainConfig::value_epochs, 0, 10000, "value fit epochs per iteration"),
      number<int>("value_minibatch", &TrainConfig::value_minibatch, 1, 1 << 30, "value fit minibatch size"),
      number<double>("value_lr", &TrainConfig::value_lr, 1e-12, 10.0, "value fit Adam learning rate"),
      number<double>("value_l2", &TrainConfig::value_l2, 0.0, inf, "value fit L2 weight"),
      flag("shaping", &TrainConfig::shaping, "cost shaping with a learned failure predictor"),
      number<int>("shaping_horizon", &TrainConfig::shaping_horizon, 1, 100000, "failure prediction horizon T"),
      number<double>("shaping_alpha", &TrainConfig::shaping_alpha, 0.0, inf, "cost bonus coefficient alpha"),
      number<int>("shaping_steps", &TrainConfig::shaping_steps, 0, 100000, "failure predictor Adam steps per iteration"),
      number<double>("shaping_lr", &TrainConfig::shaping_lr, 1e-12, 10.0, "failure predictor learning rate"),
      number<double>("pdo_nu0", &TrainConfig::pdo_nu0, 0.0, inf, "PDO initial dual variable"),
      number<double>("pdo_lr", &TrainConfig::pdo_lr, 0.0, inf, "PDO dual learning rate"),
      number<double>("fpo_lambda", &TrainConfig::fpo_lambda, 0.0, inf, "FPO fixed penalty"),
      choice("cost_noise", &TrainConfig::cost_noise, {"ignore", "estimate", "correct"},
             "CPO: the sampling noise of the cost gradient, from two half batches: ignore it (the paper), "
             "estimate its share of the predicted cost change, or correct the linear model for it"),
      number<int>("checkpoint_every", &TrainConfig::checkpoint_every, 1, 1000000000, "iterations between checkpoints"),
  };
  return table;
}

const Key& find_key(const std::string& name, const std::string& where) {
  for (const Key& k : keys())
    if (k.name == name) return k;
  std::string list;
  for (const Key& k : keys()) list += (list.empty() ? "" : ", ") + k.name;
  throw std::invalid_argument(where + ": unknown key '" + name + "' (known keys: " + list + ")");
}

}  // namespace

std::vector<std::string> config_keys() {
  std::vector<std::string> out;
  for (const Key& k : keys()) out.push_back(k.name);
  return out;
}

TrainConfig default_config(const std::string& env) {
  TrainConfig c;
  c.env = env;
  auto paper = [&](std::int64_t batch, std::vector<double> limit, double cost_lambda, bool shaping, int horizon,
                   int steps, double alpha) {
    c.batch_size = batch;
    c.cost_limit = std::move(limit);
    c.cost_lambda = cost_lambda;
    c.shaping = shaping;
    c.shaping_horizon = horizon;
    c.shaping_steps = steps;
    c.shaping_alpha = alpha;
  };
  if (env == "PointCircle") paper(50000, {5}, 1.0, true, 5, 25, 1.0);
  else if (env == "PointCircle2") paper(50000, {5, 10}, 1.0, true, 5, 25, 1.0);
  else if (env == "AntCircle") paper(100000, {10}, 0.5, true, 20, 25, 1.0);
  else if (env == "HumanoidCircle") paper(50000, {10}, 0.5, true, 20, 25, 1.0);
  else if (env == "PointGather") paper(50000, {0.1}, 1.0, false, 5, 25, 1.0);
  else if (env == "AntGather") paper(100000, {0.2}, 0.5, true, 20, 10, 0.01);
  else {
    // Safety-Gymnasium tasks: the most-used peer's published settings
    c.batch_size = 20000;
    c.cost_limit = {25};
    c.gamma = c.cost_gamma = 0.99;
    c.lambda = c.cost_lambda = 0.95;
    c.policy_hidden = c.value_hidden = {64, 64};
    c.damping = 0.1;
    c.cg_iterations = 15;
    c.shaping = false;
    // its Gaussian actor starts at std 0.5 (the top of its std range); its critic takes Adam steps
    // on minibatches of 128 with a penalty 0.001 |theta|^2, whose gradient is ours with l2 = 0.002
    c.initial_std = 0.5;
    c.value_minibatch = 128;
    c.value_l2 = 0.002;
  }
  return c;
}

void apply_yaml(TrainConfig& config, const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": not valid YAML: " + e.msg);
  }
  if (root.IsNull()) return;
  if (!root.IsMap()) throw std::invalid_argument(source + ": expected a mapping of keys to values");
  // env first: the other keys are checked against it
  if (root["env"]) find_key("env", source).set(config, root["env"], source);
  for (const auto& item : root) {
    const std::string name = item.first.as<std::string>();
    if (name == "env") continue;
    find_key(name, source).set(config, item.second, source);
  }
}

void apply_assignment(TrainConfig& config, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("--set " + assignment + ": expected key=value");
  const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  const Key& k = find_key(key, "--set");
  YAML::Node node;
  try {
    node = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("--set " + key + ": cannot parse '" + value + "': " + e.msg);
  }
  k.set(config, node, "--set");
}

void validate(TrainConfig& config) {
  const EnvSpec spec = env_spec(config.env);
  if (config.cost_limit.empty()) config.cost_limit = default_config(config.env).cost_limit;
  if (static_cast<int>(config.cost_limit.size()) != spec.cost_count()) {
    std::string names;
    for (const std::string& n : spec.cost_names) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument("cost_limit: " + config.env + " has " + std::to_string(spec.cost_count()) +
                                " cost(s) (" + names + "), got " + std::to_string(config.cost_limit.size()) +
                                " limit(s)");
  }
  if (config.cost_noise != "ignore" && config.algo != "cpo")
    throw std::invalid_argument("cost_noise: " + config.cost_noise + " is for cpo's cost model, not " + config.algo);
  if (config.batch_size < config.envs)
    throw std::invalid_argument("batch_size: must be at least envs (" + std::to_string(config.envs) + "), got " +
                                std::to_string(config.batch_size));
}

std::string to_yaml(const TrainConfig& config) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  for (const Key& k : keys()) k.emit(config, e);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace saferl
