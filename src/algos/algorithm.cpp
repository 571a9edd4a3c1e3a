#include <stdexcept>

#include "saferl/algos/algorithm.hpp"

namespace saferl {

std::unique_ptr<Algorithm> make_cpo(const AlgorithmOptions&);
std::unique_ptr<Algorithm> make_trpo(const AlgorithmOptions&);
std::unique_ptr<Algorithm> make_pdo(const AlgorithmOptions&);
std::unique_ptr<Algorithm> make_fpo(const AlgorithmOptions&);

std::unique_ptr<Algorithm> make_algorithm(const std::string& name, const AlgorithmOptions& options) {
  if (name == "cpo") return make_cpo(options);
  if (name == "trpo") return make_trpo(options);
  if (name == "pdo") return make_pdo(options);
  if (name == "fpo") return make_fpo(options);
  throw std::invalid_argument("unknown algorithm '" + name + "' (allowed: cpo, trpo, pdo, fpo)");
}

}  // namespace saferl
