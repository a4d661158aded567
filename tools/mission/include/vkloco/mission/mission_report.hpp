#pragma once
// A mission's report folder (issue 10, deliverable 6): summary.json, the tick log
// ticks.csv, the paper's Fig. 12 and 13 as SVG (distance, facing and align angles to the
// current waypoint over time, the forward and turn phases shaded, the thresholds drawn), a
// top view of the map with the robot's and the object's paths (top_view.png), and
// index.html, which holds all of it and opens without a network. Every file is written
// atomically.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "vkloco/control/mission.hpp"
#include "vkloco/control/robot_profile.hpp"
#include "vkloco/control/tick_log.hpp"
#include "vkloco/mission/mission_run.hpp"
#include "vkloco/slam/map.hpp"

namespace vkloco::mission {

// The summary as summary.json holds it: inserted, failure (null or the reason),
// lateral_error_m, angle_error_deg, mission_time_s, regrasps, collisions (the count), actions
// (started, by name), and the run's particulars (mission, profile, seed, perception, the
// collision list, wall time, real-time factor).
nlohmann::json summary_json(const MissionResult& result, const MissionSetup& setup);

// Writes the report into `folder` (created if needed). `map`: the enriched map whose cloud
// the top view draws under the paths, if any.
void write_mission_report(const std::filesystem::path& folder, const MissionResult& result, const MissionSetup& setup,
                          const control::TickLog& log, const slam::Map* map);

}  // namespace vkloco::mission
