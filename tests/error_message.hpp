#pragma once
// What a call that should be refused says: the std::invalid_argument's message, or "accepted".
#include <stdexcept>
#include <string>

namespace saferl::testing {

template <class F>
std::string error_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace saferl::testing
