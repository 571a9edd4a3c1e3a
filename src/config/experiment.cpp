#include "saferl/config/experiment.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <set>
#include <stdexcept>

namespace saferl {
namespace {

std::string flow(const YAML::Node& node) {
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

// a name with its control characters shown as escapes, for a message
std::string quoted_name(const std::string& name) {
  std::string out = "'";
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\x%02x", u);
      out += escape;
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string path_component(const YAML::Node& node, const std::string& what, const std::string& file) {
  if (!node.IsScalar()) throw std::invalid_argument(file + ": " + what + " must be a name");
  const std::string name = node.Scalar();
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos)
    throw std::invalid_argument(file + ": " + what + " '" + name +
                                "' must be a single directory name (no '/', not '.' or '..')");
  // a name becomes directory names, log lines, CSV fields and figure labels: no control characters
  for (const char c : name)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      throw std::invalid_argument(file + ": " + what + " " + quoted_name(name) +
                                  " holds a control character (a newline, a tab, ...): name it with printable characters");
  // with "-seedN" and the creation's ".creating-PID" it must stay a file name (255 bytes)
  if (name.size() > 200)
    throw std::invalid_argument(file + ": " + what + " '" + name.substr(0, 40) + "...' is " + std::to_string(name.size()) +
                                " bytes long; a name is at most 200");
  return name;
}

// a mapping's keys as assignments, refusing a key given twice
void add_keys(const YAML::Node& map, const std::string& where, std::vector<ConfigAssignment>& out) {
  std::set<std::string> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) throw std::invalid_argument(where + ": a key must be a name");
    const std::string key = kv.first.Scalar();
    if (!seen.insert(key).second) throw std::invalid_argument(where + ": key '" + key + "' appears twice");
    // every run of a sweep is trained for each of --seeds: a seed here would make them all one
    if (key == "seed")
      throw std::invalid_argument(where + ": seed is not an experiment's key: a sweep trains each run once per seed "
                                  "of --seeds N (0..N-1)");
    out.push_back({where, key, flow(kv.second)});
  }
}

}  // namespace

Experiment parse_experiment(const std::string& text, const std::string& file) {
  if (const int documents = yaml_documents(text); documents > 1)
    throw std::invalid_argument(file + ": holds " + std::to_string(documents) + " YAML documents; an experiment is one");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(file + ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap() || !root["name"] || !root["env"] || !root["runs"] || !root["runs"].IsMap())
    throw std::invalid_argument(file + ": needs name, env and a runs mapping (label: {config keys})");
  Experiment experiment;
  experiment.name = path_component(root["name"], "name", file);
  std::vector<ConfigAssignment> common{{file, "env", flow(root["env"])}};
  if (root["iterations"]) common.push_back({file, "iterations", flow(root["iterations"])});
  if (root["set"]) {
    if (!root["set"].IsMap()) throw std::invalid_argument(file + ": set must be a mapping of config keys");
    add_keys(root["set"], file + " set", common);
  }
  std::set<std::string> labels;
  for (const auto& run : root["runs"]) {
    ExperimentRun r{path_component(run.first, "run label", file), common};
    if (!labels.insert(r.label).second) throw std::invalid_argument(file + ": run " + r.label + " appears twice");
    if (!run.second.IsMap() && !run.second.IsNull())
      throw std::invalid_argument(file + ": run " + r.label + " must be a mapping of config keys");
    if (run.second.IsMap()) add_keys(run.second, file + " run " + r.label, r.keys);
    experiment.runs.push_back(std::move(r));
  }
  return experiment;
}

}  // namespace saferl
