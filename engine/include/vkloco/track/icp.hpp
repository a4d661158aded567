#pragma once
// Point-to-plane ICP in the distorted image (paper section IV, eq. 3-4; DESIGN.md, tracker
// step 5): the association gates, the 29 sums one step reduces to, the CPU reference of
// that reduction, and the 6x6 solve on SE(3).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <span>

#include "vkloco/camera/intrinsics.hpp"
#include "vkloco/track/pyramid.hpp"

namespace vkloco::track {

enum class RobustKernel { none, huber, tukey };

struct IcpOptions {
  double delta_d_m = 0.05;                   // largest 3-D distance of a correspondence
  double delta_theta_rad = 45.0 * M_PI / 180.0;  // largest angle between their normals
  RobustKernel robust = RobustKernel::none;  // weights on the point-to-plane residual
  double robust_scale_m = 0.01;              // Huber's k or Tukey's c
};

// The 29 floats of one step: JtJ's upper triangle (21, row by row), Jtr (6), sum of r^2,
// and the number of correspondences.
using IcpSums = std::array<float, 29>;

struct NormalEquations {
  Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> Jtr = Eigen::Matrix<double, 6, 1>::Zero();
  double sum_r2 = 0.0;
  double count = 0.0;
};

NormalEquations to_normal_equations(const IcpSums& sums);

// The CPU reference of shaders/track/icp_associate.comp and its reduction: the sums of one
// step for model pixels in `rect`, the model moved by `model_to_captured` and projected
// into `captured` with `captured_camera`; captured pixels outside `captured_rect` are not
// used (they were not computed this frame). Sums in double, returned as floats.
IcpSums associate_and_reduce(const PyramidLevel& model, const PyramidLevel& captured,
                             const camera::Intrinsics& captured_camera,
                             const Eigen::Isometry3d& model_to_captured, const PixelRect& rect,
                             const PixelRect& captured_rect, const IcpOptions& options);

// The increment xi = (translation, rotation) minimizing the linearized energy
// (JtJ xi = -Jtr, LDLT in double); nullopt when there are fewer than 6 correspondences or
// the system is singular.
std::optional<Eigen::Matrix<double, 6, 1>> solve_increment(const NormalEquations& equations);

// How well a step's correspondences pin the pose: the weakest over the strongest
// eigenvalue of JtJ re-expressed for rotations about the object's centre `centre_c` (in
// the captured camera) and scaled by the object's radius, so that rotations count as the
// motion they cause at the object's rim. 0 when a direction is free (a plane seen alone),
// about 0.1 for a box seen on three faces; independent of distance and size.
double constraint_ratio(const NormalEquations& equations, const Eigen::Vector3d& centre_c, double radius_m);

// exp(xi) on SE(3), xi = (translation, rotation vector): the left update T <- exp(xi) T.
Eigen::Isometry3d se3_exp(const Eigen::Matrix<double, 6, 1>& xi);

}  // namespace vkloco::track
