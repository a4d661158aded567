#pragma once
// Building blocks of the scripted motions: camera poses that look at a point, and a bobbin
// that rolls without slipping along a path integrated from its speed and turn rate.

#include <Eigen/Geometry>
#include <functional>
#include <vector>

namespace vkloco::sensor {

// The camera (x right, y down, z forward) at `eye_w` looking at `target_w`, with the
// world's z up.
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye_w, const Eigen::Vector3d& target_w);

// Rotation about the world's z axis.
Eigen::Isometry3d yawed(const Eigen::Vector3d& position_w, double yaw_rad);

// A bobbin rolled on the floor (z = 0): its speed (m/s, along its heading) and turn rate
// (rad/s) as functions of time, from a start position and heading at t = 0.
struct RollingPath {
  std::function<double(double)> speed_mps;
  std::function<double(double)> turn_rate_radps;
  Eigen::Vector2d start_w = Eigen::Vector2d::Zero();
  double start_heading_rad = 0.0;
  double wheel_radius_m = 0.665;
};

// Where the rolled object is at time t: its ground contact frame (heading, no rolling)
// and its pose with the rolling about its y axis, centred wheel_radius_m above the floor.
struct RolledPose {
  Eigen::Isometry3d w_T_heading;  // on the axle's height, x forward, z up
  Eigen::Isometry3d w_T_o;        // w_T_heading rolled by distance / radius about y
};

// Integrates the path with a fixed step, so that the result depends on t only.
RolledPose rolled_pose(const RollingPath& path, double t_s);

// A walk on the floor along a closed curve guided by `points` (the uniform cubic B-spline
// of them as control points, the last joined to the first: it passes near each point, not
// through it), at constant speed, looping. Constant speed, not a constant spline
// parameter: the spline's own parameter runs faster on long segments, and a walk's speed
// does not jump at the control points.
class LoopPath {
 public:
  // Throws vkloco::Error for fewer than 3 points or a speed <= 0.
  LoopPath(std::vector<Eigen::Vector2d> points, double speed_mps);

  Eigen::Vector2d position(double t_s) const;
  Eigen::Vector2d direction(double t_s) const;  // unit, along the walk
  double length_m() const { return arc_m_.back(); }

 private:
  Eigen::Vector2d at_arc(double s_m) const;

  std::vector<Eigen::Vector2d> samples_;  // the spline, densely, the first repeated at the end
  std::vector<double> arc_m_;             // arc length at each sample
  double speed_mps_;
};

}  // namespace vkloco::sensor
