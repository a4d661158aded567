#include "vkloco/control/pose2.hpp"

#include <cmath>
#include <numbers>

namespace vkloco::control {

Eigen::Isometry3d to_isometry(const Pose2& pose, double z_m) {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  transform.translation() = Eigen::Vector3d(pose.x_m, pose.y_m, z_m);
  return transform;
}

Pose2 floor_pose(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d x_axis = pose.linear().col(0);
  return {pose.translation().x(), pose.translation().y(), std::atan2(x_axis.y(), x_axis.x())};
}

Pose2 rolling_floor_pose(const Eigen::Isometry3d& pose, const Eigen::Vector3d& axis_o) {
  const Eigen::Vector3d heading = (pose.linear() * axis_o).cross(Eigen::Vector3d::UnitZ());
  return {pose.translation().x(), pose.translation().y(), std::atan2(heading.y(), heading.x())};
}

double wrap_angle(double angle_rad) {
  const double wrapped = std::remainder(angle_rad, 2.0 * std::numbers::pi);
  return wrapped <= -std::numbers::pi ? wrapped + 2.0 * std::numbers::pi : wrapped;
}

Pose2 relative(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw_rad);
  const double s = std::sin(a.yaw_rad);
  const double dx = b.x_m - a.x_m;
  const double dy = b.y_m - a.y_m;
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle(b.yaw_rad - a.yaw_rad)};
}

Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw_rad);
  const double s = std::sin(a.yaw_rad);
  return {a.x_m + c * b.x_m - s * b.y_m, a.y_m + s * b.x_m + c * b.y_m, wrap_angle(a.yaw_rad + b.yaw_rad)};
}

}  // namespace vkloco::control
