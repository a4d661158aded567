#include "vkloco/track/icp.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "vkloco/camera/camera_model.hpp"

namespace vkloco::track {
namespace {

double robust_weight(const IcpOptions& o, double r) {
  const double a = std::abs(r);
  switch (o.robust) {
    case RobustKernel::none: return 1.0;
    case RobustKernel::huber: return a <= o.robust_scale_m ? 1.0 : o.robust_scale_m / a;
    case RobustKernel::tukey: {
      const double t = a / o.robust_scale_m;
      return t < 1.0 ? (1.0 - t * t) * (1.0 - t * t) : 0.0;
    }
  }
  return 1.0;
}

}  // namespace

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

IcpSums associate_and_reduce(const PyramidLevel& model, const PyramidLevel& captured,
                             const camera::Intrinsics& captured_camera,
                             const Eigen::Isometry3d& model_to_captured, const PixelRect& rect,
                             const PixelRect& captured_rect, const IcpOptions& options) {
  // Float projection, as camera.glsl does, so that both pick the same captured pixels.
  const camera::CameraModel<float> camera(captured_camera);
  const Eigen::Matrix4f T = model_to_captured.matrix().cast<float>();
  const float cos_theta = static_cast<float>(std::cos(options.delta_theta_rad));
  const float delta_d2 = static_cast<float>(options.delta_d_m * options.delta_d_m);
  std::array<double, 29> sums{};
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
      if (n_moved.dot(nc.head<3>()) < cos_theta) continue;
      const double r = d.cast<double>().dot(nc.head<3>().cast<double>());
      const double w = robust_weight(options, r);
      Eigen::Matrix<double, 6, 1> J;
      J << nc.head<3>().cast<double>(), pc.cast<double>().cross(nc.head<3>().cast<double>());
      int k = 0;
      for (int a = 0; a < 6; ++a) {
        for (int b = a; b < 6; ++b) sums[std::size_t(k++)] += w * J(a) * J(b);
      }
      for (int a = 0; a < 6; ++a) sums[std::size_t(21 + a)] += w * J(a) * r;
      sums[27] += r * r;
      sums[28] += 1.0;
    }
  }
  IcpSums out;
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = static_cast<float>(sums[k]);
  return out;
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

double constraint_ratio(const NormalEquations& e, const Eigen::Vector3d& centre_c, double radius_m) {
  if (!(radius_m > 0.0) || !(e.count > 0.0)) return 0.0;
  // A motion (t', w) about the centre is (t' + c x w, w) about the camera: J' = J B.
  Eigen::Matrix<double, 6, 6> B = Eigen::Matrix<double, 6, 6>::Identity();
  B.topRightCorner<3, 3>() << 0, -centre_c.z(), centre_c.y(), centre_c.z(), 0, -centre_c.x(), -centre_c.y(),
      centre_c.x(), 0;
  Eigen::Matrix<double, 6, 1> scale;
  scale << 1, 1, 1, Eigen::Vector3d::Constant(1.0 / radius_m);
  const Eigen::Matrix<double, 6, 6> M = scale.asDiagonal() * B.transpose() * e.JtJ * B * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen(M, Eigen::EigenvaluesOnly);
  const auto& values = eigen.eigenvalues();  // increasing
  return values(5) > 0.0 ? std::max(0.0, values(0) / values(5)) : 0.0;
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
