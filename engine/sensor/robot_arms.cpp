#include "vkloco/sensor/robot_arms.hpp"

#include <algorithm>
#include <cmath>

#include "box_mesh.hpp"

namespace vkloco::sensor {
namespace {

mesh::Model one_box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, const Eigen::Vector4f& color,
                    const char* name) {
  mesh::Mesh m;
  m.name = name;
  m.material.base_color = color;
  add_box(m, centre, Eigen::Matrix3d::Identity(), half);
  mesh::compute_normals(m);
  return {{m}};
}

// A frame at `origin` whose x axis points along `direction` (unit), its y axis horizontal
// where it can be.
Eigen::Isometry3d along(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
  Eigen::Vector3d y = Eigen::Vector3d::UnitZ().cross(direction);
  y = y.norm() > 1e-6 ? y.normalized() : Eigen::Vector3d::UnitY();
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear().col(0) = direction;
  frame.linear().col(1) = y;
  frame.linear().col(2) = direction.cross(y);
  frame.translation() = origin;
  return frame;
}

}  // namespace

mesh::Model arm_segment_model(double length_m, const ArmGeometry& g) {
  const double half_section = 0.5 * g.thickness_m;
  return one_box({0.5 * length_m, 0.0, 0.0}, {0.5 * length_m, half_section, half_section}, g.color, "arm_segment");
}

mesh::Model hand_model(const ArmGeometry& g) { return one_box(Eigen::Vector3d::Zero(), 0.5 * g.hand_size_m, g.color, "hand"); }

ArmPlacement place_arm(const Eigen::Vector3d& shoulder_w, const Eigen::Vector3d& hand_w,
                       const Eigen::Vector3d& elbow_towards_w, const ArmGeometry& g) {
  const double upper = g.upper_arm_m;
  const double fore = g.forearm_m;
  const Eigen::Vector3d to_hand = hand_w - shoulder_w;
  const double wanted_m = to_hand.norm();
  const Eigen::Vector3d u = wanted_m > 1e-9 ? Eigen::Vector3d(to_hand / wanted_m) : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
  // Within the arm's span the law of cosines places the elbow; a shorter reach than the
  // segments' difference folds the arm as far as it goes.
  const double d = std::clamp(wanted_m, std::abs(upper - fore) + 1e-6, upper + fore);
  const double cos_shoulder = std::clamp((upper * upper + d * d - fore * fore) / (2.0 * upper * d), -1.0, 1.0);
  Eigen::Vector3d bend = elbow_towards_w - elbow_towards_w.dot(u) * u;
  if (bend.norm() < 1e-9) bend = u.unitOrthogonal();
  bend.normalize();
  const Eigen::Vector3d elbow =
      shoulder_w + upper * (cos_shoulder * u + std::sqrt(1.0 - cos_shoulder * cos_shoulder) * bend);
  const Eigen::Vector3d fore_direction = (shoulder_w + d * u - elbow).normalized();
  const Eigen::Vector3d hand_at = elbow + fore * fore_direction;
  ArmPlacement placement;
  placement.upper_arm_w = along(shoulder_w, (elbow - shoulder_w).normalized());
  placement.forearm_w = along(elbow, fore_direction);
  placement.hand_w = along(hand_at, fore_direction);
  placement.reached = (hand_at - hand_w).norm() < 1e-6;
  return placement;
}

}  // namespace vkloco::sensor
