#pragma once
// What the controller sees and what it says (DESIGN.md, "Layout"): perception gives it a
// small Estimates struct, the robot's own sensors a RobotFeedback, and it answers with a
// Command. The same controller drives the simulated world (vkloco::sim) or, one day, a
// real robot bridge; it never sees the world's ground truth.

#include <Eigen/Geometry>
#include <array>
#include <string_view>
#include <vector>

#include "vkloco/control/pose2.hpp"

namespace vkloco::control {

// How far an estimate may be acted on. good: the data support it. degraded: the data
// support it only partly (too few inliers, a weakly constrained direction): the robot may
// look on, but no action starts or continues on it. lost: no usable estimate.
enum class Quality { good, degraded, lost };

// "good", "degraded" or "lost".
std::string_view to_string(Quality quality);

// Perception's output at one camera tick, everything in the enriched map's frame.
struct Estimates {
  double time_s = 0.0;
  // The robot's base on the floor, from the SLAM's camera pose and the robot's head
  // kinematics (RobotProfile: camera height and pitch).
  Pose2 base;
  Quality localization = Quality::lost;
  // The manipulated object: w_T_c * c_T_o with its rolling axis kept horizontal, and its
  // footprint (its origin on the floor, the yaw of its x axis).
  Eigen::Isometry3d map_T_object = Eigen::Isometry3d::Identity();
  Pose2 object;
  Quality object_quality = Quality::lost;
};

// A hand or a foot: left or right.
enum class Side { left, right };

// One foot placement of a footstep plan, in the map's frame: the foot's sole centre and
// heading, and how long the step (swing and double support) takes.
struct Footstep {
  Side side = Side::left;
  Pose2 foot;
  double duration_s = 0.0;
};

// The robot's proprioception and force sensing at one tick: what a real robot knows of
// itself without any camera.
struct RobotFeedback {
  double time_s = 0.0;
  // Steps of the current plan still to be made (0: standing).
  int steps_left = 0;
  // Each hand (left, right) closed on the object, as its wrist force sensor says.
  std::array<bool, 2> holding{false, false};
  // The base's pose by the legs' odometry, in its own frame (the start's pose is the
  // origin): smooth and always there, but drifting, and blind to a foot slipping.
  Pose2 odometry;
};

// The controller's command at one tick.
struct Command {
  // Replace the footstep plan by `footsteps` (empty: stop after the current step, standing).
  bool replan = false;
  std::vector<Footstep> footsteps;
  // Close the hands on the object at these points of the object's frame (left, right),
  // or open them. A hand closes only within the robot's reach of its point.
  bool close_hands = false;
  std::array<Eigen::Vector3d, 2> grasp_points_o{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  // While both hands hold the object: the motion the arms impose on it (their impedance
  // tracks it within the robot's force limits), along the object's floor heading (its x
  // axis) and about the vertical through its floor contact. Zero: hold it still.
  double object_speed_mps = 0.0;
  double object_yaw_rate_radps = 0.0;
};

}  // namespace vkloco::control
