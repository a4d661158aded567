#pragma once
// A robot profile and pushing helpers shared by the sim tests.

#include <cmath>
#include <vector>

#include "vkloco/sim/world.hpp"

namespace vkloco::sim::testing {

// An HRP-5P-like robot (paper section VI-D), numbers chosen for the tests, not the mission's
// profile (assets/profiles): only their order of magnitude matters here.
inline control::RobotProfile test_profile() {
  control::RobotProfile p;
  p.name = "test-hrp5p-like";
  p.walk_speed_mps = 0.3;
  p.step_length_m = 0.3;
  p.step_width_m = 0.2;
  p.step_turn_rad = 0.3;
  p.step_duration_s = 0.5;
  p.foot_length_m = 0.24;
  p.foot_width_m = 0.12;
  p.body_radius_m = 0.3;
  p.camera_height_m = 1.6;
  p.camera_forward_m = 0.1;
  p.camera_pitch_rad = 0.5;
  p.head_sway_m = 0.02;
  p.reach_m = 0.75;
  p.shoulder_height_m = 1.35;
  p.shoulder_width_m = 0.4;
  p.stance_distance_m = 0.6;
  p.push_length_m = 0.64;
  p.turn_per_grasp_rad = 0.5;
  p.regrasp_time_s = 4.0;
  p.arm_force_n = 300.0;
  p.arm_torque_nm = 250.0;
  p.object_speed_mps = 0.3;
  p.object_turn_rate_radps = 0.3;
  p.support_slip_per_turn = 0.2;
  return p;
}

// The hands on the rims' back, 20 degrees above the axle (left hand on the +y rim), for
// the bobbin rolled forward by roll_rad about its axle since it stood at its start.
inline std::array<Eigen::Vector3d, 2> rim_grasp_points_o(const BobbinSpec& bobbin, double roll_rad = 0.0) {
  const double radius_m = bobbin.rim_radius_m - 0.025;
  const double angle_rad = 20.0 * std::numbers::pi / 180.0 - roll_rad;
  const Eigen::Vector3d back(-radius_m * std::cos(angle_rad), 0.0, radius_m * std::sin(angle_rad));
  return {back + bobbin.rim_centre_y_m * Eigen::Vector3d::UnitY(), back - bobbin.rim_centre_y_m * Eigen::Vector3d::UnitY()};
}

// Straight footsteps from `base` along its heading, the base advancing speed_mps: each foot
// lands one step's advance ahead of the other.
inline std::vector<control::Footstep> straight_footsteps(const control::RobotProfile& profile, const control::Pose2& base,
                                                         double distance_m, double speed_mps) {
  const double advance_m = speed_mps * profile.step_duration_s;
  const int steps = static_cast<int>(std::ceil(distance_m / advance_m));
  std::vector<control::Footstep> plan;
  for (int k = 1; k <= steps + 1; ++k) {
    const bool left = k % 2 == 1;
    const double along_m = std::min(k, steps) * advance_m;
    const control::Pose2 foot =
        control::compose(base, {along_m, (left ? 0.5 : -0.5) * profile.step_width_m, 0.0});
    plan.push_back({left ? control::Side::left : control::Side::right, foot, profile.step_duration_s});
  }
  return plan;
}

// The robot standing behind the bobbin at its stance distance, facing its heading.
inline control::Pose2 stance_behind(const control::RobotProfile& profile, const control::Pose2& bobbin) {
  return control::compose(bobbin, {-profile.stance_distance_m, 0.0, 0.0});
}

// The command of a push or a turn with the hands on `grasp_points_o`.
inline control::Command holding_command(const std::array<Eigen::Vector3d, 2>& grasp_points_o, double speed_mps,
                                        double yaw_rate_radps) {
  control::Command command;
  command.close_hands = true;
  command.grasp_points_o = grasp_points_o;
  command.object_speed_mps = speed_mps;
  command.object_yaw_rate_radps = yaw_rate_radps;
  return command;
}

}  // namespace vkloco::sim::testing
