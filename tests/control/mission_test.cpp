#include "vkloco/control/mission.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <functional>
#include <fstream>

#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <string>

#include "vkloco/control/robot_profile.hpp"
#include "vkloco/error.hpp"

namespace vkloco::control {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

const std::filesystem::path kAssets = VKLOCO_ASSETS_DIR;
const std::filesystem::path kMissions = kAssets / "missions";
const std::filesystem::path kFixtures = std::filesystem::path(VKLOCO_TEST_DATA_DIR) / "control";

constexpr double kPi = std::numbers::pi;
constexpr double kRadPerDeg = kPi / 180.0;

std::string load_error(const std::filesystem::path& file) {
  try {
    load_mission(file);
  } catch (const Error& error) {
    return error.what();
  }
  return "no error";
}

std::string action_error(std::string_view line) {
  try {
    parse_action_line(line, "commands.txt:3");
  } catch (const Error& error) {
    return error.what();
  }
  return "no error";
}

TEST(Mission, EveryMissionInTheAssetsLoadsWithItsModelsAndProfile) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kMissions)) {
    if (entry.path().extension() != ".json") continue;
    ++count;
    const Mission mission = load_mission(entry.path());
    EXPECT_EQ(mission.name, entry.path().stem().string());
    EXPECT_EQ(mission.scene, "lab");
    EXPECT_TRUE(std::filesystem::is_regular_file(kAssets / "models" / mission.machine.model)) << mission.name;
    EXPECT_TRUE(std::filesystem::is_regular_file(kAssets / "models" / mission.object.model)) << mission.name;
    EXPECT_NO_THROW(find_robot_profile(mission.profile, kAssets / "profiles")) << mission.name;
    if (mission.action_source == ActionSource::command_file) {
      EXPECT_TRUE(std::filesystem::is_regular_file(mission.command_file)) << mission.name;
    }
  }
  EXPECT_EQ(count, 4);
}

TEST(Mission, BobbinIsTheDrawnBenchmarkThroughAllTheMapsWaypoints) {
  const Mission mission = load_mission(kMissions / "bobbin.json");
  EXPECT_EQ(mission.machine.name, "unwinder");
  EXPECT_EQ(mission.object.kind, ObjectKind::bobbin);
  // assets/models/README.md: 0.665 m radius, rims' outer faces 0.40 m apart, 8 spokes, axle y.
  EXPECT_DOUBLE_EQ(mission.object.rolling_radius_m, 0.665);
  EXPECT_DOUBLE_EQ(mission.object.width_m, 0.40);
  EXPECT_EQ(mission.object.spoke_count, 8);
  EXPECT_TRUE(mission.object.rolling_axis_o.isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_EQ(mission.waypoints.source, WaypointSource::map);
  EXPECT_TRUE(mission.waypoints.map_names.empty());
  ASSERT_TRUE(mission.draw.has_value());
  EXPECT_DOUBLE_EQ(mission.draw->object_distance_min_m, 2.0);
  EXPECT_DOUBLE_EQ(mission.draw->object_distance_max_m, 4.0);
  EXPECT_NEAR(mission.draw->heading_offset_max_rad, 60.0 * kRadPerDeg, 1e-12);
  EXPECT_EQ(mission.programming, Programming::autonomous);
  EXPECT_TRUE(mission.fsm.is_null());
}

TEST(Mission, InsertionStartsNearTheSlotEntryForAboutAMinute) {
  const Mission mission = load_mission(kMissions / "bobbin-insertion.json");
  EXPECT_EQ(mission.waypoints.map_names, (std::vector<std::string>{"slot-entry", "inserted"}));
  EXPECT_FALSE(mission.draw.has_value());
  // assets/waypoints/unwinder.json: slot-entry at x = 1.25 m, y = 0.
  const MissionStart start = draw_start(mission, 7);
  EXPECT_NEAR(start.object.x_m, 1.25, 0.6);
  EXPECT_NEAR(start.object.y_m, 0.0, 0.1);
  EXPECT_NEAR(start.object.yaw_rad, -176.0 * kRadPerDeg, 1e-12);
  EXPECT_GE(mission.time_limit_s, 60.0);
  EXPECT_LE(mission.time_limit_s, 120.0);
}

TEST(Mission, WheelbarrowIsThePapersInteractiveSequence) {
  const Mission mission = load_mission(kMissions / "wheelbarrow.json");
  EXPECT_EQ(mission.object.kind, ObjectKind::wheelbarrow);
  EXPECT_EQ(mission.programming, Programming::interactive);
  EXPECT_EQ(mission.action_source, ActionSource::mission);
  EXPECT_EQ(mission.waypoints.source, WaypointSource::none);
  // Paper VI-C1: walk to it, grasp, forward 0.5 m, turn 30 deg, forward 0.5 m.
  ASSERT_EQ(mission.actions.size(), 6u);
  const std::vector<ActionKind> kinds = {ActionKind::walk_relative,   ActionKind::grasp_object,
                                         ActionKind::straight_object, ActionKind::turn_object,
                                         ActionKind::straight_object, ActionKind::release_object};
  for (std::size_t i = 0; i < kinds.size(); ++i) EXPECT_EQ(mission.actions[i].kind, kinds[i]) << i;
  EXPECT_DOUBLE_EQ(mission.actions[2].distance_m, 0.5);
  EXPECT_NEAR(mission.actions[3].angle_rad, 30.0 * kRadPerDeg, 1e-12);
  EXPECT_DOUBLE_EQ(mission.actions[4].distance_m, 0.5);
  // Held by its grips (assets/models/README.md: x -0.85..-0.65, y +-0.28, z 0.56), turning about
  // its wheel's contact (axle at x = 0.65).
  EXPECT_TRUE(mission.object.grips_o[0].isApprox(Eigen::Vector3d(-0.75, 0.28, 0.56)));
  EXPECT_TRUE(mission.object.grips_o[1].isApprox(Eigen::Vector3d(-0.75, -0.28, 0.56)));
  EXPECT_TRUE(mission.object.turn_pivot_o.isApprox(Eigen::Vector2d(0.65, 0.0)));
}

TEST(Mission, GripsAreAWheelbarrowsAndOnlyItsToGive) {
  const auto error_with = [](const std::string& mission_file, const std::function<void(nlohmann::json&)>& edit) {
    std::ifstream in(kMissions / mission_file);
    nlohmann::json json = nlohmann::json::parse(in);
    edit(json);
    const std::filesystem::path file = std::filesystem::path(::testing::TempDir()) / ("grips_" + mission_file);
    std::ofstream(file) << json.dump();
    return load_error(file);
  };
  EXPECT_THAT(error_with("bobbin.json", [](nlohmann::json& j) { j["object"]["grips_m"] = {{0, 0.2, 0.5}, {0, -0.2, 0.5}}; }),
              HasSubstr("object.grips_m is for a wheelbarrow"));
  EXPECT_THAT(error_with("wheelbarrow.json", [](nlohmann::json& j) { j["object"].erase("grips_m"); }),
              HasSubstr("give its \"grips_m\""));
  EXPECT_THAT(error_with("wheelbarrow.json", [](nlohmann::json& j) { j["object"]["grips_m"].erase(1); }),
              HasSubstr("must be two points"));
  EXPECT_THAT(error_with("wheelbarrow.json",
                         [](nlohmann::json& j) { std::swap(j["object"]["grips_m"][0], j["object"]["grips_m"][1]); }),
              HasSubstr("left grip (larger y) first"));
  EXPECT_THAT(error_with("wheelbarrow.json", [](nlohmann::json& j) { j["object"].erase("turn_pivot_m"); }),
              HasSubstr("give its \"turn_pivot_m\""));
}

TEST(Mission, CommandFileIsBesideTheMissionAndTheFsmPassesVerbatim) {
  const Mission mission = load_mission(kFixtures / "mission_command_file.json");
  EXPECT_EQ(mission.action_source, ActionSource::command_file);
  EXPECT_EQ(mission.command_file, kFixtures / "wheelbarrow_commands.txt");
  EXPECT_TRUE(mission.actions.empty());
  EXPECT_EQ(mission.fsm, nlohmann::json::parse(R"({"initial": "Approach",
      "states": {"Approach": {"base": "WalkRelative"}, "Grasp": {"base": "GraspObject"}},
      "transitions": [["Approach", "OK", "Grasp"]]})"));
}

TEST(Mission, DashReadsTheActionsFromStandardInput) {
  EXPECT_EQ(load_mission(kFixtures / "mission_stdin.json").action_source, ActionSource::standard_input);
}

TEST(Mission, ListedWaypointsAreReadInTheMachinesFrame) {
  const Mission mission = load_mission(kFixtures / "mission_listed_waypoints.json");
  ASSERT_EQ(mission.waypoints.source, WaypointSource::mission);
  ASSERT_EQ(mission.waypoints.listed.size(), 2u);
  const MissionWaypoint& entry = mission.waypoints.listed[0];
  EXPECT_EQ(entry.name, "slot-entry");
  EXPECT_EQ(entry.kind, WaypointKind::milestone);
  EXPECT_TRUE(entry.position_m.isApprox(Eigen::Vector3d(0.9, 0.0, 0.665)));
  EXPECT_DOUBLE_EQ(entry.tolerance_m, 0.05);
  EXPECT_NEAR(entry.tolerance_rad, 4.4 * kRadPerDeg, 1e-12);
  EXPECT_EQ(mission.waypoints.listed[1].kind, WaypointKind::insertion);
}

TEST(Mission, NumberBeyondDoubleIsAnError) {
  EXPECT_THAT(load_error(kFixtures / "mission_overflow.json"),
              AllOf(HasSubstr("mission_overflow.json: not valid JSON"), HasSubstr("9e400")));
}

TEST(Mission, MissingKeyIsNamed) {
  EXPECT_THAT(load_error(kFixtures / "mission_missing_key.json"),
              AllOf(HasSubstr("mission_missing_key.json"), HasSubstr("time_limit_s is missing")));
}

TEST(Mission, UnknownKeyIsNamedByItsPath) {
  EXPECT_THAT(load_error(kFixtures / "mission_unknown_key.json"), HasSubstr("object.colour is not a known key"));
}

TEST(Mission, WrongTypeIsNamed) {
  EXPECT_THAT(load_error(kFixtures / "mission_wrong_type.json"),
              AllOf(HasSubstr("object.spoke_count must be an integer"), HasSubstr("\"8\"")));
}

TEST(Mission, NanIsAnErrorQuotingItsLine) {
  EXPECT_THAT(load_error(kFixtures / "mission_nan.json"),
              AllOf(HasSubstr("mission_nan.json:10"), HasSubstr("\"x_m\": NaN")));
}

TEST(Mission, NegativeMassIsNamed) {
  EXPECT_THAT(load_error(kFixtures / "mission_negative.json"),
              AllOf(HasSubstr("object.mass_kg must be > 0"), HasSubstr("-140")));
}

TEST(Mission, RepeatedWaypointNameIsNamed) {
  EXPECT_THAT(load_error(kFixtures / "mission_bad_waypoints.json"),
              HasSubstr("waypoints.list[1] repeats the waypoint name \"slot-entry\""));
}

TEST(Mission, UnknownWaypointKindIsNamed) {
  EXPECT_THAT(load_error(kFixtures / "mission_bad_waypoint_kind.json"),
              AllOf(HasSubstr("waypoints.list[0].kind must be"), HasSubstr("\"slot\"")));
}

TEST(Mission, BadActionIsNamedByItsIndexAndText) {
  EXPECT_THAT(load_error(kFixtures / "mission_bad_action.json"),
              AllOf(HasSubstr("programming.actions[3]"), HasSubstr("`TurnObject thirty`"), HasSubstr("ANGLE_DEG")));
}

TEST(ActionLine, ParsesEachActionWithItsParameters) {
  const std::optional<Action> walk = parse_action_line("  Walk 1.5 -0.25 90", "stdin:1");
  ASSERT_TRUE(walk.has_value());
  EXPECT_EQ(walk->kind, ActionKind::walk);
  EXPECT_DOUBLE_EQ(walk->target.x_m, 1.5);
  EXPECT_DOUBLE_EQ(walk->target.y_m, -0.25);
  EXPECT_NEAR(walk->target.yaw_rad, kPi / 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(parse_action_line("StraightObject -0.3", "")->distance_m, -0.3);
  EXPECT_NEAR(parse_action_line("TurnObject\t-30", "")->angle_rad, -30.0 * kRadPerDeg, 1e-12);
  EXPECT_EQ(parse_action_line("GraspObject", "")->kind, ActionKind::grasp_object);
  EXPECT_EQ(parse_action_line("ReleaseObject\r", "")->kind, ActionKind::release_object);
  EXPECT_EQ(parse_action_line("WalkRelative", "")->kind, ActionKind::walk_relative);
}

TEST(ActionLine, BlankAndCommentLinesHaveNoAction) {
  EXPECT_FALSE(parse_action_line("", "").has_value());
  EXPECT_FALSE(parse_action_line("   \t", "").has_value());
  EXPECT_FALSE(parse_action_line("# forward, then turn", "").has_value());
}

TEST(ActionLine, ErrorsNameTheLine) {
  EXPECT_THAT(action_error("Jump 1"),
              AllOf(HasSubstr("commands.txt:3: unknown action \"Jump\""), HasSubstr("StraightObject")));
  EXPECT_THAT(action_error("StraightObject"), AllOf(HasSubstr("commands.txt:3"), HasSubstr("got 0 parameter")));
  EXPECT_THAT(action_error("StraightObject 0.5 1"), HasSubstr("got 2 parameter"));
  EXPECT_THAT(action_error("StraightObject 0.5m"), HasSubstr("\"0.5m\", not a finite number"));
  EXPECT_THAT(action_error("StraightObject nan"), HasSubstr("\"nan\", not a finite number"));
  EXPECT_THAT(action_error("StraightObject 0"), HasSubstr("non-zero"));
  EXPECT_THAT(action_error("TurnObject 270"), HasSubstr("at most 180 deg"));
  EXPECT_THAT(action_error("GraspObject 1"), HasSubstr("GraspObject takes nothing"));
  EXPECT_THAT(action_error("straightobject 0.5"), HasSubstr("unknown action"));
}

// ---- draw_start ----------------------------------------------------------------------

double distance_to_box(const Eigen::Vector2d& point, const FloorBox& box) {
  return (point - point.cwiseMax(box.min_m).cwiseMin(box.max_m)).norm();
}

bool inside(const Eigen::Vector2d& point, const FloorBox& box, double margin_m) {
  return point.x() >= box.min_m.x() + margin_m && point.x() <= box.max_m.x() - margin_m &&
         point.y() >= box.min_m.y() + margin_m && point.y() <= box.max_m.y() - margin_m;
}

// Points around the rectangle's edges, 1 cm apart, and its corners.
std::vector<Eigen::Vector2d> outline(const Pose2& object, const MissionObject& shape) {
  const Eigen::Vector2d along(std::cos(object.yaw_rad), std::sin(object.yaw_rad));
  const Eigen::Vector2d across(-along.y(), along.x());
  std::vector<Eigen::Vector2d> points;
  const double half_length_m = shape.rolling_radius_m;
  const double half_width_m = 0.5 * shape.width_m;
  for (double a = -half_length_m; a <= half_length_m + 1e-9; a += 0.01) {
    for (const double side : {-1.0, 1.0})
      points.push_back(object.position() + a * along + side * half_width_m * across);
  }
  for (double b = -half_width_m; b <= half_width_m + 1e-9; b += 0.01) {
    for (const double end : {-1.0, 1.0}) points.push_back(object.position() + end * half_length_m * along + b * across);
  }
  return points;
}

bool inside_object(const Eigen::Vector2d& point, const Pose2& object, const MissionObject& shape) {
  const Pose2 local = relative(object, Pose2{point.x(), point.y(), 0.0});
  return std::abs(local.x_m) <= shape.rolling_radius_m && std::abs(local.y_m) <= 0.5 * shape.width_m;
}

double distance_to_object(const Eigen::Vector2d& point, const Pose2& object, const MissionObject& shape) {
  if (inside_object(point, object, shape)) return 0.0;
  double nearest_m = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& p : outline(object, shape)) nearest_m = std::min(nearest_m, (p - point).norm());
  return nearest_m;
}

TEST(DrawStart, TwoHundredSeedsRespectEveryBound) {
  const Mission mission = load_mission(kMissions / "bobbin.json");
  const StartDraw& draw = *mission.draw;
  const FloorBox& footprint = mission.machine.footprint;
  std::set<std::pair<double, double>> positions;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const MissionStart start = draw_start(mission, seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Pose2& object = start.object;
    const double distance_m = object.position().norm();
    EXPECT_GE(distance_m, draw.object_distance_min_m);
    EXPECT_LE(distance_m, draw.object_distance_max_m);
    const double to_slot_rad = std::atan2(-object.y_m, -object.x_m);
    EXPECT_LE(std::abs(wrap_angle(object.yaw_rad - to_slot_rad)), draw.heading_offset_max_rad + 1e-12);
    for (const Eigen::Vector2d& p : outline(object, mission.object)) {
      ASSERT_GT(p.x(), 0.0);
      ASSERT_TRUE(inside(p, draw.floor, draw.clearance_m));
      ASSERT_GE(distance_to_box(p, footprint), draw.clearance_m - 1e-9);
      for (const FloorBox& obstacle : draw.obstacles) ASSERT_GE(distance_to_box(p, obstacle), draw.clearance_m - 1e-9);
    }
    for (const Eigen::Vector2d& corner :
         {footprint.min_m, footprint.max_m, Eigen::Vector2d(footprint.min_m.x(), footprint.max_m.y()),
          Eigen::Vector2d(footprint.max_m.x(), footprint.min_m.y())}) {
      EXPECT_FALSE(inside_object(corner, object, mission.object));
    }

    const Pose2& robot = start.robot;
    const Eigen::Vector2d offset = robot.position() - object.position();
    EXPECT_GE(offset.norm(), draw.robot_distance_min_m - 1e-9);
    EXPECT_LE(offset.norm(), draw.robot_distance_max_m + 1e-9);
    const double bearing_rad = std::atan2(offset.y(), offset.x()) - object.yaw_rad;
    // [90, 270] deg from the object's heading: beside it or behind it, never ahead.
    EXPECT_LE(std::cos(bearing_rad), 1e-9);
    const double facing_rad = std::atan2(-offset.y(), -offset.x());
    EXPECT_LE(std::abs(wrap_angle(robot.yaw_rad - facing_rad)), draw.robot_yaw_offset_max_rad + 1e-9);
    EXPECT_TRUE(inside(robot.position(), draw.floor, draw.robot_clearance_m));
    EXPECT_GE(distance_to_box(robot.position(), footprint), draw.robot_clearance_m);
    for (const FloorBox& obstacle : draw.obstacles) {
      EXPECT_GE(distance_to_box(robot.position(), obstacle), draw.robot_clearance_m);
    }
    EXPECT_GE(distance_to_object(robot.position(), object, mission.object), draw.robot_clearance_m - 1e-9);
    positions.insert({object.x_m, object.y_m});
  }
  EXPECT_EQ(positions.size(), 200u);
}

// engine/sensor's lab_T_unwinder: the unwinder at (4.6, 0) of the lab, turned by 180 deg;
// assets/models/README.md: the lab's walls at x = +-6 m, y = +-5 m, pillars at (+-3, +-2.5),
// three shelves.
TEST(DrawStart, BobbinKnowsTheLabAroundTheUnwinder) {
  const StartDraw draw = *load_mission(kMissions / "bobbin.json").draw;
  EXPECT_TRUE(draw.floor.min_m.isApprox(Eigen::Vector2d(4.6 - 6.0, -5.0)));
  EXPECT_TRUE(draw.floor.max_m.isApprox(Eigen::Vector2d(4.6 + 6.0, 5.0)));
  ASSERT_EQ(draw.obstacles.size(), 7u);
  EXPECT_TRUE(draw.obstacles[0].min_m.isApprox(Eigen::Vector2d(4.6 - 3.0 - 0.2, -2.5 - 0.2)));
}

TEST(DrawStart, CoversTheWholeRange) {
  const Mission mission = load_mission(kMissions / "bobbin.json");
  double nearest_m = std::numeric_limits<double>::infinity(), farthest_m = 0.0, leftmost_rad = 0.0, rightmost_rad = 0.0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const Pose2 object = draw_start(mission, seed).object;
    nearest_m = std::min(nearest_m, object.position().norm());
    farthest_m = std::max(farthest_m, object.position().norm());
    const double offset_rad = wrap_angle(object.yaw_rad - std::atan2(-object.y_m, -object.x_m));
    leftmost_rad = std::max(leftmost_rad, offset_rad);
    rightmost_rad = std::min(rightmost_rad, offset_rad);
  }
  EXPECT_LT(nearest_m, 2.2);
  EXPECT_GT(farthest_m, 3.8);
  EXPECT_GT(leftmost_rad, 50.0 * kRadPerDeg);
  EXPECT_LT(rightmost_rad, -50.0 * kRadPerDeg);
}

TEST(DrawStart, IsDeterministicPerSeed) {
  const Mission mission = load_mission(kMissions / "bobbin.json");
  for (const std::uint64_t seed : {0ull, 1ull, 12345ull, 0xffffffffffffffffull}) {
    const MissionStart a = draw_start(mission, seed);
    const MissionStart b = draw_start(mission, seed);
    EXPECT_EQ(a.object.x_m, b.object.x_m);
    EXPECT_EQ(a.object.y_m, b.object.y_m);
    EXPECT_EQ(a.object.yaw_rad, b.object.yaw_rad);
    EXPECT_EQ(a.robot.x_m, b.robot.x_m);
    EXPECT_EQ(a.robot.y_m, b.robot.y_m);
    EXPECT_EQ(a.robot.yaw_rad, b.robot.yaw_rad);
  }
}

TEST(DrawStart, ImpossibleDrawIsAnErrorNotAHang) {
  Mission mission = load_mission(kMissions / "bobbin.json");
  // Within 0.5 m of the slot, the 1.33 m long bobbin always crosses x = 0 or the machine.
  mission.draw->object_distance_min_m = 0.2;
  mission.draw->object_distance_max_m = 0.5;
  EXPECT_THROW(draw_start(mission, 3), Error);
}

}  // namespace
}  // namespace vkloco::control
