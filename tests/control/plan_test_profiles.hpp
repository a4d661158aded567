#pragma once
// Robot profiles for the planning tests, written out so that the tests hold the geometry to
// numbers they state: those of assets/profiles/hrp2kai.json and hrp5p.json as first
// written (branch profiles, 2026-12-16; their README gives the sources), the fields that
// planning reads.

#include <numbers>

#include "vkloco/control/robot_profile.hpp"

namespace vkloco::control::testing {

inline RobotProfile hrp2kai_like() {
  RobotProfile profile;
  profile.name = "hrp2kai-test";
  profile.step_length_m = 0.20;
  profile.step_width_m = 0.19;
  profile.step_turn_rad = 15.0 * std::numbers::pi / 180.0;
  profile.step_duration_s = 0.8;
  profile.foot_width_m = 0.14;
  profile.body_radius_m = 0.35;
  profile.reach_m = 0.60;
  profile.shoulder_height_m = 1.30;
  profile.shoulder_width_m = 0.38;
  profile.crouch_m = 0.35;
  profile.stance_distance_m = 0.85;
  profile.side_step_before_turn = true;
  profile.side_step_m = 0.30;
  return profile;
}

inline RobotProfile hrp5p_like() {
  RobotProfile profile;
  profile.name = "hrp5p-test";
  profile.step_length_m = 0.22;
  profile.step_width_m = 0.20;
  profile.step_turn_rad = 15.0 * std::numbers::pi / 180.0;
  profile.step_duration_s = 0.8;
  profile.foot_width_m = 0.15;
  profile.body_radius_m = 0.40;
  profile.reach_m = 0.75;
  profile.shoulder_height_m = 1.40;
  profile.shoulder_width_m = 0.42;
  profile.crouch_m = 0.40;
  profile.stance_distance_m = 1.00;
  profile.side_step_before_turn = false;
  profile.side_step_m = 0.0;
  return profile;
}

}  // namespace vkloco::control::testing
