#include "vkloco/mission/reacquire.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vkloco/control/pose2.hpp"

namespace vkloco::mission {
namespace {

constexpr double kPi = std::numbers::pi;

// The bobbin upright, its axle along the object's y, heading (rolling direction) 30 deg in
// the map, rolled by 0.4 rad about its axle.
Eigen::Isometry3d bobbin_pose() {
  Eigen::Isometry3d pose = control::to_isometry({2.0, 1.0, kPi / 6.0}, 0.665);
  pose.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()));
  return pose;
}

TEST(Reacquire, TheLastPoseFirstThenNearestAlongTheHeadingAndAboutTheVertical) {
  const Eigen::Isometry3d last = bobbin_pose();
  const std::vector<Eigen::Isometry3d> hypotheses = reacquisition_hypotheses(last, Eigen::Vector3d::UnitY(), 0.665);
  ASSERT_EQ(hypotheses.size(), 21u);  // 7 steps along x 3 turns
  EXPECT_TRUE(hypotheses.front().isApprox(last));
  const control::Pose2 last_floor = control::rolling_floor_pose(last, Eigen::Vector3d::UnitY());
  double previous_cost = 0.0;
  for (const Eigen::Isometry3d& h : hypotheses) {
    const control::Pose2 floor = control::rolling_floor_pose(h, Eigen::Vector3d::UnitY());
    const control::Pose2 off = control::relative(last_floor, floor);
    // Along the heading only, within 0.3 m, turned within 5 deg; never lifted.
    EXPECT_NEAR(off.y_m, 0.0, 1e-9);
    EXPECT_LE(std::abs(off.x_m), 0.3 + 1e-9);
    EXPECT_LE(std::abs(off.yaw_rad), 5.0 * kPi / 180.0 + 1e-9);
    EXPECT_NEAR(h.translation().z(), 0.665, 1e-9);
    const double cost = std::abs(off.x_m) / 0.1 + std::abs(off.yaw_rad) / (5.0 * kPi / 180.0);
    EXPECT_GE(cost, previous_cost - 1e-6);
    previous_cost = cost;
  }
}

TEST(Reacquire, ARolledHypothesisTurnsAboutTheAxleAsRollingForwardWould) {
  const Eigen::Isometry3d last = bobbin_pose();
  const std::vector<Eigen::Isometry3d> hypotheses = reacquisition_hypotheses(last, Eigen::Vector3d::UnitY(), 0.665);
  const control::Pose2 last_floor = control::rolling_floor_pose(last, Eigen::Vector3d::UnitY());
  for (const Eigen::Isometry3d& h : hypotheses) {
    const control::Pose2 off = control::relative(last_floor, control::rolling_floor_pose(h, Eigen::Vector3d::UnitY()));
    if (std::abs(off.yaw_rad) > 1e-9 || std::abs(off.x_m) < 1e-9) continue;
    // Rolling without slip: a point on the rim that touched the floor moved by the distance
    // rolled minus the arc, i.e. the contact point stays put: the axle-frame rotation is
    // distance / radius, its top carried forward.
    const Eigen::Vector3d top_o = last.inverse() * (last.translation() + 0.665 * Eigen::Vector3d::UnitZ());
    const Eigen::Vector3d top_moved = h * top_o - last * top_o;
    const Eigen::Vector3d heading(std::cos(last_floor.yaw_rad), std::sin(last_floor.yaw_rad), 0.0);
    // The top of the rim moves twice as far as the axle when rolling (to first order).
    EXPECT_NEAR(top_moved.dot(heading) / off.x_m, 2.0, 0.1) << off.x_m;
    const Eigen::AngleAxisd turn(last.linear().transpose() * h.linear());
    EXPECT_NEAR(turn.angle(), std::abs(off.x_m) / 0.665, 1e-9);
  }
}

TEST(Reacquire, AnObjectThatDoesNotRollIsOnlyMovedAndTurned) {
  const Eigen::Isometry3d last = control::to_isometry({1.0, -1.0, 0.3}, 0.0);
  for (const Eigen::Isometry3d& h : reacquisition_hypotheses(last, Eigen::Vector3d::UnitY(), 0.0)) {
    // Its orientation differs from the last by a turn about the vertical only.
    const Eigen::Matrix3d relative = last.linear().transpose() * h.linear();
    EXPECT_NEAR(relative(2, 2), 1.0, 1e-9);
  }
}

}  // namespace
}  // namespace vkloco::mission
