#include "vkloco/sim/scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace vkloco::sim {
namespace {

const StaticBox& find_box(const std::vector<StaticBox>& boxes, const std::string& name) {
  const auto it = std::find_if(boxes.begin(), boxes.end(), [&](const StaticBox& box) { return box.name() == name; });
  EXPECT_NE(it, boxes.end()) << name;
  return *it;
}

Eigen::Isometry3d lab_T_unwinder() {
  return Eigen::Translation3d(4.6, 0.0, 0.0) * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ());
}

TEST(Scene, UnwinderSlotIsFiftyCentimetresWideWhereTheLabPutsIt) {
  const std::vector<StaticBox> boxes = unwinder_boxes(lab_T_unwinder());
  const StaticBox& left = find_box(boxes, "unwinder/side_plate_left");
  const StaticBox& right = find_box(boxes, "unwinder/side_plate_right");
  // Yawed by pi: the unwinder's left frame is on the lab's -y side, its open end at x = 4.1 m.
  EXPECT_NEAR(left.lab_T_box.translation().y() + left.half_size_m.y(), -0.25, 1e-12);
  EXPECT_NEAR(right.lab_T_box.translation().y() - right.half_size_m.y(), 0.25, 1e-12);
  EXPECT_NEAR(left.lab_T_box.translation().x() - left.half_size_m.x(), 4.1, 1e-12);
  EXPECT_NEAR(left.bottom_z_m(), 0.0, 1e-12);
}

TEST(Scene, ChockFaceMeetsTheInsertedRim) {
  const std::vector<StaticBox> boxes = unwinder_boxes(Eigen::Isometry3d::Identity());
  const StaticBox& chock = find_box(boxes, "unwinder/chock");
  const double face_x = chock.lab_T_box.translation().x() + chock.half_size_m.x();
  const double height_m = 2.0 * chock.half_size_m.z();
  // The rim of radius 0.665 m about the inserted axle (0, 0, 0.665) at the chock's height.
  const double rim_x = -std::sqrt(0.665 * 0.665 - (0.665 - height_m) * (0.665 - height_m));
  EXPECT_GT(rim_x, face_x);
  EXPECT_LT(rim_x - face_x, 0.002);
}

TEST(Scene, FootprintsOverlapOnlyWhenTheyTouch) {
  const FloorRectangle square{{0.0, 0.0, 0.0}, 0.5, 0.5};
  EXPECT_TRUE(disc_overlaps({0.8, 0.0}, 0.31, square));
  EXPECT_FALSE(disc_overlaps({0.8, 0.8}, 0.4, square));  // off the corner by 0.42 m
  const FloorRectangle diamond{{1.2, 0.0, std::numbers::pi / 4.0}, 0.5, 0.5};  // its corner at x = 0.49 m
  EXPECT_TRUE(rectangles_overlap(square, diamond));
  const FloorRectangle far_diamond{{1.25, 0.0, std::numbers::pi / 4.0}, 0.5, 0.5};
  EXPECT_FALSE(rectangles_overlap(square, far_diamond));
}

TEST(Scene, LabBoxesStandInsideTheLabsOutline) {
  for (const StaticBox& box : lab_boxes()) {
    EXPECT_NEAR(box.bottom_z_m(), 0.0, 1e-12) << box.name();
    EXPECT_LE(std::abs(box.lab_T_box.translation().x()), 6.1) << box.name();
    EXPECT_LE(std::abs(box.lab_T_box.translation().y()), 5.1) << box.name();
  }
}

}  // namespace
}  // namespace vkloco::sim
