#include "vkloco/mesh/load_model.hpp"

#include <algorithm>
#include <cctype>

#include "loaders.hpp"
#include "vkloco/error.hpp"

namespace vkloco::mesh {

namespace {

std::string lowercase_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

Model load_by_extension(const std::filesystem::path& path) {
  const std::string extension = lowercase_extension(path);
  if (extension == ".gltf") return load_gltf(path, false);
  if (extension == ".glb") return load_gltf(path, true);
  if (extension == ".obj") return load_obj(path);
  if (extension == ".ply") return load_ply(path);
  throw Error(path.string() + ": unknown model format '" + extension +
              "', expected .gltf, .glb, .obj or .ply");
}

}  // namespace

Model load_model(const std::filesystem::path& path) {
  Model model = load_by_extension(path);
  // Primitives without triangles (e.g. a degenerate strip) carry nothing to render.
  std::erase_if(model.meshes, [](const Mesh& mesh) { return mesh.indices.empty(); });
  if (model.meshes.empty()) {
    throw Error(path.string() + ": the model is empty, it has no triangles");
  }
  for (Mesh& mesh : model.meshes) {
    const bool has_normals = !mesh.normals.empty();
    // Placeholder normals let check_mesh vet the indices before compute_normals uses them.
    if (!has_normals) mesh.normals.assign(mesh.positions.size(), Eigen::Vector3f::UnitZ());
    check_mesh(mesh, path.string());
    if (!has_normals) compute_normals(mesh);
  }
  return model;
}

}  // namespace vkloco::mesh
