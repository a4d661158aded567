#pragma once
// The error between two poses, as the tracker's tests and benchmarks report it:
// translation in metres and the geodesic rotation angle in degrees.

#include <Eigen/Geometry>
#include <cmath>

namespace vkloco::test {

struct PoseError {
  double translation_m;
  double rotation_deg;
};

inline PoseError error_between(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Isometry3d d = a.inverse() * b;
  return {d.translation().norm(), Eigen::AngleAxisd(d.linear()).angle() * 180.0 / M_PI};
}

}  // namespace vkloco::test
