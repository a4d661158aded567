#include "vkloco/control/obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

namespace {

// The floor distance from the segment a-b to the rectangle: the segment is sampled (every
// 2 cm): the distances here are tens of centimetres, and a closed form for a segment
// against a rotated rectangle buys nothing.
double segment_distance(const FloorObstacle& obstacle, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const int samples = std::max(2, static_cast<int>(std::ceil((b - a).norm() / 0.02)) + 1);
  double nearest_m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < samples; ++i) {
    const double t = static_cast<double>(i) / (samples - 1);
    nearest_m = std::min(nearest_m, distance_to(obstacle, a + t * (b - a)));
  }
  return nearest_m;
}

}  // namespace

bool segment_clear(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double clearance_m,
                   const std::vector<FloorObstacle>& obstacles) {
  return std::all_of(obstacles.begin(), obstacles.end(), [&](const FloorObstacle& o) {
    return o.goal_machine || segment_distance(o, from, to) > clearance_m;
  });
}

std::vector<Eigen::Vector2d> detour_points(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double clearance_m,
                                           const std::vector<FloorObstacle>& obstacles) {
  if (segment_clear(from, to, clearance_m, obstacles)) return {};
  const auto clear_way = [&](const std::vector<Eigen::Vector2d>& through) {
    Eigen::Vector2d at = from;
    double length_m = 0.0;
    for (const Eigen::Vector2d& point : through) {
      if (!segment_clear(at, point, clearance_m, obstacles)) return std::numeric_limits<double>::infinity();
      length_m += (point - at).norm();
      at = point;
    }
    return segment_clear(at, to, clearance_m, obstacles) ? length_m + (to - at).norm()
                                                         : std::numeric_limits<double>::infinity();
  };
  std::vector<Eigen::Vector2d> best;
  double best_m = std::numeric_limits<double>::infinity();
  const double out_m = 1.1 * clearance_m;
  for (const FloorObstacle& o : obstacles) {
    if (o.goal_machine || segment_distance(o, from, to) > clearance_m) continue;
    std::vector<Eigen::Vector2d> corners;
    for (const double sx : {-1.0, 1.0}) {
      for (const double sy : {-1.0, 1.0}) {
        corners.push_back(
            compose(o.centre, {sx * (o.half_length_m + out_m), sy * (o.half_width_m + out_m), 0.0}).position());
      }
    }
    std::vector<std::vector<Eigen::Vector2d>> ways;
    for (const Eigen::Vector2d& a : corners) {
      ways.push_back({a});
      for (const Eigen::Vector2d& b : corners) {
        if (&a != &b) ways.push_back({a, b});
      }
    }
    for (const std::vector<Eigen::Vector2d>& way : ways) {
      const double length_m = clear_way(way);
      if (length_m < best_m) {
        best_m = length_m;
        best = way;
      }
    }
  }
  return best;
}

}  // namespace vkloco::control
