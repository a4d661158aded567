#include "vkloco/mesh/mesh.hpp"

#include <cmath>
#include <string>

#include "vkloco/error.hpp"

namespace vkloco::mesh {

std::size_t triangle_count(const Mesh& mesh) { return mesh.indices.size() / 3; }

std::size_t triangle_count(const Model& model) {
  std::size_t count = 0;
  for (const Mesh& mesh : model.meshes) count += triangle_count(mesh);
  return count;
}

Eigen::AlignedBox3f bounding_box(const Mesh& mesh) {
  Eigen::AlignedBox3f box;
  for (const Eigen::Vector3f& p : mesh.positions) box.extend(p);
  return box;
}

Eigen::AlignedBox3f bounding_box(const Model& model) {
  Eigen::AlignedBox3f box;
  for (const Mesh& mesh : model.meshes) box.extend(bounding_box(mesh));
  return box;
}

Mesh merge_meshes(const Model& model) {
  Mesh merged;
  merged.name = "merged";
  for (const Mesh& mesh : model.meshes) {
    const auto offset = static_cast<std::uint32_t>(merged.positions.size());
    merged.positions.insert(merged.positions.end(), mesh.positions.begin(), mesh.positions.end());
    merged.normals.insert(merged.normals.end(), mesh.normals.begin(), mesh.normals.end());
    for (std::uint32_t index : mesh.indices) merged.indices.push_back(offset + index);
  }
  return merged;
}

void compute_normals(Mesh& mesh) {
  // In double: the cross product of two float edges overflows float from edges of about
  // 1.8e19 on (a PLY with such coordinates gave NaN normals; found by fuzz/ply.cpp), double
  // holds it for any pair of finite floats.
  std::vector<Eigen::Vector3d> sums(mesh.positions.size(), Eigen::Vector3d::Zero());
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
    const Eigen::Vector3d pa = mesh.positions[a].cast<double>();
    // The cross product's length is twice the triangle's area: the weighting for free.
    const Eigen::Vector3d n =
        (mesh.positions[b].cast<double>() - pa).cross(mesh.positions[c].cast<double>() - pa);
    sums[a] += n;
    sums[b] += n;
    sums[c] += n;
  }
  mesh.normals.resize(sums.size());
  for (std::size_t v = 0; v < sums.size(); ++v) {
    const double length = sums[v].norm();
    mesh.normals[v] = length > 0.0 ? Eigen::Vector3f((sums[v] / length).cast<float>()) : Eigen::Vector3f::UnitZ();
  }
}

void apply_transform(Mesh& mesh, const Eigen::Affine3d& a_T_m) {
  // Most glTF nodes carry no transform; leaving their data untouched keeps it bit-exact.
  if (a_T_m.matrix() == Eigen::Matrix4d::Identity()) return;
  const Eigen::Affine3f transform = a_T_m.cast<float>();
  const Eigen::Matrix3f normal_matrix = transform.linear().inverse().transpose();
  for (Eigen::Vector3f& p : mesh.positions) p = transform * p;
  for (Eigen::Vector3f& n : mesh.normals) n = (normal_matrix * n).normalized();
  if (a_T_m.linear().determinant() < 0.0) {
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
    }
  }
}

namespace {

template <typename Vector>
void check_finite(const std::vector<Vector>& values, const char* attribute, const Mesh& mesh,
                  const std::string& source) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!values[i].allFinite()) {
      throw Error(source + ": mesh '" + mesh.name + "' has a NaN or inf " + attribute +
                  " at vertex " + std::to_string(i));
    }
  }
}

void check_count(std::size_t count, const char* attribute, const Mesh& mesh,
                 const std::string& source) {
  if (count != mesh.positions.size()) {
    throw Error(source + ": mesh '" + mesh.name + "' has " + std::to_string(count) + " " +
                attribute + " for " + std::to_string(mesh.positions.size()) +
                " positions, expected one per position");
  }
}

}  // namespace

void check_mesh(const Mesh& mesh, const std::string& source) {
  if (mesh.indices.size() % 3 != 0) {
    throw Error(source + ": mesh '" + mesh.name + "' has " + std::to_string(mesh.indices.size()) +
                " triangle indices, expected a multiple of 3");
  }
  for (std::size_t i = 0; i < mesh.indices.size(); ++i) {
    if (mesh.indices[i] >= mesh.positions.size()) {
      throw Error(source + ": mesh '" + mesh.name + "' index " +
                  std::to_string(mesh.indices[i]) + " of triangle " + std::to_string(i / 3) +
                  " is out of range, the mesh has " + std::to_string(mesh.positions.size()) +
                  " vertices");
    }
  }
  check_count(mesh.normals.size(), "normals", mesh, source);
  if (!mesh.uvs.empty()) check_count(mesh.uvs.size(), "UVs", mesh, source);
  check_finite(mesh.positions, "position", mesh, source);
  check_finite(mesh.normals, "normal", mesh, source);
  check_finite(mesh.uvs, "UV", mesh, source);
  const Texture* texture = mesh.material.texture.get();
  if (texture != nullptr &&
      (texture->width <= 0 || texture->height <= 0 ||
       texture->rgba.size() != static_cast<std::size_t>(texture->width) * texture->height * 4)) {
    throw Error(source + ": mesh '" + mesh.name + "' has a texture of " +
                std::to_string(texture->rgba.size()) + " bytes for " +
                std::to_string(texture->width) + "x" + std::to_string(texture->height) +
                " RGBA8 texels");
  }
}

}  // namespace vkloco::mesh
