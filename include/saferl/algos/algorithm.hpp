#pragma once
// The registry of policy-update algorithms: one entry per algorithm, written in the algorithm's
// own file next to its update (its name, its paper, the config keys it reads with their defaults
// and ranges, and how to make it). The config's choice list and keys, the dispatch, the CLI's
// help and the docs' table (saferl algos --markdown) all come from these entries, so adding an
// algorithm is its file, its tests and one line in src/algos/registry.cpp.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "saferl/algos/trust_region.hpp"
#include "saferl/algos/update.hpp"

namespace saferl {

// A setting an algorithm reads: a config key of its own, checked, written to config.yaml and
// documented by the config layer like any other key. Several algorithms may declare the same key
// (the Lagrangian methods share their multiplier's settings); their declarations must agree in
// everything but the default, which is each algorithm's own (CUP's KL target is not PPO's).
struct AlgorithmParameter {
  enum class Kind { number, integer, choice };
  std::string key;
  std::string help;
  Kind kind = Kind::number;
  double value = 0.0;                // the default (a choice: the index of its name in choices)
  double low = 0.0, high = 0.0;      // the allowed range, inclusive (numbers and integers)
  std::vector<std::string> choices;  // a choice's names
  std::vector<std::string> aliases;  // older names of the key, still read (never written)
};
AlgorithmParameter number_parameter(std::string key, double value, double low, double high, std::string help);
AlgorithmParameter integer_parameter(std::string key, int value, int low, int high, std::string help);
AlgorithmParameter choice_parameter(std::string key, std::vector<std::string> choices, const std::string& value,
                                    std::string help);
// any finite double, for a parameter's range
inline constexpr double kAnyFinite = 1.7976931348623157e308;

// every algorithm parameter's value by key (a choice: the index of its name)
using ParameterValues = std::map<std::string, double>;

// What an algorithm is made from.
struct AlgorithmContext {
  TrustRegionOptions trust_region;
  int cost_count = 1;
  Eigen::Index policy_parameters = 0;  // the policy's parameter count (a first-order optimiser's state)
  int iterations = 1;          // the run's length (a learning-rate schedule's)
  std::uint64_t seed = 0;      // the run's seed (minibatch orders)
  double cost_gamma = 0.99, cost_gae_lambda = 0.95;  // the cost channel's GAE (CUP's coefficient)
  ParameterValues parameters;  // at least the algorithm's own; a missing key reads its default

  double number(const std::string& key) const;
  int integer(const std::string& key) const;
  const std::string& choice(const std::string& key) const;
};

struct AlgorithmEntry {
  std::string name;        // the config's algo value
  std::string title;       // what it is called
  std::string reference;   // where it comes from (paper and year)
  bool constrained = true; // it reads the cost limits
  std::vector<AlgorithmParameter> parameters;
  std::function<std::unique_ptr<Algorithm>(const AlgorithmContext&)> make;
  int max_constraints = 0; // the most constraints its paper handles (0: any number)
  bool declares(const std::string& key) const;
  // its own default of a key it declares (std::logic_error for another)
  double default_of(const std::string& key) const;
};

// every algorithm, in the registry's order
const std::vector<AlgorithmEntry>& algorithms();
std::vector<std::string> algorithm_names();
// throws std::invalid_argument naming the known algorithms
const AlgorithmEntry& find_algorithm(const std::string& name);
// every parameter once, in the registry's order (as its first declaration has it, default
// included: another algorithm's may differ, AlgorithmEntry::default_of); the one a key or an
// alias names (null: none)
const std::vector<AlgorithmParameter>& algorithm_parameters();
const AlgorithmParameter* find_algorithm_parameter(const std::string& key);
// the algorithms that declare a key, as "a, b or c"
std::string algorithms_declaring(const std::string& key);

// the algorithm, its keys missing from context.parameters at its own defaults
std::unique_ptr<Algorithm> make_algorithm(const std::string& name, const AlgorithmContext& context);

// the registry as a Markdown table (name, what, paper, constrained, keys with defaults): docs
std::string algorithms_markdown();

// Checks a list of entries: unique names, every parameter's default inside its range, a key two
// entries share declared alike but for its default, no key or alias naming two parameters.
// Throws std::logic_error.
void check_registry(const std::vector<AlgorithmEntry>& entries);

}  // namespace saferl
