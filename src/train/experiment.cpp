#include "saferl/train/experiment.hpp"

#include <yaml-cpp/yaml.h>

#include <set>
#include <stdexcept>

namespace saferl {
namespace {

std::string flow(const YAML::Node& node) {
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

std::string path_component(const YAML::Node& node, const std::string& what, const std::string& file) {
  if (!node.IsScalar()) throw std::invalid_argument(file + ": " + what + " must be a name");
  const std::string name = node.Scalar();
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      name.find('\0') != std::string::npos)
    throw std::invalid_argument(file + ": " + what + " '" + name +
                                "' must be a single directory name (no '/', not '.' or '..')");
  return name;
}

// a mapping's keys as assignments, refusing a key given twice
void add_keys(const YAML::Node& map, const std::string& where, std::vector<ConfigAssignment>& out) {
  std::set<std::string> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) throw std::invalid_argument(where + ": a key must be a name");
    const std::string key = kv.first.Scalar();
    if (!seen.insert(key).second) throw std::invalid_argument(where + ": key '" + key + "' appears twice");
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
