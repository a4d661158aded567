#include "vkloco/control/pose2.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace vkloco::control {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Pose2, ComposeThenRelativeGivesBack) {
  const Pose2 a{1.0, -2.0, 0.7};
  const Pose2 b{0.3, 0.4, -2.9};
  const Pose2 back = relative(a, compose(a, b));
  EXPECT_NEAR(back.x_m, b.x_m, 1e-12);
  EXPECT_NEAR(back.y_m, b.y_m, 1e-12);
  EXPECT_NEAR(back.yaw_rad, b.yaw_rad, 1e-12);
}

TEST(Pose2, MatchesTheIsometries) {
  const Pose2 a{1.0, -2.0, 0.7};
  const Pose2 b{0.3, 0.4, 2.9};
  const Eigen::Isometry3d product = to_isometry(a) * to_isometry(b);
  const Pose2 composed = compose(a, b);
  EXPECT_NEAR(composed.x_m, product.translation().x(), 1e-12);
  EXPECT_NEAR(composed.y_m, product.translation().y(), 1e-12);
  EXPECT_NEAR(composed.yaw_rad, floor_pose(product).yaw_rad, 1e-12);
}

TEST(Pose2, WrapsIntoMinusPiPi) {
  EXPECT_NEAR(wrap_angle(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-0.5 * kPi - 4.0 * kPi), -0.5 * kPi, 1e-12);
}

TEST(Pose2, RollingHeadingIgnoresTheRoll) {
  // A bobbin (axle +y) headed 30 deg from the map's x axis, rolled by any angle about its
  // axle: its x axis points anywhere in the rim's plane, its heading stays.
  for (const double roll_rad : {0.0, 1.0, 0.5 * kPi, 2.5}) {
    Eigen::Isometry3d pose = to_isometry({2.0, 1.0, kPi / 6.0}, 0.665);
    pose.rotate(Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitY()));
    const Pose2 footprint = rolling_floor_pose(pose, Eigen::Vector3d::UnitY());
    EXPECT_NEAR(footprint.yaw_rad, kPi / 6.0, 1e-12) << roll_rad;
    EXPECT_NEAR(footprint.x_m, 2.0, 1e-12);
  }
}

}  // namespace
}  // namespace vkloco::control
