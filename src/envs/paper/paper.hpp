#pragma once
// The CPO paper's tasks (Section 8, appendix 10.3.1) and our multi-constraint PointCircle2.

#include <memory>

#include "saferl/envs/env.hpp"

namespace saferl::envs {

std::unique_ptr<Env> make_point_circle();
std::unique_ptr<Env> make_ant_circle();
std::unique_ptr<Env> make_humanoid_circle();
std::unique_ptr<Env> make_point_circle2();
std::unique_ptr<Env> make_point_gather();
std::unique_ptr<Env> make_ant_gather();

}  // namespace saferl::envs
