// Waypoint files and carrying waypoints into a map through their machine's pose.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "vkloco/error.hpp"
#include "vkloco/slam/enrichment.hpp"

namespace vkloco::slam {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const std::filesystem::path kUnwinderWaypoints = VKLOCO_ASSETS_DIR "/waypoints/unwinder.json";

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / name;
  std::ofstream(path) << text;
  return path;
}

Machine unwinder_at(double x, double y, double yaw_rad) {
  Machine m{.name = "unwinder", .model = "unwinder.glb"};
  m.map_T_machine.translation() = Eigen::Vector3d(x, y, 0.0);
  m.map_T_machine.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return m;
}

TEST(Waypoints, TheUnwindersFileHoldsTheBobbinsWayIntoTheSlot) {
  const WaypointFile file = read_waypoints(kUnwinderWaypoints);
  EXPECT_EQ(file.machine, "unwinder");
  ASSERT_EQ(file.waypoints.size(), 3u);
  EXPECT_EQ(file.waypoints[0].kind, WaypointKind::approach);
  EXPECT_EQ(file.waypoints[2].kind, WaypointKind::insertion);
  EXPECT_EQ(file.waypoints[2].name, "inserted");
  EXPECT_TRUE(file.waypoints[2].machine_T_waypoint.translation().isApprox(Eigen::Vector3d(0, 0, 0.665)));
  EXPECT_DOUBLE_EQ(file.waypoints[2].tolerance_m, 0.05);
  EXPECT_NEAR(file.waypoints[2].tolerance_rad, 4.4 * M_PI / 180.0, 1e-12);
}

TEST(Waypoints, AreCarriedThroughTheMachinesPoseAndFollowItsRegistration) {
  Map map;
  set_machine(map, unwinder_at(4.6, 0.0, M_PI));
  set_waypoints(map, read_waypoints(kUnwinderWaypoints));
  ASSERT_EQ(map.enrichment.waypoints.size(), 3u);
  // The approach, 2 m out of the open end, which faces -x of the map.
  EXPECT_TRUE(map.enrichment.waypoints[0].map_T_waypoint.translation().isApprox(Eigen::Vector3d(2.6, 0.0, 0.665), 1e-12));
  // Registered again 10 cm further and turned 90 deg: the waypoints move with it.
  set_machine(map, unwinder_at(4.7, 0.0, M_PI / 2));
  ASSERT_EQ(map.enrichment.machines.size(), 1u);
  EXPECT_TRUE(map.enrichment.waypoints[0].map_T_waypoint.translation().isApprox(Eigen::Vector3d(4.7, 2.0, 0.665), 1e-12));
  const Eigen::Matrix3d r = map.enrichment.waypoints[0].map_T_waypoint.linear();
  EXPECT_TRUE(r.isApprox(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
  // A second file for the same machine replaces its waypoints.
  set_waypoints(map, read_waypoints(kUnwinderWaypoints));
  EXPECT_EQ(map.enrichment.waypoints.size(), 3u);
}

TEST(Waypoints, NeedTheirMachineRegistered) {
  Map map;
  EXPECT_THAT([&] { set_waypoints(map, read_waypoints(kUnwinderWaypoints)); },
              ThrowsMessage<Error>(HasSubstr("no machine \"unwinder\"")));
}

TEST(Waypoints, MalformedFilesAreClearErrors) {
  const std::string good_waypoint =
      R"({"name": "a", "kind": "approach", "position_m": [1, 0, 0.665], "yaw_deg": 0, "tolerance_m": 0.1, "tolerance_deg": 5})";
  const auto with = [&](const std::string& waypoints) {
    return R"({"machine": "unwinder", "waypoints": [)" + waypoints + "]}";
  };
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string w = good_waypoint;
    w.replace(w.find(from), from.size(), to);
    return with(w);
  };
  struct Case {
    std::string text;
    std::string message;
  };
  const std::vector<Case> cases{
      {"{", "not valid JSON"},
      {"[]", "must be a JSON object"},
      {R"({"machine": "unwinder"})", "missing field \"waypoints\""},
      {R"({"machine": "unwinder", "waypoints": [], "extra": 1})", "unknown field \"extra\""},
      {with(""), "non-empty array"},
      {with(good_waypoint + "," + good_waypoint), "the name \"a\" is repeated"},
      {replaced(R"("kind": "approach")", R"("kind": "park")"), "unknown waypoint kind 'park'"},
      {replaced("[1, 0, 0.665]", "[1, 0]"), "\"position_m\" must be 3 finite numbers"},
      {replaced(R"("tolerance_m": 0.1)", R"("tolerance_m": -0.1)"), "\"tolerance_m\" must be > 0"},
      {replaced(R"("yaw_deg": 0)", R"("yaw_deg": "north")"), "\"yaw_deg\" must be a finite number"},
      {replaced(R"("yaw_deg": 0)", R"("yaw": 0)"), "unknown field \"yaw\""},
  };
  for (const Case& c : cases) {
    const std::filesystem::path path = write_temp("waypoints.json", c.text);
    EXPECT_THAT([&] { read_waypoints(path); }, ThrowsMessage<Error>(HasSubstr(c.message))) << c.text;
    EXPECT_THAT([&] { read_waypoints(path); }, ThrowsMessage<Error>(HasSubstr(path.string()))) << c.text;
  }
  EXPECT_THAT([] { read_waypoints("/nonexistent/waypoints.json"); },
              ThrowsMessage<Error>(HasSubstr("no such waypoint file")));
}

}  // namespace
}  // namespace vkloco::slam
