#pragma once
// Invariants of the values the readers return, shared by the targets that read the same
// kinds: what a user of the value relies on without checking it again.

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "fuzz_support.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/intrinsics.hpp"

namespace vkloco::fuzz {

template <typename Derived>
bool all_finite(const Eigen::DenseBase<Derived>& values) {
  return values.allFinite();
}

// A rigid transform: finite, a rotation (orthonormal, det +1, to float-file rounding) and
// the last row 0 0 0 1.
inline void require_rigid(const Eigen::Isometry3d& pose, std::string_view what) {
  const Eigen::Matrix3d r = pose.linear();
  require(all_finite(pose.matrix()), std::string(what) + " is not finite");
  require((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-3 && r.determinant() > 0.0,
          std::string(what) + " is not a rotation");
  require(pose.matrix().row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)),
          std::string(what) + " has a last row other than 0 0 0 1");
}

// What validate() promises, checked independently of it: finite, positive sizes and focal
// lengths, a pinhole without distortion.
inline void require_valid(const camera::Intrinsics& camera, std::string_view what) {
  const std::string name(what);
  require(camera.width > 0 && camera.height > 0, name + " has a size that is not positive");
  require(std::isfinite(camera.fx) && std::isfinite(camera.fy) && camera.fx > 0.0 && camera.fy > 0.0,
          name + " has a focal length that is not finite and positive");
  require(std::isfinite(camera.cx) && std::isfinite(camera.cy) && std::isfinite(camera.p1) &&
              std::isfinite(camera.p2) && std::isfinite(camera.codx) && std::isfinite(camera.cody) &&
              std::isfinite(camera.metric_radius) && camera.metric_radius >= 0.0,
          name + " has a parameter that is not finite");
  for (const double k : camera.k) require(std::isfinite(k), name + " has a k that is not finite");
  if (camera.model == camera::LensModel::pinhole) {
    bool distortion = camera.p1 != 0.0 || camera.p2 != 0.0;
    for (const double k : camera.k) distortion = distortion || k != 0.0;
    require(!distortion, name + " is a pinhole with distortion terms");
  }
}

inline void require_valid(const camera::Calibration& calibration) {
  require(std::isfinite(calibration.depth_scale) && calibration.depth_scale > 0.0,
          "depth_scale is not finite and positive");
  require_valid(calibration.depth, "depth");
  if (calibration.color) require_valid(*calibration.color, "color");
  if (calibration.color_T_depth) {
    require(calibration.color.has_value(), "color_T_depth without a colour camera");
    require_rigid(*calibration.color_T_depth, "color_T_depth");
  }
  if (calibration.imu_T_depth) require_rigid(*calibration.imu_T_depth, "imu_T_depth");
}

}  // namespace vkloco::fuzz
