#pragma once
// MoveObject's choice of the next object motion (paper III-B, Fig. 3, and V): push the
// object straight (forward or backward: it rolls both ways), turn it on the spot to face
// the waypoint, turn it to the waypoint's heading once there, or stop: the waypoint is
// reached.
//
// The paper gives two threshold pairs, (Delta_d, Delta_theta) = (0.12 m, 10 deg) when the
// next motion is of the same type as the current one and (0.08 m, 7.5 deg) when it
// differs. Our reading:
// - Facing. A straight push goes on while the facing angle stays within 10 deg (the motion
//   was straight and stays so); a straight push after anything else (a turn, a start at
//   rest) needs 7.5 deg. Between the two the previous motion decides: hysteresis.
// - Reaching. The waypoint counts as reached at 0.12 m when the move after it is of the
//   same type (straight on through an intermediate waypoint) and at 0.08 m when it differs
//   (an align turn, the end of the path). Once reached (previous motion TurnObjectAlign or
//   Reached at this waypoint), it stays reached until the distance grows by the pairs' gap
//   (0.04 m) beyond that: the same hysteresis as for facing. Below the distance threshold
//   the object-to-waypoint vector is estimation noise (paper VI-C2, Fig. 13), so there
//   only the alignment counts.
// - Lateral. Beyond the distance threshold but with the waypoint's lateral offset within
//   half of it, the push to the waypoint's foot on the rolling line ends within reach
//   whatever the facing angle: push straight (at 9 cm a 2 cm offset is a 13 deg facing
//   angle, and a turn there, inside a machine's slot, only adds an align error). Half: the
//   push is then long enough to matter and may end a little long or short.
// - Aligning. The align turn ends at 7.5 deg (the next motion differs: Reached) and, once
//   aligned, the object stays so until it is 2.5 deg (the pairs' gap) further off.
// A waypoint's own tolerance (industry defined: the insertion's 5 cm / 4.4 deg) replaces
// an entry threshold it is below (facing and align for the angle, reaching for the
// distance), never one it is above; the hysteresis bands stay on top of it, so a tight
// tolerance does not make the decision chatter either.

#include <limits>
#include <numbers>
#include <optional>
#include <string_view>

#include "vkloco/control/pose2.hpp"

namespace vkloco::control {

// MoveObject's next motion: push straight, turn to face the waypoint, turn to its
// heading, or none (reached).
enum class ObjectMotion { straight, turn_facing, turn_align, reached };

// "StraightObject", "TurnObjectFacing", "TurnObjectAlign", "Reached" (the paper's names).
std::string_view to_string(ObjectMotion motion);

// The paper's two threshold pairs (section V).
struct MoveThresholds {
  double same_distance_m = 0.12;
  double same_angle_rad = 10.0 * std::numbers::pi / 180.0;
  double change_distance_m = 0.08;
  double change_angle_rad = 7.5 * std::numbers::pi / 180.0;
  // The object looks the same rolled half a turn about the vertical (a bobbin's two rims
  // are alike), so the align angle is taken modulo pi as the facing angle is. False for
  // an object with a front (a wheelbarrow).
  bool align_modulo_pi = true;
};

// The waypoint the object is moved to, with its own tolerances.
struct MoveTarget {
  Pose2 pose;
  double tolerance_m = std::numeric_limits<double>::infinity();
  double tolerance_rad = std::numeric_limits<double>::infinity();
  // The object must take the waypoint's heading there (TurnObjectAlign): the path's last
  // waypoint, a machine's entry. False for a waypoint the push goes straight on through.
  bool align_required = false;
};

// Where the object stands relative to its waypoint (Fig. 3), whatever motion is chosen.
struct MoveErrors {
  double distance_m = 0.0;  // object to waypoint, on the floor
  // Along the rolling line, signed: > 0 when the waypoint is ahead of the heading.
  double along_m = 0.0;
  // Fig. 3's "lateral": the waypoint's distance from the object's rolling line, signed,
  // > 0 to the left of the heading.
  double lateral_m = 0.0;
  // The turn that makes the rolling line point at the waypoint, modulo pi: in [-pi/2, pi/2].
  double facing_rad = 0.0;
  // The turn that gives the object the waypoint's heading (modulo pi when
  // MoveThresholds::align_modulo_pi).
  double align_rad = 0.0;
};

// The next motion and its amount.
struct MoveDecision {
  ObjectMotion motion = ObjectMotion::reached;
  // StraightObject: the signed push to the waypoint's foot on the rolling line (> 0
  // forward, along the heading); TurnObject*: the signed turn (counter-clockwise > 0).
  // Zero when reached. The action clamps it to one grasp's push or turn.
  double distance_m = 0.0;
  double angle_rad = 0.0;
  MoveErrors errors;
};

// The errors of `object` (its floor pose, heading = rolling direction) to `target`.
MoveErrors move_errors(const Pose2& object, const MoveTarget& target, bool align_modulo_pi = true);

// The next motion for the object at `object` towards `target`. `previous`: the motion last
// decided at this waypoint; std::nullopt at a new waypoint with the object at rest, and
// ObjectMotion::straight when the push goes on through the waypoint before it.
MoveDecision decide_object_motion(const Pose2& object, const MoveTarget& target, std::optional<ObjectMotion> previous,
                                  const MoveThresholds& thresholds = {});

}  // namespace vkloco::control
