#include "vkloco/sim/walker.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/sim_fixtures.hpp"

namespace vkloco::sim {
namespace {

using control::Pose2;
using control::Side;

Eigen::Vector2d left_of(double yaw_rad) { return {-std::sin(yaw_rad), std::cos(yaw_rad)}; }

TEST(Walker, StandsWithItsFeetAStepWidthApartAcrossItsHeading) {
  const control::RobotProfile profile = testing::test_profile();
  const Walker walker(profile, {1.0, 2.0, 0.7});
  const Eigen::Vector2d across = walker.foot(Side::left).position() - walker.foot(Side::right).position();
  EXPECT_NEAR(across.dot(left_of(0.7)), profile.step_width_m, 1e-12);
  EXPECT_NEAR(walker.base().x_m, 1.0, 1e-12);
  EXPECT_NEAR(walker.base().y_m, 2.0, 1e-12);
  EXPECT_NEAR(walker.base().yaw_rad, 0.7, 1e-12);
  EXPECT_EQ(walker.steps_left(), 0);
}

TEST(Walker, ReplanKeepsTheStepInProgressAndReplacesTheRest) {
  const control::RobotProfile profile = testing::test_profile();
  Walker walker(profile, {0.0, 0.0, 0.0});
  const std::vector<control::Footstep> first = testing::straight_footsteps(profile, walker.base(), 1.0, 0.3);
  walker.replan(first);
  walker.advance(0.5 * profile.step_duration_s);
  const Pose2 mid_swing = walker.foot(first[0].side);
  EXPECT_NEAR(mid_swing.x_m, 0.5 * first[0].foot.x_m, 1e-12);

  const std::vector<control::Footstep> turn_back{{Side::right, {0.0, -0.1, 0.0}, 0.4}};
  walker.replan(turn_back);
  EXPECT_EQ(walker.steps_left(), 2);
  walker.advance(0.5 * profile.step_duration_s);
  EXPECT_EQ(walker.steps_left(), 1);
  EXPECT_NEAR(walker.foot(first[0].side).x_m, first[0].foot.x_m, 1e-12);
  walker.advance(0.4);
  EXPECT_EQ(walker.steps_left(), 0);
  EXPECT_NEAR(walker.foot(Side::right).y_m, -0.1, 1e-12);
}

TEST(Walker, EmptyReplanStopsAfterTheStepInProgress) {
  const control::RobotProfile profile = testing::test_profile();
  Walker walker(profile, {0.0, 0.0, 0.0});
  const std::vector<control::Footstep> plan = testing::straight_footsteps(profile, walker.base(), 1.0, 0.3);
  walker.replan(plan);
  walker.advance(0.25 * profile.step_duration_s);
  walker.replan({});
  EXPECT_EQ(walker.steps_left(), 1);
  walker.advance(profile.step_duration_s);
  EXPECT_EQ(walker.steps_left(), 0);
  EXPECT_NEAR(walker.foot(plan[0].side).x_m, plan[0].foot.x_m, 1e-12);
  EXPECT_NEAR(walker.foot(plan[1].side).x_m, 0.0, 1e-12);
}

TEST(Walker, HeadCameraLooksAlongTheBasePitchedDownInOpenCvAxes) {
  const control::RobotProfile profile = testing::test_profile();
  const double yaw_rad = 0.5;
  const Walker walker(profile, {1.0, -1.0, yaw_rad});
  const Eigen::Isometry3d w_T_c = walker.w_T_c();
  const Eigen::Vector3d forward(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  const double pitch = profile.camera_pitch_rad;
  EXPECT_TRUE(w_T_c.linear().col(2).isApprox(std::cos(pitch) * forward - std::sin(pitch) * Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE(w_T_c.linear().col(0).isApprox(Eigen::Vector3d(std::sin(yaw_rad), -std::cos(yaw_rad), 0.0), 1e-12));
  EXPECT_LT(w_T_c.linear().col(1).z(), 0.0);  // image rows run down
  EXPECT_NEAR(w_T_c.linear().determinant(), 1.0, 1e-12);
  const Eigen::Vector3d expected = Eigen::Vector3d(1.0, -1.0, profile.camera_height_m) + profile.camera_forward_m * forward;
  EXPECT_TRUE(w_T_c.translation().isApprox(expected, 1e-12));
}

TEST(Walker, HeadSwaysTowardsTheSupportFootMidStep) {
  const control::RobotProfile profile = testing::test_profile();
  Walker walker(profile, {0.0, 0.0, 0.0});
  walker.replan({{Side::left, {0.2, 0.1, 0.0}, 1.0}});
  walker.advance(0.5);
  const Pose2 base = walker.base();
  const Eigen::Vector3d camera = walker.w_T_c().translation();
  const double sideways_m = (camera.head<2>() - base.position()).dot(left_of(base.yaw_rad));
  EXPECT_NEAR(sideways_m, -profile.head_sway_m, 1e-12);  // over the right (support) foot
  walker.advance(0.5);
  EXPECT_NEAR((walker.w_T_c().translation().head<2>() - walker.base().position()).dot(left_of(0.0)), 0.0, 1e-12);
}

TEST(Walker, SlipTurnsTheStanceAboutTheBase) {
  const control::RobotProfile profile = testing::test_profile();
  Walker walker(profile, {1.0, 1.0, 0.2});
  walker.slip(0.1);
  EXPECT_NEAR(walker.base().yaw_rad, 0.3, 1e-12);
  EXPECT_NEAR(walker.base().x_m, 1.0, 1e-12);
  EXPECT_NEAR(walker.base().y_m, 1.0, 1e-12);
  const Eigen::Vector2d across = walker.foot(Side::left).position() - walker.foot(Side::right).position();
  EXPECT_NEAR(across.dot(left_of(0.3)), profile.step_width_m, 1e-12);
}

}  // namespace
}  // namespace vkloco::sim
