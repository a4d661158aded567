#pragma once
// Point-to-plane ICP in the distorted image (paper section IV, eq. 3-4; DESIGN.md, tracker
// step 5): the association gates, the 29 sums one step reduces to, the CPU reference of
// that reduction, and the 6x6 solve on SE(3).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <span>

#include "pyramid.hpp"
#include "vkloco/camera/intrinsics.hpp"
#include "vkloco/track/options.hpp"

namespace vkloco::track {

// The factor on sigma of the data-driven scale: the kernel's constant for 95 % efficiency
// on normal noise (Huber 1.345, Tukey 4.6851); 0 for no kernel.
double robust_kernel_factor(RobustKernel kernel);

// The factor on (z / 1 m)^depth_sigma_exponent of the depth noise's floor under a step's
// scale: kernel factor x depth_sigma_at_1m_m, 0 for a fixed scale or no kernel.
double noise_floor_factor(const IcpOptions& options);

// The 29 floats of one step: JtJ's upper triangle (21, row by row), Jtr (6), sum of r^2,
// and the number of correspondences. JtJ and Jtr are weighted, r^2 and the count are not.
using IcpSums = std::array<float, 29>;

struct NormalEquations {
  Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> Jtr = Eigen::Matrix<double, 6, 1>::Zero();
  double sum_r2 = 0.0;
  double count = 0.0;
};

NormalEquations to_normal_equations(const IcpSums& sums);

struct IcpStep {
  IcpSums sums{};
  double robust_scale_m = 0.0;  // the scale the weights used (fixed, or from the data)
};

// The CPU reference of one GPU step (shaders/track/icp_residuals.comp, icp_scale.comp,
// icp_associate.comp and the reduction): the sums of one step for model pixels in `rect`,
// the model moved by `model_to_captured` and projected into `captured` with
// `captured_camera`; captured pixels outside `captured_rect` are not used (they were not
// computed this frame). Sums in double, returned as floats.
IcpStep associate_and_reduce(const PyramidLevel& model, const PyramidLevel& captured,
                             const camera::Intrinsics& captured_camera,
                             const Eigen::Isometry3d& model_to_captured, const PixelRect& rect,
                             const PixelRect& captured_rect, const IcpOptions& options);

// The quantile `share` (0.5: the median) of absolute residuals as the GPU takes it from
// its histogram (log-spaced bins 9.5 % wide from 1 um to 0.1 m, interpolated inside a
// bin); 0 for none.
double histogram_quantile(std::span<const double> abs_residuals_m, double share);

// The increment xi = (translation, rotation) minimizing the linearized energy
// (JtJ xi = -Jtr, LDLT in double); nullopt when there are fewer than 6 correspondences or
// the system is singular.
std::optional<Eigen::Matrix<double, 6, 1>> solve_increment(const NormalEquations& equations);

// How well a step's correspondences pin the pose: the weakest over the strongest
// eigenvalue of JtJ re-expressed for rotations about the object's centre `centre_c` (in
// the captured camera) and scaled by the object's radius, so that rotations count as the
// motion they cause at the object's rim. 0 when a direction is free (a plane seen alone),
// about 0.1 for a box seen on three faces; independent of distance and size. With
// `free_axis_c` (a direction in the captured camera), the rotation about the axis through
// the centre along it is left out: the figure of the five other directions, for a body of
// revolution whose roll its shape alone does not pin.
double constraint_ratio(const NormalEquations& equations, const Eigen::Vector3d& centre_c, double radius_m,
                        const std::optional<Eigen::Vector3d>& free_axis_c = std::nullopt);

// exp(xi) on SE(3), xi = (translation, rotation vector): the left update T <- exp(xi) T.
Eigen::Isometry3d se3_exp(const Eigen::Matrix<double, 6, 1>& xi);

}  // namespace vkloco::track
