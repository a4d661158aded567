#pragma once
// The robot's head camera on its base, as its kinematics give it (RobotProfile): the
// depth camera (OpenCV axes: x right, y down, z forward) at camera_height_m above the
// floor and camera_forward_m ahead of the base, looking along the base's heading and
// pitched down by camera_pitch_rad. The world puts the camera there (plus the head's
// sway); perception turns the SLAM's camera pose back into the base's.

#include <Eigen/Geometry>

#include "vkloco/control/pose2.hpp"
#include "vkloco/control/robot_profile.hpp"

namespace vkloco::control {

// The depth camera in the base's frame (x forward, y left, z up, origin on the floor).
Eigen::Isometry3d base_T_camera(const RobotProfile& profile);

// The base on the floor under a camera pose in the map: the inverse of base_T_camera,
// projected onto the floor (the head's sway and any tilt become a small error of it).
Pose2 base_from_camera(const Eigen::Isometry3d& map_T_camera, const RobotProfile& profile);

}  // namespace vkloco::control
