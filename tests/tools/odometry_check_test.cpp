#include "vkloco/perception/odometry_check.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "vkloco/error.hpp"

namespace vkloco::perception {
namespace {

Eigen::Isometry3d at(double x_m, double y_m, double yaw_rad) {
  return Eigen::Translation3d(x_m, y_m, 1.5) * Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ());
}

// The map and the odometry's frames differ by a rigid motion: the check only ever compares
// motions, never the frames themselves.
const Eigen::Isometry3d kMapTOdom = at(3.0, -2.0, 1.0) * Eigen::Translation3d(0.0, 0.0, -1.5);

TEST(OdometryCheck, WithoutOdometryTheSlamPosesAreTakenAsTheyCome) {
  OdometryCheck check({});
  const Located first = check.locate(0.0, at(0.0, 0.0, 0.0), std::nullopt);
  EXPECT_EQ(first.localization, Localization::slam);
  const Located jumped = check.locate(0.1, at(5.0, 0.0, 2.0), std::nullopt);
  EXPECT_EQ(jumped.localization, Localization::slam);
  EXPECT_FALSE(jumped.refused_slam_pose);
  const Located none = check.locate(0.2, std::nullopt, std::nullopt);
  EXPECT_EQ(none.localization, Localization::lost);
  EXPECT_FALSE(none.map_T_depth);
  EXPECT_FALSE(none.prior);
}

TEST(OdometryCheck, AcceptsASlamPoseWithinThePredictionAndRefusesAJump) {
  OdometryCheck check({});
  const Eigen::Isometry3d odom_0 = kMapTOdom.inverse() * at(0.0, 0.0, 0.0);
  ASSERT_EQ(check.locate(0.0, at(0.0, 0.0, 0.0), odom_0).localization, Localization::slam);
  // The robot walked 0.3 m and turned 0.2 rad by its odometry; the SLAM says 0.05 m more.
  const Eigen::Isometry3d odom_1 = kMapTOdom.inverse() * at(0.3, 0.0, 0.2);
  const Located close = check.locate(1.0, at(0.35, 0.0, 0.2), odom_1);
  EXPECT_EQ(close.localization, Localization::slam);
  EXPECT_TRUE(close.map_T_depth->isApprox(at(0.35, 0.0, 0.2)));
  EXPECT_FALSE(close.prior);
  // A relocalization 2 m away is refused: the prediction from the last accepted pose stands in.
  const Eigen::Isometry3d odom_2 = kMapTOdom.inverse() * at(0.4, 0.0, 0.2);
  const Located jump = check.locate(1.1, at(2.4, 1.0, 0.2), odom_2);
  EXPECT_TRUE(jump.refused_slam_pose);
  EXPECT_EQ(jump.localization, Localization::odometry);
  const Eigen::Isometry3d expected = at(0.45, 0.0, 0.2);  // 0.1 m on from the accepted 0.35
  EXPECT_LT((jump.map_T_depth->translation() - expected.translation()).norm(), 1e-9);
  ASSERT_TRUE(jump.prior);
  EXPECT_TRUE(jump.prior->isApprox(*jump.map_T_depth));
  // So is a turn of 30 deg the odometry did not feel.
  const Located turned = check.locate(1.2, at(0.45, 0.0, 0.2 + 0.52), odom_2);
  EXPECT_TRUE(turned.refused_slam_pose);
}

TEST(OdometryCheck, TheMarginGrowsWithTheMotionSinceTheLastAcceptedPose) {
  OdometryCheck check({.margin_m = 0.1, .margin_rad = 0.1, .drift_share = 0.1, .dead_reckoning_s = 100.0});
  ASSERT_EQ(check.locate(0.0, at(0.0, 0.0, 0.0), at(0.0, 0.0, 0.0)).localization, Localization::slam);
  // Lost while the robot walks 3 m: the SLAM's pose 0.35 m off the prediction is within
  // 0.1 m + 10 % of 3 m.
  for (int k = 1; k < 30; ++k) check.locate(0.1 * k, std::nullopt, at(0.1 * k, 0.0, 0.0));
  EXPECT_EQ(check.locate(3.0, at(3.35, 0.0, 0.0), at(3.0, 0.0, 0.0)).localization, Localization::slam);
  // Just accepted: the margin is back to 0.1 m.
  EXPECT_TRUE(check.locate(3.1, at(3.6, 0.0, 0.0), at(3.1, 0.0, 0.0)).refused_slam_pose);
}

TEST(OdometryCheck, ThePredictionStandsInForTheLostSlamForTheDeadReckoningTimeOnly) {
  OdometryCheck check({.dead_reckoning_s = 2.0});
  ASSERT_EQ(check.locate(0.0, at(1.0, 1.0, 0.5), at(0.0, 0.0, 0.0)).localization, Localization::slam);
  const Located bridged = check.locate(2.0, std::nullopt, at(0.5, 0.0, 0.0));
  EXPECT_EQ(bridged.localization, Localization::odometry);
  const Eigen::Vector3d expected = at(1.0, 1.0, 0.5) * Eigen::Vector3d(0.5, 0.0, 0.0);
  EXPECT_LT((bridged.map_T_depth->translation() - expected).norm(), 1e-9);
  const Located expired = check.locate(2.1, std::nullopt, at(0.6, 0.0, 0.0));
  EXPECT_EQ(expired.localization, Localization::lost);
  EXPECT_FALSE(expired.map_T_depth);
  // The SLAM is still told where to look.
  ASSERT_TRUE(expired.prior);
  EXPECT_LT((expired.prior->translation() - at(1.0, 1.0, 0.5) * Eigen::Vector3d(0.6, 0.0, 0.0)).norm(), 1e-9);
}

TEST(OdometryCheck, RefusesNegativeOrNotANumberOptions) {
  EXPECT_THROW(OdometryCheck({.margin_m = -0.1}), Error);
  EXPECT_THROW(OdometryCheck({.drift_share = std::nan("")}), Error);
  EXPECT_THROW(OdometryCheck({.dead_reckoning_s = INFINITY}), Error);
}

}  // namespace
}  // namespace vkloco::perception
