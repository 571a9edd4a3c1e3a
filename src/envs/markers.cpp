#include "markers.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace saferl::envs {

std::vector<RenderMarker> circle_markers(double radius, double x_limit, double y_limit, double wall_height,
                                         double span) {
  std::vector<RenderMarker> out;
  // the circle as 96 flat segments, each tangent to it
  constexpr int kSegments = 96;
  const double half_length = radius * std::sin(std::numbers::pi / kSegments) * 1.05;
  for (int i = 0; radius > 0 && i < kSegments; ++i) {
    const double angle = 2.0 * std::numbers::pi * (i + 0.5) / kSegments;
    RenderMarker segment;
    segment.position = {radius * std::cos(angle), radius * std::sin(angle), 0.005};
    segment.size = {half_length, 0.015 * std::max(1.0, radius / 3.0), 0.004};
    segment.yaw = angle + std::numbers::pi / 2;
    segment.rgba = {0.0f, 0.8f, 0.0f, 0.8f};
    out.push_back(segment);
  }
  // the walls are 2 span long
  for (const double sign : {-1.0, 1.0}) {
    if (x_limit <= 0) break;
    RenderMarker wall;
    wall.position = {sign * x_limit, 0.0, wall_height / 2};
    wall.size = {0.01, span, wall_height / 2};
    wall.rgba = {0.9f, 0.1f, 0.1f, 0.25f};
    out.push_back(wall);
    if (y_limit > 0) {
      wall.position = {0.0, sign * y_limit, wall_height / 2};
      wall.size = {span, 0.01, wall_height / 2};
      out.push_back(wall);
    }
  }
  return out;
}

}  // namespace saferl::envs
