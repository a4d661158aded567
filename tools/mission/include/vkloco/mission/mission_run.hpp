#pragma once
// One mission in the simulated world, closed loop (paper Fig. 2; DESIGN.md "Controller"):
// every camera tick the world's truth is rendered through the head camera, perception
// (the real pipeline, or an oracle) gives the controller its estimates, the mission's FSM
// of task templates answers with a command, and the world's physics runs until the next
// tick. The result is judged on the simulation's ground truth.

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vkloco/camera/calibration.hpp"
#include "vkloco/control/actions.hpp"
#include "vkloco/control/mission.hpp"
#include "vkloco/control/obstacles.hpp"
#include "vkloco/control/robot_profile.hpp"
#include "vkloco/control/tick_log.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/sensor/synthetic_kinect.hpp"
#include "vkloco/slam/map.hpp"

namespace vkloco::mission {

enum class PerceptionMode { real, oracle };

// An injected loss of the object's estimate (a test of the controller's safety).
struct InjectedLoss {
  double start_s = 0.0;
  double duration_s = 0.0;
};

struct MissionSetup {
  control::Mission mission;
  control::RobotProfile profile;
  std::uint64_t seed = 0;
  PerceptionMode perception = PerceptionMode::real;
  bool worn_bobbin = false;
  std::optional<InjectedLoss> inject_loss;
  // Real perception: the perception's GPU device lost at this simulated time (a test of
  // its recovery, gpu::Context::inject_fault); the simulated world renders on a device of
  // its own, as a real robot's camera is not on the GPU.
  std::optional<double> inject_device_lost_s;
  std::filesystem::path models_folder;  // assets/models
  camera::Calibration calibration;      // the head camera (real perception)
  // How the head camera's depth is made (real perception): the GPU renderer, the tracker's
  // own, or CPU rays on the models as in their files, which the tracker's renderer and
  // subdivided meshes had no hand in (slower).
  sensor::DepthSource depth_source = sensor::DepthSource::gpu_render;
  // The enriched map (real perception: required; it holds the machine's registered pose and
  // its waypoints) and the map's frame in the lab (its build's ground truth).
  std::optional<slam::Map> map;
  Eigen::Isometry3d lab_T_map = Eigen::Isometry3d::Identity();
  // Oracle without a map: the map is the lab, the machine at its true pose, and the
  // waypoints those of this file (assets/waypoints/<machine>.json).
  std::filesystem::path machine_waypoints;
  // Real perception: also write the head camera's frames there as a sequence folder (depth,
  // colour, the camera's and the objects' ground truth in the lab), to replay them through
  // `vkloco track` or `vkloco slam`. Empty: none.
  std::filesystem::path record_folder;
  // Called after every tick with the time and the FSM's state (progress bars).
  std::function<void(double time_s, const std::string& state)> on_tick;
};

// One tick, as the report plots it (paper Fig. 12 and 13): the errors to the waypoint the
// object is moved to, estimated and true, and the motion being made.
struct TickSample {
  double time_s = 0.0;
  std::size_t waypoint = 0;
  std::string moving;  // "StraightObject", "TurnObjectFacing", "TurnObjectAlign" or empty
  double distance_m = 0.0, facing_deg = 0.0, align_deg = 0.0;  // estimated (NaN: no estimate)
  double true_distance_m = 0.0, true_facing_deg = 0.0, true_align_deg = 0.0;
};

struct MissionResult {
  // An autonomous mission takes the object through the machine's waypoints into its slot
  // and is judged on the insertion (inserted: in the slot, within the tolerances); an
  // interactive one on its operator's actions all carried out (completed).
  bool judged_on_insertion = true;
  bool inserted = false;
  bool completed = false;              // the FSM ended with "Done"
  std::optional<std::string> failure;  // why not inserted (or not completed)
  std::string fsm_output;              // the FSM's last output ("Done", "Timeout", ...)
  double lateral_error_m = 0.0;        // against the slot's centre line, truth
  double angle_error_deg = 0.0;
  double depth_error_m = 0.0;          // along the slot from the inserted pose
  double mission_time_s = 0.0;         // simulated
  double wall_time_s = 0.0;
  int regrasps = 0;
  int stops_on_lost = 0;
  // Real perception: SLAM poses refused because they were away from the odometry's prediction.
  int rejected_camera_jumps = 0;
  // Real perception: tracker restarts from a hypothesis around the lost object's last pose.
  int reacquisition_tries = 0;
  // Real perception: frames the GPU failed (their objects reported lost, the robot stopped).
  int gpu_faults = 0;
  std::vector<std::string> collisions;  // "time: what with what"
  std::map<std::string, int> actions;   // started, by the paper's names
  int frames = 0;
  // The object's motion over the mission, truth: its final floor pose in its start's frame.
  control::Pose2 object_moved;
  bool succeeded() const { return judged_on_insertion ? inserted : completed; }
  // The paths for the report, in the map: the robot's base and the object, true and
  // estimated, one sample per tick.
  std::vector<Eigen::Vector3d> base_path_map, object_path_map, estimated_object_path_map;
  std::vector<control::NamedTarget> waypoints;  // in the map
  std::vector<TickSample> history;
  Eigen::Isometry3d map_T_machine = Eigen::Isometry3d::Identity();  // as the map has it
  std::vector<control::FloorObstacle> obstacles;  // the controller's, in the map
};

// Runs the mission to its end (the FSM finishes) or its time limit; `log` gets one row per
// tick (the state, estimates, truth, errors to the current waypoint, the command). Throws
// vkloco::Error for a setup that does not fit (no map with real perception, a machine or
// waypoint the map lacks).
MissionResult run_mission(const gpu::Context* context, const MissionSetup& setup, control::TickLog& log);

}  // namespace vkloco::mission
