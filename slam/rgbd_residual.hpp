#pragma once
// The one measurement model of the SLAM's optimizations (pose refinement, local bundle
// adjustment, relocalization): a map point seen by a camera as an undistorted ray and,
// where the feature has depth, an inverse depth. As in ORB-SLAM2's RGB-D mode the depth is
// a virtual stereo disparity bf / z, so that one robust threshold serves all three rows.

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vkloco::slam {

// The camera's scales: focal lengths turn ray errors into pixels, bf (focal length x a
// virtual baseline) turns inverse depth into disparity pixels.
struct ResidualScale {
  double fx = 1.0;
  double fy = 1.0;
  double bf = 1.0;
};

// Virtual baseline of the disparity row: the Kinect's 7.5 cm, as ORB-SLAM2's TUM settings.
inline constexpr double kVirtualBaselineM = 0.075;

// Chi-square thresholds at 95 % for 2 and 3 rows: an observation above them is an outlier.
inline constexpr double kChi2Ray = 5.991;
inline constexpr double kChi2RayDepth = 7.815;

// What one feature measured.
struct Observation {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // undistorted normalized ray
  double depth_m = 0.0;                          // 0 = no depth row
  double sigma_px = 1.0;                         // 1.2^octave
};

// Residual rows (2 or 3) of point p_w seen from the camera c_T_w = (q_cw, t_cw), each in
// units of its standard deviation. Templated for Ceres' automatic differentiation.
template <typename T>
bool rgbd_residual(const Observation& obs, const ResidualScale& scale, const T* q_cw,
                   const T* t_cw, const T* p_w, T* residual) {
  const Eigen::Map<const Eigen::Quaternion<T>> q(q_cw);
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(t_cw);
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(p_w);
  const Eigen::Matrix<T, 3, 1> p_c = q * p + t;
  // Behind the camera: a large, constant residual (robust loss caps it) rather than a
  // division by a tiny z.
  if (p_c.z() < T(1e-3)) {
    residual[0] = T(1e3);
    residual[1] = T(1e3);
    if (obs.depth_m > 0.0) residual[2] = T(1e3);
    return true;
  }
  const T inv_z = T(1) / p_c.z();
  const T inv_sigma = T(1.0 / obs.sigma_px);
  residual[0] = (T(scale.fx) * (p_c.x() * inv_z - T(obs.xy.x()))) * inv_sigma;
  residual[1] = (T(scale.fy) * (p_c.y() * inv_z - T(obs.xy.y()))) * inv_sigma;
  if (obs.depth_m > 0.0) {
    residual[2] = (T(scale.bf) * (inv_z - T(1.0 / obs.depth_m))) * inv_sigma;
  }
  return true;
}

// The squared norm of the residual at double precision, for inlier decisions.
inline double rgbd_chi2(const Observation& obs, const ResidualScale& scale,
                        const Eigen::Isometry3d& c_T_w, const Eigen::Vector3d& p_w) {
  const Eigen::Quaterniond q(c_T_w.rotation());
  const Eigen::Vector3d t = c_T_w.translation();
  double r[3] = {0, 0, 0};
  rgbd_residual(obs, scale, q.coeffs().data(), t.data(), p_w.data(), r);
  return r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
}

inline double chi2_threshold(const Observation& obs) {
  return obs.depth_m > 0.0 ? kChi2RayDepth : kChi2Ray;
}

}  // namespace vkloco::slam
