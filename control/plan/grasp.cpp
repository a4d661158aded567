#include "vkloco/control/grasp.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "vkloco/error.hpp"

namespace vkloco::control {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

void check_object(const SpokedObject& object) {
  if (object.spoke_count < 2) {
    throw Error("spoked object: spoke_count must be >= 2 to have gaps between spokes, got " +
                std::to_string(object.spoke_count));
  }
  if (!(object.grasp_radius_m() > 0.0) || !(object.rim_plane_y_m() > 0.0)) {
    throw Error(
        "spoked object: rolling_radius_m must exceed rim_depth_m / 2 and width_m must exceed "
        "rim_thickness_m (got rolling_radius_m " +
        std::to_string(object.rolling_radius_m) + ", rim_depth_m " + std::to_string(object.rim_depth_m) + ", width_m " +
        std::to_string(object.width_m) + ", rim_thickness_m " + std::to_string(object.rim_thickness_m) + ")");
  }
}

int wrap_gap(int gap, int spoke_count) { return ((gap % spoke_count) + spoke_count) % spoke_count; }

// Each hand's rim (left, right) as seen from the base: facing the tread, the rims are on
// the robot's left and right; facing a rim's face (the axle nearer the robot's heading than
// its lateral axis), both hands take the nearer rim.
std::array<int, 2> rim_signs(const Eigen::Isometry3d& map_T_object, const Pose2& base) {
  const Eigen::Vector3d axle_map = map_T_object.linear().col(1);
  const double axle_forward = axle_map.x() * std::cos(base.yaw_rad) + axle_map.y() * std::sin(base.yaw_rad);
  const double axle_left = -axle_map.x() * std::sin(base.yaw_rad) + axle_map.y() * std::cos(base.yaw_rad);
  if (std::abs(axle_left) >= std::abs(axle_forward)) {
    const int left_sign = axle_left >= 0.0 ? 1 : -1;
    return {left_sign, -left_sign};
  }
  const int near_sign = axle_forward > 0.0 ? -1 : 1;
  return {near_sign, near_sign};
}

// A hand's preferred rim point, as an angle in the rim's plane and the gaps around it.
struct GapChoice {
  int nearest = 0;
  int second = 0;  // the other neighbour of the preferred angle
};

GapChoice choose_gaps(const SpokedObject& object, const Eigen::Vector3d& shoulder_o) {
  GapChoice choice;
  // The rim point nearest the shoulder lies in the direction of the shoulder's projection
  // onto the rim's plane; gap k's middle sits at k + 1/2 in units of the spoke spacing.
  const double angle_rad = std::atan2(shoulder_o.z(), shoulder_o.x());
  const double in_gaps = angle_rad / kTwoPi * object.spoke_count - 0.5;
  const double nearest = std::round(in_gaps);
  choice.nearest = wrap_gap(static_cast<int>(nearest), object.spoke_count);
  choice.second = wrap_gap(static_cast<int>(nearest) + (in_gaps >= nearest ? 1 : -1), object.spoke_count);
  return choice;
}

HandGrasp make_grasp(const SpokedObject& object, const Eigen::Isometry3d& map_T_object, const Eigen::Vector3d& shoulder,
                     int rim_sign, int gap, const RobotProfile& profile) {
  HandGrasp grasp;
  const double angle_rad = gap_middle_angle_rad(object, gap);
  const double radius_m = object.grasp_radius_m();
  grasp.point_o = {radius_m * std::cos(angle_rad), rim_sign * object.rim_plane_y_m(), radius_m * std::sin(angle_rad)};
  grasp.gap = gap;
  grasp.rim_sign = rim_sign;
  const Eigen::Vector3d point = map_T_object * grasp.point_o;
  grasp.shoulder_distance_m = (point - reaching_shoulder(shoulder, point, profile.crouch_m)).norm();
  grasp.within_reach = grasp.shoulder_distance_m <= profile.reach_m;
  return grasp;
}

}  // namespace

Eigen::Vector3d shoulder_position(const Pose2& base, Side side, const RobotProfile& profile) {
  const double lateral_m = (side == Side::left ? 0.5 : -0.5) * profile.shoulder_width_m;
  const Pose2 shoulder = compose(base, {0.0, lateral_m, 0.0});
  return {shoulder.x_m, shoulder.y_m, profile.shoulder_height_m};
}

GraspTargets plan_grip_grasp(const std::array<Eigen::Vector3d, 2>& grips_o, const Eigen::Isometry3d& map_T_object,
                             const Pose2& base, const RobotProfile& profile) {
  // The grip further to the robot's left goes to its left hand.
  const Eigen::Isometry3d base_T_object = to_isometry(base, 0.0).inverse() * map_T_object;
  const bool in_order = (base_T_object * grips_o[0]).y() >= (base_T_object * grips_o[1]).y();
  GraspTargets targets;
  for (const Side side : {Side::left, Side::right}) {
    const int hand = static_cast<int>(side);
    const int grip = (hand == 0) == in_order ? 0 : 1;
    HandGrasp& grasp = targets.hands[hand];
    grasp.point_o = grips_o[grip];
    grasp.rim_sign = grips_o[grip].y() >= 0.0 ? 1 : -1;
    const Eigen::Vector3d point = map_T_object * grasp.point_o;
    const Eigen::Vector3d shoulder = shoulder_position(base, side, profile);
    grasp.shoulder_distance_m = (point - reaching_shoulder(shoulder, point, profile.crouch_m)).norm();
    grasp.within_reach = grasp.shoulder_distance_m <= profile.reach_m;
  }
  return targets;
}

Eigen::Vector3d reaching_shoulder(const Eigen::Vector3d& standing, const Eigen::Vector3d& point, double crouch_m) {
  const double z_m = std::clamp(point.z(), standing.z() - crouch_m, standing.z());
  return {standing.x(), standing.y(), z_m};
}

double gap_middle_angle_rad(const SpokedObject& object, int gap) { return kTwoPi * (gap + 0.5) / object.spoke_count; }

GraspTargets plan_grasp(const SpokedObject& object, const Eigen::Isometry3d& map_T_object, const Pose2& base,
                        const RobotProfile& profile) {
  check_object(object);
  const Eigen::Isometry3d object_T_map = map_T_object.inverse();
  const std::array<int, 2> rims = rim_signs(map_T_object, base);
  std::array<Eigen::Vector3d, 2> shoulders;
  std::array<GapChoice, 2> choices;
  GraspTargets targets;
  for (const Side side : {Side::left, Side::right}) {
    const int hand = static_cast<int>(side);
    shoulders[hand] = shoulder_position(base, side, profile);
    choices[hand] = choose_gaps(object, object_T_map * shoulders[hand]);
    targets.hands[hand] =
        make_grasp(object, map_T_object, shoulders[hand], rims[hand], choices[hand].nearest, profile);
  }
  const bool same_gap = rims[0] == rims[1] && choices[0].nearest == choices[1].nearest;
  if (same_gap) {
    // One hand per gap: the hand that reaches the shared gap less well moves to its other
    // neighbour, which is also nearer its own shoulder than any remaining gap.
    const int yielding = targets.hands[0].shoulder_distance_m > targets.hands[1].shoulder_distance_m ? 0 : 1;
    targets.hands[yielding] = make_grasp(object, map_T_object, shoulders[yielding], rims[yielding],
                                         choices[yielding].second, profile);
  }
  return targets;
}

}  // namespace vkloco::control
