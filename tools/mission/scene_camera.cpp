#include "vkloco/mission/scene_camera.hpp"

#include <utility>

#include "vkloco/mesh/load_model.hpp"
#include "vkloco/mesh/subdivide.hpp"
#include "vkloco/sensor/scenario.hpp"

namespace vkloco::mission {
namespace {

std::uint32_t add_file_model(sensor::SyntheticKinect& kinect, const std::filesystem::path& file, double max_edge_m) {
  const mesh::Model original = mesh::load_model(file);
  return kinect.add_model(mesh::subdivide_long_edges(original, {.max_edge_m = max_edge_m}), original);
}

}  // namespace

struct SceneCamera::State {
  sensor::SyntheticKinect kinect;
  SceneModels models;
  sensor::ArmGeometry arm_geometry;
  std::uint32_t lab = 0;
  std::uint32_t machine = 0;
  std::uint32_t object = 0;
  std::uint32_t upper_arm = 0;
  std::uint32_t forearm = 0;
  std::uint32_t hand = 0;
};

SceneCamera::SceneCamera(std::unique_ptr<State> state) : state_(std::move(state)) {}
SceneCamera::~SceneCamera() = default;
SceneCamera::SceneCamera(SceneCamera&&) noexcept = default;
SceneCamera& SceneCamera::operator=(SceneCamera&&) noexcept = default;

SceneCamera SceneCamera::create(const gpu::Context& context, const camera::Calibration& calibration,
                                const SceneModels& models, const sensor::SensorOptions& options,
                                const sensor::ArmGeometry& arms) {
  auto state = std::make_unique<State>(State{.kinect = sensor::SyntheticKinect::create(context, calibration, options),
                                             .models = models,
                                             .arm_geometry = arms});
  state->lab = add_file_model(state->kinect, models.lab, sensor::kSceneMaxEdgeM);
  state->machine = add_file_model(state->kinect, models.machine, sensor::kObjectMaxEdgeM);
  state->object = add_file_model(state->kinect, models.object, sensor::kObjectMaxEdgeM);
  // Boxes: flat faces that the lens bends only along their edges, short enough as they are.
  state->upper_arm = state->kinect.add_model(sensor::arm_segment_model(arms.upper_arm_m, arms));
  state->forearm = state->kinect.add_model(sensor::arm_segment_model(arms.forearm_m, arms));
  state->hand = state->kinect.add_model(sensor::hand_model(arms));
  return SceneCamera(std::move(state));
}

sensor::SensorFrame SceneCamera::capture(const SceneState& scene_state) {
  State& s = *state_;
  std::vector<sensor::Placement> scene{
      {.model = s.lab, .w_T_o = Eigen::Isometry3d::Identity(), .name = ""},
      {.model = s.machine, .w_T_o = scene_state.lab_T_machine, .name = s.models.machine_name},
      {.model = s.object, .w_T_o = scene_state.lab_T_object, .name = s.models.object_name}};
  for (const ArmState& arm : scene_state.arms) {
    const sensor::ArmPlacement placed = sensor::place_arm(arm.shoulder_w, arm.hand_w, arm.elbow_towards_w, s.arm_geometry);
    scene.push_back({.model = s.upper_arm, .w_T_o = placed.upper_arm_w, .name = ""});
    scene.push_back({.model = s.forearm, .w_T_o = placed.forearm_w, .name = ""});
    scene.push_back({.model = s.hand, .w_T_o = placed.hand_w, .name = ""});
  }
  return s.kinect.capture(scene_state.frame_index, scene_state.lab_T_camera, scene);
}

}  // namespace vkloco::mission
