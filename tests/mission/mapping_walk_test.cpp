// The walk a mission's enriched map is built from (lab-mission-map) sees the floor of the
// drawn starts as the robot's head camera sees it there: for the starts of bobbin.json,
// some camera of the walk looks at the same floor the same way. A start whose floor the
// walk never saw is one the SLAM cannot localize (a map of the machine's surroundings
// alone left the first full-mission runs lost at their starts).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "vkloco/control/head_camera.hpp"
#include "vkloco/control/mission.hpp"
#include "vkloco/control/pose2.hpp"
#include "vkloco/control/robot_profile.hpp"
#include "vkloco/sensor/scenario.hpp"

namespace vkloco::mission {
namespace {

// The walk's cameras, every 0.1 s of the loop.
std::vector<Eigen::Isometry3d> walk_cameras(const std::string& scenario, double duration_s) {
  const sensor::Scenario walk = sensor::make_scenario(scenario, VKLOCO_ASSETS_DIR "/models");
  std::vector<Eigen::Isometry3d> cameras;
  for (double t = 0.0; t < duration_s; t += 0.1) cameras.push_back(walk.poses_at(t).w_T_c);
  return cameras;
}

// Where a head camera looks on the floor: the middle of what its depth sees there, 1.8 m
// ahead, and its heading.
struct FloorView {
  Eigen::Vector2d spot_w;
  Eigen::Vector2d heading_w;
};

FloorView floor_view(const Eigen::Isometry3d& w_T_c) {
  const Eigen::Vector2d heading = w_T_c.linear().col(2).head<2>().normalized();
  return {.spot_w = w_T_c.translation().head<2>() + 1.8 * heading, .heading_w = heading};
}

// How far the walk's nearest view of the same floor is from a start's: the distance
// between the spots they look at, over the walk's views whose heading is within 30 deg
// of the start's or of its opposite (ORB features turn with the image: a floor seen from
// the other side looks the same, turned over; seen from 90 deg across, it is foreshortened
// the other way).
double nearest_view_m(const std::vector<Eigen::Isometry3d>& walk, const Eigen::Isometry3d& lab_T_camera) {
  const FloorView start = floor_view(lab_T_camera);
  const double min_cos = std::cos(30.0 * std::numbers::pi / 180.0);
  double nearest_m = std::numeric_limits<double>::infinity();
  for (const Eigen::Isometry3d& w : walk) {
    const FloorView view = floor_view(w);
    if (std::abs(view.heading_w.dot(start.heading_w)) < min_cos) continue;
    nearest_m = std::min(nearest_m, (view.spot_w - start.spot_w).norm());
  }
  return nearest_m;
}

// nearest_view_m of each drawn start's head camera, for seeds [0, seeds), sorted.
std::vector<double> start_view_distances_m(const std::vector<Eigen::Isometry3d>& walk, const std::string& profile_name,
                                           int seeds) {
  const control::Mission mission = control::load_mission(VKLOCO_ASSETS_DIR "/missions/bobbin.json");
  const control::RobotProfile profile = control::find_robot_profile(profile_name, VKLOCO_ASSETS_DIR "/profiles");
  const control::Pose2 lab_machine = control::floor_pose(sensor::lab_T_unwinder());
  std::vector<double> distances;
  for (int seed = 0; seed < seeds; ++seed) {
    const control::MissionStart start = control::draw_start(mission, std::uint64_t(seed));
    const control::Pose2 robot = control::compose(lab_machine, start.robot);
    distances.push_back(nearest_view_m(walk, control::to_isometry(robot) * control::base_T_camera(profile)));
  }
  std::sort(distances.begin(), distances.end());
  return distances;
}

// Measured 2026-12-17 over 100 starts, both profiles: lab-mission-map's nearest view of a
// start's floor 0.58 m away at the median, 1.15 m at the 90th, 2.1 m at most; the first
// 18 s of lab-map (the pass round the machine, the missions' earlier map) 3.0, 3.8 and
// 4.7 m.
TEST(MappingWalk, SeesTheFloorOfTheDrawnStartsAsTheRobotsHeadDoes) {
  const std::vector<Eigen::Isometry3d> walk = walk_cameras("lab-mission-map", 58.0);
  for (const char* profile : {"hrp5p", "hrp2kai"}) {
    const std::vector<double> d = start_view_distances_m(walk, profile, 100);
    EXPECT_LE(d[50], 0.7) << profile << ": the median of 100 starts";
    EXPECT_LE(d[89], 1.5) << profile << ": the 90th of 100 starts";
    EXPECT_LE(d.back(), 2.5) << profile << ": the farthest";
  }
}

}  // namespace
}  // namespace vkloco::mission
