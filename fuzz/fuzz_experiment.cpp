// libFuzzer target: an experiment file's text through its reader and each run's config
// resolution, as `saferl sweep` does before it starts anything. Anything but a clear
// std::invalid_argument is a finding; so is a name or label that is not one directory name.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <saferl/config/experiment.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const saferl::Experiment experiment = saferl::parse_experiment(text, "fuzz.yaml");
    for (const std::string* name : {&experiment.name}) {
      if (name->empty() || name->find('/') != std::string::npos || *name == "." || *name == "..") __builtin_trap();
    }
    for (const saferl::ExperimentRun& run : experiment.runs) {
      if (run.label.empty() || run.label.find('/') != std::string::npos || run.label == "..") __builtin_trap();
      try {
        saferl::resolve_config({"", "", run.keys, {}});
      } catch (const std::invalid_argument&) {
      }
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
