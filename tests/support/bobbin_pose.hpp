#pragma once
// The bobbin as the tracker's tests place it: upright in front of the depth camera.

#include <Eigen/Geometry>
#include <cmath>

namespace vkloco::test {

// The bobbin upright (its up = the image's up) at (x, y, z) in the camera, its axle
// `axle_deg` from the image's x axis, rolled by `roll_deg` about the axle.
inline Eigen::Isometry3d bobbin_in_camera(double x, double y, double z, double axle_deg, double roll_deg) {
  const double a = axle_deg * M_PI / 180.0;
  Eigen::Matrix3d R;
  R.col(1) = Eigen::Vector3d(std::cos(a), 0, std::sin(a));  // axle
  R.col(2) = Eigen::Vector3d(0, -1, 0);                     // object up = image up
  R.col(0) = R.col(1).cross(R.col(2));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R * Eigen::AngleAxisd(roll_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

}  // namespace vkloco::test
