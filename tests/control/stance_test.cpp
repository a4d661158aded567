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
                  {-0.85, 0.0, 0.0});
  // A backward push: from the other side, pushing towards the object's back.
  expect_stance_o(stance_pose(kObject, kBobbin, motion(ObjectMotion::straight, -0.3), {}, profile), kObject,
                  {0.85, 0.0, kPi});
  // HRP-5P-like stands further away (paper VI-D).
  expect_stance_o(stance_pose(kObject, kBobbin, motion(ObjectMotion::straight, 0.3), {}, testing::hrp5p_like()),
                  kObject, {-1.0, 0.0, 0.0});
}

TEST(Stance, AProfileThatTurnsWithoutSideSteppingTurnsFromTheEndOfTheRollingLine) {
  // HRP-5P-like (paper VI-D): it turns the bobbin from where it stands for a push.
  const RobotProfile profile = testing::hrp5p_like();
  const Pose2 from_behind = compose(kObject, {-1.2, 0.3, 0.0});
  const Pose2 from_the_front = compose(kObject, {1.2, -0.3, kPi});
  for (const ObjectMotion turn : {ObjectMotion::turn_facing, ObjectMotion::turn_align}) {
    expect_stance_o(stance_pose(kObject, kBobbin, motion(turn, 0.2), from_behind, profile), kObject, {-1.0, 0.0, 0.0});
    expect_stance_o(stance_pose(kObject, kBobbin, motion(turn, -0.2), from_the_front, profile), kObject,
                    {1.0, 0.0, kPi});
  }
}

TEST(Stance, ATurnIsMadeFromTheOtherPlaceWhenTheRobotsOwnIsTakenByAnObstacle) {
  // A machine 1.3 m ahead of the object (its footprint 0.2 m deep, 1 m wide): HRP-5P-like,
  // in front of the object, would stand 1 m ahead, 0.3 m from the machine, within its body's
  // 0.40 m: it turns the object from behind instead.
  const RobotProfile profile = testing::hrp5p_like();
  const std::vector<FloorObstacle> machine{
      {.name = "machine", .centre = compose(kObject, {1.4, 0.0, 0.0}), .half_length_m = 0.1, .half_width_m = 0.5}};
  const Pose2 from_the_front = compose(kObject, {1.2, -0.3, kPi});
  expect_stance_o(stance_pose(kObject, kBobbin, motion(ObjectMotion::turn_align, 0.2), from_the_front, profile, machine),
                  kObject, {-1.0, 0.0, 0.0});
  // The machine further off (1.6 m): its own place is clear.
  const std::vector<FloorObstacle> farther{
      {.name = "machine", .centre = compose(kObject, {1.6, 0.0, 0.0}), .half_length_m = 0.1, .half_width_m = 0.5}};
  expect_stance_o(stance_pose(kObject, kBobbin, motion(ObjectMotion::turn_align, 0.2), from_the_front, profile, farther),
                  kObject, {1.0, 0.0, kPi});
  // A side-stepping robot takes the other side the same way.
  RobotProfile side = testing::hrp2kai_like();
  side.side_step_m = 0.0;
  const std::vector<FloorObstacle> pillar{
      {.name = "pillar", .centre = compose(kObject, {0.0, 0.85, 0.0}), .half_length_m = 0.2, .half_width_m = 0.2}};
  expect_stance_o(stance_pose(kObject, kBobbin, motion(ObjectMotion::turn_facing, 0.2), compose(kObject, {-1.0, 1.5, 0.0}),
                              side, pillar),
                  kObject, {0.0, -0.55, 0.5 * kPi});
  // A backward push would stand by the machine: the robot pulls it from behind instead,
  // facing it; with both ends taken it stands where the push needs it.
  expect_stance_o(stance_pose(kObject, kBobbin, motion(ObjectMotion::straight, -0.3), {}, profile, machine), kObject,
                  {-1.0, 0.0, 0.0});
  std::vector<FloorObstacle> both = machine;
  both.push_back({.name = "pillar", .centre = compose(kObject, {-1.2, 0.0, 0.0}), .half_length_m = 0.2, .half_width_m = 0.2});
  expect_stance_o(stance_pose(kObject, kBobbin, motion(ObjectMotion::straight, -0.3), {}, profile, both), kObject,
                  {1.0, 0.0, kPi});
}

TEST(Obstacles, APillarInTheWayIsPassedByItsCornersAndTheGoalMachineIsNot) {
  const FloorObstacle pillar{.name = "pillar", .centre = {2.0, 0.05, 0.0}, .half_length_m = 0.2, .half_width_m = 0.2};
  const Eigen::Vector2d from(0.0, 0.0), to(4.0, 0.0);
  EXPECT_FALSE(segment_clear(from, to, 0.5, {pillar}));
  const std::vector<Eigen::Vector2d> through = detour_points(from, to, 0.5, {pillar});
  ASSERT_FALSE(through.empty());
  Eigen::Vector2d at = from;
  for (const Eigen::Vector2d& point : through) {
    EXPECT_TRUE(segment_clear(at, point, 0.5, {pillar}));
    at = point;
  }
  EXPECT_TRUE(segment_clear(at, to, 0.5, {pillar}));
  // The shorter way round: the pillar sits a little to the left, so the way goes right.
  EXPECT_LT(through.front().y(), 0.0);
  // A clear way needs no detour; the machine the object goes into is no obstacle to it.
  EXPECT_TRUE(detour_points(from, {0.0, 4.0}, 0.5, {pillar}).empty());
  FloorObstacle machine = pillar;
  machine.goal_machine = true;
  EXPECT_TRUE(detour_points(from, to, 0.5, {machine}).empty());
}

TEST(Obstacles, DistanceToARotatedRectangle) {
  const FloorObstacle box{.name = "box", .centre = {1.0, 1.0, 0.5 * kPi}, .half_length_m = 0.5, .half_width_m = 0.2};
  EXPECT_NEAR(distance_to(box, {1.0, 1.0}), 0.0, 1e-12);
  EXPECT_NEAR(distance_to(box, {1.5, 1.0}), 0.3, 1e-12);   // across its width (along the map's x)
  EXPECT_NEAR(distance_to(box, {1.0, 2.0}), 0.5, 1e-12);   // beyond its length's end
  EXPECT_NEAR(distance_to(box, {1.5, 2.0}), std::hypot(0.3, 0.5), 1e-12);
  EXPECT_TRUE(disc_clear({1.5, 1.0}, 0.29, {box}));
  EXPECT_FALSE(disc_clear({1.5, 1.0}, 0.31, {box}));
}

TEST(Stance, BeforeATurnASideSteppingRobotStandsBesideTheObjectOnItsOwnSide) {
  RobotProfile profile = testing::hrp2kai_like();
  profile.side_step_m = 0.0;  // the side step itself is the next test's
  // Beyond the rims' faces by the body's 0.35 m radius, more than the 0.85 - 0.665 m gap
  // to the tread behind it.
  const double axle_offset_m = 0.2 + 0.35;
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
  const double axle_offset_m = 0.2 + 0.35;
  const Pose2 from_left = compose(kObject, {-1.0, 1.5, 0.0});
  expect_stance_o(stance_pose(kObject, kBobbin, motion(ObjectMotion::turn_facing, 0.2), from_left, profile), kObject,
                  {0.30, axle_offset_m, -0.5 * kPi});
}

// Whether the walk from `from` through `through` to `to` (map) stays out of the object's
// footprint grown by the clearance, sampled every centimetre.
bool walk_stays_clear(const Pose2& object, const Pose2& from, const std::vector<Eigen::Vector2d>& through,
                      const Pose2& to, double half_length_m, double half_width_m) {
  std::vector<Eigen::Vector2d> points{from.position()};
  points.insert(points.end(), through.begin(), through.end());
  points.push_back(to.position());
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const int samples = static_cast<int>((points[i + 1] - points[i]).norm() / 0.01) + 1;
    for (int k = 0; k <= samples; ++k) {
      const Eigen::Vector2d p = points[i] + (points[i + 1] - points[i]) * (static_cast<double>(k) / samples);
      const Pose2 p_o = relative(object, {p.x(), p.y(), 0.0});
      if (std::abs(p_o.x_m) < half_length_m && std::abs(p_o.y_m) < half_width_m) return false;
    }
  }
  return true;
}

TEST(Stance, TheWalkFromBehindToBesideGoesRoundTheCorner) {
  const RobotProfile profile = testing::hrp2kai_like();
  const Pose2 behind = stance_pose(kObject, kBobbin, motion(ObjectMotion::straight, 0.3), {}, profile);
  const Pose2 beside =
      stance_pose(kObject, kBobbin, motion(ObjectMotion::turn_facing, 0.2), compose(kObject, {0.0, 1.0, 0.0}), profile);
  const std::vector<Eigen::Vector2d> through = stance_approach(kObject, kBobbin, behind, beside, profile);
  ASSERT_EQ(through.size(), 1u);
  const Pose2 corner_o = relative(kObject, {through[0].x(), through[0].y(), 0.0});
  EXPECT_NEAR(corner_o.x_m, -0.85, 1e-12);
  EXPECT_NEAR(corner_o.y_m, 0.2 + 0.35, 1e-12);
  // The straight line would cross the bobbin (1.33 m by 0.40 m); the corner's way keeps to
  // the stances' rectangle (half sides 0.85 m and 0.55 m) up to its 2 cm slack.
  EXPECT_FALSE(walk_stays_clear(kObject, behind, {}, beside, 0.665, 0.2));
  EXPECT_TRUE(walk_stays_clear(kObject, behind, through, beside, 0.83, 0.53));
}

TEST(Stance, TheWalkFromTheFrontToBehindGoesRoundTheRobotsSide) {
  const RobotProfile profile = testing::hrp5p_like();
  const Pose2 front =
      compose(stance_pose(kObject, kBobbin, motion(ObjectMotion::straight, -0.3), {}, profile), {0.0, 0.05, 0.0});
  const Pose2 behind = stance_pose(kObject, kBobbin, motion(ObjectMotion::straight, 0.3), {}, profile);
  const std::vector<Eigen::Vector2d> through = stance_approach(kObject, kBobbin, front, behind, profile);
  ASSERT_EQ(through.size(), 2u);
  // The front stance faces the object's back (-x): 5 cm to its left is the object's -y side.
  for (const Eigen::Vector2d& point : through) {
    EXPECT_NEAR(relative(kObject, {point.x(), point.y(), 0.0}).y_m, -(0.2 + 0.40), 1e-12);
  }
  EXPECT_TRUE(walk_stays_clear(kObject, front, through, behind, 0.98, 0.58));
}

TEST(Stance, AClearWalkNeedsNoDetour) {
  const RobotProfile profile = testing::hrp2kai_like();
  const Pose2 behind = stance_pose(kObject, kBobbin, motion(ObjectMotion::straight, 0.3), {}, profile);
  EXPECT_TRUE(stance_approach(kObject, kBobbin, compose(kObject, {-3.0, 0.5, 0.0}), behind, profile).empty());
  // Along the ring's side, from one corner's neighbourhood to the beside stance.
  const Pose2 beside =
      stance_pose(kObject, kBobbin, motion(ObjectMotion::turn_facing, 0.2), compose(kObject, {0.0, 1.0, 0.0}), profile);
  EXPECT_TRUE(stance_approach(kObject, kBobbin, compose(kObject, {-0.85, 0.55, 0.0}), beside, profile).empty());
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
