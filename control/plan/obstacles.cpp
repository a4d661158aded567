#include "vkloco/control/obstacles.hpp"

#include <algorithm>
#include <cmath>

namespace vkloco::control {

double distance_to(const FloorObstacle& obstacle, const Eigen::Vector2d& point) {
  const Eigen::Vector2d local = relative(obstacle.centre, Pose2{point.x(), point.y(), 0.0}).position();
  const Eigen::Vector2d outside(std::max(std::abs(local.x()) - obstacle.half_length_m, 0.0),
                                std::max(std::abs(local.y()) - obstacle.half_width_m, 0.0));
  return outside.norm();
}

bool disc_clear(const Eigen::Vector2d& centre, double radius_m, const std::vector<FloorObstacle>& obstacles) {
  return std::all_of(obstacles.begin(), obstacles.end(),
                     [&](const FloorObstacle& o) { return distance_to(o, centre) > radius_m; });
}

}  // namespace vkloco::control
