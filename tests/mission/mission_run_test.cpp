// The closed loop in oracle mode (the simulation's truth plus noise for perception; the
// real controller and the MuJoCo world): the README's main job inserts the bobbin, and an
// estimate lost in the middle of a push stops the arms at once.
#include "vkloco/mission/mission_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vkloco/error.hpp"
#include "vkloco/mission/mission_report.hpp"

namespace vkloco::mission {
namespace {

MissionSetup oracle_setup(const std::string& mission_file) {
  MissionSetup setup;
  setup.mission = control::load_mission(VKLOCO_ASSETS_DIR "/missions/" + mission_file);
  setup.profile = control::find_robot_profile(setup.mission.profile, VKLOCO_ASSETS_DIR "/profiles");
  setup.perception = PerceptionMode::oracle;
  setup.models_folder = VKLOCO_ASSETS_DIR "/models";
  setup.machine_waypoints = VKLOCO_ASSETS_DIR "/waypoints/unwinder.json";
  return setup;
}

// The log's rows as column name -> text.
std::vector<std::map<std::string, std::string>> rows_of(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream header(line); std::getline(header, line, ',');) names.push_back(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::stringstream cells(line);
    std::string cell;
    for (std::size_t i = 0; i < names.size() && std::getline(cells, cell, ','); ++i) row[names[i]] = cell;
    rows.push_back(row);
  }
  return rows;
}

TEST(MissionRun, TheInsertionMissionInsertsTheBobbinWithinTolerance) {
  const MissionSetup setup = oracle_setup("bobbin-insertion.json");
  control::TickLog log;
  const MissionResult result = run_mission(nullptr, setup, log);
  EXPECT_TRUE(result.inserted) << result.failure.value_or("");
  EXPECT_EQ(result.fsm_output, "Done");
  EXPECT_LE(std::abs(result.lateral_error_m), 0.05);
  EXPECT_LE(std::abs(result.angle_error_deg), 4.4);
  EXPECT_TRUE(result.collisions.empty()) << result.collisions.front();
  EXPECT_LT(result.mission_time_s, setup.mission.time_limit_s);
  EXPECT_GE(result.actions.at("StraightObject"), 2);
  EXPECT_EQ(result.regrasps, result.actions.at("GraspObject") - 1);

  // The report: the summary's keys, every file, the page holding the plots.
  const std::filesystem::path folder = std::filesystem::path(::testing::TempDir()) / "mission_report";
  std::filesystem::remove_all(folder);
  write_mission_report(folder, result, setup, log, nullptr);
  std::ifstream summary_file(folder / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  for (const char* key : {"inserted", "failure", "lateral_error_m", "angle_error_deg", "mission_time_s", "regrasps",
                          "collisions", "actions"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary["inserted"], true);
  EXPECT_TRUE(summary["failure"].is_null());
  for (const char* file : {"ticks.csv", "distance.svg", "facing.svg", "align.svg", "top_view.png", "index.html"}) {
    EXPECT_TRUE(std::filesystem::exists(folder / file)) << file;
  }
  std::ifstream page_file(folder / "index.html");
  const std::string page((std::istreambuf_iterator<char>(page_file)), std::istreambuf_iterator<char>());
  EXPECT_NE(page.find("<svg"), std::string::npos);
  EXPECT_NE(page.find("data:image/png;base64,"), std::string::npos);
}

TEST(MissionRun, AnEstimateLostMidPushStopsTheArmsAndTheRobotRecovers) {
  MissionSetup setup = oracle_setup("bobbin-insertion.json");
  // The insertion mission's first push (after a turn to face slot-entry) runs from about
  // 17.9 s to 25 s.
  setup.inject_loss = InjectedLoss{.start_s = 20.0, .duration_s = 3.0};
  control::TickLog log;
  const MissionResult result = run_mission(nullptr, setup, log);
  EXPECT_GE(result.stops_on_lost, 1);
  int lost_ticks = 0;
  double speed_before_mps = 0.0;
  for (const auto& row : rows_of(log.csv())) {
    const double t = std::stod(row.at("t"));
    if (t < 20.0) speed_before_mps = std::stod(row.at("speed_cmd_mps"));
    if (t < 20.0 || t >= 23.0) continue;
    ++lost_ticks;
    EXPECT_EQ(row.at("object_quality"), "lost") << t;
    // Whatever the state, no push and no turn while the object is not seen.
    EXPECT_EQ(std::stod(row.at("speed_cmd_mps")), 0.0) << t;
    EXPECT_EQ(std::stod(row.at("yaw_rate_cmd_degps")), 0.0) << t;
  }
  EXPECT_GE(lost_ticks, 29);
  EXPECT_GT(speed_before_mps, 0.0) << "the loss must come while the object is pushed";
  EXPECT_TRUE(result.inserted) << result.failure.value_or("");
}

TEST(MissionRun, AnOperatorsCommandFileIsCarriedOutActionByAction) {
  const MissionSetup setup = oracle_setup("bobbin-operator.json");
  control::TickLog log;
  const MissionResult result = run_mission(nullptr, setup, log);
  EXPECT_FALSE(result.judged_on_insertion);
  EXPECT_TRUE(result.completed) << result.failure.value_or("");
  EXPECT_TRUE(result.succeeded());
  EXPECT_FALSE(result.failure) << *result.failure;
  // 1 m forward in two pushes (0.638 m a grasp), then 30 deg: the physics makes them
  // inexact, the robot completes a push that fell short.
  EXPECT_NEAR(result.object_moved.x_m, 1.0, 0.1);
  EXPECT_NEAR(result.object_moved.yaw_rad * 180.0 / std::numbers::pi, 30.0, 5.0);
  EXPECT_GE(result.actions.at("StraightObject"), 2);
  EXPECT_GE(result.regrasps, 2);
  EXPECT_TRUE(result.collisions.empty()) << result.collisions.front();
  const nlohmann::json summary = summary_json(result, setup);
  EXPECT_TRUE(summary.at("inserted").is_null());
  EXPECT_TRUE(summary.at("lateral_error_m").is_null());
  EXPECT_EQ(summary.at("completed"), true);
}

TEST(MissionRun, TheWheelbarrowIsPushedTurnedAndPushedByItsGrips) {
  // Paper VI-C1 with HRP-2KAI: forward 0.5 m, 30 deg, forward 0.5 m. Turned about its wheel
  // 0.65 m ahead of its origin, the origin ends near (1.02, -0.08) m of its start's frame.
  const MissionSetup setup = oracle_setup("wheelbarrow.json");
  control::TickLog log;
  const MissionResult result = run_mission(nullptr, setup, log);
  EXPECT_TRUE(result.completed) << result.failure.value_or("");
  EXPECT_FALSE(result.judged_on_insertion);
  EXPECT_NEAR(result.object_moved.x_m, 1.02, 0.15);
  EXPECT_NEAR(result.object_moved.y_m, -0.08, 0.1);
  EXPECT_NEAR(result.object_moved.yaw_rad * 180.0 / std::numbers::pi, 30.0, 3.0);
  EXPECT_TRUE(result.collisions.empty()) << result.collisions.front();
  EXPECT_TRUE(summary_json(result, setup).at("inserted").is_null());
}

TEST(MissionRun, AMissingCommandFileIsAClearError) {
  MissionSetup setup = oracle_setup("bobbin-operator.json");
  setup.mission.command_file = "/nonexistent/commands.txt";
  control::TickLog log;
  try {
    run_mission(nullptr, setup, log);
    FAIL() << "ran without its command file";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/commands.txt"), std::string::npos) << error.what();
  }
}

TEST(MissionRun, RefusesTheRealPerceptionWithoutAMap) {
  MissionSetup setup = oracle_setup("bobbin-insertion.json");
  setup.perception = PerceptionMode::real;
  control::TickLog log;
  try {
    run_mission(nullptr, setup, log);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "mission bobbin-insertion: the real perception needs a GPU device and an enriched map");
  }
}

}  // namespace
}  // namespace vkloco::mission
