// Fuzz target: load_robot_profile() on a robot profile (assets/profiles/README.md).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>

#include "fuzz_support.hpp"
#include "vkloco/control/robot_profile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using vkloco::fuzz::require;
  const auto path = vkloco::fuzz::write_input("profile.json", data, size);
  vkloco::fuzz::returns_or_throws_error([&] {
    const vkloco::control::RobotProfile p = vkloco::control::load_robot_profile(path);
    require(!p.name.empty(), "a profile without a name");
    // The walking planner divides by these and steps by them: positive, finite.
    for (const double positive : {p.walk_speed_mps, p.step_length_m, p.step_width_m, p.step_turn_rad,
                                  p.step_duration_s, p.reach_m, p.push_length_m, p.turn_per_grasp_rad,
                                  p.object_speed_mps, p.object_turn_rate_radps}) {
      require(std::isfinite(positive) && positive > 0.0, "a step, speed or reach that is not positive");
    }
    for (const double value : {p.foot_length_m, p.foot_width_m, p.body_radius_m, p.camera_height_m,
                               p.camera_forward_m, p.camera_pitch_rad, p.head_sway_m, p.shoulder_height_m,
                               p.shoulder_width_m, p.crouch_m, p.stance_distance_m, p.side_step_m,
                               p.regrasp_time_s, p.arm_force_n, p.arm_torque_nm, p.support_slip_per_turn}) {
      require(std::isfinite(value), "a profile value that is not finite");
    }
  });
  return 0;
}
