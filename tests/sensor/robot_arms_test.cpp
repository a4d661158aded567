#include "vkloco/sensor/robot_arms.hpp"

#include <gtest/gtest.h>

#include <random>

namespace vkloco::sensor {
namespace {

// The segments' far ends, where the next one starts.
Eigen::Vector3d end_of(const Eigen::Isometry3d& segment_w, double length_m) {
  return segment_w * Eigen::Vector3d(length_m, 0.0, 0.0);
}

TEST(RobotArms, ReachesEveryHandWithinTheArmsSpanWithRigidSegments) {
  const ArmGeometry g;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-0.6, 0.6);
  const Eigen::Vector3d shoulder(0.1, 0.2, 1.3);
  int reachable = 0;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d hand = shoulder + Eigen::Vector3d(coordinate(random), coordinate(random), coordinate(random));
    const double distance = (hand - shoulder).norm();
    if (distance > g.upper_arm_m + g.forearm_m || distance < 1e-3) continue;
    ++reachable;
    const ArmPlacement arm = place_arm(shoulder, hand, Eigen::Vector3d(0.0, 1.0, -1.0), g);
    EXPECT_TRUE(arm.reached);
    EXPECT_TRUE(arm.upper_arm_w.linear().isUnitary(1e-9));
    EXPECT_NEAR(arm.upper_arm_w.linear().determinant(), 1.0, 1e-9);
    EXPECT_TRUE(arm.upper_arm_w.translation().isApprox(shoulder, 1e-12));
    EXPECT_LT((end_of(arm.upper_arm_w, g.upper_arm_m) - arm.forearm_w.translation()).norm(), 1e-9);
    EXPECT_LT((end_of(arm.forearm_w, g.forearm_m) - hand).norm(), 1e-6);
    EXPECT_LT((arm.hand_w.translation() - hand).norm(), 1e-6);
  }
  EXPECT_GT(reachable, 100);
}

TEST(RobotArms, BendsTheElbowTowardsTheHint) {
  const ArmGeometry g;
  const Eigen::Vector3d shoulder(0.0, 0.0, 1.3);
  const Eigen::Vector3d hand(0.45, 0.0, 1.1);
  for (const double side : {1.0, -1.0}) {
    const ArmPlacement arm = place_arm(shoulder, hand, Eigen::Vector3d(0.0, side, 0.0), g);
    EXPECT_GT(side * arm.forearm_w.translation().y(), 0.1) << side;
  }
}

TEST(RobotArms, FallsShortOfAHandOutOfReachInAStraightLine) {
  const ArmGeometry g;
  const Eigen::Vector3d shoulder(0.0, 0.0, 1.3);
  const Eigen::Vector3d hand(1.0, 0.0, 1.3);
  const ArmPlacement arm = place_arm(shoulder, hand, -Eigen::Vector3d::UnitZ(), g);
  EXPECT_FALSE(arm.reached);
  EXPECT_NEAR(arm.hand_w.translation().x(), g.upper_arm_m + g.forearm_m, 1e-5);
  EXPECT_NEAR(arm.hand_w.translation().z(), 1.3, 1e-3);
}

TEST(RobotArms, ModelsHaveTheirDimensions) {
  const ArmGeometry g;
  const Eigen::AlignedBox3f segment = mesh::bounding_box(arm_segment_model(0.3, g));
  EXPECT_NEAR(segment.min().x(), 0.0f, 1e-6f);
  EXPECT_NEAR(segment.max().x(), 0.3f, 1e-6f);
  EXPECT_NEAR(segment.max().y() - segment.min().y(), float(g.thickness_m), 1e-6f);
  const Eigen::AlignedBox3f hand = mesh::bounding_box(hand_model(g));
  EXPECT_TRUE((hand.max() - hand.min()).isApprox(g.hand_size_m.cast<float>(), 1e-6f));
}

}  // namespace
}  // namespace vkloco::sensor
