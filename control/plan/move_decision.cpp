#include "vkloco/control/move_decision.hpp"

#include <algorithm>
#include <cmath>

namespace vkloco::control {
namespace {

constexpr double kPi = std::numbers::pi;

// The same line's two directions are one: (-pi, pi] into [-pi/2, pi/2].
double fold_half_turn(double angle_rad) {
  if (angle_rad > 0.5 * kPi) return angle_rad - kPi;
  if (angle_rad < -0.5 * kPi) return angle_rad + kPi;
  return angle_rad;
}

MoveDecision straight(double distance_m, const MoveErrors& errors) {
  return {ObjectMotion::straight, distance_m, 0.0, errors};
}

MoveDecision turn(ObjectMotion motion, double angle_rad, const MoveErrors& errors) {
  return {motion, 0.0, angle_rad, errors};
}

}  // namespace

std::string_view to_string(ObjectMotion motion) {
  switch (motion) {
    case ObjectMotion::straight: return "StraightObject";
    case ObjectMotion::turn_facing: return "TurnObjectFacing";
    case ObjectMotion::turn_align: return "TurnObjectAlign";
    case ObjectMotion::reached: return "Reached";
  }
  return "unknown";
}

MoveErrors move_errors(const Pose2& object, const MoveTarget& target, bool align_modulo_pi) {
  const Pose2 target_o = relative(object, target.pose);
  MoveErrors errors;
  errors.distance_m = std::hypot(target_o.x_m, target_o.y_m);
  errors.along_m = target_o.x_m;
  errors.lateral_m = target_o.y_m;
  errors.facing_rad = fold_half_turn(std::atan2(target_o.y_m, target_o.x_m));
  errors.align_rad = align_modulo_pi ? fold_half_turn(target_o.yaw_rad) : target_o.yaw_rad;
  return errors;
}

MoveDecision decide_object_motion(const Pose2& object, const MoveTarget& target, std::optional<ObjectMotion> previous,
                                  const MoveThresholds& thresholds) {
  const MoveErrors errors = move_errors(object, target, thresholds.align_modulo_pi);
  // The pairs' gap is the hysteresis band: a motion goes on up to the "same type"
  // threshold, and another one starts only within the "differs" one.
  const double band_m = thresholds.same_distance_m - thresholds.change_distance_m;
  const double band_rad = thresholds.same_angle_rad - thresholds.change_angle_rad;
  const double angle_entry_rad = std::min(thresholds.change_angle_rad, target.tolerance_rad);
  const double reach_entry_m =
      std::min(target.align_required ? thresholds.change_distance_m : thresholds.same_distance_m, target.tolerance_m);

  const bool was_at_waypoint = previous == ObjectMotion::turn_align || previous == ObjectMotion::reached;
  const double reach_m = was_at_waypoint ? reach_entry_m + band_m : reach_entry_m;
  if (errors.distance_m <= reach_m) {
    if (!target.align_required) return turn(ObjectMotion::reached, 0.0, errors);
    const double align_limit_rad = previous == ObjectMotion::reached ? angle_entry_rad + band_rad : angle_entry_rad;
    if (std::abs(errors.align_rad) <= align_limit_rad) return turn(ObjectMotion::reached, 0.0, errors);
    return turn(ObjectMotion::turn_align, errors.align_rad, errors);
  }
  const double facing_limit_rad = previous == ObjectMotion::straight ? angle_entry_rad + band_rad : angle_entry_rad;
  if (std::abs(errors.facing_rad) <= facing_limit_rad) return straight(errors.along_m, errors);
  // Close to the waypoint a large facing angle can be a small lateral offset: a push to the
  // waypoint's foot on the rolling line then ends within reach, and turning there (in a
  // machine's slot, between its guides) would only add an align error.
  // Half the threshold: beyond the threshold the push is then at least 0.87 of it long, never
  // a push of nothing that ends where it began, and it has room to end long or short.
  if (std::abs(errors.lateral_m) <= 0.5 * reach_entry_m) return straight(errors.along_m, errors);
  return turn(ObjectMotion::turn_facing, errors.facing_rad, errors);
}

}  // namespace vkloco::control
