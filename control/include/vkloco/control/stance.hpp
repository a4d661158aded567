#pragma once
// WalkRelative's goal (paper III-B): where the robot stands relative to the object for the
// pair (object, next motion). The robot walks there with a footstep plan
// (vkloco/control/footsteps.hpp) re-planned from each new estimate of the object.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "vkloco/control/grasp.hpp"
#include "vkloco/control/move_decision.hpp"
#include "vkloco/control/obstacles.hpp"
#include "vkloco/control/pose2.hpp"
#include "vkloco/control/robot_profile.hpp"

namespace vkloco::control {

// The robot's base pose for the next motion of `object` (its floor pose, heading = its
// rolling direction), facing the object:
// - StraightObject: on the rolling line, stance_distance_m from the axle on the side
//   opposite to the push (behind it for a forward push, in front of it for a backward
//   one), so the push goes away from the robot.
// - TurnObjectFacing / TurnObjectAlign, for a profile with side_step_before_turn
//   (HRP-2KAI-like, paper VI-D: it walks to the object's lateral side before turning it,
//   lacking HRP-5P's waist DoF and power): beside it, on the axle's line, on the side of
//   `robot_base`, beyond the half width by the same gap as behind it to the tread
//   (stance_distance_m - rolling_radius_m) or by body_radius_m, whichever is larger (the
//   rims' faces are flat up to the top, where the tread curves away), and one side step
//   (side_step_m) further along the robot's own lateral axis, towards the object's
//   heading. For a profile without (HRP-5P-like, which "does not have to walk on the
//   lateral side before initiating the action"): where it stands for a push, at the end of
//   the rolling line nearer to `robot_base`.
// `decision` is MoveObject's next motion; Reached needs no stance and is a programming
// error. A turn's stance has two places (either end of the rolling line, either side):
// the one on the robot's side is taken unless the body (body_radius_m and 5 cm) would
// stand on one of `obstacles` there (a machine's footprint, a pillar) and the other is
// clear. A push stands behind the object; when that is taken and the other end is clear,
// it is a pull from there (the robot facing the object, walking backwards as it follows).
Pose2 stance_pose(const Pose2& object, const SpokedObject& shape, const MoveDecision& decision, const Pose2& robot_base,
                  const RobotProfile& profile, const std::vector<FloorObstacle>& obstacles = {});

// Where the robot stands to hold an object by its grips (a wheelbarrow), for any motion:
// on its centre line behind the grips' middle by 0.6 of the reach (arms bent forward),
// facing its heading.
Pose2 grip_stance(const Pose2& object, const std::array<Eigen::Vector3d, 2>& grips_o, const RobotProfile& profile);

// The points to walk through from `robot_base` to `stance` without crossing the object:
// the stances lie on a rectangle around it (stance_distance_m ahead and behind, the half
// width plus the clearance to each side, all in the object's frame), and a walk whose
// straight line would cut into that rectangle goes round it through one or two of its
// corners instead, the shorter way. Empty when the straight line is clear, and when the
// robot already stands inside the rectangle (it walks straight out). Positions in the map,
// for plan_footsteps(base, through_m, goal, ...).
std::vector<Eigen::Vector2d> stance_approach(const Pose2& object, const SpokedObject& shape, const Pose2& robot_base,
                                             const Pose2& stance, const RobotProfile& profile);

}  // namespace vkloco::control
