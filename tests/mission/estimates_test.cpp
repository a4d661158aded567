#include "vkloco/mission/estimates.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vkloco/control/head_camera.hpp"

namespace vkloco::mission {
namespace {

control::RobotProfile profile() {
  control::RobotProfile p;
  p.camera_height_m = 1.6;
  p.camera_forward_m = 0.05;
  p.camera_pitch_rad = 0.6;
  return p;
}

perception::FrameResult frame_with(perception::Localization localization, track::TrackingState object_state) {
  perception::FrameResult frame;
  frame.localization = localization;
  const control::Pose2 base{1.0, 2.0, 0.3};
  if (localization != perception::Localization::lost) {
    frame.map_T_depth = control::to_isometry(base) * control::base_T_camera(profile());
  }
  perception::ObjectResult object;
  object.estimate.state = object_state;
  if (frame.map_T_depth && object_state != track::TrackingState::uninitialized) {
    object.map_T_o = control::to_isometry({2.0, 2.5, 0.8}, 0.665);
  }
  frame.objects.push_back(object);
  return frame;
}

TEST(MissionEstimates, TheObjectIsAsGoodAsTheWorseOfItsTrackingAndTheLocalization) {
  const Eigen::Vector3d axle = Eigen::Vector3d::UnitY();
  const control::Estimates good =
      estimates_from(frame_with(perception::Localization::slam, track::TrackingState::tracking), 1.5, 0, axle, profile());
  EXPECT_EQ(good.localization, control::Quality::good);
  EXPECT_EQ(good.object_quality, control::Quality::good);
  EXPECT_NEAR(good.base.x_m, 1.0, 1e-12);
  EXPECT_NEAR(good.base.yaw_rad, 0.3, 1e-12);
  EXPECT_NEAR(good.object.x_m, 2.0, 1e-12);
  EXPECT_NEAR(good.object.yaw_rad, 0.8, 1e-12);
  EXPECT_EQ(good.time_s, 1.5);

  EXPECT_EQ(estimates_from(frame_with(perception::Localization::slam, track::TrackingState::degraded), 0, 0, axle,
                           profile()).object_quality,
            control::Quality::degraded);
  // On the odometry alone, both are degraded at best: the robot may walk on, not start.
  const control::Estimates odometry =
      estimates_from(frame_with(perception::Localization::odometry, track::TrackingState::tracking), 0, 0, axle, profile());
  EXPECT_EQ(odometry.localization, control::Quality::degraded);
  EXPECT_EQ(odometry.object_quality, control::Quality::degraded);
  EXPECT_NEAR(odometry.base.x_m, 1.0, 1e-12);
  EXPECT_EQ(estimates_from(frame_with(perception::Localization::slam, track::TrackingState::initialized), 0, 0, axle,
                           profile()).object_quality,
            control::Quality::lost);
  const control::Estimates no_camera =
      estimates_from(frame_with(perception::Localization::lost, track::TrackingState::tracking), 0, 0, axle, profile());
  EXPECT_EQ(no_camera.localization, control::Quality::lost);
  EXPECT_EQ(no_camera.object_quality, control::Quality::lost);
}

TEST(MissionEstimates, TheOracleIsTheTruthInTheMapWithinItsNoise) {
  const Eigen::Isometry3d map_T_lab = control::to_isometry({-0.5, 0.25, 1.0});
  OraclePerception oracle(map_T_lab, Eigen::Vector3d::UnitY(), profile(), {.position_m = 0.005, .yaw_rad = 0.003, .seed = 4});
  const control::Pose2 base_lab{3.0, -1.0, 2.0};
  const Eigen::Isometry3d lab_T_camera = control::to_isometry(base_lab) * control::base_T_camera(profile());
  Eigen::Isometry3d lab_T_object = control::to_isometry({4.0, -1.2, 2.1}, 0.665);
  lab_T_object.rotate(Eigen::AngleAxisd(1.3, Eigen::Vector3d::UnitY()));  // rolled
  const control::Pose2 object_map = control::compose(control::floor_pose(map_T_lab), {4.0, -1.2, 2.1});
  double sum_x = 0.0, sum_x2 = 0.0;
  constexpr int kSamples = 2000;
  for (int i = 0; i < kSamples; ++i) {
    const control::Estimates e = oracle.estimate(i / 30.0, lab_T_camera, lab_T_object);
    EXPECT_EQ(e.object_quality, control::Quality::good);
    EXPECT_LT(std::abs(e.object.x_m - object_map.x_m), 0.03);
    EXPECT_LT(std::abs(control::wrap_angle(e.object.yaw_rad - object_map.yaw_rad)), 0.02);
    sum_x += e.object.x_m - object_map.x_m;
    sum_x2 += std::pow(e.object.x_m - object_map.x_m, 2);
  }
  EXPECT_NEAR(sum_x / kSamples, 0.0, 0.0005);
  EXPECT_NEAR(std::sqrt(sum_x2 / kSamples), 0.005, 0.0005);
}

}  // namespace
}  // namespace vkloco::mission
