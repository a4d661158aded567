#include "vkloco/control/move_decision.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

namespace vkloco::control {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// A waypoint 2 m from the origin in direction `bearing_rad`, heading along that direction.
MoveTarget waypoint_at(double bearing_rad, double distance_m = 2.0, bool align_required = false) {
  MoveTarget target;
  target.pose = {distance_m * std::cos(bearing_rad), distance_m * std::sin(bearing_rad), bearing_rad};
  target.align_required = align_required;
  return target;
}

// The object at the origin, heading along +x.
const Pose2 kObject{0.0, 0.0, 0.0};

TEST(MoveDecision, AStraightPushStartsWithinTheChangeAngleOnly) {
  const MoveDecision facing = decide_object_motion(kObject, waypoint_at(7.0 * kDeg), std::nullopt);
  EXPECT_EQ(facing.motion, ObjectMotion::straight);
  EXPECT_NEAR(facing.distance_m, 2.0 * std::cos(7.0 * kDeg), 1e-12);
  for (const std::optional<ObjectMotion> previous :
       {std::optional<ObjectMotion>{}, std::optional{ObjectMotion::turn_facing}}) {
    const MoveDecision turning = decide_object_motion(kObject, waypoint_at(8.0 * kDeg), previous);
    EXPECT_EQ(turning.motion, ObjectMotion::turn_facing);
    EXPECT_NEAR(turning.angle_rad, 8.0 * kDeg, 1e-12);
  }
}

TEST(MoveDecision, AStraightPushGoesOnUpToTheSameTypeAngle) {
  EXPECT_EQ(decide_object_motion(kObject, waypoint_at(9.5 * kDeg), ObjectMotion::straight).motion,
            ObjectMotion::straight);
  const MoveDecision off = decide_object_motion(kObject, waypoint_at(-10.5 * kDeg), ObjectMotion::straight);
  EXPECT_EQ(off.motion, ObjectMotion::turn_facing);
  EXPECT_NEAR(off.angle_rad, -10.5 * kDeg, 1e-12);
}

TEST(MoveDecision, FacingIsModuloPiSoTheObjectRollsBackwards) {
  // The waypoint 3 deg off the object's back: a backward push, no half turn.
  const MoveDecision back = decide_object_motion(kObject, waypoint_at(kPi - 3.0 * kDeg), std::nullopt);
  EXPECT_EQ(back.motion, ObjectMotion::straight);
  EXPECT_NEAR(back.distance_m, -2.0 * std::cos(3.0 * kDeg), 1e-12);
  EXPECT_NEAR(back.errors.facing_rad, -3.0 * kDeg, 1e-12);
  // 30 deg off the back to the right: turn the back towards it, 30 deg clockwise.
  const MoveDecision turn = decide_object_motion(kObject, waypoint_at(-kPi + 30.0 * kDeg), std::nullopt);
  EXPECT_EQ(turn.motion, ObjectMotion::turn_facing);
  EXPECT_NEAR(turn.angle_rad, 30.0 * kDeg, 1e-12);
  // Beside it: a quarter turn either way; never more.
  EXPECT_LE(std::abs(decide_object_motion(kObject, waypoint_at(0.5 * kPi + 1e-3), std::nullopt).angle_rad), 0.5 * kPi);
}

TEST(MoveDecision, APassThroughWaypointIsReachedAtTheSameTypeDistance) {
  EXPECT_EQ(decide_object_motion(kObject, waypoint_at(0.0, 0.11), ObjectMotion::straight).motion,
            ObjectMotion::reached);
  EXPECT_EQ(decide_object_motion(kObject, waypoint_at(0.0, 0.13), ObjectMotion::straight).motion,
            ObjectMotion::straight);
}

TEST(MoveDecision, AWaypointWithAnAlignTurnIsReachedAtTheChangeDistanceThenAligned) {
  MoveTarget target = waypoint_at(0.0, 0.10, true);
  EXPECT_EQ(decide_object_motion(kObject, target, ObjectMotion::straight).motion, ObjectMotion::straight);
  target = waypoint_at(0.0, 0.075, true);
  target.pose.yaw_rad = 20.0 * kDeg;
  const MoveDecision align = decide_object_motion(kObject, target, ObjectMotion::straight);
  EXPECT_EQ(align.motion, ObjectMotion::turn_align);
  EXPECT_NEAR(align.angle_rad, 20.0 * kDeg, 1e-12);
  target.pose.yaw_rad = 7.0 * kDeg;
  EXPECT_EQ(decide_object_motion(kObject, target, ObjectMotion::turn_align).motion, ObjectMotion::reached);
  target.pose.yaw_rad = 8.0 * kDeg;
  EXPECT_EQ(decide_object_motion(kObject, target, ObjectMotion::turn_align).motion, ObjectMotion::turn_align);
  // Once aligned it stays so up to the same type angle; reached up to the same type distance.
  EXPECT_EQ(decide_object_motion(kObject, target, ObjectMotion::reached).motion, ObjectMotion::reached);
  target = waypoint_at(0.0, 0.11, true);
  EXPECT_EQ(decide_object_motion(kObject, target, ObjectMotion::turn_align).motion, ObjectMotion::reached);
  target = waypoint_at(0.0, 0.13, true);
  EXPECT_EQ(decide_object_motion(kObject, target, ObjectMotion::turn_align).motion, ObjectMotion::straight);
}

TEST(MoveDecision, NearTheWaypointOnlyTheAlignmentCounts) {
  // 6 cm away, straight to the object's left: the facing angle is 90 deg, but that vector
  // is noise at this range; the heading is what matters.
  MoveTarget target = waypoint_at(0.5 * kPi, 0.06, true);
  target.pose.yaw_rad = 2.0 * kDeg;
  EXPECT_EQ(decide_object_motion(kObject, target, ObjectMotion::straight).motion, ObjectMotion::reached);
  target.pose.yaw_rad = -12.0 * kDeg;
  const MoveDecision align = decide_object_motion(kObject, target, ObjectMotion::turn_facing);
  EXPECT_EQ(align.motion, ObjectMotion::turn_align);
  EXPECT_NEAR(align.angle_rad, -12.0 * kDeg, 1e-12);
}

TEST(MoveDecision, ASmallLateralOffsetNearTheWaypointIsPushedNotTurned) {
  // 9 cm short of the insertion, 2 cm to the side: a 12.5 deg facing angle, but the push to
  // the waypoint's foot ends 2 cm from it, within the insertion's 5 cm.
  MoveTarget insertion = waypoint_at(0.0, 0.0, true);
  insertion.tolerance_m = 0.05;
  insertion.tolerance_rad = 4.4 * kDeg;
  const Pose2 object{-0.09, 0.02, 0.0};
  const MoveDecision push = decide_object_motion(object, insertion, std::nullopt);
  EXPECT_EQ(push.motion, ObjectMotion::straight);
  EXPECT_NEAR(push.distance_m, 0.09, 1e-12);
  // 3 cm to the side (over half the tolerance) the object turns to face.
  const MoveDecision turn = decide_object_motion(Pose2{-0.09, 0.03, 0.0}, insertion, std::nullopt);
  EXPECT_EQ(turn.motion, ObjectMotion::turn_facing);
}

TEST(MoveDecision, AlignIsModuloPiForASymmetricObjectOnly) {
  MoveTarget target = waypoint_at(0.0, 0.05, true);
  target.pose.yaw_rad = kPi - 3.0 * kDeg;
  const MoveDecision symmetric = decide_object_motion(kObject, target, ObjectMotion::turn_align);
  EXPECT_EQ(symmetric.motion, ObjectMotion::reached);
  EXPECT_NEAR(symmetric.errors.align_rad, -3.0 * kDeg, 1e-12);
  MoveThresholds with_a_front;
  with_a_front.align_modulo_pi = false;
  const MoveDecision fronted = decide_object_motion(kObject, target, ObjectMotion::turn_align, with_a_front);
  EXPECT_EQ(fronted.motion, ObjectMotion::turn_align);
  EXPECT_NEAR(fronted.angle_rad, kPi - 3.0 * kDeg, 1e-12);
}

TEST(MoveDecision, AWaypointsToleranceTightensTheThresholdsNeverLoosens) {
  // The insertion: 5 cm / 4.4 deg (assets/waypoints/unwinder.json).
  MoveTarget insertion = waypoint_at(0.0, 0.07, true);
  insertion.tolerance_m = 0.05;
  insertion.tolerance_rad = 4.4 * kDeg;
  EXPECT_EQ(decide_object_motion(kObject, insertion, ObjectMotion::straight).motion, ObjectMotion::straight);
  insertion = waypoint_at(0.0, 0.045, true);
  insertion.tolerance_m = 0.05;
  insertion.tolerance_rad = 4.4 * kDeg;
  insertion.pose.yaw_rad = 5.0 * kDeg;
  EXPECT_EQ(decide_object_motion(kObject, insertion, ObjectMotion::straight).motion, ObjectMotion::turn_align);
  insertion.pose.yaw_rad = 4.0 * kDeg;
  EXPECT_EQ(decide_object_motion(kObject, insertion, ObjectMotion::turn_align).motion, ObjectMotion::reached);
  // Facing the insertion from afar needs 4.4 deg too.
  MoveTarget far = waypoint_at(5.0 * kDeg, 1.0, true);
  far.tolerance_rad = 4.4 * kDeg;
  EXPECT_EQ(decide_object_motion(kObject, far, std::nullopt).motion, ObjectMotion::turn_facing);

  MoveTarget loose = waypoint_at(9.0 * kDeg, 1.0, true);
  loose.tolerance_m = 0.5;
  loose.tolerance_rad = 30.0 * kDeg;
  EXPECT_EQ(decide_object_motion(kObject, loose, std::nullopt).motion, ObjectMotion::turn_facing);
}

TEST(MoveDecision, ReportsTheLateralError) {
  MoveTarget target;
  target.pose = {2.0, 0.3, 0.0};
  const MoveErrors errors = move_errors({0.5, 0.5, 0.5 * kPi}, target);
  // Heading +y from (0.5, 0.5): the waypoint is 1.5 m to the right of the rolling line,
  // 0.2 m behind the object.
  EXPECT_NEAR(errors.lateral_m, -1.5, 1e-12);
  EXPECT_NEAR(errors.along_m, -0.2, 1e-12);
  EXPECT_NEAR(errors.distance_m, std::hypot(1.5, 0.2), 1e-12);
}

// The object's estimate jittered by +-1 cm in x and y and +-1 deg in heading around a
// true pose, decided tick after tick with the previous decision fed back: the motion may
// change once (the threshold is crossed), never back and forth.
int motion_changes(const Pose2& object, const MoveTarget& target, ObjectMotion first, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> position_noise(-0.01, 0.01);
  std::uniform_real_distribution<double> angle_noise(-kDeg, kDeg);
  ObjectMotion previous = first;
  int changes = 0;
  for (int tick = 0; tick < 2000; ++tick) {
    const Pose2 estimate{object.x_m + position_noise(random), object.y_m + position_noise(random),
                         object.yaw_rad + angle_noise(random)};
    const ObjectMotion motion = decide_object_motion(estimate, target, previous).motion;
    changes += motion != previous ? 1 : 0;
    previous = motion;
  }
  return changes;
}

TEST(MoveDecision, JitterAroundEachThresholdDoesNotChatter) {
  struct Case {
    const char* name;
    Pose2 object;
    MoveTarget target;
    std::vector<ObjectMotion> firsts;
  };
  const MoveTarget pass_through = waypoint_at(0.0, 0.0);
  const MoveTarget with_align = waypoint_at(0.0, 0.0, true);
  MoveTarget insertion = with_align;
  insertion.tolerance_m = 0.05;
  insertion.tolerance_rad = 4.4 * kDeg;
  // The waypoint at the origin heading +x; the object placed so that the quantity in
  // question sits on the threshold, far from the others.
  const auto facing_at = [](double angle_rad) {
    return Pose2{-3.0 * std::cos(angle_rad), -3.0 * std::sin(angle_rad), 0.0};
  };
  // Facing the waypoint straight ahead, `distance_m` from it, its heading `yaw_rad` off.
  const auto aligned_at = [](double distance_m, double yaw_rad) {
    return Pose2{-distance_m * std::cos(yaw_rad), -distance_m * std::sin(yaw_rad), yaw_rad};
  };
  const std::vector<Case> cases = {
      {"facing 7.5 deg", facing_at(7.5 * kDeg), pass_through, {ObjectMotion::turn_facing, ObjectMotion::straight}},
      {"facing 10 deg", facing_at(10.0 * kDeg), pass_through, {ObjectMotion::straight, ObjectMotion::turn_facing}},
      {"facing 4.4 deg", facing_at(4.4 * kDeg), insertion, {ObjectMotion::turn_facing, ObjectMotion::straight}},
      {"pass through 0.12 m", aligned_at(0.12, 0.0), pass_through, {ObjectMotion::straight, ObjectMotion::reached}},
      {"align at 0.08 m",
       aligned_at(0.08, 20.0 * kDeg),
       with_align,
       {ObjectMotion::straight, ObjectMotion::turn_align}},
      {"align held to 0.12 m",
       aligned_at(0.12, 20.0 * kDeg),
       with_align,
       {ObjectMotion::turn_align, ObjectMotion::straight}},
      {"insertion at 0.05 m", aligned_at(0.05, 0.0), insertion, {ObjectMotion::straight, ObjectMotion::reached}},
      {"aligned at 7.5 deg",
       aligned_at(0.0, 7.5 * kDeg),
       with_align,
       {ObjectMotion::turn_align, ObjectMotion::reached}},
      {"aligned held to 10 deg",
       aligned_at(0.0, 10.0 * kDeg),
       with_align,
       {ObjectMotion::reached, ObjectMotion::turn_align}},
      {"inserted at 4.4 deg",
       aligned_at(0.0, 4.4 * kDeg),
       insertion,
       {ObjectMotion::turn_align, ObjectMotion::reached}},
  };
  std::uint64_t seed = 1;
  for (const Case& c : cases) {
    for (const ObjectMotion first : c.firsts) {
      EXPECT_LE(motion_changes(c.object, c.target, first, ++seed), 1) << c.name << " from " << to_string(first);
    }
  }
}

TEST(MoveDecision, WithoutHysteresisTheSameJitterWouldChatter) {
  // The test above can fail: with both pairs equal (no band), jitter on a threshold
  // alternates the motion.
  MoveThresholds no_band;
  no_band.same_angle_rad = no_band.change_angle_rad;
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> angle_noise(-kDeg, kDeg);
  ObjectMotion previous = ObjectMotion::straight;
  int changes = 0;
  for (int tick = 0; tick < 200; ++tick) {
    const Pose2 estimate{-3.0 * std::cos(7.5 * kDeg), -3.0 * std::sin(7.5 * kDeg), angle_noise(random)};
    const ObjectMotion motion = decide_object_motion(estimate, waypoint_at(0.0, 0.0), previous, no_band).motion;
    changes += motion != previous ? 1 : 0;
    previous = motion;
  }
  EXPECT_GT(changes, 10);
}

}  // namespace
}  // namespace vkloco::control
