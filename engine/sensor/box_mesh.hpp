#pragma once
// Boxes for the scenery that the scenarios make in code (arms, unmodelled objects):
// closed, counter-clockwise from outside.

#include <Eigen/Core>

#include "vkloco/mesh/mesh.hpp"

namespace vkloco::sensor {

// Appends a box centred at `centre` with its axes the columns of `axes` (right-handed)
// scaled by `half`.
void add_box(mesh::Mesh& m, const Eigen::Vector3d& centre, const Eigen::Matrix3d& axes, const Eigen::Vector3d& half);

// Appends an axis-aligned box between two corners.
void add_box_between(mesh::Mesh& m, const Eigen::Vector3d& low, const Eigen::Vector3d& high);

}  // namespace vkloco::sensor
