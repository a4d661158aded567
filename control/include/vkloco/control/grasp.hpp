#pragma once
// Grasp targets on a spoked rolling object (paper III-B, GraspObject): the hands close on
// the rims in the free gaps between consecutive spokes, "the closest empty space between
// two spokes", computed from the object's current estimated pose, so a bobbin that rolled
// further or less than planned is still grasped between its spokes.

#include <Eigen/Geometry>
#include <array>

#include "vkloco/control/interfaces.hpp"
#include "vkloco/control/pose2.hpp"
#include "vkloco/control/robot_profile.hpp"

namespace vkloco::control {

// A rolling object with two spoked rims, in its own frame: the axle (the rolling axis)
// along y, the rims in planes y = +-rim_plane_y_m(), spoke k of each rim at the angle
// 2 pi k / spoke_count from +x towards +z (assets/models/README.md, bobbin.glb).
struct SpokedObject {
  double rolling_radius_m = 0.665;  // the rims' outer radius
  double width_m = 0.40;            // the rims' outer faces apart
  int spoke_count = 8;              // per rim, at least 2
  double rim_depth_m = 0.05;        // radial
  double rim_thickness_m = 0.04;    // axial

  // The rims' mid planes; the hands hold each rim across its thickness.
  double rim_plane_y_m() const { return 0.5 * (width_m - rim_thickness_m); }
  // The hands close around the rim's section, never on its outer face or on a spoke.
  double grasp_radius_m() const { return rolling_radius_m - 0.5 * rim_depth_m; }
};

// One hand's target.
struct HandGrasp {
  // On the rim, in the object's frame.
  Eigen::Vector3d point_o = Eigen::Vector3d::Zero();
  int gap = 0;                       // between spokes gap and gap + 1 (mod spoke_count)
  int rim_sign = 1;                  // the rim at y = rim_sign * rim_plane_y_m()
  double shoulder_distance_m = 0.0;  // from the hand's shoulder to point_o
  bool within_reach = false;         // shoulder_distance_m <= the profile's reach_m
};

// Both hands' targets, indexed by Side (left, right), as Command::grasp_points_o.
struct GraspTargets {
  std::array<HandGrasp, 2> hands;

  // The target of one hand.
  const HandGrasp& hand(Side side) const { return hands[static_cast<int>(side)]; }
  // Whether both hands reach their targets.
  bool within_reach() const { return hands[0].within_reach && hands[1].within_reach; }
  // Both targets on the rim, left then right, in the object's frame.
  std::array<Eigen::Vector3d, 2> points_o() const { return {hands[0].point_o, hands[1].point_o}; }
};

// The robot's shoulder on `side`, in the map: above the base at the profile's shoulder
// height, half the shoulder width to that side.
Eigen::Vector3d shoulder_position(const Pose2& base, Side side, const RobotProfile& profile);

// A wheelbarrow's grasp: each hand on the grip on its side as the robot at `base` faces the
// object (`grips_o` in the object's frame, in any order), judged within reach as a rim grasp
// is (HandGrasp::gap and rim_sign: 0 and the grip's side, +1 left of the object's x axis).
GraspTargets plan_grip_grasp(const std::array<Eigen::Vector3d, 2>& grips_o, const Eigen::Isometry3d& map_T_object,
                             const Pose2& base, const RobotProfile& profile);

// The shoulder `standing` (shoulder_position) as the robot reaches for `point`: lowered
// towards the point's height by bending the knees and waist, by at most crouch_m (never
// raised). The world's hands and the grasp planner judge reach from it alike.
Eigen::Vector3d reaching_shoulder(const Eigen::Vector3d& standing, const Eigen::Vector3d& point, double crouch_m);

// The middle of gap `gap` (between spokes gap and gap + 1): 2 pi (gap + 1/2) / spoke_count
// from +x towards +z.
double gap_middle_angle_rad(const SpokedObject& object, int gap);

// Each hand's closest free gap: on the rim on that hand's side as the robot at `base` sees
// the object (facing its tread, the left hand takes the rim on the robot's left; facing a
// rim's face, beside the object, both hands take that near rim), the gap whose middle is
// nearest, along the rim, to the rim point nearest the hand's shoulder (where the hand
// reaches best). Any roll of the object about its axle: it is part of map_T_object. When
// both hands fall on the same gap of the near rim, the hand farther from it takes its
// next nearest gap.
// Throws vkloco::Error when the object's spoke count is below 2 or its radii are not
// positive.
GraspTargets plan_grasp(const SpokedObject& object, const Eigen::Isometry3d& map_T_object, const Pose2& base,
                        const RobotProfile& profile);

}  // namespace vkloco::control
