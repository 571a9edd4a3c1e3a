#pragma once
// What a call that should be refused says: the message of the exception of type E (by default
// std::invalid_argument) it throws, or "accepted".
#include <stdexcept>
#include <string>

namespace saferl::testing {

template <class E = std::invalid_argument, class F>
std::string error_message(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace saferl::testing
