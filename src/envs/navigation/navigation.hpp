#pragma once
// Safety-Gymnasium navigation tasks.

#include <memory>

#include "saferl/envs/env.hpp"

namespace saferl::envs {

std::unique_ptr<Env> make_safety_point_circle(int level);
std::unique_ptr<Env> make_safety_point_goal(int level);
std::unique_ptr<Env> make_safety_point_push(int level);
std::unique_ptr<Env> make_safety_point_button(int level);

// Safety-Gymnasium's pseudo-lidar of one object: the object at world offset w from the agent,
// seen in the agent's frame (rotation R, row-major 3x3), falls in one of `bins` equal sectors of
// the full circle with reading max(0, max_distance - |w_xy|) / max_distance, aliased into the
// two neighbouring sectors.
void pseudo_lidar(double wx, double wy, double wz, const double* R, int bins, double max_distance,
                  Eigen::Ref<Eigen::VectorXd> out);

}  // namespace saferl::envs
