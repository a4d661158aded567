#pragma once
// Eigen poses in the GPU layout types of shaders/include/layout_types.h.

#include <Eigen/Geometry>

#include "layout_types.h"

namespace vkloco::render {

// A rigid transform as a column-major mat4 (GLSL's layout), in float.
inline shader_layout::mat4 to_gpu_mat4(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix4f m = pose.matrix().cast<float>();
  shader_layout::mat4 out{};
  for (int c = 0; c < 4; ++c) out.columns[c] = {m(0, c), m(1, c), m(2, c), m(3, c)};
  return out;
}

}  // namespace vkloco::render
