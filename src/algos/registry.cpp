// The registry: one line per algorithm (its entry lives in its own file, next to its update).
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "saferl/algos/algorithm.hpp"

namespace saferl {

AlgorithmEntry cpo_algorithm();
AlgorithmEntry trpo_algorithm();
AlgorithmEntry pdo_algorithm();
AlgorithmEntry fpo_algorithm();
AlgorithmEntry ppo_algorithm();
AlgorithmEntry ppo_lag_algorithm();
AlgorithmEntry trpo_lag_algorithm();
AlgorithmEntry cppo_pid_algorithm();
AlgorithmEntry pcpo_algorithm();
AlgorithmEntry crpo_algorithm();
AlgorithmEntry focops_algorithm();
AlgorithmEntry ipo_algorithm();
AlgorithmEntry p3o_algorithm();
AlgorithmEntry cup_algorithm();
AlgorithmEntry trpo_pid_algorithm();

const std::vector<AlgorithmEntry>& algorithms() {
  static const std::vector<AlgorithmEntry> entries = [] {
    std::vector<AlgorithmEntry> list = {
        cpo_algorithm(),
        trpo_algorithm(),
        pdo_algorithm(),
        fpo_algorithm(),
        ppo_algorithm(),
        ppo_lag_algorithm(),
        trpo_lag_algorithm(),
        cppo_pid_algorithm(),
        pcpo_algorithm(),
        crpo_algorithm(),
        focops_algorithm(),
        ipo_algorithm(),
        p3o_algorithm(),
        cup_algorithm(),
        trpo_pid_algorithm(),
    };
    check_registry(list);
    return list;
  }();
  return entries;
}

// ---- what follows serves every entry; nothing below names an algorithm ----

AlgorithmParameter number_parameter(std::string key, double value, double low, double high, std::string help) {
  AlgorithmParameter p;
  p.key = std::move(key);
  p.help = std::move(help);
  p.kind = AlgorithmParameter::Kind::number;
  p.value = value;
  p.low = low;
  p.high = high;
  return p;
}

AlgorithmParameter integer_parameter(std::string key, int value, int low, int high, std::string help) {
  AlgorithmParameter p = number_parameter(std::move(key), value, low, high, std::move(help));
  p.kind = AlgorithmParameter::Kind::integer;
  return p;
}

AlgorithmParameter choice_parameter(std::string key, std::vector<std::string> choices, const std::string& value,
                                    std::string help) {
  AlgorithmParameter p;
  p.key = std::move(key);
  p.help = std::move(help);
  p.kind = AlgorithmParameter::Kind::choice;
  const auto it = std::find(choices.begin(), choices.end(), value);
  p.value = it == choices.end() ? -1.0 : static_cast<double>(it - choices.begin());
  p.low = 0;
  p.high = static_cast<double>(choices.size()) - 1;
  p.choices = std::move(choices);
  return p;
}

bool AlgorithmEntry::declares(const std::string& key) const {
  return std::any_of(parameters.begin(), parameters.end(), [&](const AlgorithmParameter& p) { return p.key == key; });
}

double AlgorithmEntry::default_of(const std::string& key) const {
  for (const AlgorithmParameter& p : parameters)
    if (p.key == key) return p.value;
  throw std::logic_error(name + " does not declare the parameter " + key);
}

void check_registry(const std::vector<AlgorithmEntry>& entries) {
  std::set<std::string> names;
  std::map<std::string, const AlgorithmParameter*> keys;  // key or alias -> its parameter
  for (const AlgorithmEntry& e : entries) {
    if (e.name.empty() || !names.insert(e.name).second)
      throw std::logic_error("algorithm registry: the name '" + e.name + "' is empty or taken twice");
    if (!e.make) throw std::logic_error("algorithm registry: " + e.name + " has no factory");
    std::set<std::string> own;
    for (const AlgorithmParameter& p : e.parameters) {
      const std::string where = "algorithm registry: " + e.name + ": " + p.key;
      if (!own.insert(p.key).second) throw std::logic_error(where + " declared twice");
      if (!(p.value >= p.low && p.value <= p.high) || (p.kind != AlgorithmParameter::Kind::number && p.value != std::floor(p.value)))
        throw std::logic_error(where + ": its default is outside its range");
      if (p.kind == AlgorithmParameter::Kind::choice && p.choices.empty()) throw std::logic_error(where + ": no choices");
      std::vector<std::string> names_of = p.aliases;
      names_of.push_back(p.key);
      for (const std::string& n : names_of) {
        auto [it, fresh] = keys.emplace(n, &p);
        if (fresh) continue;
        const AlgorithmParameter& q = *it->second;
        if (q.key != p.key)
          throw std::logic_error(where + ": the name " + n + " is taken by " + q.key);
        if (q.kind != p.kind || q.low != p.low || q.high != p.high || q.choices != p.choices || q.aliases != p.aliases ||
            q.help != p.help)
          throw std::logic_error(where + ": declared otherwise by another algorithm");
      }
    }
  }
}

std::vector<std::string> algorithm_names() {
  std::vector<std::string> out;
  for (const AlgorithmEntry& e : algorithms()) out.push_back(e.name);
  return out;
}

const AlgorithmEntry& find_algorithm(const std::string& name) {
  for (const AlgorithmEntry& e : algorithms())
    if (e.name == name) return e;
  std::string list;
  for (const AlgorithmEntry& e : algorithms()) list += (list.empty() ? "" : ", ") + e.name;
  throw std::invalid_argument("unknown algorithm '" + name + "' (known: " + list + ")");
}

const std::vector<AlgorithmParameter>& algorithm_parameters() {
  static const std::vector<AlgorithmParameter> all = [] {
    std::vector<AlgorithmParameter> out;
    std::set<std::string> seen;
    for (const AlgorithmEntry& e : algorithms())
      for (const AlgorithmParameter& p : e.parameters)
        if (seen.insert(p.key).second) out.push_back(p);
    return out;
  }();
  return all;
}

const AlgorithmParameter* find_algorithm_parameter(const std::string& key) {
  for (const AlgorithmParameter& p : algorithm_parameters())
    if (p.key == key || std::find(p.aliases.begin(), p.aliases.end(), key) != p.aliases.end()) return &p;
  return nullptr;
}

std::string algorithms_declaring(const std::string& key) {
  std::vector<std::string> names;
  for (const AlgorithmEntry& e : algorithms())
    if (e.declares(key)) names.push_back(e.name);
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

namespace {
const AlgorithmParameter& declared(const std::string& key) {
  const AlgorithmParameter* p = find_algorithm_parameter(key);
  if (p == nullptr || p->key != key) throw std::logic_error("no algorithm declares the parameter " + key);
  return *p;
}
}  // namespace

double AlgorithmContext::number(const std::string& key) const {
  const AlgorithmParameter& p = declared(key);
  const auto it = parameters.find(key);
  return it == parameters.end() ? p.value : it->second;
}

int AlgorithmContext::integer(const std::string& key) const { return static_cast<int>(number(key)); }

const std::string& AlgorithmContext::choice(const std::string& key) const {
  const AlgorithmParameter& p = declared(key);
  return p.choices.at(static_cast<std::size_t>(number(key)));
}

std::unique_ptr<Algorithm> make_algorithm(const std::string& name, const AlgorithmContext& context) {
  const AlgorithmEntry& entry = find_algorithm(name);
  AlgorithmContext own = context;
  for (const AlgorithmParameter& p : entry.parameters) own.parameters.emplace(p.key, p.value);  // kept where set
  return entry.make(own);
}

namespace {
std::string default_text(const AlgorithmParameter& p) {
  if (p.kind == AlgorithmParameter::Kind::choice) return p.choices.at(static_cast<std::size_t>(p.value));
  std::ostringstream s;
  s << p.value;
  return s.str();
}
}  // namespace

std::string algorithms_markdown() {
  std::ostringstream out;
  out << "| algo | what | from | constrained | its keys (default) |\n|---|---|---|---|---|\n";
  for (const AlgorithmEntry& e : algorithms()) {
    std::string keys;
    for (const AlgorithmParameter& p : e.parameters)
      keys += (keys.empty() ? "" : ", ") + std::string("`") + p.key + "` (" + default_text(p) + ")";
    const std::string constrained =
        !e.constrained ? "no" : e.max_constraints > 0 ? "yes (" + std::to_string(e.max_constraints) + ")" : "yes";
    out << "| `" << e.name << "` | " << e.title << " | " << e.reference << " | " << constrained
        << " | " << (keys.empty() ? "none" : keys) << " |\n";
  }
  out << "\nThe keys:\n\n";
  for (const AlgorithmParameter& p : algorithm_parameters()) {
    out << "- `" << p.key << "` (" << algorithms_declaring(p.key) << "): " << p.help;
    if (p.kind == AlgorithmParameter::Kind::choice) {
      std::string list;
      for (const std::string& c : p.choices) list += (list.empty() ? "" : ", ") + c;
      out << "; one of " << list;
    }
    out << "; default " << default_text(p);
    std::string others;  // the algorithms whose own default differs
    for (const AlgorithmEntry& e : algorithms())
      for (const AlgorithmParameter& q : e.parameters)
        if (q.key == p.key && q.value != p.value) others += (others.empty() ? "" : ", ") + e.name + ": " + default_text(q);
    if (!others.empty()) out << " (" << others << ")";
    if (!p.aliases.empty()) out << " (also read as " << p.aliases.front() << ")";
    out << "\n";
  }
  return out.str();
}

}  // namespace saferl
