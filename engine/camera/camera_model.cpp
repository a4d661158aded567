// The camera model of the k4a SDK (src/transformation/intrinsic_transformation.c),
// written once for float and double. The operations follow the SDK's order so that
// CameraModel<float> rounds as the SDK does; shaders/include/camera.glsl mirrors
// project() and distort().

#include "vkloco/camera/camera_model.hpp"

#include <limits>

#include <Eigen/Dense>

namespace vkloco::camera {
namespace {

// The SDK's stopping rules: stop once the squared pixel error is below this, and reject
// the ray if the best squared error is above kMaxSquaredErrorPx2.
constexpr double kConvergedSquaredErrorPx2 = 1e-22;
constexpr double kMaxSquaredErrorPx2 = 1e-6;
constexpr int kMaxGaussNewtonPasses = 20;

template <typename Scalar>
Eigen::Matrix<Scalar, 2, 3> d_normalized_d_point(const Eigen::Matrix<Scalar, 3, 1>& p_c) {
  const Scalar inv_z = Scalar(1) / p_c.z();
  Eigen::Matrix<Scalar, 2, 3> d_xy;
  d_xy << inv_z, Scalar(0), -p_c.x() * inv_z * inv_z,  //
      Scalar(0), inv_z, -p_c.y() * inv_z * inv_z;
  return d_xy;
}

// The SDK inverts the 2x2 Jacobian by its adjugate; keeping its formula keeps the float
// path's rounding identical.
template <typename Scalar>
Eigen::Matrix<Scalar, 2, 2> invert_2x2(const Eigen::Matrix<Scalar, 2, 2>& J) {
  const Scalar inv_det = Scalar(1) / (J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0));
  Eigen::Matrix<Scalar, 2, 2> J_inv;
  J_inv << inv_det * J(1, 1), -inv_det * J(0, 1),  //
      -inv_det * J(1, 0), inv_det * J(0, 0);
  return J_inv;
}

const Intrinsics& validated(const Intrinsics& intrinsics) {
  validate(intrinsics);
  return intrinsics;
}

}  // namespace

template <typename Scalar>
CameraModel<Scalar>::CameraModel(const Intrinsics& intrinsics)
    : intrinsics_(validated(intrinsics)),
      pinhole_(intrinsics.model == LensModel::pinhole),
      fx_(Scalar(intrinsics.fx)),
      fy_(Scalar(intrinsics.fy)),
      cx_(Scalar(intrinsics.cx)),
      cy_(Scalar(intrinsics.cy)),
      k1_(Scalar(intrinsics.k[0])),
      k2_(Scalar(intrinsics.k[1])),
      k3_(Scalar(intrinsics.k[2])),
      k4_(Scalar(intrinsics.k[3])),
      k5_(Scalar(intrinsics.k[4])),
      k6_(Scalar(intrinsics.k[5])),
      p1_(Scalar(intrinsics.p1)),
      p2_(Scalar(intrinsics.p2)),
      codx_(Scalar(intrinsics.codx)),
      cody_(Scalar(intrinsics.cody)),
      metric_radius_(Scalar(effective_metric_radius(intrinsics))) {}

template <typename Scalar>
auto CameraModel<Scalar>::project(const Vector3& p_c) const -> std::optional<Vector2> {
  if (!(p_c.z() > Scalar(0))) return std::nullopt;
  return project_normalized(Vector2(p_c.x() / p_c.z(), p_c.y() / p_c.z()));
}

template <typename Scalar>
auto CameraModel<Scalar>::project_normalized(const Vector2& xy) const
    -> std::optional<Vector2> {
  return distort(xy, nullptr);
}

template <typename Scalar>
auto CameraModel<Scalar>::project_normalized_with_jacobian(const Vector2& xy) const
    -> std::optional<PixelAndJacobian<Scalar, 2>> {
  Matrix22 d_uv;
  const auto uv_px = distort(xy, &d_uv);
  if (!uv_px) return std::nullopt;
  return PixelAndJacobian<Scalar, 2>{*uv_px, d_uv};
}

// transformation_project_internal() of the SDK, Brown-Conrady branch; like the SDK it
// computes the Jacobian only when asked for.
template <typename Scalar>
auto CameraModel<Scalar>::distort(const Vector2& xy, Matrix22* d_uv) const
    -> std::optional<Vector2> {
  if (pinhole_) {
    if (d_uv) *d_uv << fx_, Scalar(0), Scalar(0), fy_;
    return Vector2(xy.x() * fx_ + cx_, xy.y() * fy_ + cy_);
  }
  const Scalar xp = xy.x() - codx_;
  const Scalar yp = xy.y() - cody_;
  const Scalar xp2 = xp * xp;
  const Scalar yp2 = yp * yp;
  const Scalar xyp = xp * yp;
  const Scalar rs = xp2 + yp2;
  if (rs > metric_radius_ * metric_radius_) return std::nullopt;
  const Scalar rss = rs * rs;
  const Scalar rsc = rss * rs;
  const Scalar a = Scalar(1) + k1_ * rs + k2_ * rss + k3_ * rsc;
  const Scalar b = Scalar(1) + k4_ * rs + k5_ * rss + k6_ * rsc;
  const Scalar bi = b != Scalar(0) ? Scalar(1) / b : Scalar(1);  // the SDK's guard
  const Scalar d = a * bi;

  // The SDK's Brown-Conrady tangential terms (p2 goes with x, p1 with y), summed before
  // they are added, as the SDK's `+=` does.
  const Scalar xp_d = xp * d + ((rs + Scalar(2) * xp2) * p2_ + Scalar(2) * xyp * p1_);
  const Scalar yp_d = yp * d + ((rs + Scalar(2) * yp2) * p1_ + Scalar(2) * xyp * p2_);
  const Vector2 uv_px((xp_d + codx_) * fx_ + cx_, (yp_d + cody_) * fy_ + cy_);
  if (!d_uv) return uv_px;

  const Scalar da_drs = k1_ + Scalar(2) * k2_ * rs + Scalar(3) * k3_ * rss;
  const Scalar db_drs = k4_ + Scalar(2) * k5_ * rs + Scalar(3) * k6_ * rss;
  const Scalar dd_drs_2 = Scalar(2) * ((da_drs * b - a * db_drs) * (bi * bi));
  const Scalar xy_dd_drs_2 = yp * (xp * dd_drs_2);
  Matrix22& J = *d_uv;
  J(0, 0) = fx_ * (d + xp * (xp * dd_drs_2) + Scalar(6) * xp * p2_ + Scalar(2) * yp * p1_);
  J(0, 1) = fx_ * (xy_dd_drs_2 + Scalar(2) * yp * p2_ + Scalar(2) * xp * p1_);
  J(1, 0) = fy_ * (xy_dd_drs_2 + Scalar(2) * xp * p1_ + Scalar(2) * yp * p2_);
  J(1, 1) = fy_ * (d + yp * yp * dd_drs_2 + Scalar(6) * yp * p1_ + Scalar(2) * xp * p2_);
  return uv_px;
}

template <typename Scalar>
auto CameraModel<Scalar>::project_with_jacobian(const Vector3& p_c) const
    -> std::optional<PixelAndJacobian<Scalar, 3>> {
  if (!(p_c.z() > Scalar(0))) return std::nullopt;
  const auto projected =
      project_normalized_with_jacobian(Vector2(p_c.x() / p_c.z(), p_c.y() / p_c.z()));
  if (!projected) return std::nullopt;
  return PixelAndJacobian<Scalar, 3>{projected->uv_px,
                                     projected->d_uv * d_normalized_d_point(p_c)};
}

// The SDK's starting point: invert the radial factor at the distorted radius (in double,
// as the SDK does), then undo the tangential terms to first order.
template <typename Scalar>
auto CameraModel<Scalar>::initial_ray_guess(const Vector2& uv_px) const -> Vector2 {
  const double xp_d = (double(uv_px.x()) - double(cx_)) / double(fx_) - double(codx_);
  const double yp_d = (double(uv_px.y()) - double(cy_)) / double(fy_) - double(cody_);
  const double rs = xp_d * xp_d + yp_d * yp_d;
  const double rss = rs * rs;
  const double rsc = rss * rs;
  const double a = 1.0 + double(k1_) * rs + double(k2_) * rss + double(k3_) * rsc;
  const double b = 1.0 + double(k4_) * rs + double(k5_) * rss + double(k6_) * rsc;
  const double ai = a != 0.0 ? 1.0 / a : 1.0;  // the SDK's guard
  const double di = ai * b;
  Scalar x = Scalar(xp_d * di);
  Scalar y = Scalar(yp_d * di);

  const Scalar two_xy = Scalar(2) * x * y;
  const Scalar xx = x * x;
  const Scalar yy = y * y;
  x -= (yy + Scalar(3) * xx) * p2_ + two_xy * p1_;
  y -= (xx + Scalar(3) * yy) * p1_ + two_xy * p2_;
  return Vector2(x + codx_, y + cody_);
}

// transformation_iterative_unproject() of the SDK: Gauss-Newton on the pixel error that
// keeps the best iterate and stops as soon as the error stops falling.
template <typename Scalar>
auto CameraModel<Scalar>::unproject(const Vector2& uv_px) const -> std::optional<Vector2> {
  if (pinhole_) return Vector2((uv_px.x() - cx_) / fx_, (uv_px.y() - cy_) / fy_);

  Vector2 xy = initial_ray_guess(uv_px);
  Vector2 best_xy = xy;
  Scalar best_error_px2 = std::numeric_limits<Scalar>::max();
  for (int pass = 0; pass < kMaxGaussNewtonPasses; ++pass) {
    Matrix22 d_uv;
    const auto projected_px = distort(xy, &d_uv);
    if (!projected_px) return std::nullopt;  // an iterate left the metric radius
    const Vector2 error_px = uv_px - *projected_px;
    const Scalar error_px2 = error_px.x() * error_px.x() + error_px.y() * error_px.y();
    if (error_px2 >= best_error_px2) break;
    best_error_px2 = error_px2;
    best_xy = xy;
    if (pass + 1 == kMaxGaussNewtonPasses || best_error_px2 < Scalar(kConvergedSquaredErrorPx2))
      break;
    xy += invert_2x2(d_uv) * error_px;
  }
  if (best_error_px2 > Scalar(kMaxSquaredErrorPx2)) return std::nullopt;
  return best_xy;
}

template class CameraModel<float>;
template class CameraModel<double>;

}  // namespace vkloco::camera
