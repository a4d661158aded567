#include "vkloco/mission/estimates.hpp"

#include <algorithm>

#include "vkloco/control/head_camera.hpp"
#include "vkloco/control/pose2.hpp"

namespace vkloco::mission {

control::Quality localization_quality(perception::Localization localization) {
  switch (localization) {
    case perception::Localization::slam: return control::Quality::good;
    case perception::Localization::odometry: return control::Quality::degraded;
    case perception::Localization::lost: return control::Quality::lost;
  }
  return control::Quality::lost;
}

control::Quality object_quality(track::TrackingState state) {
  switch (state) {
    case track::TrackingState::tracking: return control::Quality::good;
    case track::TrackingState::degraded: return control::Quality::degraded;
    case track::TrackingState::uninitialized:
    case track::TrackingState::initialized:
    case track::TrackingState::lost: return control::Quality::lost;
  }
  return control::Quality::lost;
}

namespace {

// good < degraded < lost, in the order of the enum.
control::Quality worse(control::Quality a, control::Quality b) { return std::max(a, b); }

}  // namespace

control::Estimates estimates_from(const perception::FrameResult& frame, double time_s, std::size_t object_index,
                                  const Eigen::Vector3d& axis_o, const control::RobotProfile& profile) {
  control::Estimates estimates;
  estimates.time_s = time_s;
  estimates.localization = frame.map_T_depth ? localization_quality(frame.localization) : control::Quality::lost;
  if (frame.map_T_depth) estimates.base = control::base_from_camera(*frame.map_T_depth, profile);
  if (object_index < frame.objects.size() && frame.objects[object_index].map_T_o) {
    const perception::ObjectResult& object = frame.objects[object_index];
    estimates.map_T_object = *object.map_T_o;
    estimates.object = control::rolling_floor_pose(*object.map_T_o, axis_o);
    estimates.object_quality = worse(object_quality(object.estimate.state), estimates.localization);
  }
  return estimates;
}

OraclePerception::OraclePerception(const Eigen::Isometry3d& map_T_lab, const Eigen::Vector3d& axis_o,
                                   const control::RobotProfile& profile, const OracleNoise& noise)
    : map_T_lab_(map_T_lab), axis_o_(axis_o), profile_(profile), noise_(noise), random_(noise.seed) {}

Eigen::Isometry3d OraclePerception::noisy(const Eigen::Isometry3d& pose) {
  std::normal_distribution<double> position(0.0, noise_.position_m);
  std::normal_distribution<double> yaw(0.0, noise_.yaw_rad);
  // On the floor only: the map's floor frame and the object's upright axle are exact.
  Eigen::Isometry3d result = pose;
  result.linear() = Eigen::AngleAxisd(yaw(random_), Eigen::Vector3d::UnitZ()).toRotationMatrix() * pose.linear();
  result.translation() += Eigen::Vector3d(position(random_), position(random_), 0.0);
  return result;
}

control::Estimates OraclePerception::estimate(double time_s, const Eigen::Isometry3d& lab_T_camera,
                                              const Eigen::Isometry3d& lab_T_object) {
  control::Estimates estimates;
  estimates.time_s = time_s;
  estimates.base = control::base_from_camera(noisy(map_T_lab_ * lab_T_camera), profile_);
  estimates.localization = control::Quality::good;
  estimates.map_T_object = noisy(map_T_lab_ * lab_T_object);
  estimates.object = control::rolling_floor_pose(estimates.map_T_object, axis_o_);
  estimates.object_quality = control::Quality::good;
  return estimates;
}

}  // namespace vkloco::mission
