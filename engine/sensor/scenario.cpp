#include "vkloco/sensor/scenario.hpp"

#include "scenarios.hpp"
#include "vkloco/error.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/mesh/subdivide.hpp"

namespace vkloco::sensor {

const std::vector<std::string>& scenario_names() {
  static const std::vector<std::string> names{"lab-walk",     "bobbin-handheld", "unwinder-orbit", "fuselage-walkin",
                                              "bobbin-robot", "robot-route",     "blocks-approach", "bobbin-insertion", "lab-turn",
                                              "lab-map",      "lab-map-partial", "lab-mission-map"};
  return names;
}

ScenarioModel load_scene_model(const std::filesystem::path& models_folder, const std::string& name,
                               double max_edge_m, bool ground_truth) {
  ScenarioModel model = procedural_scene_model(name, mesh::load_model(models_folder / (name + ".glb")), max_edge_m);
  model.ground_truth = ground_truth;
  return model;
}

ScenarioModel procedural_scene_model(const std::string& name, const mesh::Model& model, double max_edge_m) {
  // The GPU renderers distort vertices, not pixels: long edges are split so that their
  // images bend with the lens (DESIGN.md, tracker step 3). Rays need no such help.
  return {.name = name,
          .model = max_edge_m > 0.0 ? mesh::subdivide_long_edges(model, {.max_edge_m = max_edge_m}) : model,
          .original = model};
}

Scenario make_scenario(std::string_view name, const std::filesystem::path& models_folder) {
  if (name == "lab-walk") return make_lab_walk(models_folder);
  if (name == "lab-turn") return make_lab_turn(models_folder);
  if (name == "lab-map") return make_lab_map(models_folder);
  if (name == "lab-map-partial") return make_lab_map_partial(models_folder);
  if (name == "lab-mission-map") return make_lab_mission_map(models_folder);
  if (name == "bobbin-handheld") return make_bobbin_handheld(models_folder);
  if (name == "unwinder-orbit") return make_unwinder_orbit(models_folder);
  if (name == "fuselage-walkin") return make_fuselage_walkin(models_folder);
  if (name == "bobbin-robot") return make_bobbin_robot(models_folder);
  if (name == "robot-route") return make_robot_route(models_folder);
  if (name == "blocks-approach") return make_blocks_approach(models_folder);
  if (name == "bobbin-insertion") return make_bobbin_insertion(models_folder);
  std::string known;
  for (const std::string& n : scenario_names()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown scenario \"" + std::string(name) + "\", expected one of: " + known);
}

}  // namespace vkloco::sensor
