#pragma once
// A mission (assets/missions/*.json, format in assets/missions/README.md): the scene, the
// machine whose frame every pose of the file is given in, the robot profile, the object,
// the waypoints, the start, and how the mission is programmed (autonomous: MoveObject
// through the waypoints; interactive: actions given one per line). Numbers, never code.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vkloco/control/pose2.hpp"

namespace vkloco::control {

// An axis-aligned rectangle on the floor, in the machine's frame.
struct FloorBox {
  Eigen::Vector2d min_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d max_m = Eigen::Vector2d::Zero();
};

// The machine a mission's poses are given in: its name in the enriched map, its model
// and its footprint.
struct MissionMachine {
  std::string name;             // as registered in the enriched map ("unwinder")
  std::filesystem::path model;  // relative to assets/models
  FloorBox footprint;           // what a drawn start keeps clear of
};

// What the robot moves.
enum class ObjectKind { bobbin, wheelbarrow };

// The manipulated object and what grasping and rolling it needs (paper III-B: a bobbin's
// grasp targets lie between consecutive spokes, from its width, spoke count and radius).
struct MissionObject {
  ObjectKind kind = ObjectKind::bobbin;
  std::filesystem::path model;  // relative to assets/models
  double rolling_radius_m = 0.0;
  double width_m = 0.0;  // the rims' (a wheel's tyre's) outer faces apart, along the axle
  int spoke_count = 0;   // per rim (a wheel)
  double mass_kg = 0.0;
  Eigen::Vector3d rolling_axis_o = Eigen::Vector3d::UnitY();  // unit, in the object's frame
  // A wheelbarrow's grips (left, right), in its frame, where the hands hold it.
  std::array<Eigen::Vector3d, 2> grips_o{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  // What it turns about on the floor, in its frame: a wheelbarrow's wheel contact; a bobbin
  // turns about its centre (0, 0).
  Eigen::Vector2d turn_pivot_o = Eigen::Vector2d::Zero();
};

// What a waypoint is for: approaching the machine, a point on the way, or the insertion.
enum class WaypointKind { approach, milestone, insertion };

// A waypoint of the object, in the machine's frame (the format of assets/waypoints/).
struct MissionWaypoint {
  std::string name;
  WaypointKind kind = WaypointKind::milestone;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // of the object's origin
  double yaw_rad = 0.0;                                  // about the machine's z
  double tolerance_m = 0.0;
  double tolerance_rad = 0.0;
};

// Where the object's waypoints come from.
enum class WaypointSource {
  none,     // an interactive mission without waypoints
  map,      // the machine's waypoints stored in the enriched map
  mission,  // listed in the mission file
};

// The waypoints the object is moved through.
struct MissionWaypoints {
  WaypointSource source = WaypointSource::none;
  // map: these names in this order; empty: all of the machine's, in the map's order.
  std::vector<std::string> map_names;
  std::vector<MissionWaypoint> listed;  // mission
};

// Where the object and the robot's base stand at time 0, in the machine's frame. The
// object's yaw is its floor heading (rolling_floor_pose: its rolling direction).
struct MissionStart {
  Pose2 object;
  Pose2 robot;
};

// The distributions of a drawn start (draw_start): see there.
struct StartDraw {
  double object_distance_min_m = 0.0;  // from the machine's origin (the slot)
  double object_distance_max_m = 0.0;
  double heading_offset_max_rad = 0.0;  // from the direction to the slot
  double robot_distance_min_m = 0.0;    // from the object's origin
  double robot_distance_max_m = 0.0;
  double robot_bearing_min_rad = 0.0;  // of the robot from the object, from its heading
  double robot_bearing_max_rad = 0.0;
  double robot_yaw_offset_max_rad = 0.0;  // of the robot's heading from facing the object
  double clearance_m = 0.0;               // object to the machine's footprint, at least
  double robot_clearance_m = 0.0;         // robot's base to the footprint and the object
  // The scene in the machine's frame: the free floor (inside the walls) and what stands
  // on it (pillars, shelves), which the object and the robot keep their clearance from.
  FloorBox floor;
  std::vector<FloorBox> obstacles;
};

// How the mission is programmed: MoveObject through the waypoints, or the operator's
// actions one by one.
enum class Programming { autonomous, interactive };

// An operator action, by the paper's names.
enum class ActionKind { walk, walk_relative, grasp_object, release_object, straight_object, turn_object };

// One operator action (interactive programming, paper III-B's task templates), as one
// line reads: `Walk X_M Y_M YAW_DEG` (the base to a pose in the machine's frame),
// `WalkRelative` (to the stance for the next action), `GraspObject`, `ReleaseObject`,
// `StraightObject DISTANCE_M` (signed, along the object's heading), `TurnObject ANGLE_DEG`
// (signed, counter-clockwise about the vertical).
struct Action {
  ActionKind kind = ActionKind::walk;
  Pose2 target;             // walk
  double distance_m = 0.0;  // straight_object
  double angle_rad = 0.0;   // turn_object
};

// Where an interactive mission's actions come from.
enum class ActionSource {
  mission,         // Mission::actions
  command_file,    // Mission::command_file, read at run time
  standard_input,  // read at run time, a line at a time
};

// A whole mission file.
struct Mission {
  std::string name;
  std::string scene;  // "lab"
  MissionMachine machine;
  std::string profile;  // default robot profile (find_robot_profile)
  MissionObject object;
  MissionWaypoints waypoints;
  // Drawn per seed when set (draw_start), fixed_start otherwise.
  std::optional<StartDraw> draw;
  MissionStart fixed_start;
  Programming programming = Programming::autonomous;
  ActionSource action_source = ActionSource::mission;
  std::vector<Action> actions;
  std::filesystem::path command_file;  // absolute, or relative to the mission file's folder
  // Passed verbatim to the FSM (null when the mission has none).
  nlohmann::json fsm;
  double time_limit_s = 0.0;  // simulated
  double camera_rate_hz = 0.0;
};

// Reads a mission. Throws vkloco::Error naming the file and the key (by its path, e.g.
// "start.draw.clearance_m") that is missing, unknown, of the wrong type, non-finite or
// out of range, and the action that does not parse.
Mission load_mission(const std::filesystem::path& file);

// The start of `mission` for `seed`: its fixed start, or one drawn with std::mt19937_64
// seeded with `seed` (the same seed gives the same start on every platform: uniform
// numbers are made from the engine's bits, not by the library's distributions). Drawn:
// the object's distance from the slot uniform in [object_distance_min_m, max], its
// bearing from the machine's +x uniform in (-90, 90) deg, its heading uniform within
// +-heading_offset_max_rad of the direction to the slot; the robot's distance from the
// object uniform in [robot_distance_min_m, max] at a bearing from the object's heading
// uniform in [robot_bearing_min_rad, max], facing the object within
// +-robot_yaw_offset_max_rad. A draw is kept only when the object's footprint (2 *
// rolling radius along its heading, width across) lies at x > 0, clearance_m inside the
// floor and from the machine's footprint and the obstacles, and the robot's base
// robot_clearance_m inside the floor and from all of them and the object; vkloco::Error
// when 10000 draws find no such start.
MissionStart draw_start(const Mission& mission, std::uint64_t seed);

// The action on one line of a command file or of stdin (`where` names it in errors,
// e.g. "commands.txt:3"); nullopt for a blank line or a `#` comment. vkloco::Error
// naming `where` for an unknown action, a wrong count of parameters or a bad number.
std::optional<Action> parse_action_line(std::string_view line, std::string_view where);

// The names of the mission file's action, object and waypoint kinds.
std::string_view to_string(ActionKind kind);
std::string_view to_string(ObjectKind kind);  // "bobbin", "wheelbarrow"
std::string_view to_string(WaypointKind kind);  // "approach", "milestone", "insertion"

}  // namespace vkloco::control
