#pragma once
// The invariants of a model that load_model() returned, shared by the glTF, glb, OBJ and
// PLY targets: the renderers and the subdivision index into these arrays unchecked.

#include <string>

#include "checks.hpp"
#include "vkloco/mesh/mesh.hpp"

namespace vkloco::fuzz {

inline void require_valid(const mesh::Model& model) {
  require(!model.meshes.empty(), "a model without meshes");
  for (const mesh::Mesh& mesh : model.meshes) {
    const std::size_t vertices = mesh.positions.size();
    require(!mesh.indices.empty() && mesh.indices.size() % 3 == 0,
            "index count " + std::to_string(mesh.indices.size()) + " is not a positive multiple of 3");
    for (const std::uint32_t index : mesh.indices) {
      require(index < vertices, "index " + std::to_string(index) + " is out of range");
    }
    require(mesh.normals.size() == vertices, "a normal count other than the position count");
    require(mesh.uvs.empty() || mesh.uvs.size() == vertices, "a UV count other than the position count");
    for (std::size_t i = 0; i < vertices; ++i) {
      require(all_finite(mesh.positions[i]), "a position that is not finite");
      require(all_finite(mesh.normals[i]), "a normal that is not finite");
    }
    for (const Eigen::Vector2f& uv : mesh.uvs) require(all_finite(uv), "a UV that is not finite");
    require(all_finite(mesh.material.base_color), "a base colour that is not finite");
    if (const auto& texture = mesh.material.texture) {
      require(texture->width > 0 && texture->height > 0 &&
                  texture->rgba.size() == static_cast<std::size_t>(texture->width) * texture->height * 4,
              "a texture whose byte count does not match its size");
    }
  }
}

}  // namespace vkloco::fuzz
