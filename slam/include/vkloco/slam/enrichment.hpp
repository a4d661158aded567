#pragma once
// Editing an enriched map's machines and waypoints (map.hpp, Enrichment): operator
// waypoints come as JSON in a machine's frame and are carried into the map through the
// machine's registered pose; registering a machine again carries its waypoints again.
//
// The waypoint file (`vkloco map waypoints --file`):
//   { "machine": "unwinder",
//     "waypoints": [ { "name": "approach", "kind": "approach",
//                      "position_m": [1.8, 0.0, 0.665], "yaw_deg": 0.0,
//                      "tolerance_m": 0.10, "tolerance_deg": 10.0 }, ... ] }
// in mission order. A waypoint is the manipulated object's pose in the machine's frame:
// its position and its rotation about the machine's z (the object stays upright on the
// floor); kind is approach, milestone or insertion. Unknown fields are errors.

#include <filesystem>
#include <string>
#include <vector>

#include "vkloco/slam/map.hpp"

namespace vkloco::slam {

// A waypoint file's content: the machine and its waypoints in the machine's frame.
struct WaypointFile {
  std::string machine;
  std::vector<Waypoint> waypoints;  // machine_T_waypoint set, map_T_waypoint not yet
};

// Reads a waypoint file. Throws vkloco::Error naming the file and the waypoint for
// malformed JSON, a missing or unknown field, a name that is empty or repeated, a kind
// that is not one of the three, a non-finite number, or a tolerance that is not > 0.
WaypointFile read_waypoints(const std::filesystem::path& path);

// Adds `machine` to the map, or replaces the one of the same name, and carries that
// machine's waypoints to its new pose.
void set_machine(Map& map, const Machine& machine);

// Replaces the waypoints of file.machine by file.waypoints, carried into the map. Throws
// vkloco::Error when the map has no such machine (it must be registered first).
void set_waypoints(Map& map, const WaypointFile& file);

}  // namespace vkloco::slam
