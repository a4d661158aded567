#include "vkloco/control/head_camera.hpp"

#include <cmath>

namespace vkloco::control {

Eigen::Isometry3d base_T_camera(const RobotProfile& profile) {
  const double pitch = profile.camera_pitch_rad;
  const Eigen::Vector3d forward(std::cos(pitch), 0.0, -std::sin(pitch));  // camera z
  const Eigen::Vector3d right(0.0, -1.0, 0.0);                            // camera x
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear().col(0) = right;
  transform.linear().col(1) = forward.cross(right);  // down, tilted forward
  transform.linear().col(2) = forward;
  transform.translation() = Eigen::Vector3d(profile.camera_forward_m, 0.0, profile.camera_height_m);
  return transform;
}

Pose2 base_from_camera(const Eigen::Isometry3d& map_T_camera, const RobotProfile& profile) {
  return floor_pose(map_T_camera * base_T_camera(profile).inverse());
}

}  // namespace vkloco::control
