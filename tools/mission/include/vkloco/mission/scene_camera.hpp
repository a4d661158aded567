#pragma once
// The robot's head camera in the simulated world (issue 10: "every camera tick the head
// camera's depth and RGB are rendered by engine/sensor from the simulated scene, robot arms
// included"): the lab, the machine and the manipulated object where the world's physics
// put them, and the robot's arms from its shoulders to its hands, through the synthetic
// Azure Kinect and its noise.

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "vkloco/camera/calibration.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/sensor/robot_arms.hpp"
#include "vkloco/sensor/synthetic_kinect.hpp"

namespace vkloco::mission {

struct SceneModels {
  std::filesystem::path lab;      // static scenery (assets/models/lab.glb)
  std::filesystem::path machine;  // the target machine (unwinder.glb), reported as `machine_name`
  std::string machine_name = "unwinder";
  std::filesystem::path object;   // the manipulated object (bobbin.glb), reported as `object_name`
  std::string object_name = "bobbin";
};

struct ArmState {
  Eigen::Vector3d shoulder_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d hand_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d elbow_towards_w = -Eigen::Vector3d::UnitZ();  // the direction the elbow bends to
};

// Where everything is at one camera tick, in the lab's frame.
struct SceneState {
  std::uint64_t frame_index = 0;
  Eigen::Isometry3d lab_T_camera = Eigen::Isometry3d::Identity();  // the depth camera
  Eigen::Isometry3d lab_T_machine = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d lab_T_object = Eigen::Isometry3d::Identity();
  std::vector<ArmState> arms;  // none, one or two
};

class SceneCamera {
 public:
  // Loads and subdivides the models for the lens (as the synthetic scenarios do). Throws
  // vkloco::Error naming a model file that cannot be loaded.
  static SceneCamera create(const gpu::Context& context, const camera::Calibration& calibration,
                            const SceneModels& models, const sensor::SensorOptions& options,
                            const sensor::ArmGeometry& arms = {});
  ~SceneCamera();
  SceneCamera(SceneCamera&&) noexcept;
  SceneCamera& operator=(SceneCamera&&) noexcept;

  // One frame: depth, colour (when the options ask for it) and their truth, the machine and
  // the object in the depth camera under their names.
  sensor::SensorFrame capture(const SceneState& state);

 private:
  struct State;
  explicit SceneCamera(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace vkloco::mission
