#pragma once
// Finely tessellated test shapes (object frame, metres, outward counter-clockwise faces).

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

namespace vkloco::test {

struct Shape {
  std::vector<Eigen::Vector3f> positions;
  std::vector<std::uint32_t> indices;

  void add_quad_grid(const Eigen::Vector3f& origin, const Eigen::Vector3f& du,
                     const Eigen::Vector3f& dv, int nu, int nv) {
    const auto base = static_cast<std::uint32_t>(positions.size());
    for (int j = 0; j <= nv; ++j) {
      for (int i = 0; i <= nu; ++i) positions.push_back(origin + du * float(i) / float(nu) + dv * float(j) / float(nv));
    }
    const auto at = [&](int i, int j) { return base + std::uint32_t(j * (nu + 1) + i); };
    for (int j = 0; j < nv; ++j) {
      for (int i = 0; i < nu; ++i) {
        indices.insert(indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
        indices.insert(indices.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      }
    }
  }
};

// A square of side `size_m` in the object's z = 0 plane, facing -z.
inline Shape make_plane(float size_m, int cells) {
  Shape s;
  const float h = size_m / 2;
  s.add_quad_grid({-h, -h, 0}, {0, size_m, 0}, {size_m, 0, 0}, cells, cells);
  return s;
}

// An axis-aligned box centred at the origin.
inline Shape make_box(const Eigen::Vector3f& size_m, int cells) {
  Shape s;
  const Eigen::Vector3f h = size_m / 2;
  const float x = size_m.x(), y = size_m.y(), z = size_m.z();
  s.add_quad_grid({-h.x(), -h.y(), -h.z()}, {0, y, 0}, {x, 0, 0}, cells, cells);  // -z
  s.add_quad_grid({-h.x(), -h.y(), h.z()}, {x, 0, 0}, {0, y, 0}, cells, cells);   // +z
  s.add_quad_grid({-h.x(), -h.y(), -h.z()}, {x, 0, 0}, {0, 0, z}, cells, cells);  // -y
  s.add_quad_grid({-h.x(), h.y(), -h.z()}, {0, 0, z}, {x, 0, 0}, cells, cells);   // +y
  s.add_quad_grid({-h.x(), -h.y(), -h.z()}, {0, 0, z}, {0, y, 0}, cells, cells);  // -x
  s.add_quad_grid({h.x(), -h.y(), -h.z()}, {0, y, 0}, {0, 0, z}, cells, cells);   // +x
  return s;
}

// A closed cylinder around the object's y axis.
inline Shape make_cylinder(float radius_m, float length_m, int segments, int rings) {
  Shape s;
  const float h = length_m / 2;
  for (int j = 0; j <= rings; ++j) {
    for (int i = 0; i < segments; ++i) {
      const float a = 2.0f * float(M_PI) * float(i) / float(segments);
      s.positions.push_back({radius_m * std::cos(a), -h + length_m * float(j) / float(rings), radius_m * std::sin(a)});
    }
  }
  const auto at = [&](int i, int j) { return std::uint32_t(j * segments + (i % segments)); };
  for (int j = 0; j < rings; ++j) {
    for (int i = 0; i < segments; ++i) {
      s.indices.insert(s.indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      s.indices.insert(s.indices.end(), {at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  }
  for (int cap = 0; cap < 2; ++cap) {
    const int ring = cap == 0 ? 0 : rings;
    const auto centre = static_cast<std::uint32_t>(s.positions.size());
    s.positions.push_back({0, cap == 0 ? -h : h, 0});
    for (int i = 0; i < segments; ++i) {
      if (cap == 0) s.indices.insert(s.indices.end(), {centre, at(i + 1, ring), at(i, ring)});
      else s.indices.insert(s.indices.end(), {centre, at(i, ring), at(i + 1, ring)});
    }
  }
  return s;
}

}  // namespace vkloco::test
