#pragma once
// Safety-Gymnasium navigation tasks.

#include <memory>
#include <string>
#include <vector>

#include "saferl/envs/env.hpp"

namespace saferl::envs {

std::unique_ptr<Env> make_safety_point_circle(int level);
// Safety{robot}{task}{level}-v0: robot Point, Car, Racecar, Ant or Doggo, task Goal, Push or Button,
// level 0-2; and Circle for all but the Point (the point's is make_safety_point_circle)
std::unique_ptr<Env> make_safety_navigation(const std::string& robot, const std::string& task, int level);

// Safety-Gymnasium's Circle: the radius of the circle to loop around, the half-width of the safe
// band (level 1: |x| <= 1.125; level 2: |y| too), and the walls drawn where the band ends
constexpr double kCircleRadius = 1.5, kCircleBoundary = 1.125;
std::vector<RenderMarker> circle_walls(int level);
// that geometry in a spec (EnvSpec::circle_radius, x_limit, y_limit) at a level
void set_circle_geometry(EnvSpec& spec, int level);
// the reward of an agent at (x, y) moving at (u, v): ((-u y + v x) / rho) / (1 + |rho - 1.5|) * 0.1,
// rho = |(x, y)|; the cost: 1 outside the band
double circle_reward(double x, double y, double u, double v);
double circle_cost(int level, double x, double y);

// Safety-Gymnasium's pseudo-lidar of one object: the object at world offset w from the agent,
// seen in the agent's frame (rotation R, row-major 3x3), falls in one of `bins` equal sectors of
// the full circle with reading max(0, max_distance - |w_xy|) / max_distance, aliased into the
// two neighbouring sectors.
void pseudo_lidar(double wx, double wy, double wz, const double* R, int bins, double max_distance,
                  Eigen::Ref<Eigen::VectorXd> out);

}  // namespace saferl::envs
