#include "vkloco/control/grasp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "control/plan_test_profiles.hpp"
#include "vkloco/control/stance.hpp"
#include "vkloco/error.hpp"

namespace vkloco::control {
namespace {

constexpr double kPi = std::numbers::pi;

// The bobbin of assets/models/README.md with `spokes` spokes per rim, its axle 0.665 m
// above the floor, heading `object.yaw_rad` and rolled by `roll_rad` about its axle.
Eigen::Isometry3d bobbin_pose(const Pose2& object, double roll_rad) {
  Eigen::Isometry3d pose = to_isometry(object, 0.665);
  pose.rotate(Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitY()));
  return pose;
}

SpokedObject bobbin(int spokes) {
  SpokedObject shape;
  shape.spoke_count = spokes;
  return shape;
}

// The angle from the point to the nearest spoke, in the rim's plane.
double angle_to_nearest_spoke_rad(const Eigen::Vector3d& point_o, int spokes) {
  const double angle_rad = std::atan2(point_o.z(), point_o.x());
  double nearest_rad = kPi;
  for (int k = 0; k < spokes; ++k) {
    nearest_rad = std::min(nearest_rad, std::abs(wrap_angle(angle_rad - 2.0 * kPi * k / spokes)));
  }
  return nearest_rad;
}

// The gap middle nearest the shoulder among all gaps of one rim (a brute-force twin of
// plan_grasp's choice).
int nearest_gap_by_search(const SpokedObject& shape, const Eigen::Isometry3d& map_T_object,
                          const Eigen::Vector3d& shoulder, int rim_sign) {
  int best = -1;
  double best_m = INFINITY;
  for (int gap = 0; gap < shape.spoke_count; ++gap) {
    const double angle_rad = gap_middle_angle_rad(shape, gap);
    const Eigen::Vector3d point_o(shape.grasp_radius_m() * std::cos(angle_rad), rim_sign * shape.rim_plane_y_m(),
                                  shape.grasp_radius_m() * std::sin(angle_rad));
    const double distance_m = (map_T_object * point_o - shoulder).norm();
    if (distance_m < best_m) {
      best_m = distance_m;
      best = gap;
    }
  }
  return best;
}

MoveDecision push_forward() {
  MoveDecision decision;
  decision.motion = ObjectMotion::straight;
  decision.distance_m = 0.3;
  return decision;
}

MoveDecision turn_by(double angle_rad) {
  MoveDecision decision;
  decision.motion = ObjectMotion::turn_facing;
  decision.angle_rad = angle_rad;
  return decision;
}

TEST(Grasp, BehindTheObjectEachHandTakesTheNearestGapOfItsOwnRimForAnySpokeCountAndRoll) {
  std::mt19937_64 random(10);
  std::uniform_real_distribution<double> roll(-kPi, kPi);
  std::uniform_real_distribution<double> position(-3.0, 3.0);
  for (const RobotProfile& profile : {testing::hrp2kai_like(), testing::hrp5p_like()}) {
    for (int spokes = 2; spokes <= 24; ++spokes) {
      const SpokedObject shape = bobbin(spokes);
      for (int trial = 0; trial < 20; ++trial) {
        const Pose2 object{position(random), position(random), roll(random)};
        const Eigen::Isometry3d map_T_object = bobbin_pose(object, roll(random));
        const Pose2 base = stance_pose(object, shape, push_forward(), {}, profile);
        const GraspTargets targets = plan_grasp(shape, map_T_object, base, profile);
        for (const Side side : {Side::left, Side::right}) {
          const HandGrasp& hand = targets.hand(side);
          SCOPED_TRACE(::testing::Message() << profile.name << " spokes " << spokes << " trial " << trial
                                            << (side == Side::left ? " left" : " right"));
          EXPECT_NEAR(angle_to_nearest_spoke_rad(hand.point_o, spokes), kPi / spokes, 1e-9);
          EXPECT_NEAR(std::hypot(hand.point_o.x(), hand.point_o.z()), 0.665 - 0.025, 1e-12);
          // Facing the object's heading, the robot has the +y rim (the axle's +y end) on its left.
          EXPECT_EQ(hand.rim_sign, side == Side::left ? 1 : -1);
          EXPECT_NEAR(hand.point_o.y(), hand.rim_sign * 0.18, 1e-12);
          const Eigen::Vector3d shoulder = shoulder_position(base, side, profile);
          EXPECT_EQ(hand.gap, nearest_gap_by_search(shape, map_T_object, shoulder, hand.rim_sign));
          const Eigen::Vector3d point = map_T_object * hand.point_o;
          EXPECT_NEAR(hand.shoulder_distance_m, (point - reaching_shoulder(shoulder, point, profile.crouch_m)).norm(),
                      1e-12);
          // With the bobbin's 8 spokes (a gap's middle at most 22.5 deg off the best point)
          // both profiles reach from their stances, whatever the roll: at worst 0.53 m of
          // HRP-2KAI's 0.60 m behind and 0.59 m beside, 0.70 m and 0.56 m of HRP-5P's
          // 0.75 m. Fewer spokes can leave every gap out of reach.
          if (spokes >= 8) {
            EXPECT_TRUE(hand.within_reach) << hand.shoulder_distance_m;
          }
        }
      }
    }
  }
}

TEST(Grasp, BesideTheObjectBothHandsTakeDistinctGapsOfTheNearRim) {
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> roll(-kPi, kPi);
  for (const RobotProfile& profile : {testing::hrp2kai_like(), testing::hrp5p_like()}) {
    for (int spokes = 2; spokes <= 24; ++spokes) {
      const SpokedObject shape = bobbin(spokes);
      for (int trial = 0; trial < 20; ++trial) {
        const Pose2 object{1.0, -0.5, roll(random)};
        const Eigen::Isometry3d map_T_object = bobbin_pose(object, roll(random));
        // The robot comes from the object's right (-y) side.
        const Pose2 robot = compose(object, {0.0, -2.0, 0.0});
        // Beside it, as a robot that walks to the lateral side before a turn stands.
        RobotProfile walking_beside = profile;
        walking_beside.side_step_before_turn = true;
        const Pose2 base = stance_pose(object, shape, turn_by(0.3), robot, walking_beside);
        const GraspTargets targets = plan_grasp(shape, map_T_object, base, profile);
        SCOPED_TRACE(::testing::Message() << profile.name << " spokes " << spokes << " trial " << trial);
        EXPECT_EQ(targets.hand(Side::left).rim_sign, -1);
        EXPECT_EQ(targets.hand(Side::right).rim_sign, -1);
        EXPECT_NE(targets.hand(Side::left).gap, targets.hand(Side::right).gap);
        for (const HandGrasp& hand : targets.hands) {
          EXPECT_NEAR(angle_to_nearest_spoke_rad(hand.point_o, spokes), kPi / spokes, 1e-9);
        }
        if (spokes >= 8) {
          EXPECT_TRUE(targets.within_reach());
        }
      }
    }
  }
}

TEST(Grasp, ARobotOffTheRollingLineStillHoldsOneRimWithEachHand) {
  // 0.35 m to the object's left, both shoulders are beyond the +y rim's plane; facing the
  // tread, the hands still take the rims on their own sides.
  const SpokedObject shape = bobbin(8);
  const Pose2 object{1.0, 2.0, 0.3};
  const RobotProfile profile = testing::hrp5p_like();
  const Pose2 base = compose(object, {-1.0, 0.35, 0.0});
  const GraspTargets targets = plan_grasp(shape, bobbin_pose(object, 0.7), base, profile);
  EXPECT_EQ(targets.hand(Side::left).rim_sign, 1);
  EXPECT_EQ(targets.hand(Side::right).rim_sign, -1);
}

TEST(Grasp, TwoSpokesPointingAtTheShouldersLeaveOnlyGapsOutOfReach) {
  // Two spokes, rolled to point from the axle at the shoulders (0.85 m behind it, 0.635 m
  // above it, 1.06 m away): both gaps' middles are then a quarter turn off the best point,
  // |(1.06, 0.64)| = 1.24 m from the shoulders, beyond a 0.60 m reach.
  const SpokedObject shape = bobbin(2);
  const Pose2 object{0.0, 0.0, 0.0};
  // Standing straight: the distances below are from the standing shoulders.
  RobotProfile profile = testing::hrp2kai_like();
  profile.crouch_m = 0.0;
  const double shoulder_angle_rad = std::atan2(profile.shoulder_height_m - 0.665, -profile.stance_distance_m);
  // A roll by rho about +y turns +x towards -z: spoke 0 points at -rho.
  const Eigen::Isometry3d map_T_object = bobbin_pose(object, -shoulder_angle_rad);
  const Pose2 base = stance_pose(object, shape, push_forward(), {}, profile);
  const GraspTargets targets = plan_grasp(shape, map_T_object, base, profile);
  for (const HandGrasp& hand : targets.hands) {
    const Eigen::Vector3d point_map = map_T_object * hand.point_o;
    const double from_spoke_rad = std::atan2(point_map.z() - 0.665, point_map.x()) - shoulder_angle_rad;
    EXPECT_NEAR(std::abs(wrap_angle(from_spoke_rad)), 0.5 * kPi, 1e-9);
    EXPECT_NEAR(hand.shoulder_distance_m, std::sqrt(0.85 * 0.85 + 0.635 * 0.635 + 0.64 * 0.64 + 0.01 * 0.01), 1e-9);
    EXPECT_FALSE(hand.within_reach);
  }
  EXPECT_FALSE(targets.within_reach());
}

TEST(Grasp, CrouchingLowersTheShoulderTowardsALowPointOnly) {
  const Eigen::Vector3d standing(0.0, 0.2, 1.3);
  EXPECT_TRUE(reaching_shoulder(standing, {0.4, 0.3, 1.1}, 0.35).isApprox(Eigen::Vector3d(0.0, 0.2, 1.1)));
  EXPECT_TRUE(reaching_shoulder(standing, {0.4, 0.3, 0.56}, 0.35).isApprox(Eigen::Vector3d(0.0, 0.2, 0.95)));
  EXPECT_TRUE(reaching_shoulder(standing, {0.4, 0.3, 1.6}, 0.35).isApprox(standing));
}

TEST(Grasp, AWheelbarrowsGripsGoToTheHandOnTheirSideWithinReachCrouching) {
  const std::array<Eigen::Vector3d, 2> grips{Eigen::Vector3d(-0.75, 0.28, 0.56), Eigen::Vector3d(-0.75, -0.28, 0.56)};
  const Pose2 object{1.0, 2.0, 0.5 * kPi};
  const RobotProfile profile = testing::hrp2kai_like();
  const Pose2 base = grip_stance(object, grips, profile);
  for (const bool facing_it : {true, false}) {
    // Turned round, the robot's left hand is nearest the right grip.
    const Pose2 robot = facing_it ? base : compose(base, {0.0, 0.0, kPi});
    const GraspTargets targets = plan_grip_grasp(grips, to_isometry(object), robot, profile);
    EXPECT_TRUE(targets.hand(Side::left).point_o.isApprox(grips[facing_it ? 0 : 1]));
    EXPECT_TRUE(targets.hand(Side::right).point_o.isApprox(grips[facing_it ? 1 : 0]));
  }
  EXPECT_TRUE(plan_grip_grasp(grips, to_isometry(object), base, profile).within_reach());
  // Standing straight, 0.74 m above the grips, its 0.60 m arms do not reach them.
  RobotProfile stiff = profile;
  stiff.crouch_m = 0.0;
  EXPECT_FALSE(plan_grip_grasp(grips, to_isometry(object), base, stiff).within_reach());
}

TEST(Grasp, RejectsFewerThanTwoSpokes) {
  const RobotProfile profile = testing::hrp2kai_like();
  try {
    plan_grasp(bobbin(1), bobbin_pose({}, 0.0), {-1.0, 0.0, 0.0}, profile);
    FAIL() << "expected vkloco::Error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("spoke_count"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace vkloco::control
