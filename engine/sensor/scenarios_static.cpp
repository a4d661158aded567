// The scenarios in which only the camera moves: mapping the lab (lab-walk; lab-map and
// lab-map-partial for the enriched map; lab-mission-map for a mission's), orbiting the
// unwinder, walking into the fuselage. Gait: a head bobs about 2 cm at the step frequency
// (1.8 Hz).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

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

namespace {

// Where a mapping walk looks away from the machine: a point 2 m ahead of the eye and
// `drop_m` below it, along `yaw_rad`.
Eigen::Vector3d gaze_point(const Eigen::Vector3d& eye, double yaw_rad, double drop_m) {
  return eye + Eigen::Vector3d(2.0 * std::cos(yaw_rad), 2.0 * std::sin(yaw_rad), -drop_m);
}

// Away from the machine, lab-map's walks look out from the lab's centre towards the walls,
// a little ahead, swaying. Out from the centre, not along the walk: in a tight turn the
// walk's heading spins faster than a head would. The walks go clockwise seen from above:
// ahead is clockwise of out.
Eigen::Vector3d towards_walls(const Eigen::Vector3d& eye, double t) {
  const Eigen::Vector2d out = eye.head<2>() - Eigen::Vector2d(0.5, 0.0);
  const double yaw = std::atan2(out.y(), out.x()) - 0.35 + 0.15 * std::sin(2.0 * kPi * t / 7.0);
  return gaze_point(eye, yaw, 0.7);
}

// Away from the machine, a mission's mapping walk looks as a robot that starts beside the
// bobbin does: 30 deg down (the profiles' head pitch), towards the slot swaying +-97 deg
// every 12.5 s (a robot behind or beside a bobbin that heads within 60 deg of the slot
// faces up to 150 deg from it). The sway, after mapping_walk_camera's smoothing, turns the
// head under 2 deg per frame where the walk turns with it.
Eigen::Vector3d over_the_start_floor(const Eigen::Vector3d& eye, double t) {
  const Eigen::Vector2d to_slot = lab_T_unwinder().translation().head<2>() - eye.head<2>();
  const double yaw = std::atan2(to_slot.y(), to_slot.x()) + 1.7 * std::sin(2.0 * kPi * t / 12.5);
  return gaze_point(eye, yaw, 2.0 * std::tan(30.0 * kPi / 180.0));
}

using AwayGaze = Eigen::Vector3d (*)(const Eigen::Vector3d& eye, double t);

struct WalkLook {
  double eye_height_m = 1.5;
  AwayGaze away = towards_walls;
};

// Where a mapping walk wants to look: at the unwinder's middle when within about 2.6 m of
// it (the WFOV depth reaches 2.88 m), away from it (look.away) beyond 4.2 m, blended
// between. A unit direction.
Eigen::Vector3d mapping_walk_gaze(const LoopPath& path, const WalkLook& look, double t) {
  const Eigen::Vector2d p = path.position(t);
  const Eigen::Vector3d eye(p.x(), p.y(), look.eye_height_m);
  const Eigen::Vector3d machine_w = lab_T_unwinder() * Eigen::Vector3d(-0.25, 0.2, 0.7);
  const double u = std::clamp((4.2 - (machine_w.head<2>() - p).norm()) / 1.6, 0.0, 1.0);
  const double w = u * u * (3.0 - 2.0 * u);
  return (w * machine_w + (1.0 - w) * look.away(eye, t) - eye).normalized();
}

// The head turns smoothly where the gaze's target switches (at a side of the machine, in
// a tight turn): the gaze averaged over +-3 s with Gaussian weights (sigma 1 s), which
// keeps the head under 2 deg per frame.
Eigen::Isometry3d mapping_walk_camera(const LoopPath& path, const WalkLook& look, double t) {
  Eigen::Vector3d gaze = Eigen::Vector3d::Zero();
  for (int k = -30; k <= 30; ++k) {
    const double dt = 0.1 * k;
    gaze += std::exp(-0.5 * dt * dt) * mapping_walk_gaze(path, look, t + dt);
  }
  const Eigen::Vector2d p = path.position(t);
  const Eigen::Vector3d eye(p.x(), p.y(), look.eye_height_m + gait_bob_m(t));
  return look_at(eye, eye + gaze.normalized());
}

Scenario mapping_walk(const std::filesystem::path& models_folder, std::string name, std::vector<Eigen::Vector2d> points,
                      WalkLook look = {}) {
  Scenario s{.name = std::move(name)};
  s.models.push_back(load_scene_model(models_folder, "lab", kSceneMaxEdgeM));
  s.models.push_back(load_scene_model(models_folder, "unwinder", kObjectMaxEdgeM, true));
  const LoopPath path(std::move(points), 0.55);
  s.poses_at = [path, look](double t) {
    return ScenarioPoses{.w_T_c = mapping_walk_camera(path, look, t),
                         .w_T_o = {Eigen::Isometry3d::Identity(), lab_T_unwinder()}};
  };
  return s;
}

}  // namespace

Scenario make_lab_map(const std::filesystem::path& models_folder) {
  // The walk an enriched map is built from (paper III-C1): a loop through the lab (26.3 m,
  // 48 s at 0.55 m/s) that passes along the unwinder's north side, in front of it and along
  // its south side, 0.6-2 m from it, in its first 17 s (so that a short run of the walk
  // already sees the machine from every side it can be seen from), then west between the
  // pillars and the shelves (at least 0.65 m from a pillar), round inside the western
  // pillars and back east to where it started.
  return mapping_walk(models_folder, "lab-map",
                      {{5.0, 3.5}, {5.3, 2.6}, {4.5, 2.1}, {3.5, 1.5}, {3.0, 0.0}, {3.5, -1.5}, {4.5, -2.1},
                       {5.3, -2.6}, {5.0, -3.5}, {3.6, -3.7}, {1.5, -3.5}, {-0.5, -3.0}, {-1.8, -1.6},
                       {-2.2, 0.0}, {-1.8, 1.6}, {-0.5, 3.0}, {1.5, 3.5}, {3.6, 3.7}});
}

Scenario make_lab_map_partial(const std::filesystem::path& models_folder) {
  // The same kind of walk (16.2 m, 29 s) that keeps to the west and centre of the lab and
  // comes nearest the unwinder once, in its first 10 s, 2.1 m from its north-west corner:
  // the machine is glimpsed from one side only, the case where registering its model must
  // be refused (the paper's failure case ii).
  return mapping_walk(models_folder, "lab-map-partial",
                      {{0.0, 3.3}, {1.8, 3.1}, {2.5, 1.8}, {1.5, 0.0}, {1.3, -2.2}, {0.0, -3.3}, {-1.8, -1.8},
                       {-2.2, 0.0}, {-1.8, 1.8}});
}

Scenario make_lab_mission_map(const std::filesystem::path& models_folder) {
  // The walk a mission's enriched map is built from. The map must hold the machine from
  // every side it can be seen from (to register it) and the floor where the robot starts
  // and rolls the bobbin, seen as the robot sees it (paper III-C1: the map covers "the
  // surroundings of the robot start pose and of the object start and targeted poses").
  // The starts are drawn (assets/missions/bobbin.json) 2-4 m from the slot at up to 90
  // deg from its axis, the robot 1.3-1.8 m behind or beside the bobbin: 2.5-5.8 m from the
  // slot, anywhere in front of the machine. This walk (31.8 m, 58 s), at the robots'
  // head height, follows lab-map round the unwinder's north side, its open end and south
  // side, then goes west along the south shelves, north along an arc 4.9 m from the slot,
  // back south along one at 3.4 m, and north again 1.2 m in front of the machine to where
  // it started; away from the machine it looks over the floor as a robot beside the
  // bobbin does (over_the_start_floor).
  return mapping_walk(models_folder, "lab-mission-map",
                      {{5.0, 3.5}, {5.3, 2.6}, {4.5, 2.1}, {3.5, 1.5}, {3.0, 0.0}, {3.5, -1.5}, {4.5, -2.1},
                       {5.3, -2.6}, {5.0, -3.5}, {3.6, -3.7}, {1.5, -3.6}, {0.3, -2.5}, {-0.3, 0.0}, {0.3, 2.5},
                       {1.5, 3.6}, {2.3, 2.2}, {1.2, 0.0}, {2.3, -2.2}, {3.5, -1.0}, {3.5, 1.0}, {3.9, 3.0},
                       {4.4, 3.8}},
                      {.eye_height_m = 1.65, .away = over_the_start_floor});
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
