// Fuzz target: load_mission() on a mission file (assets/missions/README.md) and, for a
// mission that loads, draw_start() with a fixed seed, as `vkloco mission` does before its
// first tick; then parse_action_line() on each line of the same bytes, the reader of an
// interactive mission's command file.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "checks.hpp"
#include "fuzz_support.hpp"
#include "vkloco/control/mission.hpp"

namespace {

using vkloco::fuzz::require;
namespace control = vkloco::control;

void require_finite(const control::Pose2& pose, std::string_view what) {
  require(std::isfinite(pose.x_m) && std::isfinite(pose.y_m) && std::isfinite(pose.yaw_rad),
          std::string(what) + " is not finite");
}

void require_valid(const control::Mission& mission) {
  require(std::isfinite(mission.time_limit_s) && mission.time_limit_s > 0.0, "a time limit that is not positive");
  require(std::isfinite(mission.camera_rate_hz) && mission.camera_rate_hz > 0.0,
          "a camera rate that is not positive");
  const control::MissionObject& object = mission.object;
  require(std::isfinite(object.rolling_radius_m) && object.rolling_radius_m > 0.0 &&
              std::isfinite(object.width_m) && object.width_m > 0.0 && std::isfinite(object.mass_kg) &&
              object.mass_kg > 0.0,
          "an object whose radius, width or mass is not positive");
  require(std::abs(object.rolling_axis_o.norm() - 1.0) < 1e-6, "a rolling axis that is not a unit vector");
  for (const control::MissionWaypoint& waypoint : mission.waypoints.listed) {
    require(vkloco::fuzz::all_finite(waypoint.position_m) && std::isfinite(waypoint.yaw_rad) &&
                std::isfinite(waypoint.tolerance_m) && std::isfinite(waypoint.tolerance_rad),
            "a waypoint that is not finite");
  }
  for (const control::Action& action : mission.actions) {
    require_finite(action.target, "an action's target");
    require(std::isfinite(action.distance_m) && std::isfinite(action.angle_rad), "an action that is not finite");
  }
  if (!mission.draw) require_finite(mission.fixed_start.object, "the fixed start's object");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = vkloco::fuzz::write_input("mission.json", data, size);
  vkloco::fuzz::returns_or_throws_error([&] {
    const control::Mission mission = control::load_mission(path);
    require_valid(mission);
    const control::MissionStart start = control::draw_start(mission, 1);
    require_finite(start.object, "the start's object");
    require_finite(start.robot, "the start's robot");
  });
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::size_t line_number = 0;
  for (std::size_t begin = 0; begin <= text.size();) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    const std::string where = "commands.txt:" + std::to_string(++line_number);
    vkloco::fuzz::returns_or_throws_error([&] {
      if (const auto action = control::parse_action_line(text.substr(begin, end - begin), where)) {
        require_finite(action->target, "an action line's target");
        require(std::isfinite(action->distance_m) && std::isfinite(action->angle_rad),
                "an action line that is not finite");
      }
    });
    begin = end + 1;
  }
  return 0;
}
