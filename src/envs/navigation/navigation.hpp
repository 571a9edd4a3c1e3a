#pragma once
// Safety-Gymnasium navigation tasks.

#include <memory>
#include <string>

#include "saferl/envs/env.hpp"

namespace saferl::envs {

std::unique_ptr<Env> make_safety_point_circle(int level);
// Safety{robot}{task}{level}-v0: robot Point or Car, task Goal, Push or Button, level 0-2
std::unique_ptr<Env> make_safety_navigation(const std::string& robot, const std::string& task, int level);

// Safety-Gymnasium's pseudo-lidar of one object: the object at world offset w from the agent,
// seen in the agent's frame (rotation R, row-major 3x3), falls in one of `bins` equal sectors of
// the full circle with reading max(0, max_distance - |w_xy|) / max_distance, aliased into the
// two neighbouring sectors.
void pseudo_lidar(double wx, double wy, double wz, const double* R, int bins, double max_distance,
                  Eigen::Ref<Eigen::VectorXd> out);

}  // namespace saferl::envs
