#pragma once
// The paper's task templates as FSM states (section III-B): WalkRelative, GraspObject,
// ReleaseObject and MoveObject, whose decision (StraightObject, TurnObjectFacing,
// TurnObjectAlign or Reached, vkloco/control/move_decision.hpp) and execution are two
// states, plus Walk (to a pose in the map) and LookAtObject (stand, turning on the spot to
// face the object's last estimate when it stays out of sight, until perception supports
// the estimates). No action starts on an estimate that is not good, and when the
// object or the robot's localization is lost or degraded the state stops the robot where
// it is and ends with the output "Lost": the mission's FSM makes it release, look again and
// re-grasp. One exception: a walk to the object's stance under way goes on through a
// degraded (not a lost) estimate of the object, towards the stance as the last good one
// placed it (walking past the object, the camera sees it at the edge of its view).
//
// The states share an ActionContext (the robot, the object, the waypoints in the map, the
// progress and the counts): register_actions() registers them in a StateFactory bound to
// one context, which must outlive the FSM.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vkloco/control/action_feed.hpp"
#include "vkloco/control/fsm.hpp"
#include "vkloco/control/grasp.hpp"
#include "vkloco/control/move_decision.hpp"
#include "vkloco/control/obstacles.hpp"
#include "vkloco/control/robot_profile.hpp"

namespace vkloco::control {

// A waypoint the object is moved to, by name.
struct NamedTarget {
  std::string name;
  MoveTarget target;  // in the map
};

// What the action states did during a mission, for its summary.
struct ActionCounts {
  std::map<std::string, int> started;  // by the paper's action name (StraightObject, ...)
  int grasps = 0;
  int regrasps = 0;    // grasps after the first
  int stops_on_lost = 0;  // actions stopped because an estimate was lost or degraded
};

// What the action states share: the robot, how the object is held and moved, the
// waypoints and obstacles, and the mission's progress.
struct ActionContext {
  RobotProfile profile;
  // How the object is held: between its spokes (`object`), or, when `grips_o` is set (a
  // wheelbarrow: left, right, in its frame), by its grips from behind. A turn pivots it about
  // `turn_pivot_o` (its frame, on the floor: a wheelbarrow's wheel contact).
  SpokedObject object;
  std::optional<std::array<Eigen::Vector3d, 2>> grips_o;
  Eigen::Vector2d turn_pivot_o = Eigen::Vector2d::Zero();
  MoveThresholds thresholds;
  std::vector<NamedTarget> waypoints;
  // What stands on the floor, in the map: turns are made from a stance clear of it.
  std::vector<FloorObstacle> obstacles;

  // Progress, written by the states.
  std::size_t waypoint = 0;                     // the one the object is moved to
  std::optional<ObjectMotion> previous_motion;  // decided last at this waypoint
  MoveDecision decision;                        // the motion being made
  Pose2 hold_offset;  // the base in the object's floor frame since the grasp
  std::string moving;  // the motion MoveObject is making ("StraightObject", ...), empty when none
  ActionCounts counts;

  // Interactive programming: the operator's actions (not owned; null for an autonomous
  // mission) and the one being carried out.
  ActionFeed* feed = nullptr;
  std::optional<Action> action;
  // The operator's motion (StraightObject / TurnObject) under way, as the operator gave it,
  // and the object's pose when it began: what is left of it is measured from there, so
  // the object's coasting after a push counts. `continuing`: its rest is queued.
  struct OperatorMotion {
    Action action;
    Pose2 origin;
    bool continuing = false;
  };
  std::optional<OperatorMotion> operator_motion;
};

// Registers "LookAtObject", "Walk", "WalkRelative", "GraspObject", "ReleaseObject",
// "MoveObjectDecision", "MoveObject" and "OperatorAction" in `factory`, bound to `context`.
// A Walk without a "goal" in its configuration walks to the current operator action's.
void register_actions(StateFactory& factory, ActionContext& context);

// The autonomous mission's FSM (paper VI-C2): look, then for each waypoint decide the
// object's next motion, walk to its stance, grasp, move, release, until the last waypoint
// is reached (output "Done"). A loss stops the motion, releases, looks again and decides
// anew; a missed grasp walks to the stance again; an object that stops following the arms
// (blocked) is released and the motion decided anew.
nlohmann::json waypoint_mission_fsm();

// The interactive mission's FSM (paper III-B, VI-C1): look, then carry out the operator's
// actions one after the other (OperatorAction hands them out from ActionContext::feed)
// until there are none left (output "Done"). A motion longer than one grasp's push or turn
// is continued after a re-grasp; one stopped by a loss is released, looked at again and
// continued the same way; one blocked (the object stopped following) is released and
// given up.
nlohmann::json interactive_mission_fsm();

}  // namespace vkloco::control
