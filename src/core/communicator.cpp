#include "saferl/core/communicator.hpp"

#include <cstdlib>
#include <cstring>

namespace saferl {

void Communicator::sum(double*, std::size_t) const {}

void Communicator::max(double*, std::size_t) const {}

void Communicator::broadcast(std::string&, int) const {}

void Communicator::abort(int code) const { std::exit(code); }

bool Communicator::agree(std::uint64_t value) const {
  if (!distributed()) return true;
  std::string bytes(sizeof value, '\0');
  std::memcpy(bytes.data(), &value, sizeof value);
  broadcast(bytes, 0);
  std::uint64_t root_value = 0;
  std::memcpy(&root_value, bytes.data(), sizeof root_value);
  // every rank learns whether any rank differs from the root
  return sum(root_value == value ? 0.0 : 1.0) == 0.0;
}

const Communicator& single_process() {
  static const Communicator local;
  return local;
}

}  // namespace saferl
