// A piecewise-planar object in contact with surfaces the tracker does not model: the
// blocks (assets/models/blocks.glb) on the lab floor, pushed against a wall, with three
// unmodelled boxes touching them, and a camera that approaches them from 0.6 to 0.4 m.
#include <cmath>
#include <numbers>

#include "box_mesh.hpp"
#include "scenarios.hpp"
#include "scene_motion.hpp"

namespace vkloco::sensor {
namespace {

constexpr double kPi = std::numbers::pi;

// The lab's +x wall (inner face at x = 6 m) between its posters, whose lower edges are
// 0.9 m up: the blocks' +y side (their plate's back edge and the tall block) against it.
Eigen::Isometry3d lab_T_blocks() { return yawed({6.0 - 0.12, 0.5, 0.0}, -0.5 * kPi); }

// Unmodelled boxes that touch the blocks, in the blocks' frame: a cardboard box on the
// floor against the plate's -x edge, the tall block's side and the wall; a tin in front,
// against the plate's front edge, which hides that edge and, from above, a strip of the
// plate and of the bar; and a box standing on the plate against the tall block, which
// hides parts of the plate and the step behind it. As a hand on a rim does, they leave
// 12-14 % of the model's pixels without a match at the true pose (noise-free, pinhole).
mesh::Model make_touching_boxes() {
  mesh::Mesh m;
  m.name = "touching_boxes";
  m.material.base_color = {0.62f, 0.45f, 0.28f, 1.0f};
  add_box_between(m, {-0.33, -0.04, 0.0}, {-0.15, 0.12, 0.12});
  add_box_between(m, {-0.02, -0.20, 0.0}, {0.10, -0.12, 0.05});
  add_box_between(m, {-0.05, 0.0, 0.02}, {0.01, 0.10, 0.12});
  mesh::compute_normals(m);
  return {{m}};
}

// The camera on a sphere around the blocks' centre: its distance, the azimuth from the
// room's side, the elevation above the floor and a roll about the view axis, all slow
// sines (periods 8-12 s) so that every frame differs from the last by a few millimetres
// and a fraction of a degree.
Eigen::Isometry3d camera_at(double t, const Eigen::Vector3d& target_w) {
  const double distance_m = 0.5 + 0.1 * std::cos(2.0 * kPi * t / 8.0);
  const double azimuth_rad = 0.30 * std::sin(2.0 * kPi * t / 12.0);
  const double elevation_rad = 0.75 + 0.12 * std::sin(2.0 * kPi * t / 10.0);
  const double roll_rad = 0.12 * std::sin(2.0 * kPi * t / 9.0);
  const Eigen::Vector3d towards_room(-std::cos(azimuth_rad), std::sin(azimuth_rad), 0.0);
  const Eigen::Vector3d eye_w = target_w + distance_m * (std::cos(elevation_rad) * towards_room +
                                                         std::sin(elevation_rad) * Eigen::Vector3d::UnitZ());
  Eigen::Isometry3d w_T_c = look_at(eye_w, target_w);
  w_T_c.rotate(Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitZ()));
  return w_T_c;
}

}  // namespace

Scenario make_blocks_approach(const std::filesystem::path& models_folder) {
  Scenario s{.name = "blocks-approach"};
  s.models.push_back(load_scene_model(models_folder, "lab", kSceneMaxEdgeM));
  s.models.push_back(load_scene_model(models_folder, "blocks", kObjectMaxEdgeM, true));
  s.models.push_back(procedural_scene_model("touching_boxes", make_touching_boxes(), kObjectMaxEdgeM));
  // From 0.6 m to 0.4 m in 4 s (120 frames), then back, and so on; looking at the
  // middle of the blocks' height.
  s.poses_at = [](double t) {
    const Eigen::Isometry3d w_T_blocks = lab_T_blocks();
    return ScenarioPoses{.w_T_c = camera_at(t, w_T_blocks * Eigen::Vector3d(0.0, 0.0, 0.06)),
                         .w_T_o = {Eigen::Isometry3d::Identity(), w_T_blocks, w_T_blocks}};
  };
  return s;
}

}  // namespace vkloco::sensor
