#pragma once
// Experiment files (experiments/*.yaml): a name, an environment, optional iterations and common
// keys (set), and runs (label: {config keys}). `saferl sweep` trains every run x seed in
// OUT/NAME/LABEL-seedN; the name and labels are single directory names, so nothing a sweep reads
// or writes lies outside OUT.

#include <string>
#include <vector>

#include "saferl/config/config.hpp"

namespace saferl {

struct ExperimentRun {
  std::string label;
  // the file's keys (env, iterations, set), then the run's own: in that order of precedence,
  // each named by where it stands in the file
  std::vector<ConfigAssignment> keys;
};

struct Experiment {
  std::string name;
  std::vector<ExperimentRun> runs;
};

// Parses an experiment file's text (`file` names it in errors); throws std::invalid_argument on
// bad YAML, a missing or malformed part, or a name or label that is not a single directory name.
// The keys themselves are checked when a run's config is resolved (resolve_config).
Experiment parse_experiment(const std::string& text, const std::string& file);

}  // namespace saferl
