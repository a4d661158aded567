#pragma once
// A humanoid as the controller and the simulated world see it: numbers, never code
// (assets/profiles/*.json). The two profiles of the paper (section VI-D) differ in reach,
// push length per StraightObject, a side step before turning, re-grasp time, power and how
// much the support foot slips when turning the object.

#include <filesystem>
#include <string>

namespace vkloco::control {

// A robot profile's numbers, grouped by what they govern.
struct RobotProfile {
  std::string name;

  // Walking.
  double walk_speed_mps = 0.0;       // mean base speed on a straight walk
  double step_length_m = 0.0;        // longest forward step
  double step_width_m = 0.0;         // lateral distance between the feet's centres
  double step_turn_rad = 0.0;        // largest change of heading per step
  double step_duration_s = 0.0;      // one step, swing and double support
  double foot_length_m = 0.0;        // sole, for the collision footprint
  double foot_width_m = 0.0;
  double body_radius_m = 0.0;        // the body's footprint around the base (collisions)

  // Head camera: the depth camera above the base, looking along the base's heading,
  // pitched down; the head sways sideways with each step.
  double camera_height_m = 0.0;
  double camera_forward_m = 0.0;     // ahead of the base
  double camera_pitch_rad = 0.0;     // down from horizontal
  double head_sway_m = 0.0;          // amplitude of the sideways sway while walking

  // Arms and manipulation.
  double reach_m = 0.0;              // from the shoulder to a grasp point, at most
  double shoulder_height_m = 0.0;
  double shoulder_width_m = 0.0;
  // How far the shoulders go down when the robot bends its knees and waist to reach low
  // (a wheelbarrow's grips, a bobbin's lower rim): a grasp point is within reach from the
  // shoulder lowered towards its height by up to this much (reaching_shoulder, grasp.hpp).
  double crouch_m = 0.0;
  double stance_distance_m = 0.0;    // base to the object's axle when standing to manipulate it
  double push_length_m = 0.0;        // object travel per StraightObject (one grasp)
  double turn_per_grasp_rad = 0.0;   // object turn per TurnObject (one grasp)
  bool side_step_before_turn = false;
  double side_step_m = 0.0;          // its length, when it is made
  double regrasp_time_s = 0.0;       // release, move the hands, close them again
  double arm_force_n = 0.0;          // the most the arms push or pull along the object's heading
  double arm_torque_nm = 0.0;        // the most they twist it about the vertical
  double object_speed_mps = 0.0;     // pushing speed
  double object_turn_rate_radps = 0.0;
  // The support foot's slip when turning the object: the fraction of the object's turn
  // by which the robot's own heading slips with it.
  double support_slip_per_turn = 0.0;
};

// Reads a profile (JSON, every field above by name in snake case, SI units as named, but
// angles in degrees under their `_deg` / `_degps` names; unknown fields are errors). Throws vkloco::Error naming the file and the field that is missing,
// of the wrong type or out of range.
RobotProfile load_robot_profile(const std::filesystem::path& file);

// A profile by name from assets/profiles ("hrp2kai", "hrp5p"), or a file when `name_or_file`
// names one (it has a ".json" extension or a path separator). vkloco::Error listing the
// known names otherwise.
RobotProfile find_robot_profile(const std::string& name_or_file, const std::filesystem::path& profiles_folder);

}  // namespace vkloco::control
