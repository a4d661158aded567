#pragma once
// The scenarios of scenario.hpp, one function each, and what they share.

#include <filesystem>
#include <string>

#include "vkloco/sensor/scenario.hpp"

namespace vkloco::sensor {

// Longest edges after subdivision. Depth inside a triangle is exact whatever its size
// (ray-plane intersection), so only silhouettes and creases follow the chords; 40 cm keeps
// the lab, the background, at 32k triangles, which lavapipe rasterizes twice per frame
// (depth and colour). The objects with ground truth (bobbin, unwinder, fuselage) are what
// the tracker is measured on: their outlines must bend with the lens as the real ones do
// (6 cm: under a pixel from 0.3 m), or the frames themselves carry a chord error of
// several pixels that the tracker's own lens-correct render cannot match.
inline constexpr double kSceneMaxEdgeM = 0.4;
inline constexpr double kObjectMaxEdgeM = 0.06;

// A model file of the models folder, as loaded (original) and subdivided to max_edge_m.
ScenarioModel load_scene_model(const std::filesystem::path& models_folder, const std::string& name,
                               double max_edge_m, bool ground_truth = false);
// A model made in code (arms, boxes), subdivided to max_edge_m; 0 keeps it as it is.
ScenarioModel procedural_scene_model(const std::string& name, const mesh::Model& model, double max_edge_m);

// The unwinder in the lab, at the +x wall with its open end towards the room.
Eigen::Isometry3d lab_T_unwinder();

Scenario make_lab_walk(const std::filesystem::path& models_folder);
Scenario make_lab_map(const std::filesystem::path& models_folder);
Scenario make_lab_map_partial(const std::filesystem::path& models_folder);
Scenario make_unwinder_orbit(const std::filesystem::path& models_folder);
Scenario make_fuselage_walkin(const std::filesystem::path& models_folder);
Scenario make_bobbin_handheld(const std::filesystem::path& models_folder);
Scenario make_lab_turn(const std::filesystem::path& models_folder);
Scenario make_bobbin_robot(const std::filesystem::path& models_folder);
Scenario make_robot_route(const std::filesystem::path& models_folder);
Scenario make_blocks_approach(const std::filesystem::path& models_folder);
Scenario make_bobbin_insertion(const std::filesystem::path& models_folder);

}  // namespace vkloco::sensor
