#pragma once
// The simulated world's static colliders: the unwinder and the lab as boxes fitted to their
// CAD models (assets/models/README.md). MuJoCo collides meshes as their convex hulls, which
// would fill the unwinder's slot, so collision shapes are primitives; the render meshes stay
// the CAD models. The same boxes give the 2-D footprints the kinematic robot is tested
// against (MuJoCo does not collide two world-fixed bodies).

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "vkloco/control/pose2.hpp"

namespace vkloco::sim {

// One static box: its centre and orientation in the lab, and its half sizes along its axes.
struct StaticBox {
  std::string object;  // "unwinder" or "lab": collisions are counted per object
  std::string part;    // "side_plate_left", "wall_north", ...
  Eigen::Isometry3d lab_T_box = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_size_m = Eigen::Vector3d::Zero();

  // "object/part", the MuJoCo geom's name.
  std::string name() const { return object + "/" + part; }
  double bottom_z_m() const;
};

// The unwinder's collision boxes placed at lab_T_unwinder (side plates, posts and top rails
// of both side frames, the chock, the back portal and its drive housing, the control cabinet
// and its panel), from tools/make_assets/unwinder.cpp's dimensions.
std::vector<StaticBox> unwinder_boxes(const Eigen::Isometry3d& lab_T_unwinder);
// The lab's walls, pillars and shelving units (each unit one box).
std::vector<StaticBox> lab_boxes();

// The unwinder's slot in its own frame (assets/models/README.md): the inserted axle sits at
// x = 0, the slot runs from the back portal to the open end between the side frames.
struct SlotGeometry {
  static constexpr double half_width_m = 0.25;
  static constexpr double back_x_m = -0.90;
  static constexpr double front_x_m = 0.50;
};

// An oriented rectangle on the floor: its centre pose and half extents along its x and y.
struct FloorRectangle {
  control::Pose2 centre;
  double half_length_m = 0.0;
  double half_width_m = 0.0;
};

// The box's footprint on the floor (its yaw only: machines and walls stand upright).
FloorRectangle footprint(const StaticBox& box);
// Whether a disc of radius_m at centre overlaps the rectangle (boundaries touching count).
bool disc_overlaps(const Eigen::Vector2d& centre, double radius_m, const FloorRectangle& rectangle);
// Whether two oriented rectangles overlap (separating axis test).
bool rectangles_overlap(const FloorRectangle& a, const FloorRectangle& b);

}  // namespace vkloco::sim
