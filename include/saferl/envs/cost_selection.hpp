#pragma once
// A choice among an environment's costs: the wrapped environment reports only the named ones, in
// the order given, so that training constrains exactly those (a navigation task's hazards and
// gremlins as two constraints, say, in place of the reference's one summed indicator).
#include <memory>
#include <string>
#include <vector>

#include "saferl/envs/env.hpp"

namespace saferl {

// the indices in inner.cost_names of `names`; std::invalid_argument naming the environment's
// costs for a name it does not have, or for a name given twice, or for none
std::vector<int> cost_indices(const EnvSpec& inner, const std::vector<std::string>& names);
// the wrapped spec: cost_names = names (every one a default constraint), the rest as inner's
EnvSpec cost_selection_spec(const EnvSpec& inner, const std::vector<std::string>& names);
std::unique_ptr<Env> make_cost_selection(std::unique_ptr<Env> inner, const std::vector<std::string>& names);

}  // namespace saferl
