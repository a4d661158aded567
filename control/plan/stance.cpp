#include "vkloco/control/stance.hpp"

#include <cassert>
#include <numbers>
#include <string>

#include "vkloco/error.hpp"

namespace vkloco::control {
namespace {

constexpr double kPi = std::numbers::pi;

// The robot's clearance to the object's tread when it stands behind it to push.
double clearance_m(const SpokedObject& shape, const RobotProfile& profile) {
  const double clearance_m = profile.stance_distance_m - shape.rolling_radius_m;
  if (!(clearance_m > 0.0)) {
    throw Error("robot profile '" + profile.name + "': stance_distance_m (" +
                std::to_string(profile.stance_distance_m) + ") must exceed the object's rolling radius (" +
                std::to_string(shape.rolling_radius_m) + ")");
  }
  return clearance_m;
}

Pose2 behind(const Pose2& object, double push_m, const RobotProfile& profile) {
  const double push_sign = push_m >= 0.0 ? 1.0 : -1.0;
  return compose(object, {-push_sign * profile.stance_distance_m, 0.0, push_m >= 0.0 ? 0.0 : kPi});
}

Pose2 beside(const Pose2& object, const SpokedObject& shape, const Pose2& robot_base, const RobotProfile& profile) {
  const double side_sign = relative(object, robot_base).y_m >= 0.0 ? 1.0 : -1.0;
  const double axle_offset_m = 0.5 * shape.width_m + clearance_m(shape, profile);
  const double along_m = profile.side_step_before_turn ? profile.side_step_m : 0.0;
  return compose(object, {along_m, side_sign * axle_offset_m, -side_sign * 0.5 * kPi});
}

}  // namespace

Pose2 stance_pose(const Pose2& object, const SpokedObject& shape, const MoveDecision& decision, const Pose2& robot_base,
                  const RobotProfile& profile) {
  assert(decision.motion != ObjectMotion::reached && "a reached waypoint needs no stance");
  if (decision.motion == ObjectMotion::straight) return behind(object, decision.distance_m, profile);
  return beside(object, shape, robot_base, profile);
}

}  // namespace vkloco::control
