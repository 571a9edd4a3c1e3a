#pragma once
// A number as the shortest text that reads back as the same value (1e-07, not 0 or
// 1.0000000000000001e-07): config.yaml's values, the navigation tasks' MJCF sizes.

#include <charconv>
#include <string>

namespace saferl {

template <class T>
std::string exact_text(T v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return std::string(buffer, result.ptr);
}

}  // namespace saferl
