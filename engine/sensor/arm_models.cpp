#include "arm_models.hpp"

#include <Eigen/Geometry>

#include "box_mesh.hpp"

namespace vkloco::sensor {
namespace {

// A square bar from a to b.
void add_bar(mesh::Mesh& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double thickness) {
  const Eigen::Vector3d x = (b - a).normalized();
  Eigen::Vector3d y = x.cross(Eigen::Vector3d::UnitZ());
  y = y.norm() > 1e-6 ? y.normalized() : Eigen::Vector3d::UnitY();
  Eigen::Matrix3d axes;
  axes << x, y, x.cross(y);
  add_box(m, 0.5 * (a + b), axes, Eigen::Vector3d(0.5 * (b - a).norm(), 0.5 * thickness, 0.5 * thickness));
}

}  // namespace

mesh::Model make_arms(const ArmOptions& o) {
  mesh::Mesh m;
  m.name = "arms";
  m.material.base_color = o.color;
  for (const double side : {1.0, -1.0}) {
    const Eigen::Vector3d grip(o.grip.x(), side * o.grip.y(), o.grip.z());
    const Eigen::Vector3d shoulder(o.shoulder.x(), side * o.shoulder.y(), o.shoulder.z());
    add_box(m, grip, Eigen::Matrix3d::Identity(), 0.5 * o.hand_size);
    add_bar(m, grip, shoulder, o.arm_thickness_m);
  }
  mesh::compute_normals(m);
  return {{m}};
}

}  // namespace vkloco::sensor
