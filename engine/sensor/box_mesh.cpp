#include "box_mesh.hpp"

#include <array>

namespace vkloco::sensor {

void add_box(mesh::Mesh& m, const Eigen::Vector3d& centre, const Eigen::Matrix3d& axes, const Eigen::Vector3d& half) {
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

void add_box_between(mesh::Mesh& m, const Eigen::Vector3d& low, const Eigen::Vector3d& high) {
  add_box(m, 0.5 * (low + high), Eigen::Matrix3d::Identity(), 0.5 * (high - low));
}

}  // namespace vkloco::sensor
