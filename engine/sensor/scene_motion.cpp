#include "scene_motion.hpp"

#include <cmath>

namespace vkloco::sensor {

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye_w, const Eigen::Vector3d& target_w) {
  const Eigen::Vector3d z = (target_w - eye_w).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();  // right of the view
  const Eigen::Vector3d y = z.cross(x);                                        // down
  Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();
  w_T_c.linear().col(0) = x;
  w_T_c.linear().col(1) = y;
  w_T_c.linear().col(2) = z;
  w_T_c.translation() = eye_w;
  return w_T_c;
}

Eigen::Isometry3d yawed(const Eigen::Vector3d& position_w, double yaw_rad) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = position_w;
  pose.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return pose;
}

RolledPose rolled_pose(const RollingPath& path, double t_s) {
  // Midpoint steps of 1/300 s, far below a frame, on a grid fixed at t = 0; the last step
  // ends at t. The pose is then a pure and smooth function of t, smooth enough for the
  // IMU's derivatives (synthetic_imu.hpp). Steps of t / ceil(t / step) instead moved the
  // whole grid with t, which across a jump of the speed (bobbin-robot's) made the position
  // jitter by up to the jump times a step.
  constexpr double kStep = 1.0 / 300.0;
  Eigen::Vector2d p = path.start_w;
  double heading = path.start_heading_rad;
  double distance = 0.0;
  const auto step = [&](double from_s, double dt) {
    const double t = from_s + 0.5 * dt;
    const double v = path.speed_mps(t);
    const double mid_heading = heading + 0.5 * dt * path.turn_rate_radps(t);
    p += v * dt * Eigen::Vector2d(std::cos(mid_heading), std::sin(mid_heading));
    heading += dt * path.turn_rate_radps(t);
    distance += v * dt;
  };
  const long full_steps = t_s > 0.0 ? static_cast<long>(std::floor(t_s / kStep)) : 0;
  for (long k = 0; k < full_steps; ++k) step(double(k) * kStep, kStep);
  const double last_from_s = double(full_steps) * kStep;
  if (t_s > last_from_s) step(last_from_s, t_s - last_from_s);
  RolledPose pose;
  pose.w_T_heading = yawed(Eigen::Vector3d(p.x(), p.y(), path.wheel_radius_m), heading);
  // Rolling forward (+x) turns the top forward: a positive rotation about +y.
  pose.w_T_o = pose.w_T_heading * Eigen::AngleAxisd(distance / path.wheel_radius_m, Eigen::Vector3d::UnitY());
  return pose;
}

}  // namespace vkloco::sensor
