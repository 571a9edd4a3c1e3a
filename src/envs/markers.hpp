#pragma once
// Render markers shared by the tasks (Env::markers): a Circle task's circle and safe band.
#include <vector>

#include "saferl/envs/env.hpp"

namespace saferl::envs {

// the circle of `radius` on the floor (green; radius 0: none, where the model draws its own) and
// translucent red walls where the safe band ends: at x = +-x_limit (x_limit 0: none), and at
// y = +-y_limit too when y_limit > 0
std::vector<RenderMarker> circle_markers(double radius, double x_limit, double y_limit, double wall_height,
                                         double span);

}  // namespace saferl::envs
