// libFuzzer target: a config file's text through the one config resolution (YAML parsing, keys,
// ranges, cross-key checks). Anything but a clear std::invalid_argument is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <saferl/config/config.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const saferl::TrainConfig config = saferl::resolve_config({"fuzz.yaml", text, {}, {}});
    // what was accepted writes back and reads again to the same config
    const saferl::TrainConfig again = saferl::resolve_config({"round trip", saferl::to_yaml(config), {}, {}});
    if (saferl::to_yaml(again) != saferl::to_yaml(config)) __builtin_trap();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
