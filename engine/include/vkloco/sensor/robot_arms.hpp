#pragma once
// A robot's arms as the head camera sees them (paper Fig. 9: the hands on the rims, the arms
// in the depth image): each arm two rigid segments and a hand, placed every frame from where
// the shoulder is and where the hand holds (the simulated world's truth), bent at the elbow
// by two-link inverse kinematics. Rigid segments of fixed length are drawn with one model
// each, placed by a rigid transform, however the arm moves.

#include <Eigen/Geometry>

#include "vkloco/mesh/mesh.hpp"

namespace vkloco::sensor {

// An arm's segment lengths and thickness, its hand's size and its colour.
struct ArmGeometry {
  double upper_arm_m = 0.30;  // shoulder to elbow
  double forearm_m = 0.30;    // elbow to the hand's centre
  double thickness_m = 0.09;  // the segments' square section
  Eigen::Vector3d hand_size_m{0.12, 0.06, 0.12};
  Eigen::Vector4f color{0.30f, 0.31f, 0.33f, 1.0f};  // linear RGBA (a robot's grey)
};

// A segment from its origin along its +x for `length_m` (a box of the given section), and a
// hand (a box centred on its origin).
mesh::Model arm_segment_model(double length_m, const ArmGeometry& geometry);
// The hand: a box centred on its origin.
mesh::Model hand_model(const ArmGeometry& geometry);

// Where an arm's segments and hand stand in the world in one frame.
struct ArmPlacement {
  Eigen::Isometry3d upper_arm_w = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d forearm_w = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d hand_w = Eigen::Isometry3d::Identity();
  bool reached = false;  // the hand is where asked (within the arm's length)
};

// The arm from `shoulder_w` to `hand_w`, its elbow bent towards `elbow_towards_w` (a
// direction, e.g. outwards and down); a hand beyond the arm's length is reached for in a
// straight line and falls short.
ArmPlacement place_arm(const Eigen::Vector3d& shoulder_w, const Eigen::Vector3d& hand_w,
                       const Eigen::Vector3d& elbow_towards_w, const ArmGeometry& geometry);

}  // namespace vkloco::sensor
