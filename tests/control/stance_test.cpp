#include "vkloco/control/stance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "control/plan_test_profiles.hpp"
#include "vkloco/error.hpp"

namespace vkloco::control {
namespace {

constexpr double kPi = std::numbers::pi;

MoveDecision motion(ObjectMotion type, double amount) {
  MoveDecision decision;
  decision.motion = type;
  (type == ObjectMotion::straight ? decision.distance_m : decision.angle_rad) = amount;
  return decision;
}

// The stance, in the object's frame, is `expected_o`.
void expect_stance_o(const Pose2& stance, const Pose2& object, const Pose2& expected_o) {
  const Pose2 stance_o = relative(object, stance);
  EXPECT_NEAR(stance_o.x_m, expected_o.x_m, 1e-12);
  EXPECT_NEAR(stance_o.y_m, expected_o.y_m, 1e-12);
  EXPECT_NEAR(wrap_angle(stance_o.yaw_rad - expected_o.yaw_rad), 0.0, 1e-12);
}

const Pose2 kObject{2.0, -1.0, 0.4};
const SpokedObject kBobbin;

TEST(Stance, BeforeAPushTheRobotStandsBehindTheObjectFacingIt) {
  const RobotProfile profile = testing::hrp2kai_like();
  expect_stance_o(stance_pose(kObject, kBobbin, motion(ObjectMotion::straight, 0.3), {}, profile), kObject,
                  {-0.95, 0.0, 0.0});
  // A backward push: from the other side, pushing towards the object's back.
  expect_stance_o(stance_pose(kObject, kBobbin, motion(ObjectMotion::straight, -0.3), {}, profile), kObject,
                  {0.95, 0.0, kPi});
  // HRP-5P-like stands further away (paper VI-D).
  expect_stance_o(stance_pose(kObject, kBobbin, motion(ObjectMotion::straight, 0.3), {}, testing::hrp5p_like()),
                  kObject, {-1.1, 0.0, 0.0});
}

TEST(Stance, BeforeATurnTheRobotStandsBesideTheObjectOnItsOwnSide) {
  const RobotProfile profile = testing::hrp5p_like();
  // The same clearance to the object as behind it: 1.1 - 0.665 m beyond the rims' faces.
  const double axle_offset_m = 0.2 + 1.1 - 0.665;
  const Pose2 from_left = compose(kObject, {-1.0, 1.5, 0.0});
  const Pose2 from_right = compose(kObject, {-1.0, -1.5, 0.0});
  for (const ObjectMotion turn : {ObjectMotion::turn_facing, ObjectMotion::turn_align}) {
    expect_stance_o(stance_pose(kObject, kBobbin, motion(turn, 0.2), from_left, profile), kObject,
                    {0.0, axle_offset_m, -0.5 * kPi});
    expect_stance_o(stance_pose(kObject, kBobbin, motion(turn, -0.2), from_right, profile), kObject,
                    {0.0, -axle_offset_m, 0.5 * kPi});
  }
}

TEST(Stance, AProfileThatSideStepsBeforeTurningStandsOneSideStepFurther) {
  const RobotProfile profile = testing::hrp2kai_like();
  const double axle_offset_m = 0.2 + 0.95 - 0.665;
  const Pose2 from_left = compose(kObject, {-1.0, 1.5, 0.0});
  expect_stance_o(stance_pose(kObject, kBobbin, motion(ObjectMotion::turn_facing, 0.2), from_left, profile), kObject,
                  {0.2, axle_offset_m, -0.5 * kPi});
}

TEST(Stance, RejectsAStanceInsideTheObject) {
  RobotProfile profile = testing::hrp2kai_like();
  profile.stance_distance_m = 0.6;
  try {
    stance_pose(kObject, kBobbin, motion(ObjectMotion::turn_facing, 0.2), {}, profile);
    FAIL() << "expected vkloco::Error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("stance_distance_m"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace vkloco::control
