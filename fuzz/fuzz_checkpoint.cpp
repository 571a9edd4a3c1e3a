// libFuzzer target: checkpoint bytes through the reader and the range checks the trainer applies.
// Anything but a clear std::runtime_error is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <saferl/run/checkpoint.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const saferl::CheckpointData checkpoint = saferl::parse_checkpoint(bytes, "fuzz.bin");
    for (const auto& [name, values] : checkpoint) {
      try {
        saferl::checkpoint_finite(checkpoint, name, values.size(), true);
        if (values.size() == 1) saferl::checkpoint_integer(checkpoint, name, 0, 1000000000);
      } catch (const std::runtime_error&) {
      }
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
