#include "vkloco/control/head_camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace vkloco::control {
namespace {

RobotProfile head(double pitch_rad) {
  RobotProfile profile;
  profile.camera_height_m = 1.6;
  profile.camera_forward_m = 0.1;
  profile.camera_pitch_rad = pitch_rad;
  return profile;
}

TEST(HeadCamera, LooksAlongTheBaseTiltedDown) {
  const double pitch = 30.0 * std::numbers::pi / 180.0;
  const Eigen::Isometry3d camera = base_T_camera(head(pitch));
  EXPECT_TRUE(camera.linear().isUnitary(1e-12));
  EXPECT_NEAR(camera.linear().determinant(), 1.0, 1e-12);
  // The optical axis points forward and down by the pitch, the image's x to the right
  // (the base's -y), its y down.
  EXPECT_TRUE(camera.linear().col(2).isApprox(Eigen::Vector3d(std::cos(pitch), 0.0, -std::sin(pitch)), 1e-12));
  EXPECT_TRUE(camera.linear().col(0).isApprox(-Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_LT(camera.linear().col(1).z(), -0.8);
  EXPECT_TRUE(camera.translation().isApprox(Eigen::Vector3d(0.1, 0.0, 1.6), 1e-12));
}

TEST(HeadCamera, GivesTheBaseBackFromTheCamera) {
  const RobotProfile profile = head(0.6);
  const Pose2 base{2.0, -1.0, 2.5};
  const Pose2 back = base_from_camera(to_isometry(base) * base_T_camera(profile), profile);
  EXPECT_NEAR(back.x_m, base.x_m, 1e-12);
  EXPECT_NEAR(back.y_m, base.y_m, 1e-12);
  EXPECT_NEAR(back.yaw_rad, base.yaw_rad, 1e-12);
}

}  // namespace
}  // namespace vkloco::control
