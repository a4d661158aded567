// The bobbin scenarios: a bobbin rolled and turned on the lab floor, seen from the head of
// whoever rolls it (paper Sec. V), with their arms in view in front of the rims.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "arm_models.hpp"
#include "scenarios.hpp"
#include "scene_motion.hpp"

namespace vkloco::sensor {
namespace {

constexpr double kPi = std::numbers::pi;

// A head behind the bobbin, in its heading frame (x forward, z up, origin on the axle):
// 1.0 m behind and 0.95 m above the axle puts the bobbin's centre 1.4 m from the camera.
struct Head {
  double behind_m = 1.0;
  double above_axle_m = 0.95;
};

// The camera on the head, looking at a point just above the axle; `sway` (in the
// heading frame) and `yaw_rad` are the head's own motion.
Eigen::Isometry3d head_camera(const Eigen::Isometry3d& w_T_heading, const Head& head,
                              const Eigen::Vector3d& sway, double yaw_rad) {
  const Eigen::Vector3d eye = w_T_heading * (Eigen::Vector3d(-head.behind_m, 0.0, head.above_axle_m) + sway);
  const Eigen::Vector3d look = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                               Eigen::Vector3d(head.behind_m, 0.0, 0.1 - head.above_axle_m);
  return look_at(eye, eye + w_T_heading.linear() * look);
}

std::vector<ScenarioModel> bobbin_scene(const std::filesystem::path& models_folder, const ArmOptions& arms) {
  std::vector<ScenarioModel> models;
  models.push_back(load_scene_model(models_folder, "lab", kSceneMaxEdgeM));
  models.push_back(load_scene_model(models_folder, "bobbin", kObjectMaxEdgeM, true));
  models.push_back(procedural_scene_model("arms", make_arms(arms), 0.0));
  return models;
}

}  // namespace

Scenario make_bobbin_handheld(const std::filesystem::path& models_folder) {
  // A person rolls the bobbin at 0.3 m/s (1 cm and 0.9 deg of rolling per frame) on a
  // 1.9 m circle, weaving left and right, hands on the rims' upper back.
  const RollingPath path{
      .speed_mps = [](double t) { return 0.3 * (1.0 - std::exp(-t)); },
      .turn_rate_radps = [](double t) { return 2.0 * kPi / 40.0 + 0.12 * std::sin(2.0 * kPi * t / 9.0); },
      .start_w = {0.0, -1.9}};
  Scenario s{.name = "bobbin-handheld", .models = bobbin_scene(models_folder, {})};
  s.poses_at = [path](double t) {
    const RolledPose bobbin = rolled_pose(path, t);
    const Eigen::Vector3d sway(0.0, 0.02 * std::sin(2.0 * kPi * 0.9 * t), 0.01 * std::sin(2.0 * kPi * 1.8 * t));
    const double yaw = 0.08 * std::sin(2.0 * kPi * t / 5.0);
    return ScenarioPoses{.w_T_c = head_camera(bobbin.w_T_heading, {}, sway, yaw),
                         .w_T_o = {Eigen::Isometry3d::Identity(), bobbin.w_T_o, bobbin.w_T_heading}};
  };
  return s;
}

namespace {

// The humanoid's route in bobbin-robot: 4 s pushes (up to 0.2 m/s) and 4 s turns (up to
// 0.3 rad/s), as StraightObject / TurnObject do.
RollingPath robot_route() {
  return RollingPath{
      .speed_mps = [](double t) {
        const double phase = std::fmod(t, 8.0);
        return phase < 4.0 ? 0.2 * std::pow(std::sin(kPi * phase / 4.0), 2) : 0.03;
      },
      .turn_rate_radps = [](double t) {
        const double phase = std::fmod(t, 8.0);
        return phase < 4.0 ? 0.0 : 0.3 * std::pow(std::sin(kPi * (phase - 4.0) / 4.0), 2);
      },
      .start_w = {-0.5, -1.0}};
}

}  // namespace

Scenario make_bobbin_robot(const std::filesystem::path& models_folder) {
  // A humanoid rolls the bobbin along robot_route(); its head sways with its steps (4 cm
  // sideways at half the step rate, 1.5 cm up and down, 3 deg of yaw). Grey arms,
  // grippers on the rims.
  const RollingPath path = robot_route();
  const ArmOptions arms{.grip = {-0.45, 0.18, 0.45}, .shoulder = {-0.80, 0.24, 0.65},
                        .hand_size = {0.12, 0.06, 0.12}, .arm_thickness_m = 0.10, .color = {0.30f, 0.31f, 0.33f, 1.0f}};
  Scenario s{.name = "bobbin-robot", .models = bobbin_scene(models_folder, arms)};
  s.poses_at = [path](double t) {
    const RolledPose bobbin = rolled_pose(path, t);
    const double step = 2.0 * kPi * 1.25 * t;  // 1.25 steps per second
    const Eigen::Vector3d sway(0.0, 0.04 * std::sin(0.5 * step), 0.015 * std::sin(step));
    const double yaw = 0.05 * std::sin(0.5 * step);
    return ScenarioPoses{.w_T_c = head_camera(bobbin.w_T_heading, {.behind_m = 0.95, .above_axle_m = 0.85}, sway, yaw),
                         .w_T_o = {Eigen::Isometry3d::Identity(), bobbin.w_T_o, bobbin.w_T_heading}};
  };
  return s;
}

Scenario make_robot_route(const std::filesystem::path& models_folder) {
  // bobbin-robot's route walked beforehand with a hand-held camera, the lab still empty:
  // what the map that the robot then localizes in is built from (paper Sec. III-C1). The
  // head is 10 cm higher and sweeps +-12 deg left and right every 6 s, so the map sees
  // more than the robot's narrow view ahead, and it bobs 1 cm with the steps.
  const RollingPath path = robot_route();
  Scenario s{.name = "robot-route"};
  s.models.push_back(load_scene_model(models_folder, "lab", kSceneMaxEdgeM));
  s.poses_at = [path](double t) {
    const RolledPose route = rolled_pose(path, t);
    const Eigen::Vector3d bob(0.0, 0.0, 0.01 * std::sin(2.0 * kPi * 1.8 * t));
    const double yaw = 0.21 * std::sin(2.0 * kPi * t / 6.0);
    return ScenarioPoses{.w_T_c = head_camera(route.w_T_heading, {.behind_m = 0.95, .above_axle_m = 0.95}, bob, yaw),
                         .w_T_o = {Eigen::Isometry3d::Identity()}};
  };
  return s;
}

Scenario make_bobbin_insertion(const std::filesystem::path& models_folder) {
  // The last 1.2 m of the mission: a person rolls the bobbin straight into the unwinder's
  // slot (assets/models/README.md: in from the open end, +x of the unwinder, until the
  // axle is over the unwinder's origin), easing in and out over 6 s (at most 0.3 m/s,
  // 1 cm per frame), then holds it there against the chock. Both are tracked: the bobbin
  // in front of the unwinder's back portal, then between its side frames, which hide its
  // lower half. The head follows 1 m behind the axle and sways as it walks, less once the
  // bobbin is in. 1.2 m, not more: from farther the unwinder's back portal is beyond the
  // sensor's 2.88 m (DepthNoiseOptions), and what is left in range, the cabinet's front
  // and the side frames' ends, does not pin the machine's pose.
  constexpr double kRollM = 1.2, kRollS = 6.0;
  const Eigen::Isometry3d w_T_unwinder = lab_T_unwinder();
  // The unwinder's +x points into the room (-x of the lab): the bobbin heads along the
  // lab's +x, from 1.2 m before its inserted pose.
  const Eigen::Vector3d inserted_w = w_T_unwinder.translation();
  const RollingPath path{
      .speed_mps = [](double t) {
        const double u = t / kRollS;
        return u < 1.0 ? kRollM * 6.0 * u * (1.0 - u) / kRollS : 0.0;
      },
      .turn_rate_radps = [](double) { return 0.0; },
      .start_w = {inserted_w.x() - kRollM, inserted_w.y()}};
  Scenario s{.name = "bobbin-insertion", .models = bobbin_scene(models_folder, {})};
  s.models.push_back(load_scene_model(models_folder, "unwinder", kObjectMaxEdgeM, true));
  s.poses_at = [path, w_T_unwinder](double t) {
    const RolledPose bobbin = rolled_pose(path, t);
    // The sway fades from walking to standing over the roll's last second: a head does
    // not jump.
    const double fade = std::clamp(t - (kRollS - 1.0), 0.0, 1.0);
    const double walking = 1.0 - 0.7 * 0.5 * (1.0 - std::cos(kPi * fade));
    const Eigen::Vector3d sway(0.0, walking * 0.02 * std::sin(2.0 * kPi * 0.9 * t),
                               walking * 0.01 * std::sin(2.0 * kPi * 1.8 * t));
    const double yaw = 0.06 * std::sin(2.0 * kPi * t / 6.0);
    return ScenarioPoses{.w_T_c = head_camera(bobbin.w_T_heading, {}, sway, yaw),
                         .w_T_o = {Eigen::Isometry3d::Identity(), bobbin.w_T_o, bobbin.w_T_heading, w_T_unwinder}};
  };
  return s;
}

}  // namespace vkloco::sensor
