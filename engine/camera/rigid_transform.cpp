#include "rigid_transform.hpp"

#include <string>

#include <Eigen/SVD>

#include "vkloco/number_text.hpp"
#include "vkloco/error.hpp"

namespace vkloco::camera {

Eigen::Isometry3d checked_rigid_transform(const Eigen::Matrix3d& rotation,
                                          const Eigen::Vector3d& translation,
                                          std::string_view name, double tolerance) {
  const double orthonormality_error =
      (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double determinant = rotation.determinant();
  if (!(orthonormality_error <= tolerance) || !(determinant > 0.0)) {
    throw Error(std::string(name) +
                " must have an orthonormal rotation R with det R = +1 (|R^T R - I| <= " +
                number_text(tolerance) + "), got |R^T R - I| = " +
                number_text(orthonormality_error) + " and det R = " + number_text(determinant));
  }
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = rotation;
  transform.translation() = translation;
  return transform;
}

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& matrix) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(matrix, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

}  // namespace vkloco::camera
