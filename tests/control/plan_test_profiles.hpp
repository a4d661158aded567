#pragma once
// Robot profiles for the planning tests, written out so the tests hold the geometry to
// numbers they state (the assets' profiles may change): HRP-2KAI-like and HRP-5P-like
// (paper VI-D: 5P taller, longer arms, stands further away, no side step before turning).

#include <numbers>

#include "vkloco/control/robot_profile.hpp"

namespace vkloco::control::testing {

inline RobotProfile hrp2kai_like() {
  RobotProfile profile;
  profile.name = "hrp2kai-test";
  profile.step_length_m = 0.2;
  profile.step_width_m = 0.19;
  profile.step_turn_rad = 15.0 * std::numbers::pi / 180.0;
  profile.step_duration_s = 0.8;
  profile.reach_m = 0.7;
  profile.shoulder_height_m = 1.25;
  profile.shoulder_width_m = 0.4;
  profile.stance_distance_m = 0.95;
  profile.side_step_before_turn = true;
  profile.side_step_m = 0.2;
  return profile;
}

inline RobotProfile hrp5p_like() {
  RobotProfile profile;
  profile.name = "hrp5p-test";
  profile.step_length_m = 0.25;
  profile.step_width_m = 0.22;
  profile.step_turn_rad = 20.0 * std::numbers::pi / 180.0;
  profile.step_duration_s = 0.8;
  profile.reach_m = 0.85;
  profile.shoulder_height_m = 1.35;
  profile.shoulder_width_m = 0.45;
  profile.stance_distance_m = 1.1;
  profile.side_step_before_turn = false;
  return profile;
}

}  // namespace vkloco::control::testing
