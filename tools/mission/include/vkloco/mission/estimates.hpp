#pragma once
// What the controller sees (control::Estimates), from the real perception or from an
// oracle. The real one turns the perception pipeline's frame into the map-frame estimates;
// the oracle (`vkloco mission --perception oracle`, for fast tests) takes the simulation's
// ground truth and adds noise of the size the real perception shows, never its failures.

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <random>

#include "vkloco/control/interfaces.hpp"
#include "vkloco/control/robot_profile.hpp"
#include "vkloco/perception/pipeline.hpp"

namespace vkloco::mission {

// good for the SLAM's pose (tracking or relocalized), degraded for the odometry's
// prediction while the SLAM has none, lost otherwise.
control::Quality localization_quality(perception::Localization localization);
// good while tracking, degraded when degraded; lost when lost or not confirmed by data yet.
control::Quality object_quality(track::TrackingState state);

// The estimates of one frame: the base under the camera (the profile's head kinematics),
// the object `object_index` of the frame in the map with its rolling axis `axis_o`
// (footprint: control::rolling_floor_pose). The object is only as good as the worse of
// its tracking and the camera's localization, since its map pose needs both.
control::Estimates estimates_from(const perception::FrameResult& frame, double time_s, std::size_t object_index,
                                  const Eigen::Vector3d& axis_o, const control::RobotProfile& profile);

struct OracleNoise {
  // Standard deviations per frame, of the size the real perception measured on the
  // synthetic lab (tests/tools/perception_pipeline_test.cpp: camera within 1.5 cm, the
  // bobbin within 1 cm and 0.3 deg in the map).
  double position_m = 0.005;
  double yaw_rad = 0.003;
  std::uint64_t seed = 0;
};

class OraclePerception {
 public:
  // `map_T_lab`: the enriched map's frame in the simulation's (the map build's ground truth).
  OraclePerception(const Eigen::Isometry3d& map_T_lab, const Eigen::Vector3d& axis_o,
                   const control::RobotProfile& profile, const OracleNoise& noise);

  // The estimates at time_s for the true camera and object poses in the lab; always good.
  control::Estimates estimate(double time_s, const Eigen::Isometry3d& lab_T_camera,
                              const Eigen::Isometry3d& lab_T_object);

 private:
  Eigen::Isometry3d noisy(const Eigen::Isometry3d& pose);

  Eigen::Isometry3d map_T_lab_;
  Eigen::Vector3d axis_o_;
  control::RobotProfile profile_;
  OracleNoise noise_;
  std::mt19937_64 random_;
};

}  // namespace vkloco::mission
