#include "vkloco/mission/mission_run.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <fstream>
#include <iostream>
#include <limits>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>

#include "vkloco/control/action_feed.hpp"
#include "vkloco/control/fsm.hpp"
#include "vkloco/control/head_camera.hpp"
#include "vkloco/control/move_decision.hpp"
#include "vkloco/control/pose2.hpp"
#include "vkloco/error.hpp"
#include "vkloco/io/sequence.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/mission/estimates.hpp"
#include "vkloco/mission/reacquire.hpp"
#include "vkloco/mission/scene_camera.hpp"
#include "vkloco/perception/pipeline.hpp"
#include "vkloco/sensor/scenario.hpp"
#include "vkloco/sim/world.hpp"
#include "vkloco/slam/enrichment.hpp"

namespace vkloco::mission {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// The insertion's tolerances (paper V): +-5 cm laterally, +-4.4 deg, and the axle within
// 5 cm of its inserted pose along the slot (against the chock).
constexpr double kLateralToleranceM = 0.05;
constexpr double kAngleToleranceDeg = 4.4;
constexpr double kDepthToleranceM = 0.05;
// A lost object is searched for (reacquire.hpp) after this long, each hypothesis tracked
// for the second.
constexpr double kReacquireAfterS = 1.0;
constexpr double kHypothesisS = 0.5;

// The machine's registered pose and the waypoints in the map, from the enriched map or,
// for the oracle without one, from the machine's true pose and its waypoint file.
struct MapTargets {
  Eigen::Isometry3d map_T_machine = Eigen::Isometry3d::Identity();
  std::vector<control::NamedTarget> waypoints;
};

control::NamedTarget named_target(const std::string& name, const Eigen::Isometry3d& map_T_waypoint, double tolerance_m,
                                  double tolerance_rad) {
  return {.name = name,
          .target = {.pose = control::floor_pose(map_T_waypoint),
                     .tolerance_m = tolerance_m,
                     .tolerance_rad = tolerance_rad,
                     .align_required = true}};
}

MapTargets map_targets(const MissionSetup& setup, const Eigen::Isometry3d& lab_T_machine) {
  const control::Mission& mission = setup.mission;
  // The enriched map's layers only (its keyframes and cloud are not needed here).
  slam::Map oracle_map;
  if (!setup.map) {
    if (setup.perception != PerceptionMode::oracle) throw Error("mission: the real perception needs an enriched map");
    slam::set_machine(oracle_map, {.name = mission.machine.name, .model = mission.machine.model.string(),
                                   .map_T_machine = setup.lab_T_map.inverse() * lab_T_machine});
    slam::set_waypoints(oracle_map, slam::read_waypoints(setup.machine_waypoints));
  }
  const slam::Map& map = setup.map ? *setup.map : oracle_map;
  const auto machine = std::find_if(map.enrichment.machines.begin(), map.enrichment.machines.end(),
                                    [&](const slam::Machine& m) { return m.name == mission.machine.name; });
  if (machine == map.enrichment.machines.end()) {
    throw Error("mission " + mission.name + ": the map has no machine \"" + mission.machine.name +
                "\" (register it with vkloco map register)");
  }
  MapTargets targets{.map_T_machine = machine->map_T_machine, .waypoints = {}};
  switch (mission.waypoints.source) {
    case control::WaypointSource::none: break;
    case control::WaypointSource::mission:
      for (const control::MissionWaypoint& w : mission.waypoints.listed) {
        const Eigen::Isometry3d machine_T_waypoint =
            Eigen::Translation3d(w.position_m) * Eigen::AngleAxisd(w.yaw_rad, Eigen::Vector3d::UnitZ());
        targets.waypoints.push_back(
            named_target(w.name, targets.map_T_machine * machine_T_waypoint, w.tolerance_m, w.tolerance_rad));
      }
      break;
    case control::WaypointSource::map: {
      std::vector<const slam::Waypoint*> ordered;
      for (const slam::Waypoint& w : map.enrichment.waypoints) {
        if (w.machine == mission.machine.name) ordered.push_back(&w);
      }
      if (!mission.waypoints.map_names.empty()) {
        std::vector<const slam::Waypoint*> named;
        for (const std::string& name : mission.waypoints.map_names) {
          const auto it = std::find_if(ordered.begin(), ordered.end(), [&](const slam::Waypoint* w) { return w->name == name; });
          if (it == ordered.end()) {
            throw Error("mission " + mission.name + ": the map has no waypoint \"" + name + "\" of " + mission.machine.name);
          }
          named.push_back(*it);
        }
        ordered = named;
      }
      for (const slam::Waypoint* w : ordered) {
        targets.waypoints.push_back(named_target(w->name, w->map_T_waypoint, w->tolerance_m, w->tolerance_rad));
      }
      break;
    }
  }
  return targets;
}

// The machine's footprint, what the start's draw keeps clear of (pillars, shelves) and the
// walls round its floor, in the map: the mission file gives them in the machine's frame,
// the map has the machine.
std::vector<control::FloorObstacle> floor_obstacles(const control::Mission& mission,
                                                    const Eigen::Isometry3d& map_T_machine) {
  const control::Pose2 map_machine = control::floor_pose(map_T_machine);
  const auto in_map = [&](const std::string& name, const control::FloorBox& box) {
    const Eigen::Vector2d centre = 0.5 * (box.min_m + box.max_m);
    const Eigen::Vector2d half = 0.5 * (box.max_m - box.min_m);
    return control::FloorObstacle{.name = name,
                                  .centre = control::compose(map_machine, {centre.x(), centre.y(), 0.0}),
                                  .half_length_m = half.x(),
                                  .half_width_m = half.y()};
  };
  std::vector<control::FloorObstacle> obstacles{in_map(mission.machine.name, mission.machine.footprint)};
  obstacles.front().goal_machine = true;
  if (mission.draw) {
    for (std::size_t i = 0; i < mission.draw->obstacles.size(); ++i) {
      obstacles.push_back(in_map("obstacle " + std::to_string(i), mission.draw->obstacles[i]));
    }
    // The walls round the floor, as strips outside its edges (how thick they are does not
    // matter to what keeps clear of them).
    constexpr double kWallM = 0.2;
    const Eigen::Vector2d lo = mission.draw->floor.min_m;
    const Eigen::Vector2d hi = mission.draw->floor.max_m;
    const std::array<std::pair<const char*, control::FloorBox>, 4> walls{{
        {"wall -x", {.min_m = {lo.x() - kWallM, lo.y() - kWallM}, .max_m = {lo.x(), hi.y() + kWallM}}},
        {"wall +x", {.min_m = {hi.x(), lo.y() - kWallM}, .max_m = {hi.x() + kWallM, hi.y() + kWallM}}},
        {"wall -y", {.min_m = {lo.x(), lo.y() - kWallM}, .max_m = {hi.x(), lo.y()}}},
        {"wall +y", {.min_m = {lo.x(), hi.y()}, .max_m = {hi.x(), hi.y() + kWallM}}},
    }};
    for (const auto& [name, box] : walls) obstacles.push_back(in_map(name, box));
  }
  return obstacles;
}

// The height of the object's origin above the floor as it stands: a bobbin's axle, a
// wheelbarrow's origin on the floor (assets/models/README.md).
double object_origin_height_m(const control::MissionObject& object) {
  return object.kind == control::ObjectKind::bobbin ? object.rolling_radius_m : 0.0;
}

// An interactive mission's actions, from its file's list, its command file (opened into
// `file`, which must outlive the feed) or the standard input; null for an autonomous one.
std::unique_ptr<control::ActionFeed> action_feed(const control::Mission& mission, const Eigen::Isometry3d& map_T_machine,
                                                 std::ifstream& file) {
  if (mission.programming != control::Programming::interactive) return nullptr;
  const control::Pose2 map_machine = control::floor_pose(map_T_machine);
  switch (mission.action_source) {
    case control::ActionSource::mission: return std::make_unique<control::ActionFeed>(mission.actions, map_machine);
    case control::ActionSource::command_file:
      file.open(mission.command_file);
      if (!file) {
        throw Error("mission " + mission.name + ": cannot read its command file " + mission.command_file.string());
      }
      return std::make_unique<control::ActionFeed>(file, mission.command_file.string(), map_machine);
    case control::ActionSource::standard_input:
      return std::make_unique<control::ActionFeed>(std::cin, "stdin", map_machine);
  }
  return nullptr;
}

sim::WorldSpec world_spec(const MissionSetup& setup, const control::MissionStart& start_machine,
                          const Eigen::Isometry3d& lab_T_machine) {
  const control::Pose2 lab_machine = control::floor_pose(lab_T_machine);
  sim::WorldSpec spec;
  spec.profile = setup.profile;
  const control::MissionObject& object = setup.mission.object;
  spec.object = object.kind;
  if (object.kind == control::ObjectKind::bobbin) {
    spec.bobbin.rim_radius_m = object.rolling_radius_m;
    spec.bobbin.mass_kg = object.mass_kg;
  } else {
    spec.wheelbarrow.wheel_radius_m = object.rolling_radius_m;
    spec.wheelbarrow.wheel_width_m = object.width_m;
    spec.wheelbarrow.mass_kg = object.mass_kg;
  }
  spec.object_start = control::compose(lab_machine, start_machine.object);
  spec.robot_start = control::compose(lab_machine, start_machine.robot);
  spec.worn_bobbin = setup.worn_bobbin;
  spec.lab_T_unwinder = lab_T_machine;
  spec.seed = setup.seed;
  return spec;
}

// The real perception in the loop: the head camera renders the world, the pipeline tracks,
// masks and localizes.
class RealPerception {
 public:
  RealPerception(const gpu::Context& context, const MissionSetup& setup, const Eigen::Isometry3d& map_T_object_start,
                 const Eigen::Isometry3d& map_T_camera_start)
      : setup_(setup),
        perception_context_(context),
        world_context_(gpu::Context::create(context.options())),
        camera_(SceneCamera::create(world_context_, setup.calibration,
                                    {.lab = setup.models_folder / "lab.glb",
                                     .machine = setup.models_folder / setup.mission.machine.model,
                                     .machine_name = setup.mission.machine.name,
                                     .object = setup.models_folder / setup.mission.object.model,
                                     .object_name = setup.mission.object.model.stem().string()},
                                    {.seed = setup.seed, .depth_source = setup.depth_source})),
        pipeline_(perception::Pipeline::create(
            context, setup.calibration,
            {{.name = setup.mission.object.model.stem().string(), .model = mesh::load_model(setup.models_folder / setup.mission.object.model),
              .rolling_axis_o = setup.mission.object.rolling_axis_o,
              .round_about_axis = setup.mission.object.kind == control::ObjectKind::bobbin}},
            *setup.map, pipeline_options(), robot_parts())),
        start_map_T_object_(map_T_object_start) {
    // Where the mission says the robot starts: the SLAM looks for the camera there first.
    pipeline_.set_camera_prior(map_T_camera_start);
    if (!setup.record_folder.empty()) {
      recorder_.emplace(io::SequenceWriter::create(setup.record_folder, setup.calibration, {.overwrite = true}));
    }
  }

  control::Estimates estimate(std::uint64_t frame_index, double time_s, const sim::Truth& truth,
                              const control::RobotFeedback& feedback, const Eigen::Isometry3d& lab_T_machine) {
    SceneState scene{.frame_index = frame_index,
                     .lab_T_camera = truth.w_T_c,
                     .lab_T_machine = lab_T_machine,
                     .lab_T_object = truth.lab_T_object,
                     .arms = {}};
    for (std::size_t hand = 0; hand < 2; ++hand) {
      const double outward = hand == 0 ? 1.0 : -1.0;
      const Eigen::Vector3d outward_w =
          control::to_isometry(truth.base).linear() * Eigen::Vector3d(0.0, outward, -1.0);
      scene.arms.push_back({.shoulder_w = truth.shoulders[hand], .hand_w = truth.hands[hand], .elbow_towards_w = outward_w});
    }
    const sensor::SensorFrame frame = camera_.capture(scene);
    if (recorder_) record(time_s, frame);
    if (setup_.inject_device_lost_s && time_s >= *setup_.inject_device_lost_s && !device_lost_injected_) {
      perception_context_.inject_fault(gpu::InjectedFault::device_lost);
      device_lost_injected_ = true;
    }
    const Eigen::Vector3d gravity_depth = truth.w_T_c.linear().transpose() * -Eigen::Vector3d::UnitZ();
    // The head's kinematics on the odometry's base; its sway, a few centimetres, is left to the SLAM.
    const Eigen::Isometry3d odom_T_depth =
        control::to_isometry(feedback.odometry) * control::base_T_camera(setup_.profile);
    const perception::FrameResult result =
        pipeline_.process({.depth_time_s = time_s, .depth = frame.depth, .color_time_s = time_s,
                           .color = *frame.rgb, .gravity_depth = gravity_depth, .odom_T_depth = odom_T_depth,
                           .robot_parts = robot_part_poses(scene.arms, truth.w_T_c)});
    if (result.refused_slam_pose) ++rejected_jumps_;
    // The frame's objects come back lost: the controller stops the robot and looks again.
    if (result.gpu_fault) {
      ++gpu_faults_;
      std::cerr << "\nmission: " << time_s << " s: " << *result.gpu_fault << "; the robot stops\n";
    }
    last_tracker_ = result.objects.at(0).estimate;
    if (!placed_ && result.map_T_depth) {
      pipeline_.place_object(0, start_map_T_object_);
      placed_ = true;
      next_try_s_ = time_s + kReacquireAfterS;
    }
    const control::Estimates e =
        estimates_from(result, time_s, 0, setup_.mission.object.rolling_axis_o, setup_.profile);
    if (e.object_quality == control::Quality::good) {
      last_good_map_T_object_ = e.map_T_object;
      search_.clear();
      next_try_s_ = time_s + kReacquireAfterS;
    } else if (placed_ && time_s >= next_try_s_) {
      // Re-acquired from around its last pose in the map (where the mission placed it, if
      // it has not been confirmed yet: a start pose a few centimetres off, or a first
      // camera pose that was), seen from the camera's current pose: one hypothesis after
      // the other, nearest first, over again until one tracks.
      if (search_.empty()) {
        const control::MissionObject& object = setup_.mission.object;
        const double rolling_m = object.kind == control::ObjectKind::bobbin ? object.rolling_radius_m : 0.0;
        search_ = reacquisition_hypotheses(last_good_map_T_object_.value_or(start_map_T_object_),
                                           object.rolling_axis_o, rolling_m);
        tried_ = 0;
      }
      pipeline_.place_object(0, search_[tried_++ % search_.size()]);
      ++reacquisition_tries_;
      next_try_s_ = time_s + kHypothesisS;
    }
    return e;
  }

  int rejected_jumps() const { return rejected_jumps_; }
  int reacquisition_tries() const { return reacquisition_tries_; }
  int gpu_faults() const { return gpu_faults_; }
  // The tracker's figures of the object in the last frame, from which its quality comes.
  const track::ObjectEstimate& last_tracker_estimate() const { return last_tracker_; }

  void finish() {
    pipeline_.slam().forget_temporary();
    if (recorder_) recorder_->finish();
  }

 private:
  // The arms the head camera sees, as SceneCamera draws them: masked out of the SLAM's
  // frames at the poses the robot's own kinematics give (its shoulders, hands and head).
  static std::vector<perception::RobotPartSpec> robot_parts() {
    const sensor::ArmGeometry arms;
    return {{.name = "upper arm", .model = sensor::arm_segment_model(arms.upper_arm_m, arms)},
            {.name = "forearm", .model = sensor::arm_segment_model(arms.forearm_m, arms)},
            {.name = "hand", .model = sensor::hand_model(arms)}};
  }

  static std::vector<perception::RobotPartPose> robot_part_poses(const std::vector<ArmState>& arms,
                                                                 const Eigen::Isometry3d& lab_T_depth) {
    const sensor::ArmGeometry geometry;
    const Eigen::Isometry3d depth_T_lab = lab_T_depth.inverse();
    std::vector<perception::RobotPartPose> poses;
    for (const ArmState& arm : arms) {
      const sensor::ArmPlacement placed = sensor::place_arm(arm.shoulder_w, arm.hand_w, arm.elbow_towards_w, geometry);
      poses.push_back({.part = 0, .depth_T_part = depth_T_lab * placed.upper_arm_w});
      poses.push_back({.part = 1, .depth_T_part = depth_T_lab * placed.forearm_w});
      poses.push_back({.part = 2, .depth_T_part = depth_T_lab * placed.hand_w});
    }
    return poses;
  }

  static perception::PipelineOptions pipeline_options() {
    perception::PipelineOptions options;
    options.slam.mode = slam::Mode::map_localize;
    options.slam.deterministic = true;
    return options;
  }

  void record(double time_s, const sensor::SensorFrame& frame) {
    recorder_->add_depth(time_s, frame.depth);
    if (frame.rgb) recorder_->add_rgb(time_s, *frame.rgb);
    recorder_->add_groundtruth(time_s, frame.w_T_c);
    for (const sensor::ObjectTruth& object : frame.objects) recorder_->add_object(time_s, object.name, object.c_T_o);
  }

  const MissionSetup& setup_;
  std::optional<io::SequenceWriter> recorder_;
  gpu::Context perception_context_;  // the one the pipeline was made on (faults are injected there)
  gpu::Context world_context_;       // the simulated camera's
  bool device_lost_injected_ = false;
  SceneCamera camera_;
  perception::Pipeline pipeline_;
  Eigen::Isometry3d start_map_T_object_;
  bool placed_ = false;
  std::optional<Eigen::Isometry3d> last_good_map_T_object_;
  double next_try_s_ = 0.0;
  std::vector<Eigen::Isometry3d> search_;
  std::size_t tried_ = 0;
  int reacquisition_tries_ = 0;
  int rejected_jumps_ = 0;
  int gpu_faults_ = 0;
  track::ObjectEstimate last_tracker_;
};

// The tick log's columns that the loop fills (the FSM adds "state", the actions theirs).
void add_columns(control::TickLog& log) {
  for (const char* column :
       {"est_base_x_m", "est_base_y_m", "est_base_yaw_deg", "est_object_x_m", "est_object_y_m", "est_object_yaw_deg",
        "true_base_x_m", "true_base_y_m", "true_base_yaw_deg", "true_object_x_m", "true_object_y_m",
        "true_object_yaw_deg", "waypoint", "distance_m", "lateral_m", "facing_deg", "align_deg", "true_distance_m",
        "true_facing_deg", "true_align_deg", "speed_cmd_mps", "yaw_rate_cmd_degps", "steps_left", "holding",
        "collisions", "tracker_model_pixels", "tracker_inlier_ratio", "tracker_rms_mm", "tracker_constraint"}) {
    log.add_number(column);
  }
  log.add_text("localization");
  log.add_text("object_quality");
}

void log_pose(control::TickLog& log, const std::string& prefix, const control::Pose2& pose) {
  log.set(prefix + "x_m", pose.x_m);
  log.set(prefix + "y_m", pose.y_m);
  log.set(prefix + "yaw_deg", pose.yaw_rad * kRadToDeg);
}

// The tracker's own figures (the oracle has none: left empty).
void log_tracker(control::TickLog& log, const track::ObjectEstimate& estimate) {
  log.set("tracker_model_pixels", double(estimate.model_pixels));
  log.set("tracker_inlier_ratio", estimate.inlier_ratio);
  log.set("tracker_rms_mm", estimate.rms_m * 1e3);
  log.set("tracker_constraint", estimate.constraint);
}

std::string collision_text(const sim::Collision& c) {
  std::ostringstream text;
  text.precision(1);
  text << std::fixed << c.time_s << " s: " << c.what << " with " << c.with;
  return text.str();
}

}  // namespace

MissionResult run_mission(const gpu::Context* context, const MissionSetup& setup, control::TickLog& log) {
  const control::Mission& mission = setup.mission;
  if (setup.perception == PerceptionMode::real && (context == nullptr || !setup.map)) {
    throw Error("mission " + mission.name + ": the real perception needs a GPU device and an enriched map");
  }
  const auto wall_start = std::chrono::steady_clock::now();
  const Eigen::Isometry3d lab_T_machine = sensor::lab_T_unwinder();
  const Eigen::Isometry3d map_T_lab = setup.lab_T_map.inverse();
  const control::Pose2 lab_map = control::floor_pose(setup.lab_T_map);  // the map's floor frame in the lab
  const MapTargets targets = map_targets(setup, lab_T_machine);
  const control::MissionStart start = control::draw_start(mission, setup.seed);
  sim::World world = sim::World::create(world_spec(setup, start, lab_T_machine));

  control::ActionContext actions;
  actions.profile = setup.profile;
  actions.object = {.rolling_radius_m = mission.object.rolling_radius_m,
                    .width_m = mission.object.width_m,
                    .spoke_count = mission.object.spoke_count};
  if (mission.object.kind == control::ObjectKind::wheelbarrow) {
    actions.grips_o = mission.object.grips_o;
    actions.turn_pivot_o = mission.object.turn_pivot_o;
    actions.thresholds.align_modulo_pi = false;  // it has a front
  }
  actions.waypoints = targets.waypoints;
  actions.obstacles = floor_obstacles(mission, targets.map_T_machine);
  std::ifstream command_file;
  const std::unique_ptr<control::ActionFeed> feed = action_feed(mission, targets.map_T_machine, command_file);
  actions.feed = feed.get();
  control::StateFactory factory;
  control::register_actions(factory, actions);
  const bool interactive = mission.programming == control::Programming::interactive;
  const nlohmann::json default_fsm = interactive ? control::interactive_mission_fsm() : control::waypoint_mission_fsm();
  control::Fsm fsm(mission.fsm.is_null() ? default_fsm : mission.fsm, factory, mission.name + ": fsm");
  fsm.add_state_column(log);
  add_columns(log);

  const Eigen::Isometry3d map_T_object_start =
      targets.map_T_machine * control::to_isometry(start.object, object_origin_height_m(mission.object));
  std::unique_ptr<RealPerception> real;
  std::unique_ptr<OraclePerception> oracle;
  if (setup.perception == PerceptionMode::real) {
    const Eigen::Isometry3d map_T_camera_start =
        targets.map_T_machine * control::to_isometry(start.robot) * control::base_T_camera(setup.profile);
    real = std::make_unique<RealPerception>(*context, setup, map_T_object_start, map_T_camera_start);
  } else {
    oracle = std::make_unique<OraclePerception>(map_T_lab, mission.object.rolling_axis_o, setup.profile,
                                                OracleNoise{.seed = setup.seed});
  }

  const control::Pose2 object_at_start = world.truth().object;
  MissionResult result;
  result.waypoints = targets.waypoints;
  result.obstacles = actions.obstacles;
  result.map_T_machine = targets.map_T_machine;
  const double dt_s = 1.0 / mission.camera_rate_hz;
  control::Command command;
  std::uint64_t frame = 0;
  double t = 0.0;
  for (; t <= mission.time_limit_s && !fsm.finished(); t += dt_s, ++frame) {
    const sim::Truth truth = world.truth();
    const control::RobotFeedback feedback = world.feedback();
    control::Estimates estimates = real ? real->estimate(frame, t, truth, feedback, lab_T_machine)
                                        : oracle->estimate(t, truth.w_T_c, truth.lab_T_object);
    if (setup.inject_loss && t >= setup.inject_loss->start_s && t < setup.inject_loss->start_s + setup.inject_loss->duration_s) {
      estimates.object_quality = control::Quality::lost;
    }
    control::Tick tick{.time_s = t, .estimates = estimates, .feedback = feedback, .command = command, .log = log};
    fsm.run(tick);

    const control::Pose2 true_object = control::floor_pose(map_T_lab * control::to_isometry(truth.object));
    const control::Pose2 true_base = control::floor_pose(map_T_lab * control::to_isometry(truth.base));
    log_pose(log, "est_base_", estimates.base);
    log_pose(log, "est_object_", estimates.object);
    log_pose(log, "true_base_", true_base);
    log_pose(log, "true_object_", true_object);
    log.set("localization", control::to_string(estimates.localization));
    log.set("object_quality", control::to_string(estimates.object_quality));
    log.set("waypoint", double(actions.waypoint));
    TickSample sample{.time_s = t, .waypoint = actions.waypoint, .moving = actions.moving};
    if (!actions.waypoints.empty()) {
      const control::MoveTarget& target =
          actions.waypoints[std::min(actions.waypoint, actions.waypoints.size() - 1)].target;
      const control::MoveErrors estimated = control::move_errors(estimates.object, target);
      const control::MoveErrors real_errors = control::move_errors(true_object, target);
      const bool seen = estimates.object_quality != control::Quality::lost;
      const double nan = std::numeric_limits<double>::quiet_NaN();
      sample.distance_m = seen ? estimated.distance_m : nan;
      sample.facing_deg = seen ? estimated.facing_rad * kRadToDeg : nan;
      sample.align_deg = seen ? estimated.align_rad * kRadToDeg : nan;
      sample.true_distance_m = real_errors.distance_m;
      sample.true_facing_deg = real_errors.facing_rad * kRadToDeg;
      sample.true_align_deg = real_errors.align_rad * kRadToDeg;
      log.set("distance_m", estimated.distance_m);
      log.set("lateral_m", estimated.lateral_m);
      log.set("facing_deg", estimated.facing_rad * kRadToDeg);
      log.set("align_deg", estimated.align_rad * kRadToDeg);
      log.set("true_distance_m", real_errors.distance_m);
      log.set("true_facing_deg", real_errors.facing_rad * kRadToDeg);
      log.set("true_align_deg", real_errors.align_rad * kRadToDeg);
    }
    log.set("speed_cmd_mps", command.object_speed_mps);
    log.set("yaw_rate_cmd_degps", command.object_yaw_rate_radps * kRadToDeg);
    log.set("steps_left", double(feedback.steps_left));
    log.set("holding", double(int(feedback.holding[0]) + int(feedback.holding[1])));
    log.set("collisions", double(truth.collisions.size()));
    if (real) log_tracker(log, real->last_tracker_estimate());
    log.record_row(t);
    result.history.push_back(sample);
    result.base_path_map.push_back(control::to_isometry(true_base).translation());
    result.object_path_map.push_back(control::to_isometry(true_object).translation());
    if (estimates.object_quality == control::Quality::good) {
      result.estimated_object_path_map.push_back(control::to_isometry(estimates.object).translation());
    }
    if (setup.on_tick) setup.on_tick(t, fsm.current_state());

    // The controller plans in the map, the world walks in the lab.
    control::Command lab_command = command;
    for (control::Footstep& step : lab_command.footsteps) step.foot = control::compose(lab_map, step.foot);
    world.apply(lab_command);
    command.replan = false;
    world.step(dt_s);
  }
  if (real) {
    real->finish();
    result.rejected_camera_jumps = real->rejected_jumps();
    result.reacquisition_tries = real->reacquisition_tries();
    result.gpu_faults = real->gpu_faults();
  }

  const sim::Truth truth = world.truth();
  // A wheelbarrow has no slot to be judged against.
  const sim::InsertionError insertion =
      mission.object.kind == control::ObjectKind::bobbin ? world.insertion_error(lab_T_machine) : sim::InsertionError{};
  result.waypoints = actions.waypoints;  // with the detours the controller added
  result.frames = int(frame);
  result.mission_time_s = t;
  result.fsm_output = fsm.finished() ? fsm.output() : "";
  result.lateral_error_m = insertion.lateral_m;
  result.angle_error_deg = insertion.yaw_rad * kRadToDeg;
  result.depth_error_m = insertion.depth_m;
  result.regrasps = actions.counts.regrasps;
  result.stops_on_lost = actions.counts.stops_on_lost;
  result.actions = actions.counts.started;
  for (const sim::Collision& c : truth.collisions) result.collisions.push_back(collision_text(c));
  const bool within = insertion.in_slot && std::abs(insertion.lateral_m) <= kLateralToleranceM &&
                      std::abs(result.angle_error_deg) <= kAngleToleranceDeg &&
                      std::abs(insertion.depth_m) <= kDepthToleranceM;
  result.completed = fsm.finished() && fsm.output() == "Done";
  // In the slot within the tolerances, and the controller done with it: a bobbin that
  // reached the slot while the robot went on pushing it until the time limit is a failure.
  result.inserted = within && result.completed;
  result.judged_on_insertion = !interactive && mission.object.kind == control::ObjectKind::bobbin;
  result.object_moved = control::relative(object_at_start, truth.object);
  if (!fsm.finished()) {
    result.failure = "the time limit of " + std::to_string(int(mission.time_limit_s)) + " s was reached in " +
                     fsm.current_state();
  } else if (fsm.output() != "Done") {
    result.failure = "the controller stopped: " + fsm.output() + " in " + fsm.current_state();
  } else if (!interactive && !insertion.in_slot) {
    result.failure = "the object is not in the slot";
  } else if (!interactive && !within) {
    std::ostringstream why;
    why.precision(3);
    why << "outside the tolerance: lateral " << insertion.lateral_m << " m, angle " << result.angle_error_deg
        << " deg, depth " << insertion.depth_m << " m";
    result.failure = why.str();
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace vkloco::mission
