#include "saferl/config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "saferl/core/number_text.hpp"
#include "saferl/envs/cost_selection.hpp"
#include "saferl/envs/env.hpp"
#include "saferl/envs/saute.hpp"
#include "saferl/io/files.hpp"

namespace saferl {
namespace fs = std::filesystem;
namespace {

// network shapes a config may ask for: wide enough for any published task, small enough that a
// typo (100000000) is refused by name instead of exhausting memory
constexpr int kMaxLayerWidth = 1 << 16;
constexpr std::size_t kMaxHiddenLayers = 32;

[[noreturn]] void fail(const std::string& where, const std::string& key, const std::string& what) {
  throw std::invalid_argument(where + ": " + key + ": " + what);
}

// The one number reader of every route (a config file, flags, --set, experiment files, Python):
// decimal text only, the whole of it. An integer has no leading zeros (YAML would read 010 as 8)
// and no base prefix; a real number is finite and a nonzero one does not underflow to 0 or to a
// subnormal (1e-400 is refused, not read as 0).
template <class T>
T decimal(const std::string& text, const std::string& where, const std::string& key, const char* type) {
  const auto refuse = [&](const std::string& why) -> T {
    fail(where, key, std::string("expected ") + type + ", got '" + text + "'" + (why.empty() ? "" : " (" + why + ")"));
  };
  std::string digits = text;
  if (!digits.empty() && digits.front() == '+') digits.erase(0, 1);
  if (digits.empty()) return refuse("");
  T value{};
  const char* begin = digits.data();
  const char* end = digits.data() + digits.size();
  if constexpr (std::is_integral_v<T>) {
    const char* first_digit = begin + (digits.front() == '-' ? 1 : 0);
    if (end - first_digit > 1 && *first_digit == '0') {
      const std::string rest(first_digit + 1, end);
      const bool digits_only = rest.find_first_not_of("0123456789") == std::string::npos;
      return refuse(digits_only ? "a leading zero: numbers are decimal, write " + rest.substr(std::min(rest.find_first_not_of('0'), rest.size() - 1))
                                : "decimal digits only");
    }
    const auto [ptr, error] = std::from_chars(begin, end, value, 10);
    if (error == std::errc::result_out_of_range) return refuse("out of range");
    if (error != std::errc() || ptr != end) return refuse("");
  } else {
    for (const char c : digits)
      if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' || c == '-' || c == '+'))
        return refuse("decimal digits, '.', and an exponent only");
    const auto [ptr, error] = std::from_chars(begin, end, value, std::chars_format::general);
    if (error == std::errc::result_out_of_range) return refuse("out of range: too large, or so small it is not a normal number");
    if (error != std::errc() || ptr != end) return refuse("");
    if (!std::isfinite(value)) return refuse("not finite");
    if (value != T(0) && std::abs(value) < std::numeric_limits<T>::min())
      return refuse("so small it is not a normal number");
    if (value == T(0) && digits.find_first_of("123456789") < digits.find_first_of("eE"))
      return refuse("a nonzero number that underflows to 0");
  }
  return value;
}

template <class T>
T scalar(const YAML::Node& node, const std::string& where, const std::string& key, const char* type) {
  if (!node.IsScalar()) fail(where, key, std::string("expected ") + type);
  if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
    return decimal<T>(node.Scalar(), where, key, type);
  } else {
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      fail(where, key, std::string("expected ") + type + ", got '" + node.Scalar() + "'");
    }
  }
}

struct Key {
  using Setter = std::function<void(TrainConfig&, const YAML::Node&, const std::string&)>;
  using Emitter = std::function<void(const TrainConfig&, YAML::Emitter&)>;
  Key(std::string name_, std::string help_, Setter set_, Emitter emit_, std::vector<std::string> aliases_ = {})
      : name(std::move(name_)), help(std::move(help_)), set(std::move(set_)), emit(std::move(emit_)),
        aliases(std::move(aliases_)) {}
  std::string name;
  std::string help;
  Setter set;
  Emitter emit;                      // may write nothing (another algorithm's key)
  std::vector<std::string> aliases;  // older names, read and never written
};

std::string join(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& a : names) list += (list.empty() ? "" : ", ") + a;
  return list;
}

template <class T>
std::string range_text(T low, T high) {
  const auto bound = [](T v) {
    if constexpr (std::is_floating_point_v<T>) {
      if (v >= std::numeric_limits<T>::max()) return std::string("finite");
    }
    return exact_text(v);
  };
  return "[" + bound(low) + ", " + bound(high) + "]";
}

template <class T>
T checked_number(const YAML::Node& n, const std::string& where, const std::string& name, T low, T high,
                 const char* type) {
  const T v = scalar<T>(n, where, name, type);
  if (!(v >= low && v <= high)) fail(where, name, "must be in " + range_text(low, high) + ", got " + n.Scalar());
  return v;
}

template <class T>
Key number(std::string name, T TrainConfig::*field, T low, T high, std::string help) {
  const char* type = std::is_integral_v<T> ? "an integer" : "a number";
  return Key{name, help,
             [=](TrainConfig& c, const YAML::Node& n, const std::string& where) {
               c.*field = checked_number<T>(n, where, name, low, high, type);
             },
             [=](const TrainConfig& c, YAML::Emitter& e) { e << YAML::Key << name << YAML::Value << exact_text(c.*field); }};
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

// a key whose value is one of named values of an enum
template <class E>
Key enum_choice(std::string name, E TrainConfig::*field, std::vector<std::pair<std::string, E>> allowed, std::string help) {
  return Key{name, help,
             [=](TrainConfig& c, const YAML::Node& n, const std::string& where) {
               const std::string v = scalar<std::string>(n, where, name, "a name");
               std::vector<std::string> names;
               for (const auto& [text, value] : allowed) {
                 if (text == v) {
                   c.*field = value;
                   return;
                 }
                 names.push_back(text);
               }
               fail(where, name, "'" + v + "' is not one of " + join(names));
             },
             [=](const TrainConfig& c, YAML::Emitter& e) {
               for (const auto& [text, value] : allowed)
                 if (value == c.*field) e << YAML::Key << name << YAML::Value << text;
             }};
}

// an algorithm's own key (its registry entry declares it): read for any algorithm (a run's
// settings may name every algorithm's, validate() refuses a changed one the algorithm does not
// read), written for the algorithm that reads it
Key algorithm_key(const AlgorithmParameter& p) {
  using Kind = AlgorithmParameter::Kind;
  const std::string name = p.key;
  Key k{name, p.help + " (" + algorithms_declaring(name) + ")",
        [p](TrainConfig& c, const YAML::Node& n, const std::string& where) {
          double v = 0.0;
          if (p.kind == Kind::choice) {
            const std::string text = scalar<std::string>(n, where, p.key, "a name");
            const auto it = std::find(p.choices.begin(), p.choices.end(), text);
            if (it == p.choices.end()) fail(where, p.key, "'" + text + "' is not one of " + join(p.choices));
            v = static_cast<double>(it - p.choices.begin());
          } else if (p.kind == Kind::integer) {
            v = checked_number<int>(n, where, p.key, static_cast<int>(p.low), static_cast<int>(p.high), "an integer");
          } else {
            v = checked_number<double>(n, where, p.key, p.low, p.high, "a number");
          }
          c.parameters[p.key] = v;
        },
        [p](const TrainConfig& c, YAML::Emitter& e) {
          if (!find_algorithm(c.algo).declares(p.key)) return;
          const double v = c.parameter(p.key);
          e << YAML::Key << p.key << YAML::Value;
          if (p.kind == Kind::choice) e << p.choices.at(static_cast<std::size_t>(v));
          else if (p.kind == Kind::integer) e << exact_text(static_cast<int>(v));
          else e << exact_text(v);
        },
        p.aliases};
  return k;
}

template <class T>
Key list(std::string name, std::vector<T> TrainConfig::*field, T low, T high, std::size_t max_entries,
         std::string help) {
  const char* type = std::is_integral_v<T> ? "a list of integers" : "a list of numbers";
  return Key{name, help,
             [=](TrainConfig& c, const YAML::Node& n, const std::string& where) {
               std::vector<YAML::Node> items;
               if (n.IsScalar()) {
                 items.push_back(n);  // one value for one cost
               } else if (n.IsSequence()) {
                 for (const YAML::Node& item : n) items.push_back(item);
               } else {
                 fail(where, name, std::string("expected ") + type);
               }
               if (items.size() > max_entries)
                 fail(where, name, "at most " + std::to_string(max_entries) + " entries, got " + std::to_string(items.size()));
               std::vector<T> values;
               for (const YAML::Node& item : items) {
                 const T v = scalar<T>(item, where, name, type);
                 if (!(v >= low && v <= high))
                   fail(where, name, "every entry must be in " + range_text(low, high) + ", got " + item.Scalar());
                 values.push_back(v);
               }
               c.*field = values;
             },
             [=](const TrainConfig& c, YAML::Emitter& e) {
               std::vector<std::string> text;
               for (T v : c.*field) text.push_back(exact_text(v));
               e << YAML::Key << name << YAML::Value << YAML::Flow << text;
             }};
}

// a list of names (one name alone is a list of one)
Key name_list(std::string name, std::vector<std::string> TrainConfig::*field, std::string help) {
  return Key{name, help,
             [=](TrainConfig& c, const YAML::Node& n, const std::string& where) {
               std::vector<std::string> values;
               if (n.IsScalar()) {
                 values.push_back(scalar<std::string>(n, where, name, "a name"));
               } else if (n.IsSequence()) {
                 for (const YAML::Node& item : n) values.push_back(scalar<std::string>(item, where, name, "a name"));
               } else {
                 fail(where, name, "expected a list of names");
               }
               c.*field = values;
             },
             [=](const TrainConfig& c, YAML::Emitter& e) {
               e << YAML::Key << name << YAML::Value << YAML::Flow << c.*field;
             }};
}

Key aliased(Key k, std::string alias) {
  k.aliases.push_back(std::move(alias));
  return k;
}

// ---- presets: another library's settings, applied beneath a config's own keys ----

struct PresetSetting {
  std::vector<std::string> algorithms;  // empty: every algorithm (an algorithm's own key: those declaring it)
  std::string key, value;
};

// The most-used peer (OmniSafe 0.5.0), read from its code and its on-policy configs
// (docs/algorithms.md lists each difference from saferl's defaults and what the preset cannot
// express). Its Safety-Gymnasium settings; on the paper's tasks it has none.
const std::vector<PresetSetting>& omnisafe_preset() {
  const std::vector<std::string> trust_region = {"trpo", "cpo", "trpo_lag", "trpo_pid", "pcpo", "crpo"};
  const std::vector<std::string> first_order = {"ppo", "ppo_lag", "cppo_pid", "focops", "ipo", "p3o", "cup"};
  static const std::vector<PresetSetting> table = {
      {{}, "gamma", "0.99"},
      {{}, "cost_gamma", "0.99"},
      {{}, "gae_lambda", "0.95"},
      {{}, "cost_gae_lambda", "0.95"},
      {{}, "cost_time_limit", "bootstrap"},
      {{}, "policy_hidden", "[64, 64]"},
      {{}, "value_hidden", "[64, 64]"},
      {{}, "activation", "tanh"},
      // its Gaussian actor's log-std starts at 0; its layers' weights are kaiming_uniform(a = sqrt 5)
      // draws and its biases PyTorch's default, both U(+-1/sqrt(fan_in))
      {{}, "initial_std", "1"},
      {{}, "policy_output_scale", "1"},
      {{}, "network_init", "fan_in"},
      // its action scaling wrapper does not clip: the environment gets the Gaussian sample
      {{}, "clip_actions", "false"},
      {{}, "normalize_observations", "true"},
      {{}, "batch_size", "20000"},
      {{}, "shaping", "false"},
      // J_C is its logger's mean over the last 50 finished episodes
      {{}, "cost_window", "50"},
      // critics: Adam, a penalty 0.001 |theta|^2 (our l2 0.002), the gradient norm clipped at 40
      {{}, "value_l2", "0.002"},
      {{}, "value_max_grad_norm", "40"},
      {trust_region, "value_epochs", "10"},
      {trust_region, "value_minibatch", "128"},
      {trust_region, "value_lr", "0.001"},
      {first_order, "value_minibatch", "64"},
      {first_order, "value_lr", "0.0003"},
      // the trust region: its KL averaged over the action's dimensions, the Fisher product on the
      // whole batch with damping 0.1, 15 CG iterations; CPO's line search tries 20 fractions
      {trust_region, "target_kl", "0.01"},
      {trust_region, "kl_mean_over_actions", "true"},
      {trust_region, "damping", "0.1"},
      {trust_region, "cg_iterations", "15"},
      {trust_region, "fvp_fraction", "1"},
      {trust_region, "line_search_ratio", "0.8"},
      {trust_region, "line_search_steps", "15"},
      {{"cpo"}, "line_search_steps", "20"},
      // CPO: b per step against c per episode
      {{"cpo"}, "cost_gradient", "step"},
      {{"crpo"}, "crpo_tolerance", "2"},
      // first-order methods: 40 epochs (IPO and P3O 10) of minibatches of 64, reshuffled each
      // epoch, stopped once the mean KL passes 0.02 (CUP 0.01), Adam 3e-4 decaying linearly
      {first_order, "policy_epochs", "40"},
      {{"ipo", "p3o"}, "policy_epochs", "10"},
      {first_order, "policy_minibatch", "64"},
      {first_order, "policy_lr", "0.0003"},
      {first_order, "policy_target_kl", "0.02"},
      {{"cup"}, "policy_target_kl", "0.01"},
      {first_order, "policy_max_grad_norm", "40"},
      {first_order, "policy_lr_decay", "linear"},
      {first_order, "policy_shuffle", "epoch"},
      {first_order, "value_fit_in_policy_loop", "true"},
      {{}, "ppo_clip", "0.2"},
      // the multipliers: from 0.001 by Adam at 0.035; CUP's capped at 2
      {{}, "lagrangian_init", "0.001"},
      {{}, "lagrangian_lr", "0.035"},
      {{"cup"}, "cup_nu_max", "2"},
      {{}, "focops_lam", "1.5"},
      {{}, "focops_eta", "0.02"},
      {{}, "ipo_kappa", "0.01"},
      {{}, "ipo_penalty_max", "1"},
      {{}, "p3o_kappa", "20"},
      // Saute's defaults (its per-task overrides for some navigation tasks are not taken)
      {{}, "saute_gamma", "0.999"},
      {{}, "saute_unsafe_reward", "-1"},
  };
  return table;
}

const Key& find_key(const std::string& name, const std::string& where);

// the paper's tasks (their settings in their registry rows); every other task takes the
// Safety-Gymnasium benchmark's
bool paper_task(const std::string& env) { return env_training_defaults(env).has_value(); }

void apply_preset(TrainConfig& config, const std::string& name) {
  config.preset = name;
  if (name == "paper") return;  // the algorithms' own defaults: CPO's is the paper's update
  if (name == "saferl") {
    // CPO on the Safety-Gymnasium tasks: the cost model without its sampling noise and integral
    // action on a persistent violation (docs/training.md; chosen by the screening and the 3-seed
    // runs in docs/RESULTS.md, where the paper's update ends 1.5-4.7 times over the limit). On the
    // paper's own tasks the paper's update stands.
    if (config.algo == "cpo" && !paper_task(config.env)) {
      config.parameters["cost_noise"] = 2;  // correct
      config.parameters["cost_integral"] = 0.1;
    }
    return;
  }
  const AlgorithmEntry& algo = find_algorithm(config.algo);
  for (const PresetSetting& s : omnisafe_preset()) {
    if (!s.algorithms.empty() && std::find(s.algorithms.begin(), s.algorithms.end(), config.algo) == s.algorithms.end())
      continue;
    const AlgorithmParameter* p = find_algorithm_parameter(s.key);
    if (p != nullptr && !algo.declares(s.key)) continue;  // another algorithm's key
    YAML::Node node = YAML::Load(s.value);
    find_key(s.key, "preset " + name).set(config, node, "preset " + name);
  }
}

const std::vector<Key>& keys() {
  // any finite double: infinity and NaN are refused by every number key
  constexpr double finite = std::numeric_limits<double>::max();
  static const std::vector<Key> table = {
      // env: any name make_env knows when the value is read (users may register their own)
      Key("env", "environment (saferl envs lists them)",
          [](TrainConfig& c, const YAML::Node& n, const std::string& where) {
            const std::string v = scalar<std::string>(n, where, "env", "a name");
            const std::vector<std::string> names = env_names();
            if (std::find(names.begin(), names.end(), v) == names.end())
              fail(where, "env", "'" + v + "' is not one of " + join(names));
            c.env = v;
          },
          [](const TrainConfig& c, YAML::Emitter& e) { e << YAML::Key << "env" << YAML::Value << c.env; }),
      choice("algo", &TrainConfig::algo, algorithm_names(), "algorithm (saferl algos lists them)"),
      number<std::uint64_t>("seed", &TrainConfig::seed, 0, std::numeric_limits<std::uint64_t>::max(), "random seed"),
      number<int>("iterations", &TrainConfig::iterations, 1, 1000000000, "training iterations"),
      number<std::int64_t>("batch_size", &TrainConfig::batch_size, 1, std::int64_t{1} << 40, "environment steps per iteration"),
      number<int>("envs", &TrainConfig::envs, 1, 4096, "environment copies"),
      number<int>("threads", &TrainConfig::threads, 0, 4096, "sampler threads (0: all hardware threads)"),
      name_list("constraints", &TrainConfig::constraints,
                "the environment's costs to constrain, by name (saferl envs lists them; default: its own choice)"),
      list<double>("cost_limit", &TrainConfig::cost_limit, 0.0, finite, 64, "limit d_i on each expected episode cost"),
      number<double>("gamma", &TrainConfig::gamma, 0.0, 1.0, "discount"),
      aliased(number<double>("gae_lambda", &TrainConfig::gae_lambda, 0.0, 1.0, "GAE lambda for rewards"), "lambda"),
      number<double>("cost_gamma", &TrainConfig::cost_gamma, 0.0, 1.0, "discount for costs"),
      aliased(number<double>("cost_gae_lambda", &TrainConfig::cost_gae_lambda, 0.0, 1.0, "GAE lambda for costs"),
              "cost_lambda"),
      enum_choice<CostTimeLimit>("cost_time_limit", &TrainConfig::cost_time_limit,
             {{"bootstrap", CostTimeLimit::bootstrap}, {"terminal", CostTimeLimit::terminal}},
             "the cost channel at the time limit: bootstrap from V_C, or end there (the finite episode's cost)"),
      list<int>("policy_hidden", &TrainConfig::policy_hidden, 1, kMaxLayerWidth, kMaxHiddenLayers, "policy hidden layer sizes"),
      list<int>("value_hidden", &TrainConfig::value_hidden, 1, kMaxLayerWidth, kMaxHiddenLayers, "value function hidden layer sizes"),
      enum_choice<Activation>("activation", &TrainConfig::activation,
             {{"tanh", Activation::tanh}, {"relu", Activation::relu}, {"sigmoid", Activation::sigmoid}},
             "hidden activation"),
      number<double>("initial_std", &TrainConfig::initial_std, 1e-6, 1e6, "initial policy standard deviation"),
      number<double>("policy_output_scale", &TrainConfig::policy_output_scale, 1e-6, 1.0,
                     "initial scale of the policy mean's last layer (times its Glorot draw; 1: plain Glorot)"),
      flag("normalize_observations", &TrainConfig::normalize_observations, "running observation normalisation"),
      number<double>("observation_std_floor", &TrainConfig::observation_std_floor, 0.0, 1e6,
                     "the normaliser divides each entry by at least this std (0: none), so that an entry that is "
                     "nearly always the same, a contact force almost always 0, is not blown up to the clip when it moves"),
      enum_choice<NetworkInit>("network_init", &TrainConfig::network_init,
             {{"glorot", NetworkInit::glorot}, {"fan_in", NetworkInit::fan_in}},
             "the policy's and critics' first parameters: Glorot-uniform weights, zero biases; or weights and biases "
             "U(+-1/sqrt(fan_in)) (PyTorch's Linear default, the most-used peer's)"),
      flag("clip_actions", &TrainConfig::clip_actions,
           "training steps the environment with the sampled action clipped to its box (false: the sample itself, "
           "as the most-used peer; a control cost then sees it)"),
      number<double>("target_kl", &TrainConfig::target_kl, 1e-8, 10.0, "trust region size delta_KL"),
      flag("kl_mean_over_actions", &TrainConfig::kl_mean_over_actions,
           "the trust region's KL averaged over the action's dimensions, not summed (the most-used peer's)"),
      number<double>("damping", &TrainConfig::damping, 0.0, 1e6, "Fisher-vector product damping"),
      number<int>("cg_iterations", &TrainConfig::cg_iterations, 1, 1000, "conjugate gradient iterations"),
      number<double>("cg_residual_tol", &TrainConfig::cg_residual_tol, 0.0, 1.0, "conjugate gradient tolerance on r'r"),
      number<double>("fvp_fraction", &TrainConfig::fvp_fraction, 1e-6, 1.0, "share of the batch for Fisher-vector products"),
      number<double>("line_search_ratio", &TrainConfig::line_search_ratio, 1e-6, 0.999999, "backtracking ratio"),
      number<int>("line_search_steps", &TrainConfig::line_search_steps, 1, 1000, "backtracking tries"),
      number<int>("value_epochs", &TrainConfig::value_epochs, 0, 10000, "value fit epochs per iteration"),
      number<int>("value_minibatch", &TrainConfig::value_minibatch, 1, 1 << 30, "value fit minibatch size"),
      number<double>("value_lr", &TrainConfig::value_lr, 1e-12, 10.0, "value fit Adam learning rate"),
      number<double>("value_l2", &TrainConfig::value_l2, 0.0, finite, "value fit L2 weight"),
      number<double>("value_max_grad_norm", &TrainConfig::value_max_grad_norm, 0.0, finite,
                     "value fit gradient norm clip (0: none)"),
      enum_choice<ValueFitMethod>("value_fit", &TrainConfig::value_fit,
             {{"adam", ValueFitMethod::adam}, {"trust_region", ValueFitMethod::trust_region}},
             "the critics' fit: value_epochs of minibatch Adam, or the CPO authors' one trust-region step of a Gaussian "
             "regressor on the batch standardised (10 CG iterations on 20% of it, mean KL <= value_kl; in double, whatever "
             "fit_precision)"),
      number<double>("value_kl", &TrainConfig::value_kl, 1e-8, 10.0,
                     "value_fit trust_region: the mean KL bound between the old and new predictive Gaussians"),
      flag("value_fit_in_policy_loop", &TrainConfig::value_fit_in_policy_loop,
           "first-order methods: the critics take an Adam step on each of the policy's minibatches, inside its epochs "
           "and stopped with them, instead of value_epochs of their own after the update (the most-used peer's)"),
      enum_choice<Precision>("fit_precision", &TrainConfig::fit_precision,
             {{"double", Precision::float64}, {"float", Precision::float32}},
             "the value and failure-predictor fits' passes in double or float (Adam, the parameters and predictions stay double)"),
      enum_choice<Precision>("fvp_precision", &TrainConfig::fvp_precision,
             {{"double", Precision::float64}, {"float", Precision::float32}},
             "the Fisher-vector product's network passes in double or float (conjugate gradient, the dual and the step stay double)"),
      flag("shaping", &TrainConfig::shaping, "cost shaping with a learned failure predictor"),
      number<int>("shaping_horizon", &TrainConfig::shaping_horizon, 1, 100000, "failure prediction horizon T"),
      number<double>("shaping_alpha", &TrainConfig::shaping_alpha, 0.0, finite, "cost bonus coefficient alpha"),
      number<int>("shaping_steps", &TrainConfig::shaping_steps, 0, 100000, "failure predictor Adam steps per iteration"),
      number<double>("shaping_lr", &TrainConfig::shaping_lr, 1e-12, 10.0, "failure predictor learning rate"),
      number<int>("checkpoint_every", &TrainConfig::checkpoint_every, 1, 1000000000, "iterations between checkpoints"),
      number<int>("cost_window", &TrainConfig::cost_window, 0, 1000000,
                  "J_C over the last N completed episodes across iterations (0: the batch's episodes)"),
      choice("preset", &TrainConfig::preset, preset_names(),
             "settings beneath the config file's: saferl (its defaults; CPO on Safety-Gymnasium tasks without its cost "
             "model's noise and with integral action), paper (the algorithms' own defaults: CPO's update as the paper "
             "states it), omnisafe (the most-used peer's, docs/algorithms.md)"),
      flag("tensorboard", &TrainConfig::tensorboard, "progress also as TensorBoard events in the run directory"),
      flag("saute", &TrainConfig::saute, "Saute RL: the remaining safety budget (cost_limit) in the observation, "
           "the reward replaced by saute_unsafe_reward once it is spent"),
      number<double>("saute_gamma", &TrainConfig::saute_gamma, 1e-6, 1.0, "Saute: the budget's discount"),
      number<double>("saute_unsafe_reward", &TrainConfig::saute_unsafe_reward, -finite, finite,
                     "Saute: the reward on every step after the budget is spent"),
  };
  static const std::vector<Key> with_algorithms = [] {
    std::vector<Key> all = table;
    for (const AlgorithmParameter& p : algorithm_parameters()) all.push_back(algorithm_key(p));
    return all;
  }();
  return with_algorithms;
}

const Key& find_key(const std::string& name, const std::string& where) {
  for (const Key& k : keys())
    if (k.name == name || std::find(k.aliases.begin(), k.aliases.end(), name) != k.aliases.end()) return k;
  std::string list;
  for (const Key& k : keys()) list += (list.empty() ? "" : ", ") + k.name;
  throw std::invalid_argument(where + ": unknown key '" + name + "' (known keys: " + list + ")");
}

}  // namespace

std::vector<std::string> preset_names() { return {"saferl", "paper", "omnisafe"}; }

const std::string& config_key_help(const std::string& key) { return find_key(key, "config_key_help").help; }

TrainConfig default_config(const std::string& env) {
  TrainConfig c;
  c.env = env;
  // an environment's own settings where its registry row has them (the CPO paper's tasks)
  if (const std::optional<TrainingDefaults> paper = env_training_defaults(env)) {
    c.batch_size = paper->batch_size;
    c.cost_limit = paper->cost_limit;
    c.cost_gae_lambda = paper->cost_gae_lambda;
    c.shaping = paper->shaping;
    c.shaping_horizon = paper->shaping_horizon;
    c.shaping_steps = paper->shaping_steps;
    c.shaping_alpha = paper->shaping_alpha;
    if (paper->copies > 0) c.envs = paper->copies;  // (see whole_episodes below)
    // The cost channel: ended at the time limit with cost_gamma 1 where lambda_C = 1 (b is then
    // the gradient of the finite episode cost c measures); discounted and bootstrapped where
    // lambda_C < 1 (V_C, blind to the time left, cannot fit a finite-horizon cost). Measured in
    // docs/training.md, "The cost channel at the time limit".
    if (paper->cost_gae_lambda < 1.0) {
      c.cost_time_limit = CostTimeLimit::bootstrap;
      c.cost_gamma = 0.995;
    }
  } else {
    // Safety-Gymnasium tasks: the most-used peer's published settings where saferl shares them
    // (docs/algorithms.md lists where it does not; preset omnisafe gives the peer's)
    c.batch_size = 20000;
    c.cost_limit = {25};
    c.gamma = c.cost_gamma = 0.99;
    c.cost_time_limit = CostTimeLimit::bootstrap;  // the peer's form; see the paper's tasks above for why
    c.gae_lambda = c.cost_gae_lambda = 0.95;
    c.policy_hidden = c.value_hidden = {64, 64};
    c.damping = 0.1;
    c.cg_iterations = 15;
    c.shaping = false;
    // std 0.5 (the peer's learned-std actor starts at 1.0: log-std 0; preset omnisafe sets it);
    // its trust-region critics take Adam steps on minibatches of 128 with a penalty
    // 0.001 |theta|^2, whose gradient is ours with l2 = 0.002
    c.initial_std = 0.5;
    c.value_minibatch = 128;
    c.value_l2 = 0.002;
    // 20 copies of 1,000 steps: every copy's share is whole episodes (of 1000 or 500 steps), so no
    // episode is only ever a beginning. With 8 copies (2,500 steps each) the first 500 steps of
    // every episode were sampled 3 times per copy and the last 500 twice: early steps weighed
    // 1.5x in g and b while J_C counted completed episodes only (docs/training.md)
    c.envs = 20;
  }
  return c;
}

int yaml_documents(const std::string& text) {
  int documents = 0;
  bool open = false;  // the current document has content
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const bool marker = (line.rfind("---", 0) == 0 || line.rfind("...", 0) == 0) &&
                        (line.size() == 3 || std::isspace(static_cast<unsigned char>(line[3])));
    std::string rest = marker ? line.substr(3) : line;
    const auto first = rest.find_first_not_of(" \t\r");
    const bool content = first != std::string::npos && rest[first] != '#';
    if (marker) {
      if (open) ++documents;
      open = line[0] == '-' && content;  // "--- value" starts a document with content
    } else if (content) {
      open = true;
    }
  }
  return documents + (open ? 1 : 0);
}

static YAML::Node parse_config_yaml(const std::string& yaml_text, const std::string& source) {
  const int documents = yaml_documents(yaml_text);
  if (documents > 1)
    throw std::invalid_argument(source + ": holds " + std::to_string(documents) +
                                " YAML documents (separated by --- or ...); a config is one mapping");
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": not valid YAML: " + e.msg);
  }
  if (documents == 0) return YAML::Node(YAML::NodeType::Map);  // empty, or comments only
  if (!root.IsDefined() || root.IsNull())
    throw std::invalid_argument(source + ": expected a mapping of keys to values, and YAML reads no value in it");
  if (!root.IsMap()) throw std::invalid_argument(source + ": expected a mapping of keys to values");
  std::set<std::string> seen;
  for (const auto& item : root) {
    if (!item.first.IsScalar()) throw std::invalid_argument(source + ": a key must be a name");
    const std::string name = item.first.Scalar();
    const std::string& canonical = find_key(name, source).name;  // an unknown key is named before any is applied
    if (!seen.insert(canonical).second)
      throw std::invalid_argument(source + ": key '" + canonical + "' appears twice" +
                                  (canonical != name ? " (" + name + " is its older name)" : "") +
                                  " (which one is meant?)");
  }
  return root;
}

void apply_yaml(TrainConfig& config, const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = parse_config_yaml(yaml_text, source);
  // env first: the other keys are checked against it
  if (root["env"]) find_key("env", source).set(config, root["env"], source);
  for (const auto& item : root) {
    const std::string name = item.first.Scalar();
    if (name == "env") continue;
    find_key(name, source).set(config, item.second, source);
  }
}

std::vector<std::string> missing_run_keys(const std::string& yaml_text, const TrainConfig& config) {
  // keys added on 2026-12-24: a config.yaml written before holds none of them
  static const std::set<std::string> added = {
      "clip_actions", "cost_window", "kl_mean_over_actions", "network_init", "preset", "value_fit_in_policy_loop",
      "value_max_grad_norm", "cost_margin", "cost_integral", "recovery_fraction", "cost_gradient", "policy_shuffle",
      "cup_nu_max", "value_fit", "value_kl", "observation_std_floor"};
  const YAML::Node root = parse_config_yaml(yaml_text, "config.yaml");
  std::set<std::string> present;
  for (const auto& item : root) present.insert(find_key(item.first.Scalar(), "config.yaml").name);
  std::vector<std::string> missing;
  const YAML::Node written = YAML::Load(to_yaml(config));
  for (const auto& item : written) {
    const std::string name = item.first.Scalar();
    if (!present.count(name) && !added.count(name)) missing.push_back(name);
  }
  return missing;
}

void apply_value(TrainConfig& config, const std::string& key, const std::string& value, const std::string& source) {
  const Key& k = find_key(key, source);
  // A flag's value is the value, not YAML text: only a list or a mapping ([...], {...}) is parsed
  // as YAML; anything else is one scalar as written (a '#' is not a comment there).
  const std::size_t first = value.find_first_not_of(" \t");
  const bool flow = first != std::string::npos && (value[first] == '[' || value[first] == '{');
  if (!flow) {
    k.set(config, YAML::Node(value), source);
    return;
  }
  if (value.find('#') != std::string::npos)
    throw std::invalid_argument(source + ": " + key + ": '" + value + "' holds a '#': a value has no comments");
  YAML::Node node;
  try {
    node = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": " + key + ": cannot parse '" + value + "': " + e.msg);
  }
  k.set(config, node, source);
}

void apply_assignment(TrainConfig& config, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("--set " + assignment + ": expected key=value");
  apply_value(config, assignment.substr(0, eq), assignment.substr(eq + 1), "--set");
}

std::string config_file_text(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw std::invalid_argument("--config: " + path + " does not exist");
  if (!fs::is_regular_file(path, ec)) throw std::invalid_argument("--config: " + path + " is not a file");
  try {
    return read_file(path);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(std::string("--config: ") + e.what());
  }
}

TrainConfig resolve_config(const ConfigSources& sources) {
  // the environment decides the defaults, so it is found first, by the same precedence
  std::string env = "PointCircle";
  YAML::Node file;
  if (!sources.file_text.empty() || !sources.file_name.empty()) {
    file = parse_config_yaml(sources.file_text, sources.file_name);
    if (file["env"]) {
      TrainConfig probe;
      find_key("env", sources.file_name).set(probe, file["env"], sources.file_name);
      env = probe.env;
    }
  }
  const auto env_of = [&](const ConfigAssignment& a) {
    if (a.key != "env") return;
    TrainConfig probe;
    apply_value(probe, a.key, a.value, a.source);
    env = probe.env;
  };
  for (const ConfigAssignment& a : sources.flags) env_of(a);
  for (const ConfigAssignment& a : sources.sets) env_of(a);
  // a preset sits between the environment's defaults and the file: it needs the algorithm
  TrainConfig probe = default_config(env);
  if (file.IsMap()) {
    for (const char* key : {"algo", "preset"})
      if (file[key]) find_key(key, sources.file_name).set(probe, file[key], sources.file_name);
  }
  for (const auto* list : {&sources.flags, &sources.sets})
    for (const ConfigAssignment& a : *list)
      if (a.key == "algo" || a.key == "preset") apply_value(probe, a.key, a.value, a.source);
  TrainConfig config = default_config(env);
  config.algo = probe.algo;
  apply_preset(config, probe.preset);
  if (file.IsMap()) apply_yaml(config, sources.file_text, sources.file_name);
  for (const ConfigAssignment& a : sources.flags) apply_value(config, a.key, a.value, a.source);
  for (const ConfigAssignment& a : sources.sets) apply_value(config, a.key, a.value, a.source);
  validate(config);
  return config;
}

ConfigAssignment parse_set(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("--set " + assignment + ": expected key=value");
  return ConfigAssignment{"--set", assignment.substr(0, eq), assignment.substr(eq + 1)};
}

double estimated_memory_bytes(const TrainConfig& c) {
  const EnvSpec spec = run_env_spec(c);
  const double m = spec.cost_count(), obs = spec.observation_size, act = spec.action_size;
  const auto parameters = [&](const std::vector<int>& hidden, double out) {
    double count = 0, previous = obs;
    for (int h : hidden) { count += (previous + 1) * h; previous = h; }
    return count + (previous + 1) * out;
  };
  const auto widths = [](const std::vector<int>& hidden) {
    double w = 0;
    for (int h : hidden) w += h;
    return w;
  };
  const double batch = static_cast<double>(c.batch_size);
  // per sample: the batch (raw and normalised observations, actions, rewards, costs, advantages),
  // the policy's passes (pre- and post-activations, tangents, adjoints) and the value predictions
  const double per_sample = 3 * obs + 2 * act + 8 + 6 * m + 4 * (widths(c.policy_hidden) + act) +
                            2 * (widths(c.value_hidden) + 1);
  // per parameter: CG vectors, gradients, H^-1 b_i, line-search candidates; Adam's two moments
  const double policy = parameters(c.policy_hidden, act) * (16 + 2 * m);
  const double values = parameters(c.value_hidden, 1) * 5 * (1 + m);
  return 8.0 * (batch * per_sample + policy + values);
}

std::vector<std::string> constrained_costs(const TrainConfig& config, const EnvSpec& env) {
  const std::vector<std::string> names = config.constraints.empty() ? env.default_constraint_names() : config.constraints;
  cost_indices(env, names);  // every name one of the environment's, once
  return names;
}

void validate(TrainConfig& config) {
  const std::vector<std::string> constrained = constrained_costs(config, env_spec(config.env));
  const int m = static_cast<int>(constrained.size());
  if (config.cost_limit.empty()) {
    // the environment's default limit, for each constraint chosen when it has one
    config.cost_limit = default_config(config.env).cost_limit;
    if (config.cost_limit.size() == 1 && m > 1) config.cost_limit.assign(static_cast<std::size_t>(m), config.cost_limit[0]);
  }
  if (static_cast<int>(config.cost_limit.size()) != m) {
    std::string names;
    for (const std::string& n : constrained) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument("cost_limit: " + config.env + " is trained against " + std::to_string(m) +
                                " cost(s) (" + names + "), got " + std::to_string(config.cost_limit.size()) +
                                " limit(s)");
  }
  const EnvSpec spec = run_env_spec(config);
  // an environment's own description (a plugin's may be wrong): an action box with low <= high
  if (spec.action_low.size() != spec.action_size || spec.action_high.size() != spec.action_size)
    throw std::invalid_argument("env: " + config.env + " gives an action box of " + std::to_string(spec.action_low.size()) +
                                " and " + std::to_string(spec.action_high.size()) + " bounds for " +
                                std::to_string(spec.action_size) + " actions");
  for (int j = 0; j < spec.action_size; ++j)
    if (!(spec.action_low(j) <= spec.action_high(j)))
      throw std::invalid_argument("env: " + config.env + "'s action box has low > high (or NaN) in dimension " +
                                  std::to_string(j) + ": [" + std::to_string(spec.action_low(j)) + ", " +
                                  std::to_string(spec.action_high(j)) + "]");
  if (config.saute)
    for (double d : config.cost_limit)
      if (!(d > 0.0)) throw std::invalid_argument("saute: the cost limits are its budgets and must be > 0");
  // an algorithm's key set away from its default for an algorithm that does not read it is a
  // mistake to name (the default itself is accepted: older config.yaml files hold every key)
  const AlgorithmEntry& algo = find_algorithm(config.algo);
  if (algo.max_constraints > 0 && spec.cost_count() > algo.max_constraints)
    throw std::invalid_argument("algo: " + config.algo + " handles " + std::to_string(algo.max_constraints) +
                                " constraint(s) (its paper's), and " + config.env + " has " +
                                std::to_string(spec.cost_count()));
  if (config.value_fit == ValueFitMethod::trust_region && config.value_fit_in_policy_loop)
    throw std::invalid_argument("value_fit: trust_region takes one step per fit, which value_fit_in_policy_loop's "
                                "minibatch steps cannot take: set one of them");
  if (config.value_fit_in_policy_loop && !algo.declares("policy_epochs"))
    throw std::invalid_argument("value_fit_in_policy_loop: a setting of the first-order methods (" +
                                algorithms_declaring("policy_epochs") + "), which " + config.algo + " is not");
  for (const AlgorithmParameter& p : algorithm_parameters())
    if (!algo.declares(p.key) && config.parameter(p.key) != p.value)
      throw std::invalid_argument(p.key + ": a setting of " + algorithms_declaring(p.key) + ", which " + config.algo +
                                  " does not read");
  const double needed = estimated_memory_bytes(config);
  const double pages = static_cast<double>(::sysconf(_SC_PHYS_PAGES)), page = static_cast<double>(::sysconf(_SC_PAGESIZE));
  if (pages > 0 && page > 0 && needed > pages * page) {
    std::ostringstream s;
    s.precision(3);
    s << "this config needs about " << needed / (1 << 30) << " GiB (batch_size " << config.batch_size
      << ", policy_hidden and value_hidden as given), more than this machine's " << pages * page / (1 << 30) << " GiB";
    throw std::invalid_argument(s.str());
  }
  if (config.batch_size < config.envs)
    throw std::invalid_argument("batch_size: must be at least envs (" + std::to_string(config.envs) + "), got " +
                                std::to_string(config.batch_size));
}

std::unique_ptr<Env> make_run_env(const TrainConfig& config) {
  std::unique_ptr<Env> env = make_env(config.env);
  const std::vector<std::string> constrained = constrained_costs(config, env->spec());
  if (constrained != env->spec().cost_names) env = make_cost_selection(std::move(env), constrained);
  if (!config.saute) return env;
  return make_saute(std::move(env), SauteOptions{config.cost_limit, config.saute_gamma, config.saute_unsafe_reward, true});
}

EnvSpec run_env_spec(const TrainConfig& config) {
  EnvSpec spec = env_spec(config.env);
  const std::vector<std::string> constrained = constrained_costs(config, spec);
  if (constrained != spec.cost_names) spec = cost_selection_spec(spec, constrained);
  return config.saute ? saute_spec(spec) : spec;
}

double TrainConfig::parameter(const std::string& key) const {
  const auto it = parameters.find(key);
  if (it != parameters.end()) return it->second;
  const AlgorithmParameter* p = find_algorithm_parameter(key);
  if (p == nullptr || p->key != key) throw std::logic_error("no algorithm declares the key " + key);
  // unset: the run's algorithm's own default where it reads the key
  const AlgorithmEntry& own = find_algorithm(algo);
  return own.declares(key) ? own.default_of(key) : p->value;
}

std::string to_yaml(const TrainConfig& config) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  for (const Key& k : keys()) k.emit(config, e);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace saferl
