// libFuzzer target: a run's TensorBoard event file through the reader and the resume's cut.
// The first byte chooses what the rest is: a whole file (the framing, its lengths and CRCs), or
// one record's payload framed here (so that the event parser sees inputs past the CRCs).
// Anything but a clear std::runtime_error is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <saferl/run/tensorboard.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::string file = (data[0] & 1) != 0 ? saferl::tensorboard_record(rest) : rest;
  try {
    const auto events = saferl::read_tensorboard_events(file, "fuzz.tfevents");
    const std::string kept = saferl::tensorboard_keep_until(file, events.empty() ? 0 : events.back().step, "fuzz");
    if (kept.size() > file.size()) __builtin_trap();  // a cut never adds bytes
  } catch (const std::runtime_error&) {
  }
  return 0;
}
