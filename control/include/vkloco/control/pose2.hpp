#pragma once
// Poses on the floor. The controller plans in the floor plane of the enriched map (z up on
// the floor, DESIGN.md "Conventions"): a robot's base, a footstep, a waypoint or an upright
// rolling object is a position and a yaw.

#include <Eigen/Geometry>

namespace vkloco::control {

// A position on the floor and a heading.
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;  // of the frame's x axis, counter-clockwise from the map's x axis

  // The position as a vector.
  Eigen::Vector2d position() const { return {x_m, y_m}; }
};

// The pose as a 3-D transform at height z_m (rotation about z only).
Eigen::Isometry3d to_isometry(const Pose2& pose, double z_m = 0.0);
// The frame's footprint: its origin dropped onto the floor and the yaw of its x axis
// projected onto the floor (a robot's base, a machine).
Pose2 floor_pose(const Eigen::Isometry3d& pose);
// The footprint of a rolling object, whose own x axis turns as it rolls: its origin on the
// floor, heading along axis x up, where `axis_o` is its rolling axis in its own frame (the
// bobbin's axle, +y: at identity the heading is the object's +x).
Pose2 rolling_floor_pose(const Eigen::Isometry3d& pose, const Eigen::Vector3d& axis_o);
// a^-1 * b: b in a's frame.
Pose2 relative(const Pose2& a, const Pose2& b);
// a * b: b given in a's frame, into a's parent.
Pose2 compose(const Pose2& a, const Pose2& b);
// The angle in (-pi, pi].
double wrap_angle(double angle_rad);

}  // namespace vkloco::control
