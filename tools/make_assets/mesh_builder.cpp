#include "mesh_builder.hpp"

#include <cmath>

namespace vkloco::assets {

MeshBuilder::MeshBuilder(std::string name, const mesh::Material& material) {
  mesh_.name = std::move(name);
  mesh_.material = material;
}

Vector2f MeshBuilder::planar_uv(const Vector3f& position, const Vector3f& normal) const {
  if (uv_tile_m_ <= 0.0f) return Vector2f::Zero();
  // Project onto the plane most facing the normal, so that textures keep their scale.
  const Vector3f a = normal.cwiseAbs();
  Vector2f uv;
  if (a.z() >= a.x() && a.z() >= a.y()) {
    uv = {position.x(), -position.y()};
  } else if (a.x() >= a.y()) {
    uv = {position.y(), -position.z()};
  } else {
    uv = {position.x(), -position.z()};
  }
  return uv / uv_tile_m_;
}

void MeshBuilder::add_triangle(const std::array<Vertex, 3>& corners) {
  const Vector3f geometric =
      (corners[1].position - corners[0].position).cross(corners[2].position - corners[0].position);
  const bool flip = geometric.dot(corners[0].normal + corners[1].normal + corners[2].normal) < 0.0f;
  const auto base = static_cast<std::uint32_t>(mesh_.positions.size());
  for (const Vertex& v : corners) {
    mesh_.positions.push_back(v.position);
    mesh_.normals.push_back(v.normal.normalized());
    mesh_.uvs.push_back(uv_tile_m_ > 0.0f ? planar_uv(v.position, v.normal) : v.uv);
  }
  mesh_.indices.insert(mesh_.indices.end(), {base, flip ? base + 2 : base + 1, flip ? base + 1 : base + 2});
}

void MeshBuilder::add_quad(const std::array<Vertex, 4>& corners) {
  add_triangle({corners[0], corners[1], corners[2]});
  add_triangle({corners[0], corners[2], corners[3]});
}

void MeshBuilder::add_textured_quad(const std::array<Vector3f, 4>& corners, const Vector3f& outward) {
  const float tile = uv_tile_m_;
  uv_tile_m_ = 0.0f;
  add_quad({Vertex{corners[0], outward, {0, 0}}, Vertex{corners[1], outward, {1, 0}},
            Vertex{corners[2], outward, {1, 1}}, Vertex{corners[3], outward, {0, 1}}});
  uv_tile_m_ = tile;
}

void MeshBuilder::add_hexahedron(const std::array<Vector3f, 8>& c) {
  Vector3f centre = Vector3f::Zero();
  for (const Vector3f& p : c) centre += p / 8.0f;
  // Each face as four corner indices in order around it.
  constexpr int kFaces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& face : kFaces) {
    const Vector3f face_centre = (c[face[0]] + c[face[1]] + c[face[2]] + c[face[3]]) / 4.0f;
    Vector3f normal = (c[face[2]] - c[face[0]]).cross(c[face[3]] - c[face[1]]).normalized();
    if (normal.dot(face_centre - centre) < 0.0f) normal = -normal;
    add_quad({Vertex{c[face[0]], normal}, Vertex{c[face[1]], normal}, Vertex{c[face[2]], normal},
              Vertex{c[face[3]], normal}});
  }
}

void MeshBuilder::add_box(const Isometry3f& pose, const Vector3f& size_m) {
  std::array<Vector3f, 8> corners;
  for (int i = 0; i < 8; ++i) {
    const Vector3f unit((i & 1) ? 0.5f : -0.5f, (i & 2) ? 0.5f : -0.5f, (i & 4) ? 0.5f : -0.5f);
    corners[i] = pose * Vector3f(unit.cwiseProduct(size_m));
  }
  add_hexahedron(corners);
}

void MeshBuilder::add_box_between(const Vector3f& low, const Vector3f& high) {
  add_box(Isometry3f(Eigen::Translation3f((low + high) / 2.0f)), high - low);
}

namespace {

Vector3f ring_point(float radius, float angle, float z) {
  return {radius * std::cos(angle), radius * std::sin(angle), z};
}

bool is_full_turn(const RevolvedSection& s) {
  return std::abs(s.angle_end_rad - s.angle_begin_rad) >= 6.283185f;
}

// The angle of ring step i. A full turn ends on its first step's angle itself: cos and
// sin of 2 pi in float are not exactly those of 0, and the seam would stay open.
float section_angle(const RevolvedSection& s, int i) {
  if (is_full_turn(s) && i == s.segments) i = 0;
  return s.angle_begin_rad + (s.angle_end_rad - s.angle_begin_rad) * static_cast<float>(i) /
                                 static_cast<float>(s.segments);
}

}  // namespace

void MeshBuilder::add_revolved_surface(const Isometry3f& pose, const RevolvedSection& s, float radius,
                                       bool outward) {
  for (int i = 0; i < s.segments; ++i) {
    const float a0 = section_angle(s, i), a1 = section_angle(s, i + 1);
    const float sign = outward ? 1.0f : -1.0f;
    const Vector3f n0 = pose.linear() * Vector3f(sign * std::cos(a0), sign * std::sin(a0), 0.0f);
    const Vector3f n1 = pose.linear() * Vector3f(sign * std::cos(a1), sign * std::sin(a1), 0.0f);
    add_quad({Vertex{pose * ring_point(radius, a0, s.z_min_m), n0}, Vertex{pose * ring_point(radius, a1, s.z_min_m), n1},
              Vertex{pose * ring_point(radius, a1, s.z_max_m), n1}, Vertex{pose * ring_point(radius, a0, s.z_max_m), n0}});
  }
}

void MeshBuilder::add_revolved_end(const Isometry3f& pose, const RevolvedSection& s, float z, float side) {
  const Vector3f normal = pose.linear() * Vector3f(0.0f, 0.0f, side);
  for (int i = 0; i < s.segments; ++i) {
    const float a0 = section_angle(s, i), a1 = section_angle(s, i + 1);
    if (s.inner_radius_m <= 0.0f) {
      add_triangle({Vertex{pose * Vector3f(0.0f, 0.0f, z), normal},
                    Vertex{pose * ring_point(s.outer_radius_m, a0, z), normal},
                    Vertex{pose * ring_point(s.outer_radius_m, a1, z), normal}});
    } else {
      add_quad({Vertex{pose * ring_point(s.inner_radius_m, a0, z), normal},
                Vertex{pose * ring_point(s.outer_radius_m, a0, z), normal},
                Vertex{pose * ring_point(s.outer_radius_m, a1, z), normal},
                Vertex{pose * ring_point(s.inner_radius_m, a1, z), normal}});
    }
  }
}

void MeshBuilder::add_revolved_cut(const Isometry3f& pose, const RevolvedSection& s, float angle,
                                   float side) {
  // The cut face of a partial turn faces along the tangent, away from the section.
  const Vector3f normal = pose.linear() * Vector3f(-std::sin(angle) * side, std::cos(angle) * side, 0.0f);
  add_quad({Vertex{pose * ring_point(s.inner_radius_m, angle, s.z_min_m), normal},
            Vertex{pose * ring_point(s.outer_radius_m, angle, s.z_min_m), normal},
            Vertex{pose * ring_point(s.outer_radius_m, angle, s.z_max_m), normal},
            Vertex{pose * ring_point(s.inner_radius_m, angle, s.z_max_m), normal}});
}

void MeshBuilder::add_revolved(const Isometry3f& pose, const RevolvedSection& s) {
  add_revolved_surface(pose, s, s.outer_radius_m, true);
  if (s.inner_radius_m > 0.0f) add_revolved_surface(pose, s, s.inner_radius_m, false);
  add_revolved_end(pose, s, s.z_min_m, -1.0f);
  add_revolved_end(pose, s, s.z_max_m, 1.0f);
  if (!is_full_turn(s)) {
    add_revolved_cut(pose, s, s.angle_begin_rad, -1.0f);
    add_revolved_cut(pose, s, s.angle_end_rad, 1.0f);
  }
}

void MeshBuilder::add_bar(const Vector3f& from, const Vector3f& to, float radius_m, int segments) {
  const float length = (to - from).norm();
  add_revolved(pose_with_z_axis((from + to) / 2.0f, to - from),
               {.outer_radius_m = radius_m, .z_min_m = -length / 2.0f, .z_max_m = length / 2.0f,
                .segments = segments});
}

mesh::Mesh MeshBuilder::build() const {
  mesh::Mesh mesh = mesh_;
  // Only textured meshes need texture coordinates.
  if (!mesh.material.texture) mesh.uvs.clear();
  return mesh;
}

Isometry3f pose_with_z_axis(const Vector3f& translation, const Vector3f& z_axis) {
  Isometry3f pose = Isometry3f::Identity();
  pose.linear() = Eigen::Quaternionf::FromTwoVectors(Vector3f::UnitZ(), z_axis).toRotationMatrix();
  pose.translation() = translation;
  return pose;
}

}  // namespace vkloco::assets
