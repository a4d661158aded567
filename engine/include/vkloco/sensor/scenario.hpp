#pragma once
// Scripted scenes for the synthetic Azure Kinect (`vkloco synth`): the models of a scene
// and a smooth camera and object motion, as a function of time. Paths move at most about
// 2 cm and 2 deg per frame at 30 Hz, and keep the bobbin 0.6-2 m from the camera (the
// blocks 0.4-0.6 m).

#include <Eigen/Geometry>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "vkloco/mesh/mesh.hpp"

namespace vkloco::sensor {

// One model of a scenario: what the GPU draws, what the CPU ray caster casts, and
// whether its pose is written as ground truth.
struct ScenarioModel {
  std::string name;  // objects.txt name when ground_truth is set
  mesh::Model model;  // subdivided for the depth camera's distortion: what the GPU draws
  bool ground_truth = false;
  // The same surface as its file (or its maker) gives it, unsubdivided: what the CPU
  // ray-cast depth source hits (SensorOptions::depth_source), and what a tracker measured
  // on those frames should load.
  mesh::Model original;
};

// Where everything is at one instant.
struct ScenarioPoses {
  Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();  // depth camera in world
  std::vector<Eigen::Isometry3d> w_T_o;  // one per ScenarioModel, same order
};

// A scripted scene: its models and the camera's and objects' motion over time.
struct Scenario {
  std::string name;
  std::vector<ScenarioModel> models;
  std::function<ScenarioPoses(double t_s)> poses_at;
};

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

// The unwinder in the lab, at the +x wall with its open end towards the room (what the
// scenarios, the enriched map's walks and the mission's world share).
Eigen::Isometry3d lab_T_unwinder();

// "lab-walk", "bobbin-handheld", "unwinder-orbit", "fuselage-walkin", "bobbin-robot",
// "robot-route" (bobbin-robot's route walked beforehand in the empty lab, to map it),
// "lab-turn" (a head turning at up to 170 deg/s),
// "blocks-approach", "bobbin-insertion" (the bobbin rolled into the unwinder, both tracked),
// "lab-map" (a loop through the lab that sees the unwinder from the front and both sides,
// for the enriched map), "lab-map-partial" (a loop that only glimpses it from one side),
// "lab-mission-map" (lab-map's pass round the unwinder, then over the floor where a
// mission's robot starts, looking as the robot does: the missions' enriched map).
const std::vector<std::string>& scenario_names();

// Loads the scenario's models from `models_folder` (assets/models: lab.glb, unwinder.glb,
// bobbin.glb, fuselage.glb, blocks.glb) and subdivides them, keeping the originals.
// Throws vkloco::Error listing the names for an unknown scenario, or naming the model
// file that cannot be loaded.
Scenario make_scenario(std::string_view name, const std::filesystem::path& models_folder);

}  // namespace vkloco::sensor
