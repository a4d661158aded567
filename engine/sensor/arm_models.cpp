#include "arm_models.hpp"

#include <array>

#include <Eigen/Geometry>

namespace vkloco::sensor {
namespace {

// A box centred at `centre` with its axes the columns of `axes` scaled by `half`.
void add_box(mesh::Mesh& m, const Eigen::Vector3d& centre, const Eigen::Matrix3d& axes,
             const Eigen::Vector3d& half) {
  const auto base = static_cast<std::uint32_t>(m.positions.size());
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d s((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
    m.positions.push_back((centre + axes * s.cwiseProduct(half)).cast<float>());
  }
  // Counter-clockwise from outside for a right-handed `axes`.
  constexpr std::array<std::uint32_t, 36> faces{0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                                                2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  for (std::uint32_t f : faces) m.indices.push_back(base + f);
}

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
