#pragma once
// Footstep plans for the Walk and WalkRelative actions (paper III-B): from the robot's
// current base pose to a goal pose, re-planned from the current estimate each time the
// controller asks, so a plan is a few dozen poses computed in closed form, never a search.

#include <Eigen/Core>
#include <vector>

#include "vkloco/control/interfaces.hpp"
#include "vkloco/control/pose2.hpp"
#include "vkloco/control/robot_profile.hpp"

namespace vkloco::control {

// How far one foot may land from the other (the stance foot), in the stance foot's frame:
// x along its heading, y towards the landing foot's side. The feet stand step_width apart.
struct StepLimits {
  double forward_m = 0.0;   // landing foot ahead of the stance foot, at most
  double backward_m = 0.0;  // behind it, at most
  double outward_m = 0.0;   // further apart than step_width, at most (a side step)
  double inward_m = 0.0;    // closer than step_width, at most (turning on the spot)
  double turn_rad = 0.0;    // heading change, at most
  double width_m = 0.0;     // the feet's nominal distance, centre to centre
};

// The profile's limits: forward and turn as the profile says; back steps and side steps at
// most half a forward step (humanoids step sideways and backwards about half as far as
// forwards); inward half the free space between the soles standing side by side
// (step_width - foot_width), which turning on the spot by a profile's 15 deg per step
// uses a small part of. Throws vkloco::Error naming the profile's field when one that
// planning needs is not positive, or the soles do not fit side by side.
StepLimits step_limits(const RobotProfile& profile);

// The footstep planner's choices.
struct FootstepOptions {
  // Moves shorter than this are made as side / back steps without turning first.
  double short_move_m = 0.3;
  // Closer than these the goal counts as the current pose: no step at all.
  double position_tolerance_m = 1e-4;
  double angle_tolerance_rad = 1e-4;
};

// Where `side`'s foot stands when the base is at `base`: step_width / 2 to that side.
Pose2 foot_pose(const Pose2& base, Side side, double step_width_m);

// A plan from `base` (the feet assumed side by side under it) to `goal`: turn towards the
// goal, walk straight to it, turn to its heading, in equal steps each within
// step_limits(profile); a move shorter than options.short_move_m is made instead as side /
// back steps (the foot on the moving side leads, the other one closes beside it) and then
// a turn on the spot. Feet alternate (a plan that starts with a turn starts with the foot
// on its side), each at step_width / 2 from the base line, and the plan ends with both
// feet together at the goal. Every step lasts the profile's step_duration_s. Empty when
// the goal is the current pose.
std::vector<Footstep> plan_footsteps(const Pose2& base, const Pose2& goal, const RobotProfile& profile,
                                     const FootstepOptions& options = {});

// The same through intermediate points (in the map, e.g. stance_approach's corners
// around an object): turn towards each one and walk to it, then to the goal and turn to
// its heading, the feet alternating all along and together at the goal. Through no
// point it is the plan above.
std::vector<Footstep> plan_footsteps(const Pose2& base, const std::vector<Eigen::Vector2d>& through_m,
                                     const Pose2& goal, const RobotProfile& profile,
                                     const FootstepOptions& options = {});

// The landing foot in the stance foot's frame, with y mirrored for a right foot so that +y
// always points away from the stance foot (what StepLimits bounds).
Pose2 step_in_stance_frame(const Footstep& stance, const Footstep& landing);
// Whether landing from `stance` respects `limits` (up to 1e-9 for rounding).
bool step_within_limits(const Footstep& stance, const Footstep& landing, const StepLimits& limits);

}  // namespace vkloco::control
