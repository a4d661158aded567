#pragma once
// What stands on the floor where the robot plans to stand (a machine's footprint, pillars,
// shelves): oriented rectangles in the map, as the mission file and the enriched map give
// them. The controller keeps its stances clear of them.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "vkloco/control/pose2.hpp"

namespace vkloco::control {

// An oriented rectangle on the floor, in the map, that the robot's stances keep clear of.
struct FloorObstacle {
  std::string name;
  Pose2 centre;  // its x and y along the rectangle's sides
  double half_length_m = 0.0;
  double half_width_m = 0.0;
  // The machine the object is moved into: its slot is the goal, so the object's path may
  // enter its footprint (a stance may not).
  bool goal_machine = false;
};

// The floor distance from `point` to the rectangle (0 on or inside it).
double distance_to(const FloorObstacle& obstacle, const Eigen::Vector2d& point);

// Whether a disc (the robot's body) of radius_m at centre keeps clear of every obstacle.
bool disc_clear(const Eigen::Vector2d& centre, double radius_m, const std::vector<FloorObstacle>& obstacles);

// Whether the segment from-to keeps clearance_m from every obstacle but the goal machine.
bool segment_clear(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double clearance_m,
                   const std::vector<FloorObstacle>& obstacles);

// The points to pass through on the way from-to when the straight way comes within
// clearance_m of an obstacle (the goal machine aside): one corner, or two of the same
// obstacle, of an obstacle in the way, each pushed out diagonally by the clearance (and
// 10 %), every leg clear; the shortest such way. Empty when the straight way is clear, or
// when no such detour clears it.
std::vector<Eigen::Vector2d> detour_points(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double clearance_m,
                                           const std::vector<FloorObstacle>& obstacles);

}  // namespace vkloco::control
