#pragma once
// Rigid transforms read from files: a rotation that is not orthonormal (a typo, a
// transposed or scaled matrix) is rejected rather than silently used.

#include <string_view>

#include <Eigen/Geometry>

namespace vkloco::camera {

// Largest |R^T R - I| accepted: calibration files store rotations in float (about 1e-7)
// or to six decimals (about 1e-6).
inline constexpr double kRotationTolerance = 1e-5;

// The transform (rotation, translation); throws vkloco::Error naming `name` when the
// rotation is not orthonormal with determinant +1 to within `tolerance`.
Eigen::Isometry3d checked_rigid_transform(const Eigen::Matrix3d& rotation,
                                          const Eigen::Vector3d& translation,
                                          std::string_view name,
                                          double tolerance = kRotationTolerance);

// The rotation nearest to `matrix` (its orthogonal polar factor), for one stored more
// coarsely than kRotationTolerance: a rotation when det matrix > 0.
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& matrix);

}  // namespace vkloco::camera
