#pragma once
// Projection, its Jacobians and iterative unprojection of one camera, written once as a
// template on the scalar type: float reproduces the k4a SDK (which computes in float),
// double is the accurate path. Only CameraModel<float> and CameraModel<double> exist.

#include <optional>

#include <Eigen/Core>

#include "camera_params.h"
#include "vkloco/camera/intrinsics.hpp"

namespace vkloco::camera {

// A pixel and the Jacobian of that pixel with respect to the projected input (2x2 for a
// normalized point, 2x3 for a camera-frame point).
template <typename Scalar, int InputDim>
struct PixelAndJacobian {
  Eigen::Matrix<Scalar, 2, 1> uv_px;
  Eigen::Matrix<Scalar, 2, InputDim> d_uv;
};

template <typename Scalar>
// One camera's distorted projection and unprojection in Scalar (float or double).
class CameraModel {
 public:
  // A pixel or a normalized point.
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  // A camera-frame point, metres.
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;

  // Validates the intrinsics (vkloco::Error if invalid) and converts them to Scalar.
  explicit CameraModel(const Intrinsics& intrinsics);

  // The intrinsics it was made from.
  const Intrinsics& intrinsics() const { return intrinsics_; }

  // Pixel of camera-frame point p_c; nullopt when z <= 0 or the point lies beyond the
  // metric radius, where the polynomial folds back (it is never folded back).
  std::optional<Vector2> project(const Vector3& p_c) const;

  // Pixel of the normalized point (x, y) = (X/Z, Y/Z); nullopt beyond the metric radius.
  std::optional<Vector2> project_normalized(const Vector2& xy) const;

  // project_normalized() and d(u, v)/d(x, y), the analytic Jacobian the SDK uses for its
  // Gauss-Newton unprojection.
  std::optional<PixelAndJacobian<Scalar, 2>> project_normalized_with_jacobian(
      const Vector2& xy) const;

  // project() and d(u, v)/d(X, Y, Z).
  std::optional<PixelAndJacobian<Scalar, 3>> project_with_jacobian(const Vector3& p_c) const;

  // Normalized ray (x, y) at z = 1 that projects to pixel uv_px, found as the SDK does
  // (radial inverse, tangential correction, up to 20 Gauss-Newton passes); nullopt when
  // it does not converge to 1e-6 px^2 or an iterate leaves the metric radius.
  std::optional<Vector2> unproject(const Vector2& uv_px) const;

 private:
  using Matrix22 = Eigen::Matrix<Scalar, 2, 2>;

  // The pixel of normalized point xy, and d(u, v)/d(x, y) into *d_uv unless it is null.
  std::optional<Vector2> distort(const Vector2& xy, Matrix22* d_uv) const;
  Vector2 initial_ray_guess(const Vector2& uv_px) const;

  Intrinsics intrinsics_;
  bool pinhole_;
  Scalar fx_, fy_, cx_, cy_;
  Scalar k1_, k2_, k3_, k4_, k5_, k6_;
  Scalar p1_, p2_, codx_, cody_;
  Scalar metric_radius_;
};

extern template class CameraModel<float>;
extern template class CameraModel<double>;

// The GPU layout of the intrinsics, read by shaders/include/camera.glsl's
// camera_project(); validates them first (vkloco::Error if invalid).
shader_layout::CameraParams to_gpu_params(const Intrinsics& intrinsics);

}  // namespace vkloco::camera
