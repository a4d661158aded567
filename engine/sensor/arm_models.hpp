#pragma once
// The arms that hold a bobbin's rims in the bobbin scenarios: a person's hands and
// forearms (paper Fig. 6d, where they occlude the rims) or a robot's grippers and arms.
// Simple boxes; what matters to the tracker is that they hide parts of the object.

#include <Eigen/Core>

#include "vkloco/mesh/mesh.hpp"

namespace vkloco::sensor {

struct ArmOptions {
  // In the frame that follows the bobbin without rolling (x forward, z up, origin on
  // the axle): where the hands grip the rims (y > 0 one side; mirrored for the other)
  // and where the shoulders are.
  Eigen::Vector3d grip{-0.35, 0.18, 0.54};
  Eigen::Vector3d shoulder{-0.85, 0.22, 0.75};
  Eigen::Vector3d hand_size{0.10, 0.08, 0.09};  // metres; wider than the rim, which they wrap
  double arm_thickness_m = 0.08;
  Eigen::Vector4f color{0.80f, 0.57f, 0.45f, 1.0f};  // skin, linear RGBA
};

// Two hands and two arms, one mesh, in the frame of ArmOptions.
mesh::Model make_arms(const ArmOptions& options);

}  // namespace vkloco::sensor
