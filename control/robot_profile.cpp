#include "vkloco/control/robot_profile.hpp"

#include <algorithm>
#include <numbers>
#include <vector>

#include "json_reader.hpp"
#include "vkloco/error.hpp"
#include "vkloco/number_text.hpp"

namespace vkloco::control {
namespace {

using json_reader::Field;

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

// The upper bounds are no robot's limits: they catch a number in the wrong unit (a step of
// 20 meant as centimetres, a force in kN), so that such a profile never reaches the world.
RobotProfile read_fields(const Field& root) {
  root.require_only({"name",
                     "walk_speed_mps", "step_length_m", "step_width_m", "step_turn_deg", "step_duration_s",
                     "foot_length_m", "foot_width_m", "body_radius_m",
                     "camera_height_m", "camera_forward_m", "camera_pitch_deg", "head_sway_m",
                     "reach_m", "shoulder_height_m", "shoulder_width_m", "crouch_m", "stance_distance_m", "push_length_m",
                     "turn_per_grasp_deg", "side_step_before_turn", "side_step_m", "regrasp_time_s", "arm_force_n",
                     "arm_torque_nm", "object_speed_mps", "object_turn_rate_degps", "support_slip_per_turn"});
  RobotProfile p;
  p.name = root.member("name").string();

  p.walk_speed_mps = root.member("walk_speed_mps").positive_up_to(2.0);
  p.step_length_m = root.member("step_length_m").positive_up_to(1.0);
  p.step_width_m = root.member("step_width_m").positive_up_to(0.6);
  p.step_turn_rad = root.member("step_turn_deg").positive_up_to(90.0) * kRadPerDeg;
  p.step_duration_s = root.member("step_duration_s").positive_up_to(5.0);
  p.foot_length_m = root.member("foot_length_m").positive_up_to(0.5);
  p.foot_width_m = root.member("foot_width_m").positive_up_to(0.3);
  p.body_radius_m = root.member("body_radius_m").positive_up_to(1.0);

  p.camera_height_m = root.member("camera_height_m").positive_up_to(3.0);
  p.camera_forward_m = root.member("camera_forward_m").number_within(-0.5, 0.5);
  p.camera_pitch_rad = root.member("camera_pitch_deg").number_within(0.0, 90.0) * kRadPerDeg;
  p.head_sway_m = root.member("head_sway_m").number_within(0.0, 0.2);

  p.reach_m = root.member("reach_m").positive_up_to(1.5);
  p.shoulder_height_m = root.member("shoulder_height_m").positive_up_to(3.0);
  p.shoulder_width_m = root.member("shoulder_width_m").positive_up_to(1.0);
  const Field crouch = root.member("crouch_m");
  p.crouch_m = crouch.number_within(0.0, 1.5);
  if (p.crouch_m >= p.shoulder_height_m) {
    crouch.fail("must be below shoulder_height_m (" + number_text(p.shoulder_height_m) + "), got " +
                number_text(p.crouch_m));
  }
  p.stance_distance_m = root.member("stance_distance_m").positive_up_to(3.0);
  const Field push_length = root.member("push_length_m");
  p.push_length_m = push_length.positive_up_to(3.0);
  // One grasp cannot carry the object further than the hands travel, from full reach
  // behind the shoulder to full reach ahead of it.
  if (p.push_length_m > 2.0 * p.reach_m) {
    push_length.fail("must be <= 2 * reach_m (" + number_text(2.0 * p.reach_m, 6) + "), got " +
                     number_text(p.push_length_m));
  }
  p.turn_per_grasp_rad = root.member("turn_per_grasp_deg").positive_up_to(180.0) * kRadPerDeg;
  p.side_step_before_turn = root.member("side_step_before_turn").boolean();
  const Field side_step = root.member("side_step_m");
  p.side_step_m = p.side_step_before_turn ? side_step.positive_up_to(2.0) : side_step.number_within(0.0, 0.0);
  p.regrasp_time_s = root.member("regrasp_time_s").positive_up_to(60.0);
  p.arm_force_n = root.member("arm_force_n").positive_up_to(5000.0);
  p.arm_torque_nm = root.member("arm_torque_nm").positive_up_to(5000.0);
  p.object_speed_mps = root.member("object_speed_mps").positive_up_to(1.0);
  p.object_turn_rate_radps = root.member("object_turn_rate_degps").positive_up_to(90.0) * kRadPerDeg;
  // 1 would mean the robot turns with the object and never turns it.
  p.support_slip_per_turn = root.member("support_slip_per_turn").number_within(0.0, 0.95);
  return p;
}

// What one field cannot say alone.
void check_consistency(const RobotProfile& p, const Field& root) {
  if (p.walk_speed_mps > p.step_length_m / p.step_duration_s) {
    root.member("walk_speed_mps")
        .fail("must be <= step_length_m / step_duration_s (" +
              number_text(p.step_length_m / p.step_duration_s, 6) +
              " m/s): a mean walk is no faster than its longest steps");
  }
  if (p.foot_width_m >= p.step_width_m) {
    root.member("foot_width_m")
        .fail("must be < step_width_m (" + number_text(p.step_width_m) + "): the feet would overlap");
  }
  if (p.shoulder_height_m >= p.camera_height_m) {
    root.member("shoulder_height_m")
        .fail("must be < camera_height_m (" + number_text(p.camera_height_m) +
              "): the camera is on the head");
  }
}

bool names_a_file(const std::string& name_or_file) {
  return std::filesystem::path(name_or_file).extension() == ".json" ||
         name_or_file.find('/') != std::string::npos || name_or_file.find('\\') != std::string::npos;
}

std::string known_profiles(const std::filesystem::path& folder) {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  std::string list;
  for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
  return list.empty() ? "none" : list;
}

}  // namespace

RobotProfile load_robot_profile(const std::filesystem::path& file) {
  const nlohmann::json document = json_reader::read_document(file, "robot profile");
  const Field root(document, file, "");
  RobotProfile profile = read_fields(root);
  check_consistency(profile, root);
  return profile;
}

RobotProfile find_robot_profile(const std::string& name_or_file, const std::filesystem::path& profiles_folder) {
  if (names_a_file(name_or_file)) return load_robot_profile(name_or_file);
  const std::filesystem::path file = profiles_folder / (name_or_file + ".json");
  if (!std::filesystem::is_regular_file(file)) {
    throw Error("no robot profile \"" + name_or_file + "\" in " + profiles_folder.string() +
                " (known: " + known_profiles(profiles_folder) + "); give a name or a .json file");
  }
  return load_robot_profile(file);
}

}  // namespace vkloco::control
