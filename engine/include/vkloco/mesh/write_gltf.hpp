#pragma once
// Writing models as glTF 2.0, the format in which vkloco commits its CAD assets.

#include <filesystem>

#include "vkloco/mesh/mesh.hpp"

namespace vkloco::mesh {

// How write_gltf encodes a model.
struct GltfWriteOptions {
  // Compress each mesh with KHR_draco_mesh_compression.
  bool draco = false;
  // Largest position error that Draco's quantization may introduce, metres; the
  // quantization bits are chosen per mesh from its extent to stay within it.
  double draco_position_tolerance_m = 1e-4;
};

// Writes the model as .glb or as .gltf with base64-embedded buffers (chosen by the
// extension), one glTF mesh and node per mesh, textures as embedded PNG. The file is
// written to a temporary name and renamed, so readers never see half a file. Throws
// vkloco::Error naming the file on an invalid model, an unknown extension or an I/O error.
void write_gltf(const Model& model, const std::filesystem::path& path,
                const GltfWriteOptions& options = {});

}  // namespace vkloco::mesh
