// The scenarios in which only the camera moves: mapping the lab, orbiting the unwinder,
// walking into the fuselage. Gait: a head bobs about 2 cm at the step frequency (1.8 Hz).
#include <cmath>
#include <numbers>

#include "scenarios.hpp"
#include "scene_motion.hpp"

namespace vkloco::sensor {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kStepHz = 1.8;

double gait_bob_m(double t) { return 0.01 * std::sin(2.0 * kPi * kStepHz * t); }

}  // namespace

Eigen::Isometry3d lab_T_unwinder() { return yawed({4.6, 0.0, 0.0}, kPi); }

Scenario make_lab_walk(const std::filesystem::path& models_folder) {
  Scenario s{.name = "lab-walk"};
  s.models.push_back(load_scene_model(models_folder, "lab", kSceneMaxEdgeM));
  s.models.push_back(load_scene_model(models_folder, "unwinder", kObjectMaxEdgeM, true));
  // An ellipse of 3 x 2 m between the pillars at about 0.5 m/s (1.7 cm per frame), the
  // camera at head height looking ahead and outwards, at the walls, shelves and machine.
  s.poses_at = [](double t) {
    const double omega = 2.0 * kPi / 32.0;
    const double a = omega * t;
    const Eigen::Vector3d eye(3.0 * std::cos(a), 2.0 * std::sin(a), 1.5 + gait_bob_m(t));
    const double ahead = a + 0.7 + 0.15 * std::sin(2.0 * kPi * t / 7.0);
    const Eigen::Vector3d target(5.0 * std::cos(ahead), 4.0 * std::sin(ahead), 0.9);
    return ScenarioPoses{.w_T_c = look_at(eye, target), .w_T_o = {Eigen::Isometry3d::Identity(), lab_T_unwinder()}};
  };
  return s;
}

Scenario make_lab_turn(const std::filesystem::path& models_folder) {
  Scenario s{.name = "lab-turn"};
  s.models.push_back(load_scene_model(models_folder, "lab", kSceneMaxEdgeM));
  s.models.push_back(load_scene_model(models_folder, "unwinder", kObjectMaxEdgeM, true));
  // A head turning fast, as the hand-held sequences that break SLAMs do (TUM fr1's turns
  // reach about 170 deg/s): yaw swings +-108 deg with a 4 s period (170 deg/s at the
  // centre of each swing, 5.7 deg per frame), pitch +-12 deg every 3 s, the head drifting
  // 10 cm around its spot.
  s.poses_at = [](double t) {
    const double yaw = 1.885 * std::sin(2.0 * kPi * t / 4.0);
    const double pitch = 0.21 * std::sin(2.0 * kPi * t / 3.0);
    const Eigen::Vector3d eye(0.1 * std::sin(2.0 * kPi * t / 7.0), 0.1 * std::sin(2.0 * kPi * t / 5.0), 1.5 + gait_bob_m(t));
    const Eigen::Vector3d ahead(std::cos(yaw) * std::cos(pitch), std::sin(yaw) * std::cos(pitch), std::sin(pitch) - 0.25);
    return ScenarioPoses{.w_T_c = look_at(eye, eye + ahead), .w_T_o = {Eigen::Isometry3d::Identity(), lab_T_unwinder()}};
  };
  return s;
}

Scenario make_unwinder_orbit(const std::filesystem::path& models_folder) {
  Scenario s{.name = "unwinder-orbit"};
  s.models.push_back(load_scene_model(models_folder, "lab", kSceneMaxEdgeM));
  s.models.push_back(load_scene_model(models_folder, "unwinder", kObjectMaxEdgeM, true));
  // 1.8 m around the slot's centre (x = -0.25 m) at 0.4 m/s, height swinging 1.1-1.5 m,
  // always looking at the slot.
  s.poses_at = [](double t) {
    const double a = 0.22 * t - 0.3;
    const Eigen::Vector3d centre(-0.25, 0.0, 0.0);
    const Eigen::Vector3d eye = centre + Eigen::Vector3d(1.8 * std::cos(a), 1.8 * std::sin(a),
                                                         1.3 + 0.2 * std::sin(2.0 * kPi * t / 20.0));
    return ScenarioPoses{.w_T_c = look_at(eye, centre + Eigen::Vector3d(0, 0, 0.6)),
                         .w_T_o = {Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()}};
  };
  return s;
}

Scenario make_fuselage_walkin(const std::filesystem::path& models_folder) {
  Scenario s{.name = "fuselage-walkin"};
  s.models.push_back(load_scene_model(models_folder, "lab", kSceneMaxEdgeM));
  s.models.push_back(load_scene_model(models_folder, "fuselage", kObjectMaxEdgeM, true));
  // The fuselage's open end at x = -3.5 m of the lab, between the pillars (|y| >= 2.3 m).
  const Eigen::Isometry3d lab_T_fuselage = yawed({-3.5, 0.0, 0.0}, 0.0);
  // From 2 m before the entrance 6 m in and back out (x = -5.5 .. 2.5 m, at most
  // 0.57 m/s), looking along the fuselage and swaying +-10 deg.
  s.poses_at = [lab_T_fuselage](double t) {
    const double x = -1.5 - 4.0 * std::cos(2.0 * kPi * t / 44.0);
    const double yaw = 0.17 * std::sin(2.0 * kPi * t / 6.0);
    const Eigen::Vector3d eye(x, 0.1 * std::sin(2.0 * kPi * t / 11.0), 1.5 + gait_bob_m(t));
    const Eigen::Vector3d target = eye + Eigen::Vector3d(std::cos(yaw), std::sin(yaw), -0.25);
    return ScenarioPoses{.w_T_c = look_at(eye, target), .w_T_o = {Eigen::Isometry3d::Identity(), lab_T_fuselage}};
  };
  return s;
}

}  // namespace vkloco::sensor
