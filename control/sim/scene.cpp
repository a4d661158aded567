#include "vkloco/sim/scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace vkloco::sim {

namespace {

// A box between two corners of `parent_T` 's frame, axis-aligned there.
StaticBox box_between(std::string object, std::string part, const Eigen::Isometry3d& parent_T,
                      const Eigen::Vector3d& low, const Eigen::Vector3d& high) {
  StaticBox box{std::move(object), std::move(part), parent_T, 0.5 * (high - low)};
  box.lab_T_box.translate(0.5 * (low + high));
  return box;
}

// Dimensions of tools/make_assets/unwinder.cpp (assets/models/README.md, "unwinder.glb").
constexpr double kFrameThickness = 0.08;
constexpr double kPlateHeight = 0.35;
constexpr double kRailHeight = 0.90;
constexpr double kPortalHeight = 1.80;
constexpr double kPortalHalfWidth = 0.60;

void add_side_frame(std::vector<StaticBox>& boxes, const Eigen::Isometry3d& lab_T_unwinder, double side) {
  const std::string name = side > 0.0 ? "left" : "right";
  const double y_in = side * SlotGeometry::half_width_m;
  const double y_out = side * (SlotGeometry::half_width_m + kFrameThickness);
  const auto between = [&](const std::string& part, double x0, double x1, double z0, double z1) {
    boxes.push_back(box_between("unwinder", part + "_" + name, lab_T_unwinder, {x0, std::min(y_in, y_out), z0},
                                {x1, std::max(y_in, y_out), z1}));
  };
  between("side_plate", SlotGeometry::back_x_m, SlotGeometry::front_x_m, 0.0, kPlateHeight);
  const std::array<double, 3> post_x{SlotGeometry::back_x_m, -0.20, SlotGeometry::front_x_m - kFrameThickness};
  for (std::size_t i = 0; i < post_x.size(); ++i) {
    between("post" + std::to_string(i), post_x[i], post_x[i] + kFrameThickness, kPlateHeight, kRailHeight);
  }
  between("top_rail", SlotGeometry::back_x_m, SlotGeometry::front_x_m, kRailHeight - kFrameThickness, kRailHeight);
}

void add_portal(std::vector<StaticBox>& boxes, const Eigen::Isometry3d& lab_T_unwinder) {
  const double x0 = SlotGeometry::back_x_m - 0.10;
  const double x1 = SlotGeometry::back_x_m;
  boxes.push_back(box_between("unwinder", "portal_upright_left", lab_T_unwinder, {x0, kPortalHalfWidth, 0.0},
                              {x1, kPortalHalfWidth + 0.10, kPortalHeight}));
  boxes.push_back(box_between("unwinder", "portal_upright_right", lab_T_unwinder,
                              {x0, -kPortalHalfWidth - 0.10, 0.0}, {x1, -kPortalHalfWidth, kPortalHeight}));
  boxes.push_back(box_between("unwinder", "portal_beam", lab_T_unwinder, {x0, -kPortalHalfWidth - 0.10, kPortalHeight - 0.12},
                              {x1, kPortalHalfWidth + 0.10, kPortalHeight}));
  boxes.push_back(box_between("unwinder", "drive_housing", lab_T_unwinder, {x0 - 0.25, -0.20, 1.20},
                              {x0, 0.20, kPortalHeight - 0.12}));
}

}  // namespace

double StaticBox::bottom_z_m() const {
  const Eigen::Vector3d half_extent_lab = lab_T_box.linear().cwiseAbs() * half_size_m;
  return lab_T_box.translation().z() - half_extent_lab.z();
}

std::vector<StaticBox> unwinder_boxes(const Eigen::Isometry3d& lab_T_unwinder) {
  std::vector<StaticBox> boxes;
  add_side_frame(boxes, lab_T_unwinder, 1.0);
  add_side_frame(boxes, lab_T_unwinder, -1.0);
  add_portal(boxes, lab_T_unwinder);
  // The rim of the inserted bobbin (axle at x = 0) touches the chock's face at x = -0.351 m.
  boxes.push_back(box_between("unwinder", "chock", lab_T_unwinder, {-0.50, -SlotGeometry::half_width_m, 0.0},
                              {-0.352, SlotGeometry::half_width_m, 0.10}));
  boxes.push_back(box_between("unwinder", "cabinet", lab_T_unwinder, {-0.80, 0.70, 0.0}, {-0.20, 1.10, 1.60}));
  boxes.push_back(box_between("unwinder", "panel", lab_T_unwinder, {-0.60, 0.60, 1.10}, {-0.40, 0.70, 1.40}));
  return boxes;
}

std::vector<StaticBox> lab_boxes() {
  // tools/make_assets/lab_scene.cpp: a 12 x 10 m floor, 3 m walls 0.10 m thick outside it.
  constexpr double x = 6.0, y = 5.0, t = 0.10, h = 3.0;
  const Eigen::Isometry3d lab = Eigen::Isometry3d::Identity();
  std::vector<StaticBox> boxes{
      box_between("lab", "wall_south", lab, {-x - t, -y - t, 0.0}, {x + t, -y, h}),
      box_between("lab", "wall_north", lab, {-x - t, y, 0.0}, {x + t, y + t, h}),
      box_between("lab", "wall_west", lab, {-x - t, -y, 0.0}, {-x, y, h}),
      box_between("lab", "wall_east", lab, {x, -y, 0.0}, {x + t, y, h}),
  };
  int index = 0;
  for (const double px : {-3.0, 3.0}) {
    for (const double py : {-2.5, 2.5}) {
      boxes.push_back(box_between("lab", "pillar" + std::to_string(index++), lab, {px - 0.2, py - 0.2, 0.0},
                                  {px + 0.2, py + 0.2, h}));
    }
  }
  // Shelving units: their posts and boards' outline, 1.84 x 0.54 x 2.0 m.
  const std::array<Eigen::Vector2d, 3> shelves{Eigen::Vector2d(-5.0, 4.45), Eigen::Vector2d(-1.5, 4.45),
                                               Eigen::Vector2d(1.5, -4.45)};
  for (std::size_t i = 0; i < shelves.size(); ++i) {
    const Eigen::Vector2d& o = shelves[i];
    boxes.push_back(box_between("lab", "shelf" + std::to_string(i), lab, {o.x() - 0.92, o.y() - 0.27, 0.0},
                                {o.x() + 0.92, o.y() + 0.27, 2.0}));
  }
  return boxes;
}

FloorRectangle footprint(const StaticBox& box) {
  return {control::floor_pose(box.lab_T_box), box.half_size_m.x(), box.half_size_m.y()};
}

bool disc_overlaps(const Eigen::Vector2d& centre, double radius_m, const FloorRectangle& rectangle) {
  const control::Pose2 local = control::relative(rectangle.centre, {centre.x(), centre.y(), 0.0});
  const double dx = std::max(std::abs(local.x_m) - rectangle.half_length_m, 0.0);
  const double dy = std::max(std::abs(local.y_m) - rectangle.half_width_m, 0.0);
  return dx * dx + dy * dy <= radius_m * radius_m;
}

namespace {

// Half the rectangle's extent projected on the unit axis.
double projected_radius(const FloorRectangle& rectangle, const Eigen::Vector2d& axis) {
  const Eigen::Vector2d u(std::cos(rectangle.centre.yaw_rad), std::sin(rectangle.centre.yaw_rad));
  const Eigen::Vector2d v(-u.y(), u.x());
  return rectangle.half_length_m * std::abs(u.dot(axis)) + rectangle.half_width_m * std::abs(v.dot(axis));
}

}  // namespace

bool rectangles_overlap(const FloorRectangle& a, const FloorRectangle& b) {
  const Eigen::Vector2d offset = b.centre.position() - a.centre.position();
  for (const double yaw_rad : {a.centre.yaw_rad, b.centre.yaw_rad}) {
    const Eigen::Vector2d u(std::cos(yaw_rad), std::sin(yaw_rad));
    for (const Eigen::Vector2d& axis : {u, Eigen::Vector2d(-u.y(), u.x())}) {
      if (std::abs(offset.dot(axis)) > projected_radius(a, axis) + projected_radius(b, axis)) return false;
    }
  }
  return true;
}

}  // namespace vkloco::sim
