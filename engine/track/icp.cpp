#include "icp.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <vector>

#include "track_layout.h"
#include "vkloco/camera/camera_model.hpp"

namespace vkloco::track {
namespace {

double robust_weight(RobustKernel kernel, double scale_m, double r) {
  const double a = std::abs(r);
  switch (kernel) {
    case RobustKernel::none: return 1.0;
    case RobustKernel::huber: return a <= scale_m ? 1.0 : scale_m / a;
    case RobustKernel::tukey: {
      const double t = a / scale_m;
      return t < 1.0 ? (1.0 - t * t) * (1.0 - t * t) : 0.0;
    }
  }
  return 1.0;
}

struct Correspondence {
  Eigen::Vector3d point;   // the model point moved into the captured camera
  Eigen::Vector3d normal;  // the model's normal, moved with it
  double r = 0.0;          // point-to-plane residual
  double noise_growth = 0.0;  // (z / 1 m)^exponent of the depth noise at the captured pixel
};

// The correspondences of one step, as shaders/include/icp_association.glsl finds them
// (float projection, as camera.glsl does, so that both pick the same captured pixels).
std::vector<Correspondence> associate(const PyramidLevel& model, const PyramidLevel& captured,
                                      const camera::Intrinsics& captured_camera,
                                      const Eigen::Isometry3d& model_to_captured, const PixelRect& rect,
                                      const PixelRect& captured_rect, const IcpOptions& options) {
  const camera::CameraModel<float> camera(captured_camera);
  const Eigen::Matrix4f T = model_to_captured.matrix().cast<float>();
  const float cos_theta = static_cast<float>(std::cos(options.delta_theta_rad));
  // As icp_association.glsl's angle_gate_cos: delta_theta, or 3x the captured normal's
  // angular noise at that depth where larger.
  const float noise_tan = float(options.depth_sigma_at_1m_m / std::sqrt(2.0)) * float(captured_camera.fx);
  const float exponent = float(options.depth_sigma_exponent);
  const auto angle_gate_cos = [&](float depth_m, float noise_growth) {
    const float tan_sigma = noise_tan * noise_growth / depth_m;
    return std::min(cos_theta, 1.0f / std::sqrt(1.0f + 9.0f * tan_sigma * tan_sigma));
  };
  const float delta_d2 = static_cast<float>(options.delta_d_m * options.delta_d_m);
  std::vector<Correspondence> out;
  for (int y = rect.y0; y < rect.y1; ++y) {
    for (int x = rect.x0; x < rect.x1; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(model.width) + std::size_t(x);
      const Eigen::Vector4f& vm = model.vertices[i];
      const Eigen::Vector4f& nm = model.normals[i];
      if (vm.w() == 0.0f || nm.w() == 0.0f) continue;
      const Eigen::Vector3f pc = (T * Eigen::Vector4f(vm.x(), vm.y(), vm.z(), 1.0f)).head<3>();
      const auto uv = camera.project(pc);
      if (!uv) continue;
      const int qx = int(std::floor((*uv).x() + 0.5f)), qy = int(std::floor((*uv).y() + 0.5f));
      if (!captured_rect.contains(qx, qy)) continue;
      const std::size_t j = std::size_t(qy) * std::size_t(captured.width) + std::size_t(qx);
      const Eigen::Vector4f& vc = captured.vertices[j];
      const Eigen::Vector4f& nc = captured.normals[j];
      if (vc.w() == 0.0f || nc.w() == 0.0f) continue;
      const Eigen::Vector3f d = pc - vc.head<3>();
      if (d.squaredNorm() > delta_d2) continue;
      const Eigen::Vector3f n_moved = T.topLeftCorner<3, 3>() * nm.head<3>();
      const float noise_growth = std::pow(vc.z(), exponent);
      if (n_moved.dot(nc.head<3>()) < angle_gate_cos(vc.z(), noise_growth)) continue;
      const Eigen::Vector3f n = n_moved.normalized();
      out.push_back({pc.cast<double>(), n.cast<double>(), double(d.dot(n)), double(noise_growth)});
    }
  }
  return out;
}

// The scale of the step's weights, as shaders/track/icp_scale.comp computes it.
double step_scale(const IcpOptions& options, const std::vector<Correspondence>& correspondences) {
  if (options.robust_scale_m) return *options.robust_scale_m;
  std::vector<double> abs_r;
  abs_r.reserve(correspondences.size());
  for (const Correspondence& c : correspondences) abs_r.push_back(std::abs(c.r));
  const double sigma_m = ICP_MAD_TO_SIGMA * histogram_quantile(abs_r, 0.5);
  return std::max({robust_kernel_factor(options.robust) * sigma_m, histogram_quantile(abs_r, options.robust_min_kept),
                   options.robust_min_scale_m});
}

}  // namespace

double noise_floor_factor(const IcpOptions& options) {
  return options.robust_scale_m ? 0.0 : robust_kernel_factor(options.robust) * options.depth_sigma_at_1m_m;
}

double robust_kernel_factor(RobustKernel kernel) {
  switch (kernel) {
    case RobustKernel::none: return 0.0;
    case RobustKernel::huber: return 1.345;
    case RobustKernel::tukey: return 4.6851;
  }
  return 0.0;
}

double histogram_quantile(std::span<const double> abs_residuals_m, double share) {
  if (abs_residuals_m.empty()) return 0.0;
  const double log_width = std::log(ICP_HISTOGRAM_MAX_M / ICP_HISTOGRAM_MIN_M) / (ICP_HISTOGRAM_BINS - 1);
  std::array<double, ICP_HISTOGRAM_BINS> counts{};
  for (double a : abs_residuals_m) {
    const double b = a < ICP_HISTOGRAM_MIN_M ? 0.0 : std::min(1.0 + std::floor(std::log(a / ICP_HISTOGRAM_MIN_M) / log_width),
                                                              double(ICP_HISTOGRAM_BINS - 1));
    counts[std::size_t(b)] += 1.0;
  }
  const double rank = share * double(abs_residuals_m.size());
  double below = 0.0;
  for (std::size_t b = 0; b < counts.size(); ++b) {
    if (counts[b] > 0.0 && below + counts[b] >= rank) {
      const double f = (rank - below) / counts[b];
      return b == 0 ? f * ICP_HISTOGRAM_MIN_M : ICP_HISTOGRAM_MIN_M * std::exp((double(b - 1) + f) * log_width);
    }
    below += counts[b];
  }
  return ICP_HISTOGRAM_MAX_M;
}

NormalEquations to_normal_equations(const IcpSums& sums) {
  NormalEquations e;
  int k = 0;
  for (int a = 0; a < 6; ++a) {
    for (int b = a; b < 6; ++b) {
      e.JtJ(a, b) = e.JtJ(b, a) = sums[std::size_t(k++)];
    }
  }
  for (int a = 0; a < 6; ++a) e.Jtr(a) = sums[std::size_t(21 + a)];
  e.sum_r2 = sums[27];
  e.count = sums[28];
  return e;
}

IcpStep associate_and_reduce(const PyramidLevel& model, const PyramidLevel& captured,
                             const camera::Intrinsics& captured_camera,
                             const Eigen::Isometry3d& model_to_captured, const PixelRect& rect,
                             const PixelRect& captured_rect, const IcpOptions& options) {
  const std::vector<Correspondence> correspondences =
      associate(model, captured, captured_camera, model_to_captured, rect, captured_rect, options);
  IcpStep step;
  step.robust_scale_m = step_scale(options, correspondences);
  std::array<double, 29> sums{};
  const double noise_factor = noise_floor_factor(options);
  for (const Correspondence& c : correspondences) {
    const double scale_m = std::max(step.robust_scale_m, noise_factor * c.noise_growth);
    const double w = robust_weight(options.robust, scale_m, c.r);
    Eigen::Matrix<double, 6, 1> J;
    J << c.normal, c.point.cross(c.normal);
    int k = 0;
    for (int a = 0; a < 6; ++a) {
      for (int b = a; b < 6; ++b) sums[std::size_t(k++)] += w * J(a) * J(b);
    }
    for (int a = 0; a < 6; ++a) sums[std::size_t(21 + a)] += w * J(a) * c.r;
    sums[27] += c.r * c.r;
    sums[28] += 1.0;
  }
  for (std::size_t k = 0; k < step.sums.size(); ++k) step.sums[k] = static_cast<float>(sums[k]);
  return step;
}

std::optional<Eigen::Matrix<double, 6, 1>> solve_increment(const NormalEquations& e) {
  if (e.count < 6.0) return std::nullopt;
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(e.JtJ);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return std::nullopt;
  // A near-singular system (a plane seen alone, a cylinder along its axis) leaves some
  // directions unconstrained; reject it rather than return a wild step.
  const Eigen::Matrix<double, 6, 1> d = ldlt.vectorD();
  if (d.minCoeff() <= 1e-12 * d.maxCoeff()) return std::nullopt;
  const Eigen::Matrix<double, 6, 1> xi = ldlt.solve(-e.Jtr);
  if (!xi.allFinite()) return std::nullopt;
  return xi;
}

namespace {

double eigenvalue_ratio(const Eigen::MatrixXd& M) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(M, Eigen::EigenvaluesOnly);
  const Eigen::VectorXd& values = eigen.eigenvalues();  // increasing
  const double largest = values(values.size() - 1);
  return largest > 0.0 ? std::max(0.0, values(0) / largest) : 0.0;
}

}  // namespace

double constraint_ratio(const NormalEquations& e, const Eigen::Vector3d& centre_c, double radius_m,
                        const std::optional<Eigen::Vector3d>& free_axis_c) {
  if (!(radius_m > 0.0) || !(e.count > 0.0)) return 0.0;
  // A motion (t', w) about the centre is (t' + c x w, w) about the camera: J' = J B.
  Eigen::Matrix<double, 6, 6> B = Eigen::Matrix<double, 6, 6>::Identity();
  B.topRightCorner<3, 3>() << 0, -centre_c.z(), centre_c.y(), centre_c.z(), 0, -centre_c.x(), -centre_c.y(),
      centre_c.x(), 0;
  Eigen::Matrix<double, 6, 1> scale;
  scale << 1, 1, 1, Eigen::Vector3d::Constant(1.0 / radius_m);
  const Eigen::Matrix<double, 6, 6> M = scale.asDiagonal() * B.transpose() * e.JtJ * B * scale.asDiagonal();
  if (!free_axis_c || !(free_axis_c->norm() > 0.0)) return eigenvalue_ratio(M);
  // M restricted to the complement of the roll (0, axis) in these coordinates: the first
  // column of the Householder reflection of the roll is the roll, its other five span the
  // complement.
  Eigen::Matrix<double, 6, 1> roll = Eigen::Matrix<double, 6, 1>::Zero();
  roll.tail<3>() = free_axis_c->normalized();
  const Eigen::HouseholderQR<Eigen::Matrix<double, 6, 1>> qr(roll);
  const Eigen::Matrix<double, 6, 6> Q = qr.householderQ();
  const Eigen::Matrix<double, 6, 5> complement = Q.rightCols<5>();
  return eigenvalue_ratio(complement.transpose() * M * complement);
}

Eigen::Isometry3d se3_exp(const Eigen::Matrix<double, 6, 1>& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d omega = xi.tail<3>();
  const double theta = omega.norm();
  Eigen::Matrix3d W;
  W << 0, -omega.z(), omega.y(), omega.z(), 0, -omega.x(), -omega.y(), omega.x(), 0;
  Eigen::Matrix3d R, V;
  if (theta < 1e-10) {
    R = Eigen::Matrix3d::Identity() + W;
    V = Eigen::Matrix3d::Identity() + 0.5 * W;
  } else {
    const double a = std::sin(theta) / theta;
    const double b = (1.0 - std::cos(theta)) / (theta * theta);
    const double c = (theta - std::sin(theta)) / (theta * theta * theta);
    R = Eigen::Matrix3d::Identity() + a * W + b * W * W;
    V = Eigen::Matrix3d::Identity() + b * W + c * W * W;
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = V * rho;
  return T;
}

}  // namespace vkloco::track
