#pragma once
// The scenarios of scenario.hpp, one function each, and what they share.

#include <filesystem>
#include <string>

#include "vkloco/sensor/scenario.hpp"

namespace vkloco::sensor {

// Longest edges after subdivision. Depth inside a triangle is exact whatever its size
// (ray-plane intersection), so only silhouettes follow the chords; 40 cm keeps the lab at
// 32k triangles, which lavapipe rasterizes twice per frame (depth and colour). The bobbin,
// the tracked object, is seen closer and its rims and spokes must bend with the lens.
inline constexpr double kSceneMaxEdgeM = 0.4;
inline constexpr double kObjectMaxEdgeM = 0.06;

// A model file of the models folder, subdivided to max_edge_m.
mesh::Model load_scene_model(const std::filesystem::path& models_folder, const std::string& file,
                             double max_edge_m);

Scenario make_lab_walk(const std::filesystem::path& models_folder);
Scenario make_unwinder_orbit(const std::filesystem::path& models_folder);
Scenario make_fuselage_walkin(const std::filesystem::path& models_folder);
Scenario make_bobbin_handheld(const std::filesystem::path& models_folder);
Scenario make_bobbin_robot(const std::filesystem::path& models_folder);

}  // namespace vkloco::sensor
